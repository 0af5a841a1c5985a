%YAML:1.0
---
camera_model: paracatadioptric
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: i
   data: [ 300, 0, 320, 0, 300, 240, 0, 0, 1 ]
