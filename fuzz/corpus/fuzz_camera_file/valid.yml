%YAML:1.0
---
camera_model: paracatadioptric
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 300., 0., 320., 0., 300., 240., 0., 0., 1. ]
f: 150.
cx: 320.
cy: 240.
aspect_ratio: 1.
skew: 0.
rms: 0.25
std_deviations: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 0.5, 0.4, 0.3, 0., 0. ]
xi: 1.
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
