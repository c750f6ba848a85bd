<!-- Shelf back board: a 0.600 x 0.018 x 0.300 m box, corner at the part origin. -->
<KinBody name="back">
  <Body name="back" type="dynamic">
    <Geom type="box">
      <Extents>0.300 0.009 0.150</Extents>
      <Translation>0.300 0.009 0.150</Translation>
    </Geom>
  </Body>
</KinBody>
