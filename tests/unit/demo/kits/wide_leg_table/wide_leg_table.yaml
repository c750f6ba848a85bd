# A table whose 60 mm square legs are wider than the youBot gripper takes (52 mm): the robots
# cannot build it; the demo must say so before simulating (exit 3, naming the leg).
parts: {top: 1, leg: 4}
attach_parts: {double_screw: 4}
attach_diameters: {double_screw: 0.006}
top: {
  file: top.xml,
  center: [0, 0, 0.016],
  holes: [
    { diameter: double_screw, position: [ 0.22,  0.22, 0.0], direction: [0, 0, 1] },
    { diameter: double_screw, position: [-0.22,  0.22, 0.0], direction: [0, 0, 1] },
    { diameter: double_screw, position: [-0.22, -0.22, 0.0], direction: [0, 0, 1] },
    { diameter: double_screw, position: [ 0.22, -0.22, 0.0], direction: [0, 0, 1] }
  ]
}
leg: {
  file: leg.xml,
  center: [0, 0, 0.2],
  holes: [ { diameter: double_screw, position: [0, 0, 0], direction: [0, 0, 1] } ]
}
