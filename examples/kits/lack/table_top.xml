<!-- Lack table top: a 0.551 x 0.551 x 0.050 m box, corner at the part origin.
     OpenRAVE KinBody XML: Extents are half sizes, Translation is the box centre. -->
<KinBody name="table_top">
  <Body name="table_top" type="dynamic">
    <Geom type="box">
      <Extents>0.2755 0.2755 0.025</Extents>
      <Translation>0.2755 0.2755 0.025</Translation>
      <diffuseColor>0.95 0.95 0.93</diffuseColor>
    </Geom>
    <Mass type="box">
      <Total>2.3</Total>
    </Mass>
  </Body>
</KinBody>
