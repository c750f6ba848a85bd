# A small table with round legs: a 0.60 x 0.45 x 0.035 m top and four turned legs, 40 mm in
# diameter and 0.38 m long (KinBody cylinders), each screwed in by a hole at its top end.
parts: {top: 1, leg: 4}
attach_parts: {double_screw: 4}
hole_diameters: [0.006]
attach_diameters: {double_screw: 0.006}
top: {
  file: top.xml,                         # 0.600 x 0.450 x 0.035 m
  center: [0.30, 0.225, 0.0175],
  holes: [
    { diameter: double_screw, position: [0.035, 0.035, 0.035], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.565, 0.035, 0.035], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.035, 0.415, 0.035], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.565, 0.415, 0.035], direction: [0, 0, -1] }
  ]
}
leg: {
  file: leg.xml,                         # radius 0.020 m, 0.380 m along z from z = 0
  center: [0.0, 0.0, 0.19],
  holes: [
    { diameter: double_screw, position: [0.0, 0.0, 0.0], direction: [0, 0, 1] }
  ]
}
