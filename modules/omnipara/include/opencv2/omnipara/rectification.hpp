// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_RECTIFICATION_HPP
#define OPENCV_OMNIPARA_RECTIFICATION_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief Flags of estimatePlaneOrientation. */
enum PlaneOrientationFlags {
    /** @brief The paper's algorithm alone (§3.2, steps 2 to 4): a line image fitted to each
    set of points (eq. 9), the axis of each set's coaxal circles, its vanishing points, and the
    horizon through them; no refinement and no standard deviations. */
    PLANE_CLOSED_FORM = 1
};

/** @brief Options of groupParallelLineImages. */
struct CV_EXPORTS_W_SIMPLE LineGroupingParams
{
    CV_WRAP LineGroupingParams();
    /** @brief A line image belongs to a set when its plane passes within this angle, in
    degrees, of the set's direction (the angle from its vanishing points, seen from the
    viewpoint). Default 0.5. */
    CV_PROP_RW double angleTolerance;
    /** @brief The fewest line images a set may have (>= 3: any two line images meet in a pair
    of antipodal points, so two alone are always "parallel"). Default 3. */
    CV_PROP_RW int minLines;
    /** @brief At most this many sets, the largest first; 0 for no limit. Default 0. */
    CV_PROP_RW int maxGroups;
};

/** @brief Groups line images into sets of images of parallel 3D lines, seen by a camera with lens
distortion or xi != 1.

The same as the form without D and xi (below), with each line image's normal fitted to the
back-projected rays of its points (fitLineImage with K, D and xi).

@param lineImagePoints The points of each line image, in pixels (see below).
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion \f$(k_1, k_2, p_1, p_2)\f$ (4 values), or empty for none.
@param xi The mirror parameter of the unified model (finite, >= 0), 1 for the paracatadioptric
camera.
@param groups Output Lx1 CV_32S: the set of each line image, -1 for none.
@param directions Optional output Gx1 CV_64FC3: the unit direction of each set.
@param params Options.
@return The number of sets G.

Declared before the form without D and xi so that Python tries it first: in Python pass D and
xi (or name them) to reach it.
 */
CV_EXPORTS_W int groupParallelLineImages(InputArrayOfArrays lineImagePoints, InputArray K,
                                         InputArray D, double xi, OutputArray groups,
                                         OutputArray directions = noArray(),
                                         const LineGroupingParams& params = LineGroupingParams());

/** @brief Groups line images into sets of images of parallel 3D lines.

The images of parallel lines with direction \f$u\f$ are coaxal circles that meet at the two
vanishing points, the images of \f$\pm u\f$: the planes through the viewpoint and the lines all
contain \f$u\f$, so their unit normals \f$n_j\f$ (fitLineImage) satisfy \f$n_j \cdot u = 0\f$.
The sets are found greedily: the direction \f$n_i \times n_j\f$ of every pair of line images
is scored by how many planes pass within params.angleTolerance of it, the best is refined
(the direction closest to all its members' planes, the paper's axis fit in §3.2 step 3) and
its members removed, until no set of params.minLines remains. Lines through one 3D point are
indistinguishable from parallel lines in this test (their planes share the point's ray).

@param lineImagePoints The points of each line image, in pixels: a vector of Nx2
single-channel or Nx1 2-channel CV_32F / CV_64F arrays, at least 2 distinct points each.
@param K Camera matrix (see composeCameraMatrix).
@param groups Output Lx1 CV_32S: the set of each line image, 0 for the largest set, 1 for
the next, ...; -1 for line images in no set.
@param directions Optional output Gx1 CV_64FC3: the unit direction \f$u\f$ of each set in the
camera frame, signed so that \f$u_z \ge 0\f$.
@param params Options.
@return The number of sets G.
 */
CV_EXPORTS_W int groupParallelLineImages(InputArrayOfArrays lineImagePoints, InputArray K,
                                         OutputArray groups, OutputArray directions = noArray(),
                                         const LineGroupingParams& params = LineGroupingParams());

/** @brief Estimates the orientation of a plane from the images of sets of parallel lines on
it, seen by a camera with lens distortion or xi != 1.

The same as the form without D and xi (below), on the sphere of directions: each line image is
the plane through the viewpoint of its points' back-projected rays (fitLineImage with K, D and
xi), and the maximum-likelihood refinement minimises the first-order pixel distances of the
points to the curves \f$n_j \cdot X(\text{pixel}) = 0\f$, which are no circles. Points that do
not back-project (beyond the fold of the distortion) are left out. K, D and xi are taken as
exact.

@param lineImagePoints The points of each line image, in pixels (see below).
@param groups The set of each line image (see below).
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion \f$(k_1, k_2, p_1, p_2)\f$ (4 values), or empty for none.
@param xi The mirror parameter of the unified model (finite, >= 0).
@param normal Output 3x1 CV_64F unit normal \f$N\f$.
@param stdDeviations Optional output 3x1 CV_64F standard deviations of \f$N\f$.
@param vanishingPoints Optional output (2G)x1 CV_64FC2, projected through K, D and xi.
@param horizon Optional output: the 3x3 pixel conic of the horizon for an ideal camera (empty
D, xi = 1); empty otherwise, where the horizon is no conic (project directions perpendicular
to \f$N\f$ with projectPoints to draw it).
@param flags 0 or PLANE_CLOSED_FORM.
@param criteria Stopping rule of the refinement.
@return The RMS distance in pixels of the points to the line images of the estimate.

Declared before the form without D and xi so that Python tries it first.
 */
CV_EXPORTS_W double estimatePlaneOrientation(InputArrayOfArrays lineImagePoints, InputArray groups,
                                             InputArray K, InputArray D, double xi,
                                             OutputArray normal,
                                             OutputArray stdDeviations = noArray(),
                                             OutputArray vanishingPoints = noArray(),
                                             OutputArray horizon = noArray(), int flags = 0,
                                             TermCriteria criteria = TermCriteria(
                                                     TermCriteria::COUNT + TermCriteria::EPS,
                                                     100, 1e-12));

/** @brief Estimates the orientation of a plane from the images of sets of parallel lines on
it (§3.2 of the paper), with its standard deviation.

Each set of parallel lines with direction \f$u_g\f$ images to coaxal circles through the
vanishing points \f$\pm u_g\f$; the plane's horizon is the line image through all the
vanishing points, the great circle of the plane's normal \f$N\f$, which is perpendicular to
every \f$u_g\f$ (for two sets \f$N \propto u_1 \times u_2\f$). The paper's closed form
(PLANE_CLOSED_FORM) fits each line image alone (eq. 9), the axis of each set (the direction
closest to its line images' planes, which is the line through their circles' centers), and the
horizon to the vanishing points. By default that is refined to the maximum-likelihood estimate
under Gaussian pixel noise: the line images constrained to their sets' vanishing points and the
vanishing points to one horizon, over \f$N\f$ (2 degrees of freedom), each \f$u_g\f$ in the
plane (1 each) and each line image about its \f$u_g\f$ (1 each), minimising the squared
distances in pixels (Sampson's approximation) of all the points to their line images by
Levenberg-Marquardt. The intrinsics K are taken as exact.

Sign: \f$N\f$ points from the plane towards the viewpoint, so that the plane is
\f$\{X : N \cdot X = -d\}\f$ with \f$d > 0\f$ its distance (the rays of the points make
\f$N \cdot X < 0\f$); for a ceiling above a camera whose \f$+z\f$ looks up, \f$N\f$ is near
\f$(0, 0, -1)\f$, as the renderer's ground truth gives it. The paper's
\f$\hat n = (-h_x / r, -h_y / r, 2f / r)\f$ is \f$\pm N\f$ in its frame, whose \f$z\f$ is
reversed.

@param lineImagePoints The points of each line image, in pixels: a vector of Nx2
single-channel or Nx1 2-channel CV_32F / CV_64F arrays, at least 3 distinct points each.
@param groups The set of each line image: L integers (CV_32S, or any array convertible to
it). Line images with a negative label are left out; every other label must have at least two
line images, and at least two labels are needed. groupParallelLineImages makes such labels.
@param K Camera matrix (see composeCameraMatrix).
@param normal Output 3x1 CV_64F unit normal \f$N\f$ in the scene frame (the camera frame of
projectPoints with \f$y\f$ reversed, right-handed for a catadioptric camera: see
@ref omnipara_frames), as planeViewRotation and initRectifyMaps take it.
@param stdDeviations Optional output 3x1 CV_64F: the standard deviations of the components
of \f$N\f$, from the inverse Hessian of the fit scaled by the residual variance. Their root
sum of squares is the expected RMS angle, in radians, between \f$N\f$ and the true normal.
Empty with PLANE_CLOSED_FORM.
@param vanishingPoints Optional output (2G)x1 CV_64FC2: the pixels of \f$u_g\f$ and
\f$-u_g\f$ for each set g in increasing order of label, \f$u_g\f$ signed with
\f$u_{g,z} \ge 0\f$ (the vanishing point within the circle of radius \f$2f\f$ first). A
direction that does not project (\f$-u_g\f$ on the mirror axis) gives NaN.
@param horizon Optional output 3x3 CV_64F: the pixel conic of the horizon,
lineImageConic(N, K).
@param flags 0 or PLANE_CLOSED_FORM.
@param criteria Stopping rule of the refinement.
@return The RMS distance in pixels of the points to the line images of the estimate.

Bad input throws a cv::Exception that says what is wrong: fewer than two sets of two line
images, a set whose line images coincide (its axis is undetermined), sets whose directions
coincide (their vanishing points are the same, no horizon).
 */
CV_EXPORTS_W double estimatePlaneOrientation(InputArrayOfArrays lineImagePoints, InputArray groups,
                                             InputArray K, OutputArray normal,
                                             OutputArray stdDeviations = noArray(),
                                             OutputArray vanishingPoints = noArray(),
                                             OutputArray horizon = noArray(), int flags = 0,
                                             TermCriteria criteria = TermCriteria(
                                                     TermCriteria::COUNT + TermCriteria::EPS,
                                                     100, 1e-12));

/** @brief The rotation from the scene frame to a virtual camera that looks straight at a
plane.

The virtual camera's \f$z\f$ axis is \f$-N\f$ (towards the plane), so its image plane is
parallel to the plane. With angle 0 its \f$x\f$ axis is the scene frame's \f$x\f$ axis projected
on the plane (its \f$y\f$ axis when \f$N\f$ is along \f$x\f$); angle turns the view
about its \f$z\f$ axis, from its \f$x\f$ towards its \f$y\f$ axis. The frame is right-handed in
the scene frame (see @ref omnipara_frames): through initUnwarpMaps the plane appears as seen
from the viewpoint, not mirrored (a sign on it reads).

@param normal The plane's normal N (3 values, need not be unit), as estimatePlaneOrientation
gives it.
@param angle In-plane rotation in degrees.
@return R (scene frame to view frame, rows the view's axes), as initUnwarpMaps takes it.
 */
CV_EXPORTS_W Matx33d planeViewRotation(InputArray normal, double angle = 0);

/** @brief Computes the maps that rectify a plane, for a camera with lens distortion or xi != 1.

The same as the form without D and xi (below): the maps of initUnwarpMaps(K, D, xi, ...) with
VIEW_PERSPECTIVE.

@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion \f$(k_1, k_2, p_1, p_2)\f$ (4 values), or empty for none.
@param xi The mirror parameter of the unified model (finite, >= 0).
@param normal The plane's normal N, as estimatePlaneOrientation gives it.
@param size Size of the rectified image.
@param scale Pixels per unit of length on the plane, per unit of the plane's distance, > 0.
@param m1type CV_32FC1, CV_32FC2 or CV_16SC2 (see initUnwarpMaps).
@param map1 Output map.
@param map2 Output map.
@param angle In-plane rotation in degrees (see planeViewRotation).
@param offset The point of the plane at the image's center (see below).
@param fieldOfView The camera's field of view in degrees (see initUnwarpMaps).
@param newK Optional output 3x3 CV_64F: the virtual camera's matrix.
@param R Optional output 3x3 CV_64F: the rotation of planeViewRotation.

Declared before the form without D and xi so that Python tries it first.
 */
CV_EXPORTS_W void initRectifyMaps(InputArray K, InputArray D, double xi, InputArray normal,
                                  Size size, double scale, int m1type, OutputArray map1,
                                  OutputArray map2, double angle = 0, Point2d offset = Point2d(),
                                  double fieldOfView = 360, OutputArray newK = noArray(),
                                  OutputArray R = noArray());

/** @brief Computes the maps that rectify a plane: a perspective view whose image plane is
parallel to the plane, for cv::remap or Unwarper::create.

A point of the plane at distance \f$d\f$ from the viewpoint, \f$(x, y)\f$ from the foot of
the perpendicular along the view's axes (planeViewRotation), appears at
\f$(c_x + s\,x/d,\ c_y + s\,y/d)\f$ with \f$s\f$ the scale and
\f$(c_x, c_y) = ((w - 1)/2, (h - 1)/2) - s\,\mathrm{offset}\f$: an image in which lengths and
angles on the plane are those of the plane, to one scale. The maps are those of
initUnwarpMaps with VIEW_PERSPECTIVE, R = planeViewRotation(normal, angle), and newK below.

@param K Camera matrix (see composeCameraMatrix).
@param normal The plane's normal N, as estimatePlaneOrientation gives it.
@param size Size of the rectified image (its extent).
@param scale Pixels per unit of length on the plane, per unit of the plane's distance (the
virtual camera's focal length), > 0.
@param m1type CV_32FC1, CV_32FC2 or CV_16SC2 (see initUnwarpMaps).
@param map1 Output map.
@param map2 Output map.
@param angle In-plane rotation in degrees (see planeViewRotation).
@param offset The point of the plane at the image's center, in the view's axes and in units
of the plane's distance; (0, 0) puts the foot of the perpendicular there.
@param fieldOfView The camera's field of view in degrees (see initUnwarpMaps).
@param newK Optional output 3x3 CV_64F: the virtual camera's matrix
\f$[[s, 0, c_x], [0, s, c_y], [0, 0, 1]]\f$.
@param R Optional output 3x3 CV_64F: the rotation of planeViewRotation. With newK it makes the
same view through Unwarper::createView and Unwarper::setRotation.
 */
CV_EXPORTS_W void initRectifyMaps(InputArray K, InputArray normal, Size size, double scale,
                                  int m1type, OutputArray map1, OutputArray map2,
                                  double angle = 0, Point2d offset = Point2d(),
                                  double fieldOfView = 360, OutputArray newK = noArray(),
                                  OutputArray R = noArray());

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_RECTIFICATION_HPP
