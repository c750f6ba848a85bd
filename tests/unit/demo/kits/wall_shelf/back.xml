<!-- Wall shelf back: 400 x 18 x 160 mm, corner at the origin. -->
<KinBody name="back">
  <Body name="back" type="dynamic">
    <Geom type="box">
      <Extents>0.200 0.009 0.080</Extents>
      <Translation>0.200 0.009 0.080</Translation>
    </Geom>
  </Body>
</KinBody>
