<!-- Low table leg: 38 x 38 x 245 mm, frame at its centre. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="box">
      <Extents>0.019 0.019 0.1225</Extents>
      <Translation>0 0 0</Translation>
    </Geom>
  </Body>
</KinBody>
