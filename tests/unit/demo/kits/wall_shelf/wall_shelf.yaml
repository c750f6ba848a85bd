# Wall shelf: a shelf board and a back board standing behind it, its bottom edge flush with
# the shelf's underside; two 4 mm wood screws go horizontally through the back (pass-through
# holes, driven from its rear face) into the shelf's rear edge. The shelf is listed first.
parts: {shelf: 1, back: 1}
attach_parts: {wood_screw: 2}
hole_diameters: [0.004]
attach_diameters: {wood_screw: 0.004}
shelf: {
  file: shelf.xml,                       # 0.400 x 0.180 x 0.018 m
  center: [0.200, 0.090, 0.009],
  holes: [
    { diameter: wood_screw, position: [0.080, 0.0, 0.009], direction: [0, 1, 0] },
    { diameter: wood_screw, position: [0.320, 0.0, 0.009], direction: [0, 1, 0] }
  ]
}
back: {
  file: back.xml,                        # 0.400 x 0.018 x 0.160 m
  center: [0.200, 0.009, 0.080],
  holes: [
    { diameter: wood_screw, position: [0.080, 0.0, 0.009], direction: [0, 1, 0], pass_through: 0.018 },
    { diameter: wood_screw, position: [0.320, 0.0, 0.009], direction: [0, 1, 0], pass_through: 0.018 }
  ]
}
