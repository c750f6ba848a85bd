<!-- Round seat: a cylinder of radius 0.15 m, 0.030 m thick. OpenRAVE cylinders run along y;
     the rotation stands it on z, the frame at the centre of its underside. -->
<KinBody name="seat">
  <Body name="seat" type="dynamic">
    <Geom type="cylinder">
      <Radius>0.15</Radius>
      <Height>0.030</Height>
      <RotationAxis>1 0 0 90</RotationAxis>
      <Translation>0 0 0.015</Translation>
    </Geom>
  </Body>
</KinBody>
