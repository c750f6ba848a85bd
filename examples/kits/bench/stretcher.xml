<!-- Bench stretcher between the leg panels: 0.770 x 0.040 x 0.060 m box spanning [0,0.770]x[0,0.040]x[0,0.060] in part coordinates.
     OpenRAVE KinBody format: Extents are half sizes. -->
<KinBody name="stretcher">
  <Body name="stretcher" type="dynamic">
    <Geom type="box">
      <Extents>0.385 0.02 0.03</Extents>
      <Translation>0.385 0.02 0.03</Translation>
    </Geom>
  </Body>
</KinBody>
