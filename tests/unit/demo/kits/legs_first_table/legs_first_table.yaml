# Night stand, parts listed as the bag is packed: the four legs first, then the top.
# Legs 35 mm square, 0.40 m long, each with a dowel screw hole in its upper end (z = 0.40);
# the top is 450 x 450 x 22 mm, its holes 50 mm in from each edge, opening on its face.
parts: {leg: 4, top: 1}
attach_parts: {double_screw: 4}
hole_diameters: [0.006]
attach_diameters: {double_screw: 0.006}
leg: {
  file: leg.xml,
  center: [0.0175, 0.0175, 0.20],
  holes: [ { diameter: double_screw, position: [0.0175, 0.0175, 0.40], direction: [0, 0, -1] } ]
}
top: {
  file: top.xml,
  center: [0.225, 0.225, 0.011],
  holes: [
    { diameter: double_screw, position: [0.050, 0.050, 0.022], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.400, 0.050, 0.022], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.400, 0.400, 0.022], direction: [0, 0, -1] },
    { diameter: double_screw, position: [0.050, 0.400, 0.022], direction: [0, 0, -1] }
  ]
}
