%YAML:1.0
---
calibration_time: "today"
image_width: 1280
image_height: 1024
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 296.9, 0.1, 640.2, 0., 297.3, 520.7, 0., 0., 1. ]
D: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.064, 0.0101, 0.0004, -0.0002 ]
xi: !!opencv-matrix
   rows: 1
   cols: 1
   dt: d
   data: [ 1. ]
