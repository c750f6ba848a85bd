<!-- Bookshelf shelf, two dowel holes in each end: 0.564 x 0.280 x 0.018 m box spanning [0,0.564]x[0,0.280]x[0,0.018] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="shelf">
  <Body name="shelf" type="dynamic">
    <Geom type="box">
      <Extents>0.282 0.14 0.009</Extents>
      <Translation>0.282 0.14 0.009</Translation>
    </Geom>
  </Body>
</KinBody>
