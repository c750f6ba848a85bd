# LOW TABLE (coffee-height), 700 x 550 mm top, four 38 mm square legs 245 mm long.
# Legs come in two bags, front and back (same leg), each screwed at the centre of its top
# end by a 6 mm dowel screw. Holes of the top are 60 mm in from the long edges and 90 mm
# from the short ones. Leg frames are at the leg's centre.
# Field order as our CAD exporter writes it: holes first; scientific notation.
parts:
  tableTop: 1
  front_leg: 2
  back_leg: 2
attach_parts:
  dowel_screw: 4
attach_diameters:
  dowel_screw: 6.0e-3
attach_kinds:
  dowel_screw: screw
tableTop:
  holes:
    - {direction: [0, 0, -1], position: [0.090, 0.060, 0.025], diameter: dowel_screw}
    - {direction: [0, 0, -1], position: [0.610, 0.060, 0.025], diameter: dowel_screw}
    - {direction: [0, 0, -1], position: [0.610, 0.490, 0.025], diameter: dowel_screw}
    - {direction: [0, 0, -1], position: [0.090, 0.490, 0.025], diameter: dowel_screw}
  center: [0.35, 0.275, 0.0125]
  file: table_top.xml
front_leg:
  holes:
    - {direction: [0, 0, -1], position: [0, 0, 0.1225], diameter: dowel_screw}
  center: [0, 0, 0]
  file: leg.xml
back_leg:
  holes:
    - {direction: [0, 0, -1], position: [0, 0, 0.1225], diameter: dowel_screw}
  center: [0, 0, 0]
  file: leg.xml
