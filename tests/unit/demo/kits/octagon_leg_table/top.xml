<!-- Top: 560 x 420 x 22 mm, its frame at the centre of its underside. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.280 0.210 0.011</Extents>
      <Translation>0 0 0.011</Translation>
    </Geom>
  </Body>
</KinBody>
