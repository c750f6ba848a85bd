# Side table, apron-less: a 560 x 420 x 22 mm top (KinBody box, frame at the centre of its
# UNDERSIDE, z up, as drawn standing) on four octagonal legs (OBJ, 36 mm across the flats,
# 420 mm long, frame at the FOOT). Each leg takes an M8 hanger bolt in its top end into the
# top's underside, 50 mm in from each edge. Holes are listed clockwise seen from above,
# starting at the back right; the legs' hole is at their far end (z = 0.42), going down.
parts: {top: 1, leg: 4}
attach_parts: {hanger_bolt: 4}
hole_diameters: [0.008]
attach_diameters: {hanger_bolt: 0.008}
attach_kinds: {hanger_bolt: screw}
top: {
  file: top.xml,
  center: [0, 0, 0.011],
  holes: [
    { position: [0.230, 0.160, 0.0], direction: [0, 0, 1], diameter: hanger_bolt },
    { position: [0.230, -0.160, 0.0], direction: [0, 0, 1], diameter: hanger_bolt },
    { position: [-0.230, -0.160, 0.0], direction: [0, 0, 1], diameter: hanger_bolt },
    { position: [-0.230, 0.160, 0.0], direction: [0, 0, 1], diameter: hanger_bolt }
  ]
}
leg: {
  file: leg.obj,
  center: [0, 0, 0.21],
  holes: [ { position: [0, 0, 0.42], direction: [0, 0, -1], diameter: hanger_bolt } ]
}
