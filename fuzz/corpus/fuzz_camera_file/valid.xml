<?xml version="1.0"?>
<opencv_storage>
<camera_model>paracatadioptric</camera_model>
<image_width>640</image_width>
<image_height>480</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    300. 0. 320. 0. 300. 240. 0. 0. 1.</data></camera_matrix>
<xi>1.</xi>
</opencv_storage>
