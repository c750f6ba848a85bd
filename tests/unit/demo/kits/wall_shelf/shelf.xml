<!-- Wall shelf board: 400 x 180 x 18 mm, corner at the origin. -->
<KinBody name="shelf">
  <Body name="shelf" type="dynamic">
    <Geom type="box">
      <Extents>0.200 0.090 0.009</Extents>
      <Translation>0.200 0.090 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
