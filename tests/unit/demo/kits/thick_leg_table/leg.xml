<!-- A square leg exported from CAD in millimetres (leg_mm.stl: 50 x 50 x 420 mm, its screw
     end at z = 0); the KinBody scales it to meters. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="trimesh">
      <Data>leg_mm.stl 0.001</Data>
    </Geom>
  </Body>
</KinBody>
