<!-- Top of the upper (half-height Lack) table: 0.551 x 0.551 x 0.050 m box spanning [0,0.551]x[0,0.551]x[0,0.050] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="table_top">
  <Body name="table_top" type="dynamic">
    <Geom type="box">
      <Extents>0.2755 0.2755 0.025</Extents>
      <Translation>0.2755 0.2755 0.025</Translation>
    </Geom>
  </Body>
</KinBody>
