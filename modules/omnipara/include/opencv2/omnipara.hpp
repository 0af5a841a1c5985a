// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_HPP
#define OPENCV_OMNIPARA_HPP

#include "opencv2/omnipara/camera.hpp"
#include "opencv2/omnipara/line_image.hpp"
#include "opencv2/omnipara/calibration.hpp"
#include "opencv2/omnipara/simulation.hpp"
#include "opencv2/omnipara/unwarp.hpp"
#include "opencv2/omnipara/mirror_boundary.hpp"
#include "opencv2/omnipara/detection.hpp"
#include "opencv2/omnipara/rectification.hpp"
#include "opencv2/omnipara/pipeline.hpp"

/** @defgroup omnipara Paracatadioptric camera calibration

A paracatadioptric camera is a parabolic mirror seen through an orthographic (telecentric)
lens: a single-viewpoint camera whose field of view exceeds a hemisphere. This module
implements the calibration of such a camera from the images of straight lines, with no metric
information about the scene, following @cite Geyer2002.

A 3D line images to a circle whose radius \f$r\f$ and distance \f$d\f$ from its center to the
mirror center \f$\xi\f$ satisfy \f$r^2 - d^2 = 4f^2\f$ (eq. 3), or to a straight line through
\f$\xi\f$ when the 3D line meets the mirror axis. From three or more such *line images* the
aspect ratio, the skew, the mirror center and the combined focal length follow in closed form.

Conventions used throughout the module (see camera.hpp for the formulas):
- The camera frame has \f$z\f$ along the mirror axis, towards the scene in front of the lens:
  the direction \f$(0, 0, 1)\f$ images at the mirror center and the horizon \f$z = 0\f$ at
  radius \f$2f\f$ around it. The projection equals `cv::omnidir::projectPoints` with
  `xi = 1` and zero distortion.
- Pixel coordinates are OpenCV's: \f$(0, 0)\f$ is the center of the top-left pixel, \f$x\f$ to
  the right, \f$y\f$ down.
- Intrinsics are a 3x3 camera matrix
  \f$K = \begin{bmatrix} 2f\alpha & 2f\beta & c_x \\ 0 & 2f/\alpha & c_y \\ 0 & 0 & 1 \end{bmatrix}\f$
  with aspect ratio \f$a = \alpha^2\f$, skew \f$\beta\f$ and mirror center
  \f$\xi = (c_x, c_y)\f$ (eqs. 1 and 2 of the paper).
*/

#endif  // OPENCV_OMNIPARA_HPP
