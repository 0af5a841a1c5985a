// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_RANSAC_HPP
#define OPENCV_OMNIPARA_RANSAC_HPP

#include <algorithm>
#include <cmath>

namespace cv {
namespace omnipara {
namespace detail {

/// RANSAC's adaptive bound: the draws after which a sample made only of inliers has been drawn
/// with probability 1 - failure, when one draw is such a sample with probability p:
/// log(failure) / log(1 - p), rounded up, at most maxDraws. Computed in double and capped
/// before it becomes an int: a small p asks for more draws than an int holds (about 6.9e12 for
/// p = 1e-12 and failure = 0.001), and where 1 - p rounds to 1 no number is enough.
inline int ransacDraws(double p, double failure, int maxDraws)
{
    if (!(p > 0) || !(1 - p < 1))
        return maxDraws;
    if (p >= 1)
        return std::min(1, maxDraws);
    const double draws = std::ceil(std::log(failure) / std::log(1 - p));
    return static_cast<int>(std::min<double>(maxDraws, draws));
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_RANSAC_HPP
