# A two-board shelf: a small shelf dowelled into the inner (+x) face of a side board, 18 mm
# pine; the side board's kit frame stands it up. The cell lays the side board flat on its
# outer face, and the shelf goes in from above standing on its end, like the bookend's upright.
parts: {side: 1, shelf: 1}
attach_parts: {dowel: 2}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
side: {
  file: side.xml,                        # 0.018 x 0.160 x 0.400 m
  center: [0.009, 0.080, 0.200],
  holes: [
    { diameter: dowel, position: [0.018, 0.040, 0.150], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.018, 0.120, 0.150], direction: [-1, 0, 0] }
  ]
}
shelf: {
  file: shelf.xml,                       # 0.200 x 0.160 x 0.018 m
  center: [0.100, 0.080, 0.009],
  holes: [
    { diameter: dowel, position: [0.0, 0.040, 0.009], direction: [1, 0, 0] },
    { diameter: dowel, position: [0.0, 0.120, 0.009], direction: [1, 0, 0] }
  ]
}
