%YAML:1.0
---
camera_model: paracatadioptric
image_width: 512
image_height: 512
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 170., 0., 2.5550000000000000e+02, 0., 170.,
       2.5550000000000000e+02, 0., 0., 1. ]
f: 85.
cx: 2.5550000000000000e+02
cy: 2.5550000000000000e+02
aspect_ratio: 1.
skew: 0.
xi: 1.
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
