%YAML:1.0
---
camera_model: paracatadioptric
camera_matrix: "300 0 320 0 300 240 0 0 1"
image_width: -640
image_height: abc
