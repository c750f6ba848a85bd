<!-- Top of the lower table, 10 cm wider than the upper one: 0.651 x 0.651 x 0.050 m box spanning [0,0.651]x[0,0.651]x[0,0.050] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="lower_top">
  <Body name="lower_top" type="dynamic">
    <Geom type="box">
      <Extents>0.3255 0.3255 0.025</Extents>
      <Translation>0.3255 0.3255 0.025</Translation>
    </Geom>
  </Body>
</KinBody>
