<!-- Letter rack divider: a 0.018 x 0.160 x 0.120 m box, corner at the part origin. -->
<KinBody name="divider">
  <Body name="divider" type="dynamic">
    <Geom type="box">
      <Extents>0.009 0.080 0.060</Extents>
      <Translation>0.009 0.080 0.060</Translation>
    </Geom>
  </Body>
</KinBody>
