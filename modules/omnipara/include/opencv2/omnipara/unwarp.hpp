// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_UNWARP_HPP
#define OPENCV_OMNIPARA_UNWARP_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief The kinds of view that initUnwarpMaps and Unwarper make, with the values and the
ray formulas of `cv::omnidir::RECTIFY_*`, so that either name works with either function.

The view's frame is right-handed in the scene frame (see @ref omnipara_frames): a view of a
catadioptric camera's picture shows the scene as it is, not its mirror image. Add
VIEW_CAMERA_FRAME to the view to take R from the camera frame instead, as `cv::omnidir` does.

For a view pixel \f$(u, v)\f$ let \f$(p, q, w)^T = \mathtt{newK}^{-1} (u, v, 1)^T\f$; the
ray in the view's frame is then, before the rotation R is undone:
 */
enum UnwarpViews {
    /** @brief A pinhole camera: the ray \f$(p, q, w)\f$. */
    VIEW_PERSPECTIVE = 1,
    /** @brief A cylinder around the view's \f$z\f$ axis: \f$(\cos p, \sin p, q)\f$. With
    R = I the axis is the mirror axis: a panorama (see panoramaViewMatrix). */
    VIEW_CYLINDRICAL = 2,
    /** @brief Longitude and latitude about the view's \f$x\f$ axis, as `cv::omnidir`:
    \f$(-\cos p, -\sin p \cos q, \sin p \sin q)\f$. */
    VIEW_LONGLAT = 3,
    /** @brief The stereographic projection from the view's \f$-y\f$ pole onto the plane
    through its \f$+y\f$ pole, as `cv::omnidir`: the ray \f$((1 - t)p/2, t, (1 - t)q/2)\f$
    with \f$t\f$ the smaller root that makes it a unit vector. */
    VIEW_STEREOGRAPHIC = 4,
    /** @brief A flag added to one of the views above: R rotates the camera frame, not the
    scene frame, into the view's. The maps are then those of
    `cv::omnidir::initUndistortRectifyMap`, the mirror image of the scene for a catadioptric
    camera. */
    VIEW_CAMERA_FRAME = 256
};

/** @brief Computes the maps from a view of the camera to the camera's image, for cv::remap
or Unwarper::create, with the semantics of `cv::omnidir::initUndistortRectifyMap`.

A view pixel \f$(u, v)\f$ looks along the ray \f$R^{-1} X_v\f$ in the scene frame, where
\f$X_v\f$ is the ray of the view (UnwarpViews) and R rotates the scene frame into the view's
(the inverse, not the transpose, as `cv::omnidir` takes it: they differ for an R rounded to
single precision). That ray is \f$X = \mathrm{diag}(1, -1, 1) R^{-1} X_v\f$ in the camera frame
(see @ref omnipara_frames), or \f$X = R^{-1} X_v\f$ with VIEW_CAMERA_FRAME, which gives
`cv::omnidir::initUndistortRectifyMap`'s maps.
\f$X\f$ projects with the unified model of `cv::omnidir`,
\f[
m = \frac{1}{z + \xi \|X\|}\begin{pmatrix} x \\ y \end{pmatrix},\quad
m_d = (1 + k_1 r^2 + k_2 r^4)\, m + \begin{pmatrix} 2 p_1 m_x m_y + p_2 (r^2 + 2 m_x^2) \\
p_1 (r^2 + 2 m_y^2) + 2 p_2 m_x m_y \end{pmatrix},\quad r = \|m\|,\quad
\begin{pmatrix} u_s \\ v_s \\ 1 \end{pmatrix} = K \begin{pmatrix} m_d \\ 1 \end{pmatrix},
\f]
which with \f$\xi = 1\f$ and no distortion is the paracatadioptric camera of projectPoints.

The map holds \f$(u_s, v_s)\f$, OpenCV's pixel convention. Where the ray does not project
(\f$z + \xi\|X\| \le 0\f$), leaves the camera's field of view (its angle to the mirror axis
\f$+z\f$ exceeds fieldOfView / 2) or lies beyond the radius where the radial distortion folds
over (\f$r \ge\f$ distortionMonotonicRadius(D), where a source pixel would be seen twice) the
map holds (-1, -1), which cv::remap and Unwarper treat as outside the source.

@param K Camera matrix of the source image, 3x3 CV_32F or CV_64F, upper triangular with
positive K(0,0) and K(1,1) and K(2,2) = 1 (see composeCameraMatrix; any `cv::omnidir` camera
matrix qualifies).
@param D Distortion \f$(k_1, k_2, p_1, p_2)\f$ of `cv::omnidir`, 4 values CV_32F or CV_64F,
or empty for none.
@param xi The mirror parameter \f$\xi\f$ of the unified model (>= 0): 1 for a parabolic
mirror seen through an orthographic lens.
@param R Rotation from the scene frame (the camera frame with VIEW_CAMERA_FRAME) to the view's:
3x3 or a 3-vector (Rodrigues), CV_32F or CV_64F; empty for the identity. See viewRotation. A
3x3 matrix that is not a rotation (orthonormal within 1e-6, determinant +1) throws.
@param newK Intrinsics of the view, 3x3 CV_32F or CV_64F, invertible, with last row (0, 0, 1)
for the views other than VIEW_PERSPECTIVE. See perspectiveViewMatrix, panoramaViewMatrix and
longLatViewMatrix.
@param size Size of the view, each side in [1, 32767] (the range of CV_16SC2 maps), and at
most \f$2^{27}\f$ pixels (1 GiB of CV_32FC1 maps): a larger size throws before any allocation.
@param m1type CV_32FC1 (map1 holds \f$u_s\f$, map2 \f$v_s\f$), CV_32FC2 (map1 holds both,
map2 is released) or CV_16SC2 (map1 holds the integer parts and map2, CV_16UC1, the index of
the 1/32-pixel fractions, as cv::convertMaps makes them).
@param map1 Output map, size `size`, of type m1type.
@param map2 Output map (see m1type).
@param view One of UnwarpViews, optionally with VIEW_CAMERA_FRAME added.
@param fieldOfView The camera's full field of view in degrees, in (0, 360]; 360 leaves only
the rays that do not project out.
 */
CV_EXPORTS_W void initUnwarpMaps(InputArray K, InputArray D, double xi, InputArray R,
                                 InputArray newK, Size size, int m1type, OutputArray map1,
                                 OutputArray map2, int view = VIEW_PERSPECTIVE,
                                 double fieldOfView = 360);

/** @brief The intrinsics of a square-pixel perspective view of a given horizontal field of
view, centered on its optical axis.

@param size Size of the view, each side in [1, 32767] as for initUnwarpMaps.
@param horizontalFov Horizontal field of view in degrees, in (0, 180).
@return \f$[[f, 0, (w - 1)/2], [0, f, (h - 1)/2], [0, 0, 1]]\f$ with
\f$f = (w/2) / \tan(\mathrm{fov}/2)\f$, for VIEW_PERSPECTIVE.
 */
CV_EXPORTS_W Matx33d perspectiveViewMatrix(Size size, double horizontalFov);

/** @brief The intrinsics of a full 360-degree panorama around the mirror axis between two
elevations, for VIEW_CYLINDRICAL with R = I (or a rotation about the axis, to turn it).

Elevation is the angle above the mirror's horizon plane \f$z = 0\f$, positive away from the
direction \f$+z\f$ that images at the mirror center (the paper's own \f$z\f$, eq. 1): a
camera of 180 degrees sees the elevations from -90 (the mirror center) to 0 (the circle of
radius \f$2f\f$). The panorama's top row is at maxElevation, its bottom row at minElevation;
its columns cover the azimuths \f$[-\pi, \pi)\f$ of the scene frame (see @ref omnipara_frames)
with 0, the direction \f$+x\f$ (the source image's right of the mirror center), at the middle
column, increasing to the right, towards \f$+y\f$ (the image's top). When \f$-z\f$ is up (the
mirror above the lens) the panorama is upright and shows the scene as it is, not mirrored.

@param size Size of the panorama: at least 1x2, each side at most 32767.
@param minElevation Elevation of the bottom row in degrees, in (-90, 90).
@param maxElevation Elevation of the top row in degrees, in (minElevation, 90).
@return \f$[[w / 2\pi, 0, w/2], [0, f_y, f_y \tan e_{max}], [0, 0, 1]]\f$ with
\f$f_y = (h - 1) / (\tan e_{max} - \tan e_{min})\f$.
 */
CV_EXPORTS_W Matx33d panoramaViewMatrix(Size size, double minElevation, double maxElevation);

/** @brief The intrinsics of a full 360-degree longitude-latitude view around the mirror axis
between two elevations, for VIEW_LONGLAT with R = longLatViewRotation.

The rows are equally spaced in elevation, from maxElevation at the top row to minElevation at
the bottom row, and may reach the poles: elevation -90 is the direction \f$+z\f$ that images
at the mirror center. Elevations and azimuths are those of panoramaViewMatrix (the middle
column looks along the scene frame's \f$+x\f$, azimuths increase to the right), so that a
row of the two views of the same elevation shows the same rays.

@param size Size of the view: at least 1x2, each side at most 32767.
@param minElevation Elevation of the bottom row in degrees, in [-90, 90).
@param maxElevation Elevation of the top row in degrees, in (minElevation, 90].
@return \f$[[0, -w / 2\pi, w/2], [1/\rho, 0, -p_0/\rho], [0, 0, 1]]\f$ with
\f$\rho = (e_{max} - e_{min}) / (h - 1)\f$ and \f$p_0 = \pi/2 - e_{max}\f$ (radians): VIEW_LONGLAT
looks along \f$(-\cos p, -\sin p \cos q, \sin p \sin q)\f$ with \f$(p, q, 1) = newK^{-1}(u, v, 1)\f$,
so p, the angle from the view's \f$-x\f$ axis, follows the rows.
 */
CV_EXPORTS_W Matx33d longLatViewMatrix(Size size, double minElevation, double maxElevation);

/** @brief The rotation R (scene frame to view frame) of a longitude-latitude view
(longLatViewMatrix) with its poles on the mirror axis, turned about the axis by yaw.

VIEW_LONGLAT has its poles on the view's \f$x\f$ axis: R puts the view's \f$x\f$, \f$y\f$
and \f$z\f$ axes on the scene frame's \f$+z\f$, \f$-x\f$ and \f$-y\f$, then turns the view as
viewRotation(yaw, 0, 0) turns a panorama: yaw = A puts the azimuth A at the middle column.

@param yaw Degrees about the mirror axis.
 */
CV_EXPORTS_W Matx33d longLatViewRotation(double yaw = 0);

/** @brief The rotation R (scene frame to view frame) of a view aimed by yaw, pitch and roll.

With all three 0 the view looks along the mirror axis \f$+z\f$ (the direction imaged at the
mirror center) with its \f$x\f$ and \f$y\f$ axes along the scene frame's (see
@ref omnipara_frames): the region around the mirror center, reflected top to bottom from the
source image, as the scene shows it. The view's axes in the scene frame are the columns of
\f$R^T = R_z(\mathrm{yaw})\, R_x(\mathrm{pitch})\, R_z(\mathrm{roll})\f$, right-handed
rotations about the frame's axes. Read from the right: roll turns the view about its optical
axis (still the mirror axis), pitch then tilts that axis about \f$x\f$ towards \f$-y\f$ (with
roll 0, up in the view; with yaw 0, the source image's bottom), and yaw last turns the whole
view about the mirror axis, from \f$+x\f$ towards \f$+y\f$ (from the image's right towards its
top). The optical axis is \f$R^T (0, 0, 1)^T = (\sin\mathrm{yaw} \sin\mathrm{pitch},
-\cos\mathrm{yaw} \sin\mathrm{pitch}, \cos\mathrm{pitch})\f$. With VIEW_CAMERA_FRAME the same
R is taken in the camera frame, as `cv::omnidir` takes it.

@param yaw Degrees.
@param pitch Degrees.
@param roll Degrees.
@return R, 3x3 CV_64F, as initUnwarpMaps and Unwarper::setRotation take it.
 */
CV_EXPORTS_W Matx33d viewRotation(double yaw, double pitch, double roll);

/** @brief Applies a remap table to 8-bit images fast: bilinear interpolation with a zero
border, with SIMD and threads.

create() turns any maps that cv::remap takes into a compact table of its own (source offsets
and 1/32-pixel fixed-point weights). apply() equals
`cv::remap(src, dst, map1, map2, INTER_LINEAR, BORDER_CONSTANT)` within one gray level:
the same 1/32-pixel rounding of the coordinates, the same weights.

createView() makes an Unwarper of a view of the camera that can be re-aimed before every
frame with setRotation(): it computes the source coordinates of each row on the fly instead
of reading a table, so a new rotation costs nothing but the frame.

apply() is const and may be called from several threads at once; setRotation() may not run
concurrently with apply() on the same object.
 */
class CV_EXPORTS_W Unwarper
{
public:
    virtual ~Unwarper();

    /** @brief An Unwarper from maps.

    @param map1 CV_32FC1 x coordinates with map2 CV_32FC1 y coordinates; CV_32FC2 (x, y) with
    map2 empty; or CV_16SC2 integer coordinates with map2 CV_16UC1 fraction indices, as
    cv::remap takes them. A CV_16SC2 map1 with an empty map2 samples the integer positions
    themselves (what cv::remap does with INTER_NEAREST). At most 32767 columns and rows.
    @param map2 See map1.
    @param srcSize Size of the source images that apply() will take.
    @param srcType Their type: CV_8UC1, CV_8UC3 or CV_8UC4.
     */
    CV_WRAP static Ptr<Unwarper> create(InputArray map1, InputArray map2, Size srcSize,
                                        int srcType);

    /** @brief An Unwarper of a view of the camera, aimed by setRotation (identity at first).

    The camera and view parameters are those of initUnwarpMaps. apply() computes the source
    coordinates in single precision, where initUnwarpMaps uses double: it gives what remapping
    with initUnwarpMaps' maps gives except where the rounding moves a coordinate across a
    1/32-pixel step, a change of at most 1/32 pixel in position.

    @param K 3x3 camera matrix of the source (see composeCameraMatrix).
    @param D Empty, or the 4 distortion coefficients (k1, k2, p1, p2) of cv::omnidir's model.
    @param xi Mirror parameter of the unified model (1: the parabolic mirror).
    @param view VIEW_PERSPECTIVE, VIEW_CYLINDRICAL, VIEW_LONGLAT or VIEW_STEREOGRAPHIC, with
    VIEW_CAMERA_FRAME OR-ed in for a rotation in the camera frame (see initUnwarpMaps).
    @param newK 3x3 matrix of the view (perspectiveViewMatrix, panoramaViewMatrix).
    @param size Size of the view, the images apply() writes.
    @param srcSize Size of the source images that apply() will take.
    @param srcType Their type: CV_8UC1, CV_8UC3 or CV_8UC4.
    @param fieldOfView The camera's full field of view in degrees, as initUnwarpMaps takes it.
     */
    CV_WRAP static Ptr<Unwarper> createView(InputArray K, InputArray D, double xi, int view,
                                            InputArray newK, Size size, Size srcSize,
                                            int srcType, double fieldOfView = 360);

    /** @brief Unwarps one image.

    @param src Image of the size and type given to create (a view into a larger image is
    fine).
    @param dst Output image of the map's size and the source's type. It may be src itself
    (then src is copied first).
     */
    CV_WRAP virtual void apply(InputArray src, OutputArray dst) const = 0;

    /** @brief Re-aims a view made by createView. An Unwarper made from maps has no camera to
    turn and throws.

    @param R Rotation from the scene frame (the camera frame with VIEW_CAMERA_FRAME) to the
    view's, as initUnwarpMaps takes it: 3x3 or a 3-vector (Rodrigues), CV_32F or CV_64F; empty
    for the identity.
     */
    CV_WRAP virtual void setRotation(InputArray R) = 0;

    /** @brief Size of the output images. */
    CV_WRAP virtual Size dstSize() const = 0;
    /** @brief Size of the source images that apply() takes. */
    CV_WRAP virtual Size srcSize() const = 0;
    /** @brief Type of the source (and output) images. */
    CV_WRAP virtual int srcType() const = 0;
};

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_UNWARP_HPP
