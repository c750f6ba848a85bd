<!-- Seat: 600 x 260 x 28 mm, its frame at one corner of its underside. -->
<KinBody name="seat">
  <Body name="seat" type="dynamic">
    <Geom type="box">
      <Extents>0.300 0.130 0.014</Extents>
      <Translation>0.300 0.130 0.014</Translation>
    </Geom>
  </Body>
</KinBody>
