<!-- Turned leg: a cylinder of radius 0.020 m, 0.380 m long. OpenRAVE cylinders run along y;
     the rotation stands it on z, from z = 0 (the screw end) to z = 0.38. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="cylinder">
      <Radius>0.020</Radius>
      <Height>0.380</Height>
      <RotationAxis>1 0 0 90</RotationAxis>
      <Translation>0 0 0.19</Translation>
    </Geom>
  </Body>
</KinBody>
