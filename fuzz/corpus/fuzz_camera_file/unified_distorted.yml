%YAML:1.0
---
camera_model: paracatadioptric
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 303.4, 1.2, 322.4, 0., 299.5, 241.9, 0., 0., 1. ]
xi: 0.94
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.061, 0.0083, 0.0012, -0.0009 ]
