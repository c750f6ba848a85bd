<!-- Peg board: a 0.030 x 0.400 x 0.500 m box, corner at the part origin; pegs join its +x face. -->
<KinBody name="board">
  <Body name="board" type="dynamic">
    <Geom type="box">
      <Extents>0.015 0.200 0.250</Extents>
      <Translation>0.015 0.200 0.250</Translation>
    </Geom>
  </Body>
</KinBody>
