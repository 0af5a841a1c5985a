// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_MIRROR_BOUNDARY_HPP
#define OPENCV_OMNIPARA_MIRROR_BOUNDARY_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief Finds the circle of the mirror's rim in an image: the baseline calibration that
the paper compares with (section 4.2 and Table 1 of @cite Geyer2002).

The rim is where the bright disc of the mirror ends and the dark mount around it begins. The
search has two stages:
1. A first circle from the disc, on the image reduced to at most 512 pixels a side and
   smoothed. The disc is neither the brightest nor the darkest part of every picture, so three
   thresholds are tried (Otsu's level, and Otsu's level within each of its two classes; within
   the mask when one is given). For each, the largest bright region is kept (its holes, such
   as the camera's own lens near the center, do not matter), and a circle is fitted robustly to
   the points of its outline that lie on its convex hull and away from the image border (the
   rim may leave the image). The roundest, fullest of the three wins: the share of its outline
   on its circle times the share of its circle's disc that the region fills.
2. Subpixel refinement: along 720 rays from the current center, within a window around the
   current radius, the outermost bright-to-dark step of the smoothed image whose slope reaches
   a third of the steepest one along the ray (beyond the rim lies the dark mount, so a stronger
   edge of the scene inside the rim is not taken), located to a fraction of a pixel by a
   parabola through the derivative; a circle fitted to these points by RANSAC and then by
   geometric least squares on the inliers. The window narrows from a tenth of the radius to 3
   pixels over four passes. The dark ring outside the rim ends with a dark-to-bright step and
   the lens disc lies far inside the window, so neither is taken. Rays whose window leaves the
   image are skipped.

@param image 8-bit, 16-bit or 32-bit float image, 1, 3 or 4 channels (converted to grey).
@param mask Optional 8-bit single-channel mask of the image's size, nonzero where the image
is usable (the mirror's disc): only its pixels count as the disc in the first stage. Empty for
none.
@return \f$(c_x, c_y, r)\f$: the center and radius of the rim in pixels.

Throws cv::Exception for an empty image, an unsupported type, a mask of another size or type,
and when no disc or too few rim points (fewer than 36 rays) are found.
 */
CV_EXPORTS_W Vec3d detectMirrorBoundary(InputArray image, InputArray mask = noArray());

/** @brief The camera matrix from the mirror's rim and the field of view.

The rim is the image of the rays at \f$\theta = \mathrm{fov}/2\f$ from the mirror axis. A
direction at \f$\theta\f$ from \f$+z\f$ projects (projectPoints) to the normalised radius
\f$\sin\theta / (1 + \cos\theta) = \tan(\theta/2)\f$, so the rim is the circle of radius
\f[
r = 2f \tan(\mathrm{fov}/4)
\f]
around the mirror center, and \f$f = r / (2\tan(\mathrm{fov}/4))\f$ (for a field of view of
180 degrees, the rim is the horizon, \f$r = 2f\f$). The mirror center is the rim's center;
aspect ratio 1 and skew 0. This assumes that the rim is exactly at the given angle and centered
on the mirror axis: what the paper's comparison puts to the test.

@param boundary \f$(c_x, c_y, r)\f$ of the rim, in pixels (detectMirrorBoundary); r > 0.
@param fieldOfView The full field of view in degrees, in (0, 360).
@return K = composeCameraMatrix(f, (c_x, c_y)).
 */
CV_EXPORTS_W Matx33d calibrateFromMirrorBoundary(Vec3d boundary, double fieldOfView);

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_MIRROR_BOUNDARY_HPP
