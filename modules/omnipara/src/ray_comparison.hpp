// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_RAY_COMPARISON_HPP
#define OPENCV_OMNIPARA_RAY_COMPARISON_HPP

// How two cameras differ where it matters to their users: in where they put the same rays.
// rayDistance (camera.hpp) and calibrateFromPictures' ray deviation share these directions.

#include <vector>

#include "intrinsics.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// Unit rays every degree from minAngle up to maxAngle off the axis (in degrees, maxAngle
/// included when minAngle is a whole number of degrees below it), every 2 degrees of azimuth.
std::vector<Eigen::Vector3d> comparisonRays(double minAngle, double maxAngle);

/// The RMS distance in pixels between where cameras a and b put `rays`, over the rays that
/// both project; NaN when none does.
double rayDistance(const Intrinsics& a, const Intrinsics& b, const std::vector<Eigen::Vector3d>& rays);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_RAY_COMPARISON_HPP
