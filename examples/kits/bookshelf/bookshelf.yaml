# Bookshelf: two side panels and three shelves held by wooden dowels, two at each shelf end.
# The side panels are identical; the right one is the left one turned about the vertical.
parts: {side_panel: 2, shelf: 3}
attach_parts: {dowel: 12}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
side_panel: {
  file: side_panel.xml,                  # 0.018 x 0.280 x 1.000 m
  center: [0.009, 0.140, 0.500],
  holes: [
    { diameter: dowel, position: [0.018, 0.060, 0.059], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.018, 0.220, 0.059], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.018, 0.060, 0.459], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.018, 0.220, 0.459], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.018, 0.060, 0.859], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.018, 0.220, 0.859], direction: [-1, 0, 0] }
  ]
}
shelf: {
  file: shelf.xml,                       # 0.564 x 0.280 x 0.018 m
  center: [0.282, 0.140, 0.009],
  holes: [
    { diameter: dowel, position: [0.0, 0.060, 0.009], direction: [1, 0, 0] },
    { diameter: dowel, position: [0.0, 0.220, 0.009], direction: [1, 0, 0] },
    { diameter: dowel, position: [0.564, 0.060, 0.009], direction: [-1, 0, 0] },
    { diameter: dowel, position: [0.564, 0.220, 0.009], direction: [-1, 0, 0] }
  ]
}
