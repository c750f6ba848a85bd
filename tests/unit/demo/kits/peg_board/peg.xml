<!-- Peg: a 0.300 x 0.045 x 0.030 m box; its screw hole is in the x = 0 end. -->
<KinBody name="peg">
  <Body name="peg" type="dynamic">
    <Geom type="box">
      <Extents>0.150 0.0225 0.015</Extents>
      <Translation>0.150 0.0225 0.015</Translation>
    </Geom>
  </Body>
</KinBody>
