<!-- Two-board shelf side: a 0.018 x 0.160 x 0.400 m box, corner at the part origin. -->
<KinBody name="side">
  <Body name="side" type="dynamic">
    <Geom type="box">
      <Extents>0.009 0.080 0.200</Extents>
      <Translation>0.009 0.080 0.200</Translation>
    </Geom>
  </Body>
</KinBody>
