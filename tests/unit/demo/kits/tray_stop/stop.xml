<!-- Tray stop board: a 0.018 x 0.180 x 0.140 m box, corner at the part origin. -->
<KinBody name="stop">
  <Body name="stop" type="dynamic">
    <Geom type="box">
      <Extents>0.009 0.090 0.070</Extents>
      <Translation>0.009 0.090 0.070</Translation>
    </Geom>
  </Body>
</KinBody>
