# Cube shelf with two fastener types: each corner joint has a wooden dowel (its holes given
# by diameter) in front and a cam bolt (given by name) behind, so panels fit one way only.
parts: {side: 2, panel: 2}
attach_parts: {dowel: 4, cam_bolt: 4}
hole_diameters: [0.008, 0.006]
attach_diameters: {dowel: 0.008, cam_bolt: 0.006}
side: {
  file: side.xml,                        # 0.018 x 0.300 x 0.400 m
  center: [0.009, 0.150, 0.200],
  holes: [
    { diameter: 0.008, position: [0.018, 0.080, 0.009], direction: [-1, 0, 0] },
    { diameter: cam_bolt, position: [0.018, 0.220, 0.009], direction: [-1, 0, 0] },
    { diameter: 0.008, position: [0.018, 0.080, 0.391], direction: [-1, 0, 0] },
    { diameter: cam_bolt, position: [0.018, 0.220, 0.391], direction: [-1, 0, 0] }
  ]
}
panel: {
  file: panel.xml,                       # 0.364 x 0.300 x 0.018 m
  center: [0.182, 0.150, 0.009],
  holes: [
    { diameter: 0.008, position: [0.0, 0.080, 0.009], direction: [1, 0, 0] },
    { diameter: cam_bolt, position: [0.0, 0.220, 0.009], direction: [1, 0, 0] },
    { diameter: 0.008, position: [0.364, 0.080, 0.009], direction: [-1, 0, 0] },
    { diameter: cam_bolt, position: [0.364, 0.220, 0.009], direction: [-1, 0, 0] }
  ]
}
