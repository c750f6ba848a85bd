<!-- Leg: 60 x 60 x 400 mm, screw end at z = 0. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="box">
      <Extents>0.030 0.030 0.200</Extents>
      <Translation>0 0 0.200</Translation>
    </Geom>
  </Body>
</KinBody>
