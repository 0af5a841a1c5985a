// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_ROBUST_HPP
#define OPENCV_OMNIPARA_ROBUST_HPP

#include <vector>

#include "closed_form.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// The noise level of the points, from each set's own circle fit: the median over the sets of
/// their RMS distance to their best circle. Arcs that are not line images fit circles too, so
/// it is robust to them.
double estimatePointNoise(const std::vector<Points2d>& sets);

/// The RMS distance of each set to its line image fitted with `intrinsics` (fitLineImage).
std::vector<double> lineImageRms(const std::vector<Points2d>& sets, const Intrinsics& intrinsics);

/// Whether a set's RMS distance to its line image is what noise of deviation sigma explains:
/// m squared distances to a curve with 2 free parameters sum to sigma^2 chi^2(m - 2), and the
/// test accepts up to its 99.9 % quantile.
struct InlierTest
{
    double sigma = 0;

    double maxRms(size_t points) const;
    bool accepts(double rms, size_t points) const
    {
        return rms <= maxRms(points);
    }
};

/// RANSAC over line images (CALIB_ROBUST): three line images give the intrinsics in closed
/// form, every other one votes with its distance to the line image those intrinsics fit to it;
/// the best hypothesis is re-estimated from its inliers. Returns which sets are inliers.
/// Throws when fewer than three sets agree.
std::vector<bool> findConsistentLineImages(const std::vector<Points2d>& sets,
                                           const ClosedFormOptions& options,
                                           const InlierTest& test, uint64 seed);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_ROBUST_HPP
