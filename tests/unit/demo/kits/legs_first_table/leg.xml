<!-- Night-stand leg: 35 x 35 x 400 mm, from z = 0 (its foot) to z = 0.40 (the screw end). -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="box">
      <Extents>0.0175 0.0175 0.200</Extents>
      <Translation>0.0175 0.0175 0.200</Translation>
    </Geom>
  </Body>
</KinBody>
