<!-- Table top: 0.620 x 0.620 x 0.032 m, the part frame at the centre of its underside. -->
<KinBody name="top">
  <Body name="top" type="dynamic">
    <Geom type="box">
      <Extents>0.310 0.310 0.016</Extents>
      <Translation>0 0 0.016</Translation>
    </Geom>
  </Body>
</KinBody>
