<!-- Screwed rail: a 0.240 x 0.018 x 0.100 m box, corner at the part origin. -->
<KinBody name="rail">
  <Body name="rail" type="dynamic">
    <Geom type="box">
      <Extents>0.120 0.009 0.050</Extents>
      <Translation>0.120 0.009 0.050</Translation>
    </Geom>
  </Body>
</KinBody>
