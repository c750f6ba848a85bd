<!-- Half-height leg of the upper table, a hole in each end: 0.200 x 0.050 x 0.050 m box spanning [0,0.200]x[0,0.050]x[0,0.050] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="upper_leg">
  <Body name="upper_leg" type="dynamic">
    <Geom type="box">
      <Extents>0.1 0.025 0.025</Extents>
      <Translation>0.1 0.025 0.025</Translation>
    </Geom>
  </Body>
</KinBody>
