<!-- Shelf board: 360 x 240 x 18 mm, frame at its centre. -->
<KinBody name="board">
  <Body name="board" type="dynamic">
    <Geom type="box">
      <Extents>0.180 0.120 0.009</Extents>
      <Translation>0 0 0</Translation>
    </Geom>
  </Body>
</KinBody>
