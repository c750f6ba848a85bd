<!-- Leg exported from CAD in inches (leg_in.obj: 1.5 x 1.5 x 16 in, frame at the centre of
     its top end, the leg running down -z); the KinBody scales it to meters. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="trimesh">
      <Data>leg_in.obj 0.0254</Data>
    </Geom>
  </Body>
</KinBody>
