<!-- Cube shelf top or bottom panel: 0.364 x 0.300 x 0.018 m box spanning [0,0.364]x[0,0.300]x[0,0.018] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="panel">
  <Body name="panel" type="dynamic">
    <Geom type="box">
      <Extents>0.182 0.15 0.009</Extents>
      <Translation>0.182 0.15 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
