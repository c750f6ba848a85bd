# Milking stool: a round seat (KinBody cylinder) on three round legs (OBJ, 20-sided, radius
# 16 mm, 0.38 m long from the dowel end at z = 0), splayed 10 degrees outwards: each seat
# hole, 0.10 m from the centre, is drilled 10 degrees off vertical, leaning towards the centre.
parts: {seat: 1, leg: 3}
attach_parts: {dowel: 3}
hole_diameters: [0.010]
attach_diameters: {dowel: 0.010}
seat: {
  file: seat.xml,
  center: [0, 0, 0.015],
  holes: [
    { diameter: dowel, position: [0.000000, 0.100000, 0.0], direction: [0.000000, -0.173648, 0.984808] },
    { diameter: dowel, position: [-0.086603, -0.050000, 0.0], direction: [0.150384, 0.086824, 0.984808] },
    { diameter: dowel, position: [0.086603, -0.050000, 0.0], direction: [-0.150384, 0.086824, 0.984808] }
  ]
}
leg: {
  file: leg.obj,
  center: [0, 0, 0.19],
  holes: [ { diameter: dowel, position: [0, 0, 0], direction: [0, 0, 1] } ]
}
