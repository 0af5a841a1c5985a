// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_POINT_FRAME_HPP
#define OPENCV_OMNIPARA_POINT_FRAME_HPP

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace cv {
namespace omnipara {
namespace detail {

/// The frame in which the fits run: the points' centroid and their RMS distance to it, so that
/// points moved to the centroid and divided by the scale are O(1) numbers.
struct PointFrame
{
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    double scale = 1;
};

/// Whether a PointFrame can normalise its points: a finite mean and a finite, positive scale.
inline bool isUsable(const PointFrame& frame)
{
    return frame.mean.allFinite() && frame.scale > 0 && std::isfinite(frame.scale);
}

/// The PointFrame of the points that forEachPoint(visit) passes to visit, one at a time. The
/// usual sums keep their bits where they are finite and the spread positive; coordinates near
/// the ends of the double range, whose sum overflows or whose squares underflow, get the mean
/// of p / count and the spread in units of the largest deviation instead. A frame that is still
/// not usable (no points, all points equal) is returned for the caller to refuse.
template <typename ForEachPoint>
PointFrame pointFrameOf(const ForEachPoint& forEachPoint)
{
    PointFrame frame;
    size_t count = 0;
    forEachPoint([&](const Eigen::Vector2d& p) {
        frame.mean += p;
        ++count;
    });
    frame.mean /= static_cast<double>(count);
    double spread2 = 0;
    forEachPoint([&](const Eigen::Vector2d& p) { spread2 += (p - frame.mean).squaredNorm(); });
    frame.scale = std::sqrt(spread2 / count);
    if (isUsable(frame))
        return frame;

    frame.mean.setZero();
    forEachPoint([&](const Eigen::Vector2d& p) { frame.mean += p / static_cast<double>(count); });
    double largest = 0;
    forEachPoint([&](const Eigen::Vector2d& p) {
        largest = std::max(largest, (p - frame.mean).cwiseAbs().maxCoeff());
    });
    spread2 = 0;
    forEachPoint([&](const Eigen::Vector2d& p) {
        spread2 += ((p - frame.mean) / largest).squaredNorm();
    });
    frame.scale = largest * std::sqrt(spread2 / count);
    return frame;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_POINT_FRAME_HPP
