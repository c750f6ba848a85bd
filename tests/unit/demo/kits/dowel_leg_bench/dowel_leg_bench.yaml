# Low bench (a child's bench): a 600 x 260 x 28 mm seat (KinBody box, its frame at a corner
# of its underside) on four round legs (OBJ, 16-sided, 34 mm across, 0.30 m long, frame at
# the dowel end, z along the leg), each pushed onto a 10 mm dowel glued into the seat's
# underside. Holes in the order the drill template numbers them: the two at the left end,
# then the two at the right; diameters as numbers, not names.
parts:
  seat: 1
  leg: 4
attach_parts:
  dowel: 4
hole_diameters: [0.010]
attach_diameters:
  dowel: 0.010
attach_kinds:
  dowel: press_fit
leg:
  file: leg.obj
  center: [0, 0, 0.15]
  holes:
    - {position: [0, 0, 0], direction: [0, 0, 1], diameter: 0.010}
seat:
  file: seat.xml
  center: [0.300, 0.130, 0.014]
  holes:
    - {position: [0.070, 0.060, 0.0], direction: [0, 0, 1], diameter: 0.010}
    - {position: [0.070, 0.200, 0.0], direction: [0, 0, 1], diameter: 0.010}
    - {position: [0.530, 0.060, 0.0], direction: [0, 0, 1], diameter: 0.010}
    - {position: [0.530, 0.200, 0.0], direction: [0, 0, 1], diameter: 0.010}
