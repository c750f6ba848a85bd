# A two-board wall shelf: a bottom board and an upright back board standing on its rear edge,
# joined by two wooden dowels. Boards are 18 mm particle board.
parts: {bottom: 1, back: 1}
attach_parts: {dowel: 2}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
bottom: {
  file: bottom.xml,                      # 0.600 x 0.240 x 0.018 m
  center: [0.300, 0.120, 0.009],
  holes: [
    { diameter: dowel, position: [0.100, 0.009, 0.018], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.500, 0.009, 0.018], direction: [0, 0, -1] }
  ]
}
back: {
  file: back.xml,                        # 0.600 x 0.018 x 0.300 m
  center: [0.300, 0.009, 0.150],
  holes: [
    { diameter: dowel, position: [0.100, 0.009, 0.0], direction: [0, 0, 1] },
    { diameter: dowel, position: [0.500, 0.009, 0.0], direction: [0, 0, 1] }
  ]
}
