# A bookend: a small upright board dowelled onto the rear edge of a base board, 18 mm pine.
# Light and narrow enough for one youBot to hold level by an edge (see docs/robots.md).
parts: {base: 1, upright: 1}
attach_parts: {dowel: 2}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
base: {
  file: base.xml,                        # 0.240 x 0.160 x 0.018 m
  center: [0.120, 0.080, 0.009],
  holes: [
    { diameter: dowel, position: [0.080, 0.009, 0.018], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.160, 0.009, 0.018], direction: [0, 0, -1] }
  ]
}
upright: {
  file: upright.xml,                     # 0.240 x 0.018 x 0.200 m
  center: [0.120, 0.009, 0.100],
  holes: [
    { diameter: dowel, position: [0.080, 0.009, 0.0], direction: [0, 0, 1] },
    { diameter: dowel, position: [0.160, 0.009, 0.0], direction: [0, 0, 1] }
  ]
}
