// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_CIRCLE_FIT_HPP
#define OPENCV_OMNIPARA_CIRCLE_FIT_HPP

#include "input_arrays.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// A circle or line A (x^2 + y^2) + D x + E y + F = 0, as (A, D, E, F).
using Circle = Eigen::Vector4d;

/// Fits a circle with the given CircleFitMethod and returns it normalised so that
/// D^2 + E^2 - 4 A F = 1 and A >= 0. Throws if fewer than 3 points or all points equal.
Circle fitCircle(const Points2d& points, int method);

/// A (x^2 + y^2) + D x + E y + F at p: the signed distance to first order for a normalised circle.
inline double circleResidual(const Circle& c, const Eigen::Vector2d& p)
{
    return c[0] * p.squaredNorm() + c[1] * p.x() + c[2] * p.y() + c[3];
}

/// The exact signed distance of p to a normalised circle (positive outside), stable for
/// large radii and exact for lines: with g the residual, |p - center| - r = 2g / (1 + sqrt(1 + 4Ag)).
inline double circleDistance(const Circle& c, const Eigen::Vector2d& p)
{
    const double g = circleResidual(c, p);
    return 2 * g / (1 + std::sqrt(std::max(0.0, 1 + 4 * c[0] * g)));
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_CIRCLE_FIT_HPP
