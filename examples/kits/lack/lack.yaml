# IKEA Lack side table, from Listing 1 of the IkeaBot paper: a top and four legs, one double
# screw each. Meters, part coordinates; KinBody XML geometry (box Extents are half sizes).
parts: {table_top: 1, leg: 4}
attach_parts: {double_screw: 4}
hole_diameters: [0.006]
attach_diameters: {double_screw: 0.006}
table_top: {
  file: table_top.xml,                   # 0.551 x 0.551 x 0.050 m
  center: [0.28, 0.28, 0.025],
  holes: [
    { diameter: double_screw, position: [0.026, 0.026, 0.050], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.525, 0.026, 0.050], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.026, 0.525, 0.050], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.525, 0.525, 0.050], direction: [0, 0, -1] }
  ]
}
leg: {
  file: leg.xml,                         # 0.400 x 0.050 x 0.050 m
  center: [0.200, 0.025, 0.025],
  holes: [
    { diameter: double_screw, position: [0.0, 0.025, 0.025], direction: [1, 0, 0] }
  ]
}
