<!-- Round stool seat: a cylinder of radius 0.16 m and height 0.03 m. OpenRAVE cylinders run
     along y; the rotation stands it on z, so the seat spans z in [0, 0.03] about the z axis. -->
<KinBody name="seat">
  <Body name="seat" type="dynamic">
    <Geom type="cylinder">
      <Radius>0.16</Radius>
      <Height>0.03</Height>
      <RotationAxis>1 0 0 90</RotationAxis>
      <Translation>0 0 0.015</Translation>
    </Geom>
  </Body>
</KinBody>
