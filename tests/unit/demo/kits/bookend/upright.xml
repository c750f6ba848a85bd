<!-- Bookend upright: a 0.240 x 0.018 x 0.200 m box, corner at the part origin. -->
<KinBody name="upright">
  <Body name="upright" type="dynamic">
    <Geom type="box">
      <Extents>0.120 0.009 0.100</Extents>
      <Translation>0.120 0.009 0.100</Translation>
    </Geom>
  </Body>
</KinBody>
