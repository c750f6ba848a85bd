<!-- Low table top: 700 x 550 x 25 mm, corner at the origin. -->
<KinBody name="tableTop">
  <Body name="tableTop" type="dynamic">
    <Geom type="box">
      <Extents>0.350 0.275 0.0125</Extents>
      <Translation>0.350 0.275 0.0125</Translation>
    </Geom>
  </Body>
</KinBody>
