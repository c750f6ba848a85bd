# Three-legged stool: a round seat (KinBody cylinder) and three legs given as a mesh (OBJ).
# The holes sit 120 degrees apart, so no join lines up with the frame's axes.
parts: {seat: 1, leg: 3}
attach_parts: {dowel: 3}
hole_diameters: [0.010]
attach_diameters: {dowel: 0.010}
seat: {
  file: seat.xml,                        # radius 0.16 m, 0.03 m thick, centred on the z axis
  center: [0.0, 0.0, 0.015],
  holes: [
    { diameter: 0.010, position: [0.0, 0.110, 0.0], direction: [0, 0, 1] },
    { diameter: 0.010, position: [-0.0952628, -0.055, 0.0], direction: [0, 0, 1] },
    { diameter: 0.010, position: [0.0952628, -0.055, 0.0], direction: [0, 0, 1] }
  ]
}
leg: {
  file: leg.obj,                         # radius 0.018 m, 0.42 m long
  center: [0.0, 0.0, 0.210],
  holes: [
    { diameter: 0.010, position: [0.0, 0.0, 0.0], direction: [0, 0, 1] }
  ]
}
