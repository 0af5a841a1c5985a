%YAML:1.0
---
lines:
   - !!opencv-matrix
      rows: 100000
      cols: 100000
      dt: d
      data: [ 1, 2, 3 ]
