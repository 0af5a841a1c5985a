// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_AFFINE_STEP_HPP
#define OPENCV_OMNIPARA_AFFINE_STEP_HPP

#include <vector>

#include "input_arrays.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// The aspect ratio a = alpha^2 and skew beta of eq. 2.
struct AspectSkew
{
    double aspect = 1;
    double skew = 0;
};

/// Step 2 of section 3.1: the aspect ratio and skew that turn the line images into circles.
///
/// With T = [[alpha, beta], [0, 1/alpha]] the affine part of K, the points p = T^-1 q lie on
/// circles. The algebraic residual of a circle fit to p, minimised over the circle, is
/// q^T Q q + l^T q + g with Q = T^-T T^-1 and free (l, g), so the weighted sum chi of the
/// residuals over all line images is a quadratic form theta^T M theta in
/// theta = (Q11, Q12, Q22), to be minimised under det Q = theta^T N theta = 1.
///
/// `sets` are the points of each line image, in a frame where all of them together have unit
/// RMS spread (chi does not depend on the frame, but its curvature thresholds are stated in
/// this one), `weights` the weight of each line image's residuals. The
/// parameters not estimated keep the values in `fixed`. Throws when the line images do not
/// determine the estimated parameters (all of them straight, for instance).
AspectSkew estimateAspectSkew(const std::vector<Points2d>& sets, const std::vector<double>& weights,
                              bool estimateAspect, bool estimateSkew, const AspectSkew& fixed);

/// Beyond the paper: the aspect ratio and skew again, now with the invariant (eq. 3), from the
/// mirror center xi and focal length f of a first pass (in the frame of `sets`). A line image
/// through u = T^-1 (q - xi) is (q - xi)^T Q (q - xi) - m_i^T (q - xi) - 4 f^2 = 0, with m_i
/// free per line: linear in Q, and far more telling than circles of free radius, since the
/// invariant ties every arc to the mirror center. The scale of Q moves f, which the caller
/// estimates again; the parameters not estimated keep the values in `fixed`. Returns `first`
/// when the line images do not determine Q.
AspectSkew estimateAspectSkewWithInvariant(const std::vector<Points2d>& sets,
                                           const std::vector<double>& weights,
                                           const Eigen::Vector2d& xi, double f,
                                           bool estimateAspect, bool estimateSkew,
                                           const AspectSkew& fixed, const AspectSkew& first);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_AFFINE_STEP_HPP
