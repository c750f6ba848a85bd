# A table top on four legs with a heavier top (0.95 kg simulated, more than one youBot arm's
# 0.5 kg payload) on the legs' dowels: the stacked stool without its lower legs, written for
# the team carry's end-to-end test (two robots carry the lower top onto the four legs).
parts: {table_top: 1, lower_top: 1, upper_leg: 4}
attach_parts: {double_screw: 4, dowel: 4}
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
    { diameter: dowel, position: [0.575, 0.575, 0.050], direction: [0, 0, -1] }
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
