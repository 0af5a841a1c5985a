%YAML:1.0
---
lines:
   - !!opencv-matrix
      rows: 6
      cols: 2
      dt: i
      data: [ 179, 419, 143, 357, 123, 288, 120, 216, 135, 146, 165, 81 ]
   - !!opencv-matrix
      rows: 6
      cols: 2
      dt: i
      data: [ 150, 163, 201, 128, 260, 106, 321, 100, 383, 107, 441, 130 ]
   - !!opencv-matrix
      rows: 6
      cols: 2
      dt: i
      data: [ 507, 232, 480, 293, 439, 346, 386, 388, 325, 416, 259, 429 ]
   - !!opencv-matrix
      rows: 6
      cols: 2
      dt: i
      data: [ 465, 388, 391, 407, 315, 408, 240, 390, 172, 356, 114, 306 ]
