# Bench with pass-through holes: wood screws go through the seat into the leg panels'
# top edges, and through the leg panels into the ends of the stretcher between them.
parts: {seat: 1, leg_panel: 2, stretcher: 1}
attach_parts: {wood_screw: 8}
hole_diameters: [0.005]
attach_diameters: {wood_screw: 0.005}
seat: {
  file: seat.xml,                        # 1.000 x 0.300 x 0.030 m
  center: [0.500, 0.150, 0.015],
  holes: [
    { diameter: wood_screw, position: [0.100, 0.075, 0.030], direction: [0, 0, -1], pass_through: 0.030 },
    { diameter: wood_screw, position: [0.100, 0.225, 0.030], direction: [0, 0, -1], pass_through: 0.030 },
    { diameter: wood_screw, position: [0.900, 0.075, 0.030], direction: [0, 0, -1], pass_through: 0.030 },
    { diameter: wood_screw, position: [0.900, 0.225, 0.030], direction: [0, 0, -1], pass_through: 0.030 }
  ]
}
leg_panel: {
  file: leg_panel.xml,                   # 0.030 x 0.300 x 0.420 m
  center: [0.015, 0.150, 0.210],
  holes: [
    { diameter: wood_screw, position: [0.015, 0.075, 0.420], direction: [0, 0, -1] },
    { diameter: wood_screw, position: [0.015, 0.225, 0.420], direction: [0, 0, -1] },
    { diameter: wood_screw, position: [0.0, 0.150, 0.135], direction: [1, 0, 0], pass_through: 0.030 },
    { diameter: wood_screw, position: [0.0, 0.150, 0.165], direction: [1, 0, 0], pass_through: 0.030 }
  ]
}
stretcher: {
  file: stretcher.xml,                   # 0.770 x 0.040 x 0.060 m
  center: [0.385, 0.020, 0.030],
  holes: [
    { diameter: wood_screw, position: [0.0, 0.020, 0.015], direction: [1, 0, 0] },
    { diameter: wood_screw, position: [0.0, 0.020, 0.045], direction: [1, 0, 0] },
    { diameter: wood_screw, position: [0.770, 0.020, 0.015], direction: [-1, 0, 0] },
    { diameter: wood_screw, position: [0.770, 0.020, 0.045], direction: [-1, 0, 0] }
  ]
}
