<!-- Bookshelf side panel, dowel holes on its inner (x = 0.018) face: 0.018 x 0.280 x 1.000 m box spanning [0,0.018]x[0,0.280]x[0,1.000] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="side_panel">
  <Body name="side_panel" type="dynamic">
    <Geom type="box">
      <Extents>0.009 0.14 0.5</Extents>
      <Translation>0.009 0.14 0.5</Translation>
    </Geom>
  </Body>
</KinBody>
