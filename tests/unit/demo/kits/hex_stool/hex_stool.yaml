# Hex stool (kit written from a CAD export, not for this project): a round seat and three
# hexagonal, tapered legs, all binary STL (seat: 64-sided, radius 0.16 m, 0.030 m thick, its
# frame at the centre of its underside, z up; legs: 36 mm across the flats at the seat end,
# 28 mm at the foot, 0.36 m long along z from the dowel end at z = 0). Each leg takes one
# 10 mm beech dowel into the seat's underside, 0.11 m from the centre, 120 degrees apart.
# Written in block style, numeric hole diameters, the centre before the file.
parts:
  seat: 1
  leg: 3
attach_parts:
  beech_dowel: 3
hole_diameters: [0.010]
attach_diameters:
  beech_dowel: 0.010
attach_kinds:
  beech_dowel: press_fit
seat:
  center: [0, 0, 0.015]
  file: seat.stl
  holes:
    - position: [0.0, 0.11, 0.0]
      direction: [0, 0, 1]
      diameter: 0.010
    - position: [-0.095263, -0.055, 0.0]
      direction: [0, 0, 1]
      diameter: 0.010
    - position: [0.095263, -0.055, 0.0]
      direction: [0, 0, 1]
      diameter: 0.010
leg:
  center: [0, 0, 0.17]
  file: leg.stl
  holes:
    - {position: [0, 0, 0], direction: [0, 0, 1], diameter: 0.010}
