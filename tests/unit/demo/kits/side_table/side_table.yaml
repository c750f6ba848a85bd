# A side table the demo was not written for: a 0.50 x 0.40 x 0.03 m top and four legs of
# 45 x 30 mm section, 0.30 m long, screwed in by the hole at their x = 0 end.
parts: {top: 1, leg: 4}
attach_parts: {double_screw: 4}
hole_diameters: [0.006]
attach_diameters: {double_screw: 0.006}
top: {
  file: top.xml,                         # 0.500 x 0.400 x 0.030 m
  center: [0.25, 0.20, 0.015],
  holes: [
    { diameter: double_screw, position: [0.040, 0.040, 0.030], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.460, 0.040, 0.030], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.040, 0.360, 0.030], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.460, 0.360, 0.030], direction: [0, 0, -1] }
  ]
}
leg: {
  file: leg.xml,                         # 0.300 x 0.045 x 0.030 m
  center: [0.15, 0.0225, 0.015],
  holes: [
    { diameter: double_screw, position: [0.0, 0.0225, 0.015], direction: [1, 0, 0] }
  ]
}
