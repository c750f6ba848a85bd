<!-- Coffee table leg: a 0.350 x 0.040 x 0.040 m box; its screw hole is in the x = 0.35 end. -->
<KinBody name="leg">
  <Body name="leg" type="dynamic">
    <Geom type="box">
      <Extents>0.175 0.020 0.020</Extents>
      <Translation>0.175 0.020 0.020</Translation>
    </Geom>
  </Body>
</KinBody>
