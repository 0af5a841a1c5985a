// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_LINE_IMAGE_HPP
#define OPENCV_OMNIPARA_LINE_IMAGE_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief How fitCircle weighs the algebraic residuals. */
enum CircleFitMethod {
    /** @brief The paper's algebraic fit (eqs. 6 to 8), solved with single sums: the center
    and radius minimising \f$\sum_i (\|c - p_i\|^2 - r^2)^2\f$ (Kasa's fit). It cannot
    represent a straight line; on short arcs it shrinks the radius. Points collinear to
    working precision return their total-least-squares line. */
    CIRCLE_FIT_ALGEBRAIC = 0,
    /** @brief The hyper-accurate algebraic fit of Al-Sharadqah and Chernov (2009): the same
    algebraic residual under a constraint that cancels its second-order bias, so the radius
    is unbiased on short arcs. Straight lines are ordinary solutions. */
    CIRCLE_FIT_HYPER = 1
};

/** @brief Fits a circle, or a straight line, to 2D points.

The result is homogeneous: the curve \f$A(x^2 + y^2) + Dx + Ey + F = 0\f$, normalised so that
\f$D^2 + E^2 - 4AF = 1\f$ and \f$A \ge 0\f$. A circle has center \f$-(D, E) / 2A\f$ and radius
\f$1 / 2A\f$; a straight line has \f$A = 0\f$ and unit normal \f$(D, E)\f$. With this
normalisation \f$A\|p\|^2 + Dp_x + Ep_y + F\f$ is, to first order, the signed distance of a
point \f$p\f$ to the curve (positive outside a circle).

@param points At least 3 points, not all equal: Nx2 single-channel or Nx1 / 1xN 2-channel,
CV_32F or CV_64F. NaN or Inf throws.
@param method A CircleFitMethod.
@return \f$(A, D, E, F)\f$.
 */
CV_EXPORTS_W Vec4d fitCircle(InputArray points, int method = CIRCLE_FIT_HYPER);

/** @brief Fits a line image to points for known intrinsics (eq. 9).

A 3D line and the single viewpoint span a plane with unit normal \f$n\f$; its image is the set
of pixels whose normalised coordinates \f$m\f$ (see projectPoints) satisfy
\f[
n_z (\|m\|^2 - 1) - 2 (n_x m_x + n_y m_y) = 0,
\f]
which is eq. 5 in pixel units: in the frame with \f$K = \mathrm{diag}(2f, 2f, 1)\f$ it is the
circle of center \f$2f (n_x, n_y) / n_z\f$ and radius \f$2f / |n_z|\f$, so the invariant
\f$r^2 - d^2 = 4f^2\f$ (eq. 3) holds by construction, and the straight line
\f$n_x m_x + n_y m_y = 0\f$ through the mirror center when \f$n_z = 0\f$. The fit minimises
the residual above, each point weighted by the inverse square of its gradient in pixels
(Sampson's approximation of the geometric distance), over unit normals \f$n\f$. It starts
from the unweighted closed-form solution (the smallest eigenvector of a 3x3 scatter matrix,
eq. 9 with the invariant imposed homogeneously) and reweights twice.

For a camera with distortion or \f$\xi \ne 1\f$ the line image is no conic: the fit is then
the plane through the viewpoint closest to the back-projected rays (see backprojectPoints),
each ray weighted by the inverse square of the gradient of \f$n \cdot X\f$ in pixels (Sampson's
approximation again), reweighted twice. Points that do not back-project are left out.

@param points At least 2 distinct points: Nx2 single-channel or Nx1 / 1xN 2-channel, CV_32F
or CV_64F. NaN or Inf throws.
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion (k1, k2, p1, p2) as in projectPoints, or empty for none.
@param xi The mirror parameter, as in projectPoints.
@return The unit normal \f$n\f$ of the plane through the viewpoint, signed so that
\f$n_z \ge 0\f$.
 */
CV_EXPORTS_W Vec3d fitLineImage(InputArray points, InputArray K, InputArray D = noArray(),
                                double xi = 1.0);

/** @brief The conic of a line image in pixel coordinates, from the normal of its plane
(eq. 5).

@param normal Normal of the plane through the viewpoint (need not be unit, must not be zero).
@param K Camera matrix (see composeCameraMatrix).
@return The symmetric 3x3 matrix \f$C\f$ with \f$\tilde q^T C \tilde q = 0\f$ for the
homogeneous pixels \f$\tilde q = (u, v, 1)\f$ of the line image, scaled to unit Frobenius
norm. It is an ellipse when the aspect ratio is not 1 or the skew is not 0, a circle
otherwise, and degenerates to a straight line (zero upper-left 2x2 block) when
\f$n_z = 0\f$.
 */
CV_EXPORTS_W Matx33d lineImageConic(const Vec3d& normal, InputArray K);

/** @brief The normal of the plane of a line image from its pixel conic, the inverse of
lineImageConic.

A conic that is not exactly a line image (a circle fitted to noisy points) is projected onto
the family of line images by least squares on the entries of \f$K^T C K\f$.

@param conic Symmetric 3x3 conic in pixel coordinates (any scale and sign).
@param K Camera matrix (see composeCameraMatrix).
@return The unit normal, signed so that \f$n_z \ge 0\f$.
 */
CV_EXPORTS_W Vec3d lineImageNormal(const Matx33d& conic, InputArray K);

/** @brief Distances in pixels of points to a line image.

Each distance is the geometric distance for aspect ratio 1 and skew 0 (exact, from the
circle), and its first-order approximation for other intrinsics (the distance in the frame
where the line image is a circle, scaled by the local stretch of the pixel grid). With
distortion or \f$\xi \ne 1\f$ it is the first-order distance
\f$-(n \cdot X) / \|\partial (n \cdot X) / \partial q\|\f$ of the back-projected ray \f$X\f$
of each pixel \f$q\f$. The sign is positive outside the line image's circle (on the side of
\f$n \cdot X < 0\f$).

@param points N points: Nx2 single-channel or Nx1 / 1xN 2-channel, CV_32F or CV_64F.
@param normal Normal of the plane of the line image (see fitLineImage).
@param K Camera matrix (see composeCameraMatrix).
@param D Lens distortion (k1, k2, p1, p2) as in projectPoints, or empty for none.
@param xi The mirror parameter, as in projectPoints. A point that does not back-project
throws.
@param distances Optional output, Nx1 CV_64F signed distances.
@return The RMS of the distances.
 */
CV_EXPORTS_W double lineImageDistances(InputArray points, const Vec3d& normal, InputArray K,
                                       InputArray D = noArray(), double xi = 1.0,
                                       OutputArray distances = noArray());

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_LINE_IMAGE_HPP
