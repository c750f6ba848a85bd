<!-- Bench seat plank with four screw holes through it: 1.000 x 0.300 x 0.030 m box spanning [0,1.000]x[0,0.300]x[0,0.030] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="seat">
  <Body name="seat" type="dynamic">
    <Geom type="box">
      <Extents>0.5 0.15 0.015</Extents>
      <Translation>0.5 0.15 0.015</Translation>
    </Geom>
  </Body>
</KinBody>
