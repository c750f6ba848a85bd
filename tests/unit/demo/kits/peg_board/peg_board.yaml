# A peg board: four pegs screwed into the face of a board whose joined face is its +x side
# (its kit frame stands it on its 0.40 m edge, 0.50 m tall). The cell lays the board on its
# back, the face the pegs join facing up, and the pegs go in from above like the Lack's legs.
parts: {board: 1, peg: 4}
attach_parts: {double_screw: 4}
hole_diameters: [0.006]
attach_diameters: {double_screw: 0.006}
board: {
  file: board.xml,                       # 0.030 x 0.400 x 0.500 m
  center: [0.015, 0.20, 0.25],
  holes: [
    { diameter: double_screw, position: [0.030, 0.040, 0.040], direction: [-1, 0, 0] },
    { diameter: double_screw, position: [0.030, 0.040, 0.460], direction: [-1, 0, 0] },
    { diameter: double_screw, position: [0.030, 0.360, 0.040], direction: [-1, 0, 0] },
    { diameter: double_screw, position: [0.030, 0.360, 0.460], direction: [-1, 0, 0] }
  ]
}
peg: {
  file: peg.xml,                         # 0.300 x 0.045 x 0.030 m
  center: [0.15, 0.0225, 0.015],
  holes: [
    { diameter: double_screw, position: [0.0, 0.0225, 0.015], direction: [1, 0, 0] }
  ]
}
