<!-- Upright side: 18 x 240 x 600 mm, frame at the centre of its bottom edge. -->
<KinBody name="upright">
  <Body name="upright" type="dynamic">
    <Geom type="box">
      <Extents>0.009 0.120 0.300</Extents>
      <Translation>0 0 0.300</Translation>
    </Geom>
  </Body>
</KinBody>
