# Square shop stool drawn in inches: a 14 x 14 x 1 in seat on four 1.5 in square legs, 16 in
# long, each hung from a 5/16 in hanger bolt in the seat's underside 2 in from two edges.
# The meshes are in inches (their KinBodies scale them by 0.0254); the positions below are
# the same inches converted to meters by our exporter (0.0254 m/in), to 4 decimals.
# Leg frames at the centre of their top end; the legs run down their -z axis.
parts: {seat: 1, leg: 4}
attach_parts: {hanger_bolt: 4}
hole_diameters: [0.0079]
attach_diameters: {hanger_bolt: 0.0079}
attach_kinds: {hanger_bolt: screw}
seat: {
  file: seat.xml,
  center: [0.0, 0.0, 0.0127],
  holes: [
    { diameter: hanger_bolt, position: [-0.1270, -0.1270, 0.0], direction: [0, 0, 1] },
    { diameter: hanger_bolt, position: [-0.1270, 0.1270, 0.0], direction: [0, 0, 1] },
    { diameter: hanger_bolt, position: [0.1270, 0.1270, 0.0], direction: [0, 0, 1] },
    { diameter: hanger_bolt, position: [0.1270, -0.1270, 0.0], direction: [0, 0, 1] }
  ]
}
leg: {
  file: leg.xml,
  center: [0.0, 0.0, -0.2032],
  holes: [ { diameter: hanger_bolt, position: [0.0, 0.0, 0.0], direction: [0, 0, -1] } ]
}
