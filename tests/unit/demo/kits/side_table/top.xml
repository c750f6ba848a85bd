<!-- Side table top: a 0.500 x 0.400 x 0.030 m box, corner at the part origin. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.250 0.200 0.015</Extents>
      <Translation>0.250 0.200 0.015</Translation>
    </Geom>
  </Body>
</KinBody>
