# Thick-leg table: a 0.62 m square top on four 50 mm square legs (the youBot gripper takes
# 52 mm), 0.42 m long, each screwed by a hanger bolt at the centre of its end into the top's
# underside, 0.075 m in from each edge. The legs are an STL in millimetres, scaled by the
# KinBody file; the top's frame is at the centre of its underside.
parts: {top: 1, leg: 4}
attach_parts: {hanger_bolt: 4}
attach_diameters: {hanger_bolt: 0.008}
top:
  file: top.xml
  center: [0, 0, 0.016]
  holes:
    - {diameter: hanger_bolt, position: [ 0.235,  0.235, 0.0], direction: [0, 0, 1]}
    - {diameter: hanger_bolt, position: [-0.235,  0.235, 0.0], direction: [0, 0, 1]}
    - {diameter: hanger_bolt, position: [-0.235, -0.235, 0.0], direction: [0, 0, 1]}
    - {diameter: hanger_bolt, position: [ 0.235, -0.235, 0.0], direction: [0, 0, 1]}
leg:
  file: leg.xml
  center: [0, 0, 0.21]
  holes:
    - {diameter: hanger_bolt, position: [0, 0, 0], direction: [0, 0, 1]}
