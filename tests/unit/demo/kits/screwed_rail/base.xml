<!-- Screwed rail base board: a 0.240 x 0.160 x 0.018 m box, corner at the part origin. -->
<KinBody name="base">
  <Body name="base" type="dynamic">
    <Geom type="box">
      <Extents>0.120 0.080 0.009</Extents>
      <Translation>0.120 0.080 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
