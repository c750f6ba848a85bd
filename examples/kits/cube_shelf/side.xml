<!-- Cube shelf side panel, holes on its inner (x = 0.018) face: 0.018 x 0.300 x 0.400 m box spanning [0,0.018]x[0,0.300]x[0,0.400] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="side">
  <Body name="side" type="dynamic">
    <Geom type="box">
      <Extents>0.009 0.15 0.2</Extents>
      <Translation>0.009 0.15 0.2</Translation>
    </Geom>
  </Body>
</KinBody>
