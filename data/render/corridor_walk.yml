%YAML:1.0
---
camera_model: paracatadioptric
image_width: 128
image_height: 96
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 32., 0., 6.3500000000000000e+01, 0., 32.,
       4.7500000000000000e+01, 0., 0., 1. ]
f: 16.
cx: 6.3500000000000000e+01
cy: 4.7500000000000000e+01
aspect_ratio: 1.
skew: 0.
xi: 1.
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
device:
   central: 1
   fov_degrees: 210.
   lens_disc_angle_degrees: 8.
   mirror_focal_m: 1.0000000000000000e-02
   mirror_tilt_degrees: 0.
   mirror_shift_m: !!opencv-matrix
      rows: 1
      cols: 3
      dt: d
      data: [ 0., 0., 0. ]
   lens_distance_m: 0.
fps: 6.
frame_count: 12
poses_world_from_camera:
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ -3., 0., 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.9000000540221900e-01, -1.4106732188429186e-01, 0.,
             1.4106732188429186e-01, 9.9000000540221900e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ -2.4545454545454546e+00, 1.3516020436389939e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.7177816189309563e-01, -2.3589659613414615e-01, 0.,
             2.3589659613414615e-01, 9.7177816189309563e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ -1.9090909090909092e+00, 2.2740799883862958e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.6661208156793910e-01, -2.5624418777192964e-01, 0.,
             2.5624418777192964e-01, 9.6661208156793910e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ -1.3636363636363638e+00, 2.4745536047023320e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.8049051262592335e-01, -1.9656641282414952e-01, 0.,
             1.9656641282414952e-01, 9.8049051262592335e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ -8.1818181818181834e-01, 1.8893739358856457e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.9728115508199777e-01, -7.3690553792981450e-02, 0.,
             7.3690553792981450e-02, 9.9728115508199777e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ -2.7272727272727293e-01, 7.0433139210357515e-02, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.9728115508199777e-01, 7.3690553792981256e-02, 0.,
             -7.3690553792981256e-02, 9.9728115508199777e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ 2.7272727272727249e-01, -7.0433139210357348e-02, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.8049051262592335e-01, 1.9656641282414949e-01, 0.,
             -1.9656641282414949e-01, 9.8049051262592335e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ 8.1818181818181834e-01, -1.8893739358856454e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.6661208156793910e-01, 2.5624418777192964e-01, 0.,
             -2.5624418777192964e-01, 9.6661208156793910e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ 1.3636363636363633e+00, -2.4745536047023317e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.7177816189309563e-01, 2.3589659613414615e-01, 0.,
             -2.3589659613414615e-01, 9.7177816189309563e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ 1.9090909090909092e+00, -2.2740799883862955e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 9.9000000540221900e-01, 1.4106732188429205e-01, 0.,
             -1.4106732188429205e-01, 9.9000000540221900e-01, 0., 0., 0.,
             1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ 2.4545454545454541e+00, -1.3516020436389956e-01, 1. ]
   -
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 1., 6.4122356457393001e-17, 0., -6.4122356457393001e-17,
             1., 0., 0., 0., 1. ]
      t: !!opencv-matrix
         rows: 1
         cols: 3
         dt: d
         data: [ 3., -6.1232339957367660e-17, 1. ]
