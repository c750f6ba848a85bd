# A screwed rail: a low board standing on the rear edge of a base board, held by two wood
# screws driven down from its top edge, through it (pass-through holes), into the base.
parts: {base: 1, rail: 1}
attach_parts: {wood_screw: 2}
hole_diameters: [0.005]
attach_diameters: {wood_screw: 0.005}
base: {
  file: base.xml,                        # 0.240 x 0.160 x 0.018 m
  center: [0.120, 0.080, 0.009],
  holes: [
    { diameter: wood_screw, position: [0.080, 0.009, 0.018], direction: [0, 0, -1] },
    { diameter: wood_screw, position: [0.160, 0.009, 0.018], direction: [0, 0, -1] }
  ]
}
rail: {
  file: rail.xml,                        # 0.240 x 0.018 x 0.100 m
  center: [0.120, 0.009, 0.050],
  holes: [
    { diameter: wood_screw, position: [0.080, 0.009, 0.100], direction: [0, 0, -1], pass_through: 0.100 },
    { diameter: wood_screw, position: [0.160, 0.009, 0.100], direction: [0, 0, -1], pass_through: 0.100 }
  ]
}
