%YAML:1.0
---
# The robot's upward infrared camera in the simulator: 640x480, about 65 deg across.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 321.5, 0., 500., 238.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.12, 0.03, 0.0004, -0.0003, 0. ]
