<!-- Top: 600 x 600 x 32 mm, frame at the centre of its underside. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.300 0.300 0.016</Extents>
      <Translation>0 0 0.016</Translation>
    </Geom>
  </Body>
</KinBody>
