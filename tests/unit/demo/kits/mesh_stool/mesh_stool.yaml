# A three-legged stool drawn in a CAD tool and exported as STL (binary, written once with
# trimesh: a 48-sided seat, 24-sided legs). Seat: radius 0.17 m, 0.028 m thick, its frame at
# the centre of its underside, z up. Legs: radius 0.017 m, 0.40 m long along z from their
# dowel end (z = 0). Each leg is dowelled into the seat's underside, 0.12 m from the centre,
# 120 degrees apart.
parts: {seat: 1, leg: 3}
attach_parts: {dowel: 3}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
seat: {
  file: seat.stl,
  center: [0.0, 0.0, 0.014],
  holes: [
    { diameter: dowel, position: [0.103923, 0.06, 0.0], direction: [0, 0, 1] },
    { diameter: dowel, position: [-0.103923, 0.06, 0.0], direction: [0, 0, 1] },
    { diameter: dowel, position: [0.0, -0.12, 0.0], direction: [0, 0, 1] }
  ]
}
leg: {
  file: leg.stl,
  center: [0.0, 0.0, 0.20],
  holes: [
    { diameter: dowel, position: [0.0, 0.0, 0.0], direction: [0, 0, 1] }
  ]
}
