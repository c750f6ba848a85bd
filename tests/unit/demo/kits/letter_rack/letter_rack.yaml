# A desk letter rack: two small dividers dowelled upright across a base board, 18 mm pine.
parts: {base: 1, divider: 2}
attach_parts: {dowel: 4}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
base: {
  file: base.xml,                        # 0.300 x 0.160 x 0.018 m
  center: [0.150, 0.080, 0.009],
  holes: [
    { diameter: dowel, position: [0.100, 0.040, 0.018], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.100, 0.120, 0.018], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.200, 0.040, 0.018], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.200, 0.120, 0.018], direction: [0, 0, -1] }
  ]
}
divider: {
  file: divider.xml,                     # 0.018 x 0.160 x 0.120 m
  center: [0.009, 0.080, 0.060],
  holes: [
    { diameter: dowel, position: [0.009, 0.040, 0.0], direction: [0, 0, 1] },
    { diameter: dowel, position: [0.009, 0.120, 0.0], direction: [0, 0, 1] }
  ]
}
