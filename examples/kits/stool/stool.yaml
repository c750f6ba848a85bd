# Two-level table ("stool" in the IkeaBot paper, section IX): two half-height Lack tables,
# one stacked on the other. The upper table's legs screw into its top as in the Lack kit and
# stand on dowels in the lower table's top; the lower table's legs screw into its underside.
# Two fastener types. All lengths in meters; vectors in part coordinates.
parts: {table_top: 1, lower_top: 1, upper_leg: 4, lower_leg: 4}
attach_parts: {double_screw: 8, dowel: 4}
hole_diameters: [0.006, 0.008]
attach_diameters: {double_screw: 0.006, dowel: 0.008}
table_top: {
  file: table_top.xml,                   # 0.551 x 0.551 x 0.050 m
  center: [0.2755, 0.2755, 0.025],
  holes: [
    { diameter: double_screw, position: [0.026, 0.026, 0.050], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.525, 0.026, 0.050], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.026, 0.525, 0.050], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.525, 0.525, 0.050], direction: [0, 0, -1] }
  ]
}
lower_top: {
  file: lower_top.xml,                   # 0.651 x 0.651 x 0.050 m
  center: [0.3255, 0.3255, 0.025],
  holes: [
    # dowel holes for the upper legs on the top face, under the upper table's corners
    { diameter: dowel, position: [0.076, 0.076, 0.050], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.575, 0.076, 0.050], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.076, 0.575, 0.050], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.575, 0.575, 0.050], direction: [0, 0, -1] },
    # screw holes for the lower legs at the corners of the underside
    { diameter: double_screw, position: [0.026, 0.026, 0.0], direction: [0, 0, 1] },
    { diameter: double_screw, position: [0.625, 0.026, 0.0], direction: [0, 0, 1] },
    { diameter: double_screw, position: [0.026, 0.625, 0.0], direction: [0, 0, 1] },
    { diameter: double_screw, position: [0.625, 0.625, 0.0], direction: [0, 0, 1] }
  ]
}
upper_leg: {
  file: upper_leg.xml,                   # 0.200 x 0.050 x 0.050 m
  center: [0.100, 0.025, 0.025],
  holes: [
    { diameter: double_screw, position: [0.0, 0.025, 0.025], direction: [1, 0, 0] },
    { diameter: dowel, position: [0.200, 0.025, 0.025], direction: [-1, 0, 0] }
  ]
}
lower_leg: {
  file: lower_leg.xml,                   # 0.200 x 0.050 x 0.050 m
  center: [0.100, 0.025, 0.025],
  holes: [
    { diameter: double_screw, position: [0.0, 0.025, 0.025], direction: [1, 0, 0] }
  ]
}
