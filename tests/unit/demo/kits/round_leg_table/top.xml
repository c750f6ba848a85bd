<!-- Table top: a 0.600 x 0.450 x 0.035 m box, corner at the part origin. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.300 0.225 0.0175</Extents>
      <Translation>0.300 0.225 0.0175</Translation>
    </Geom>
  </Body>
</KinBody>
