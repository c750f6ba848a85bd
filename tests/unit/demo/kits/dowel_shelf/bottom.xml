<!-- Shelf bottom board: a 0.600 x 0.240 x 0.018 m box, corner at the part origin. -->
<KinBody name="bottom">
  <Body name="bottom" type="dynamic">
    <Geom type="box">
      <Extents>0.300 0.120 0.009</Extents>
      <Translation>0.300 0.120 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
