<!-- Two-board shelf shelf: a 0.200 x 0.160 x 0.018 m box, corner at the part origin. -->
<KinBody name="shelf">
  <Body name="shelf" type="dynamic">
    <Geom type="box">
      <Extents>0.100 0.080 0.009</Extents>
      <Translation>0.100 0.080 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
