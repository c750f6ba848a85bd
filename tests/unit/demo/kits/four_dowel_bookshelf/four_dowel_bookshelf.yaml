# Two-board bookshelf: one shelf board dowelled into the inner (+x) face of an upright side,
# 0.25 m up, by four 8 mm dowels in a row across the shelf's 240 mm depth (the other side
# and the back come in a second box). Part frames at the boards' centres / bottom edge.
parts: {upright: 1, board: 1}
attach_parts: {dowel: 4}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
upright: {
  file: upright.xml,                     # 0.018 x 0.240 x 0.600 m
  center: [0.0, 0.0, 0.300],
  holes: [
    { diameter: 0.008, position: [0.009, -0.090, 0.250], direction: [-1, 0, 0] },
    { diameter: 0.008, position: [0.009, -0.030, 0.250], direction: [-1, 0, 0] },
    { diameter: 0.008, position: [0.009,  0.030, 0.250], direction: [-1, 0, 0] },
    { diameter: 0.008, position: [0.009,  0.090, 0.250], direction: [-1, 0, 0] }
  ]
}
board: {
  file: board.xml,                       # 0.360 x 0.240 x 0.018 m
  center: [0.0, 0.0, 0.0],
  holes: [
    { diameter: 0.008, position: [-0.180, -0.090, 0.0], direction: [1, 0, 0] },
    { diameter: 0.008, position: [-0.180, -0.030, 0.0], direction: [1, 0, 0] },
    { diameter: 0.008, position: [-0.180,  0.030, 0.0], direction: [1, 0, 0] },
    { diameter: 0.008, position: [-0.180,  0.090, 0.0], direction: [1, 0, 0] }
  ]
}
