<!-- Night-stand top: 450 x 450 x 22 mm, corner at the origin. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.225 0.225 0.011</Extents>
      <Translation>0.225 0.225 0.011</Translation>
    </Geom>
  </Body>
</KinBody>
