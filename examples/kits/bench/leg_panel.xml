<!-- Bench leg panel: 0.030 x 0.300 x 0.420 m box spanning [0,0.030]x[0,0.300]x[0,0.420] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="leg_panel">
  <Body name="leg_panel" type="dynamic">
    <Geom type="box">
      <Extents>0.015 0.15 0.21</Extents>
      <Translation>0.015 0.15 0.21</Translation>
    </Geom>
  </Body>
</KinBody>
