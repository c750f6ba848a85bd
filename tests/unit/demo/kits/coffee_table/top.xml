<!-- Coffee table top: a 0.900 x 0.500 x 0.040 m box, corner at the part origin. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.450 0.250 0.020</Extents>
      <Translation>0.450 0.250 0.020</Translation>
    </Geom>
  </Body>
</KinBody>
