<!-- Seat exported from CAD in inches (seat_in.obj: 14 x 14 x 1 in, frame at the centre of
     its underside); the KinBody scales it to meters. -->
<KinBody name="seat">
  <Body name="seat" type="dynamic">
    <Geom type="trimesh">
      <Data>seat_in.obj 0.0254</Data>
    </Geom>
  </Body>
</KinBody>
