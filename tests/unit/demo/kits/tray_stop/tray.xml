<!-- Tray base board: a 0.260 x 0.180 x 0.018 m box, corner at the part origin. -->
<KinBody name="tray">
  <Body name="tray" type="dynamic">
    <Geom type="box">
      <Extents>0.130 0.090 0.009</Extents>
      <Translation>0.130 0.090 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
