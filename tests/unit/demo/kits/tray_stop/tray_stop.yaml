# A drawer tray stop: a base board with a stop board dowelled upright across its far end,
# 18 mm pine (the stop's plane across the base's length, unlike a bookend's back).
parts: {tray: 1, stop: 1}
attach_parts: {dowel: 2}
hole_diameters: [0.008]
attach_diameters: {dowel: 0.008}
tray: {
  file: tray.xml,                        # 0.260 x 0.180 x 0.018 m
  center: [0.130, 0.090, 0.009],
  holes: [
    { diameter: dowel, position: [0.251, 0.050, 0.018], direction: [0, 0, -1] },
    { diameter: dowel, position: [0.251, 0.130, 0.018], direction: [0, 0, -1] }
  ]
}
stop: {
  file: stop.xml,                        # 0.018 x 0.180 x 0.140 m
  center: [0.009, 0.090, 0.070],
  holes: [
    { diameter: dowel, position: [0.009, 0.050, 0.0], direction: [0, 0, 1] },
    { diameter: dowel, position: [0.009, 0.130, 0.0], direction: [0, 0, 1] }
  ]
}
