// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_CAMERA_HPP
#define OPENCV_OMNIPARA_CAMERA_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief Builds the camera matrix of a paracatadioptric camera (eqs. 1 and 2).

\f[
K = \begin{bmatrix} 2f\alpha & 2f\beta & c_x \\ 0 & 2f/\alpha & c_y \\ 0 & 0 & 1 \end{bmatrix},
\qquad \alpha = \sqrt{a}.
\f]

@param f Combined focal length of mirror and lens, in pixels (> 0). The horizon, the image
of the plane \f$z = 0\f$, is the circle of radius \f$2f\f$ around the mirror center.
@param center Mirror center \f$\xi = (c_x, c_y)\f$ in pixels.
@param aspect Aspect ratio \f$a = \alpha^2\f$ (> 0): the ratio of the horizontal to the
vertical pixel scale.
@param skew Skew \f$\beta\f$ (dimensionless, as in eq. 2).
@return The camera matrix as CV_64F.
 */
CV_EXPORTS_W Matx33d composeCameraMatrix(double f, Point2d center, double aspect = 1.0,
                                         double skew = 0.0);

/** @brief Splits a camera matrix into \f$(f, \xi, a, \beta)\f$, the inverse of
composeCameraMatrix.

@param K 3x3 camera matrix, CV_32F or CV_64F, of the form given in composeCameraMatrix: its
last row is (0, 0, 1), K(1,0) is 0 and K(0,0), K(1,1) are positive. Anything else throws.
@param f Focal length \f$f = \sqrt{K_{00} K_{11}}/2\f$.
@param center Mirror center \f$(K_{02}, K_{12})\f$.
@param aspect Aspect ratio \f$a = K_{00} / K_{11}\f$.
@param skew Skew \f$\beta = K_{01} / (2f)\f$.
 */
CV_EXPORTS_W void decomposeCameraMatrix(InputArray K, CV_OUT double& f, CV_OUT Point2d& center,
                                        CV_OUT double& aspect, CV_OUT double& skew);

/** @defgroup omnipara_frames The camera frame and the scene frame

A catadioptric picture is a mirror image of the scene: one mirror reflects it once. omnipara
names two frames, both with their origin at the viewpoint (the mirror's focus) and \f$z\f$
along the mirror axis towards the direction that images at the mirror center (back at the
lens):

- The **camera frame**, \f$x\f$ along the image's columns and \f$y\f$ along its rows, is
  the frame of `cv::omnidir` and of the paper's eq. 1 (with \f$z\f$ reversed): K, D and xi
  mean what they mean there, and projectPoints, backprojectPoints, lineImageConic,
  simulateLineImages and the line images' normals take and give rays in it. For a camera that
  sees the scene through one mirror it is left-handed: the scene reflected.
- The **scene frame** is the camera frame with \f$y\f$ reversed (towards the image's top):
  \f$X_{scene} = \mathrm{diag}(1, -1, 1)\, X_{camera}\f$. For a catadioptric camera it is the
  scene's own, right-handed frame. The views take their rotation from it (initUnwarpMaps,
  Unwarper, viewRotation, planeViewRotation, initRectifyMaps), so that they show the scene as
  an eye at the viewpoint sees it, and estimatePlaneOrientation gives a plane's normal in it.

A view made with VIEW_CAMERA_FRAME takes its rotation from the camera frame instead: the maps
of `cv::omnidir::initUndistortRectifyMap`, which are mirror images for a catadioptric camera
(and right for a camera without a mirror, such as a fisheye lens).
 */

/** @brief Projects 3D points or directions given in the camera frame to pixels.

The camera frame is `cv::omnidir`'s, a mirror image of the scene for a catadioptric camera
(see @ref omnipara_frames).

The camera model is the unified model of `cv::omnidir` (Mei and Rives), whose default, xi = 1
without distortion, is the paracatadioptric camera of the paper. A point
\f$X = (x, y, z)\f$ with \f$\rho = \|X\|\f$ projects to
\f[
m = \frac{1}{z + \xi\rho} \begin{pmatrix} x \\ y \end{pmatrix}, \qquad
d = m\,(1 + k_1 r^2 + k_2 r^4) + \begin{pmatrix} 2 p_1 m_x m_y + p_2 (r^2 + 2 m_x^2) \\
p_1 (r^2 + 2 m_y^2) + 2 p_2 m_x m_y \end{pmatrix}, \qquad
\begin{pmatrix} u \\ v \\ 1 \end{pmatrix} = K \begin{pmatrix} d \\ 1 \end{pmatrix},
\f]
with \f$r^2 = \|m\|^2\f$. At xi = 1 and no distortion this is eq. 1 of the paper with its
\f$z\f$ axis reversed; in all cases it is `cv::omnidir::projectPoints` with no rotation and no
translation. Only the direction of \f$X\f$ matters. A point projects where
\f$z + \xi\rho > 0\f$: at xi = 1 everywhere except on the half axis \f$x = y = 0,\ z \le 0\f$
(the point behind the mirror's vertex, which images at infinity).

@param objectPoints N points: Nx3 single-channel, or Nx1 / 1xN 3-channel, CV_32F or CV_64F.
@param imagePoints Output Nx1 2-channel array of pixels, of the depth of objectPoints. Points
that do not project get NaN coordinates and a zero in validMask.
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion \f$(k_1, k_2, p_1, p_2)\f$ as `cv::omnidir` takes it (4 values in any
layout, CV_32F or CV_64F), or empty for none.
@param xi The mirror parameter \f$\xi\f$ of the unified model (finite, >= 0): 1 for a
parabolic mirror seen through an orthographic lens.
@param jacobian Optional output, 2N x 13 CV_64F: rows \f$2i, 2i+1\f$ are the derivatives of
\f$(u_i, v_i)\f$ with respect to
\f$(x_i, y_i, z_i, f, c_x, c_y, a, \beta, \xi, k_1, k_2, p_1, p_2)\f$. Rows of points that do
not project are zero.
@param validMask Optional output, Nx1 CV_8U: 255 where the point projects, 0 where not.
 */
CV_EXPORTS_W void projectPoints(InputArray objectPoints, OutputArray imagePoints, InputArray K,
                                InputArray D = noArray(), double xi = 1.0,
                                OutputArray jacobian = noArray(),
                                OutputArray validMask = noArray());

/** @brief Back-projects pixels to unit rays through the single viewpoint.

The inverse of projectPoints: the distortion is inverted by Newton's method from
\f$d = K^{-1}(u, v, 1)^T\f$, and then
\f[
X = \eta \begin{pmatrix} m \\ 1 \end{pmatrix} - \begin{pmatrix} 0 \\ 0 \\ \xi \end{pmatrix},
\qquad \eta = \frac{\xi + \sqrt{1 + (1 - \xi^2)\|m\|^2}}{1 + \|m\|^2},
\f]
a unit vector; at xi = 1, \f$X = (2m, 1 - \|m\|^2) / (1 + \|m\|^2)\f$. Without distortion and
with \f$\xi \le 1\f$ every finite pixel back-projects. A pixel whose distortion does not
invert (beyond the radius where the distortion folds over) or, for \f$\xi > 1\f$, that lies
outside the image of the sphere's outline gets a NaN ray.

@param imagePoints N pixels: Nx2 single-channel or Nx1 / 1xN 2-channel, CV_32F or CV_64F.
@param rays Output Nx1 3-channel array of unit vectors, of the depth of imagePoints.
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion, as in projectPoints, or empty for none.
@param xi The mirror parameter, as in projectPoints.
 */
CV_EXPORTS_W void backprojectPoints(InputArray imagePoints, OutputArray rays, InputArray K,
                                    InputArray D = noArray(), double xi = 1.0);

/** @brief The normalised radius up to which the radial distortion of D is one-to-one.

A ray's normalised point m (see projectPoints) at radius \f$r = \|m\|\f$ is moved to the
radius \f$r (1 + k_1 r^2 + k_2 r^4)\f$. That map increases while
\f$1 + 3 k_1 r^2 + 5 k_2 r^4 > 0\f$: beyond the first radius where it stops, rays further off
the axis land back inside, so that one pixel sees two rays. calibrateFromPictures refuses a
camera whose kept rays reach this radius. The tangential terms are left out (those of real
lenses are of the order of 1e-3); simulateLineImages checks the whole distortion's Jacobian.

@param D Distortion (k1, k2, p1, p2): 4 finite values in any layout, CV_32F or CV_64F, or empty
(none).
@return The radius, or infinity when the map increases everywhere (k1 and k2 not negative, no
distortion, or a quadratic without a positive root).
 */
CV_EXPORTS_W double distortionMonotonicRadius(InputArray D);

/** @brief How far apart two cameras put the same rays: the RMS distance in pixels between
their projections (projectPoints) of the directions from minAngle to maxAngle degrees off the
mirror axis, every degree, every 2 degrees of azimuth.

This compares calibrations as their users see them: two cameras whose parameters differ along
a direction the data do not determine (f against k1, the center against p1 and p2) can put
every ray within a fraction of a pixel of each other. The default range is the annulus that a
real picture's line images cover and that the deviation of calibrateFromPictures'
`rayDeviation` uses.

@param K1 Camera matrix of the first camera (see composeCameraMatrix).
@param D1 Its distortion (k1, k2, p1, p2), or empty for none.
@param xi1 Its mirror parameter.
@param K2 Camera matrix of the second camera.
@param D2 Its distortion, or empty.
@param xi2 Its mirror parameter.
@param minAngle Smallest angle off the axis in degrees, in [0, 180].
@param maxAngle Largest angle in degrees, in [minAngle, 180].
@return The RMS distance in pixels over the directions that both cameras project. Throws when
none does, and for bad cameras or angles.
 */
CV_EXPORTS_W double rayDistance(InputArray K1, InputArray D1, double xi1, InputArray K2,
                                InputArray D2, double xi2, double minAngle = 30,
                                double maxAngle = 95);

/** @brief Writes a camera file with cv::FileStorage (YAML, JSON or XML by the extension).

The file holds `camera_model: paracatadioptric`, `image_width` and `image_height` (when
imageSize is not empty), `camera_matrix`, `f`, `cx`, `cy`, `aspect_ratio`, `skew`, `rms` (when
not negative), `std_deviations` (when given), and `xi: 1` with
`distortion_coefficients: [0, 0, 0, 0]` (a 1x4 matrix), so that the `cv::omnidir` functions
read the same intrinsics. The overload with D and xi writes a camera with lens distortion or
another xi.

@param filename Path of the file to write. Failing to open it throws.
@param K Camera matrix (see composeCameraMatrix).
@param imageSize Size of the images, or Size() when unknown.
@param rms RMS error of the calibration in pixels, or a negative value to leave it out.
@param stdDeviations Optional standard deviations written as `std_deviations`: 5 values of
\f$(f, c_x, c_y, a, \beta)\f$ (the output of calibrateParacatadioptric) or 10 of
\f$(f, c_x, c_y, a, \beta, \xi, k_1, k_2, p_1, p_2)\f$ (the output of its overload with D and
xi).
 */
CV_EXPORTS_W void writeCameraFile(const String& filename, InputArray K, Size imageSize = Size(),
                                  double rms = -1.0, InputArray stdDeviations = noArray());

/** @overload

Writes the camera of the unified model, K with the lens distortion D and the mirror parameter
xi, as `camera_matrix`, `distortion_coefficients` (1x4, the values of D, zeros when D is empty)
and `xi`: the keys and the forms in which `cv::omnidir::calibrate`'s users keep K, D and xi, so
that `cv::omnidir::projectPoints` and `cv::omnidir::initUndistortRectifyMap` take what they read
as it is.

@param filename Path of the file to write.
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion \f$(k_1, k_2, p_1, p_2)\f$ (4 values, CV_32F or CV_64F), or empty
for none.
@param xi The mirror parameter (finite, >= 0), 1 for the paracatadioptric camera.
@param imageSize Size of the images, or Size() when unknown.
@param rms RMS error of the calibration in pixels, or a negative value to leave it out.
@param stdDeviations Optional 5 or 10 standard deviations, as above.

In Python the two forms are told apart by their arguments: pass D as an array
(`np.zeros(4)` for none), or by keyword, to reach this one.
 */
CV_EXPORTS_W void writeCameraFile(const String& filename, InputArray K, InputArray D, double xi,
                                  Size imageSize = Size(), double rms = -1.0,
                                  InputArray stdDeviations = noArray());

/** @brief Reads the camera matrix and image size from a camera file written by
writeCameraFile, of an ideal camera.

Besides the files of writeCameraFile it reads those that users of `cv::omnidir` write with
cv::FileStorage from `omnidir::calibrate`'s outputs: the camera matrix under `camera_matrix` or
`K`, the distortion under `distortion_coefficients` or `D`, `xi` as a number or a 1x1 matrix,
and no `camera_model`. A file without `camera_model` is a catadioptric camera of
`cv::omnidir`'s unified model, its views mirror images undone as for any (see
@ref omnipara_frames).

@param filename Path of the file (YAML, JSON or XML). A missing, empty or unparsable file, a
directory, a `camera_model` other than `paracatadioptric`, a missing or malformed camera matrix,
both names of one key, or an `image_width` and `image_height` that are not both positive
integers throws, with a message that names the file and the key and says what it expected. A `camera_matrix` of an integer
depth (`dt: i`) is accepted and converted. A file whose `distortion_coefficients` are not all
zero or whose `xi` is not 1 throws too, since K alone would describe another camera: read it
with the overload that returns D and xi.
@param K Output camera matrix, 3x3 CV_64F.
@param imageSize Output image size, Size() when the file gives neither width nor height.
 */
CV_EXPORTS_W void readCameraFile(const String& filename, OutputArray K, CV_OUT Size& imageSize);

/** @overload

Reads the camera of the unified model: K, the lens distortion and xi. A file without
`distortion_coefficients` (or `D`) has no distortion and one without `xi` has xi = 1 (the
ideal camera). A distortion that is not a matrix or a sequence
of 4 finite numbers (5 is a pinhole camera's), or an `xi` that is not a finite number >= 0 or
a 1x1 matrix of one, throws, naming the file and the key; everything else as above.

@param filename Path of the file (YAML, JSON or XML).
@param K Output camera matrix, 3x3 CV_64F.
@param D Output lens distortion \f$(k_1, k_2, p_1, p_2)\f$, 1x4 CV_64F (zeros for none).
@param xi Output mirror parameter.
@param imageSize Output image size, Size() when the file gives neither width nor height.

In Python, where K, D, xi and imageSize are all returned, name an output to reach this form:
`K, D, xi, imageSize = cv.omnipara.readCameraFile(path, D=None)`.
 */
CV_EXPORTS_W void readCameraFile(const String& filename, OutputArray K, OutputArray D,
                                 CV_OUT double& xi, CV_OUT Size& imageSize);

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_CAMERA_HPP
