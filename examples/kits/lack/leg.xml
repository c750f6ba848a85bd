<!-- Lack leg: a 0.400 x 0.050 x 0.050 m box, corner at the part origin; the screw hole is
     in the end face at x = 0. OpenRAVE KinBody XML: Extents are half sizes. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="box">
      <Extents>0.200 0.025 0.025</Extents>
      <Translation>0.200 0.025 0.025</Translation>
      <diffuseColor>0.95 0.95 0.93</diffuseColor>
    </Geom>
    <Mass type="box">
      <Total>0.45</Total>
    </Mass>
  </Body>
</KinBody>
