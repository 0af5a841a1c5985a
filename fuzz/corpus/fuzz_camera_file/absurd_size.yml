%YAML:1.0
---
camera_model: paracatadioptric
camera_matrix: !!opencv-matrix
   rows: 100000
   cols: 100000
   dt: d
   data: [ 300, 0, 320 ]
