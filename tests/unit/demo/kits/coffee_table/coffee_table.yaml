# A coffee table the demo was not written for: a 0.90 x 0.50 m top and four square legs of
# 40 mm, 0.35 m long, whose screw hole is at their far end (x = 0.35, pointing back along -x).
parts: {top: 1, leg: 4}
attach_parts: {double_screw: 4}
hole_diameters: [0.006]
attach_diameters: {double_screw: 0.006}
top: {
  file: top.xml,                         # 0.900 x 0.500 x 0.040 m
  center: [0.45, 0.25, 0.02],
  holes: [
    { diameter: double_screw, position: [0.030, 0.030, 0.040], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.870, 0.030, 0.040], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.030, 0.470, 0.040], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.870, 0.470, 0.040], direction: [0, 0, -1] }
  ]
}
leg: {
  file: leg.xml,                         # 0.350 x 0.040 x 0.040 m
  center: [0.175, 0.02, 0.02],
  holes: [
    { diameter: double_screw, position: [0.350, 0.020, 0.020], direction: [-1, 0, 0] }
  ]
}
