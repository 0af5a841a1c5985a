// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_ROBUST_HPP
#define OPENCV_OMNIPARA_ROBUST_HPP

#include <vector>

#include "closed_form.hpp"
#include "intrinsics.hpp"
#include "refinement.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// The noise level of the points, from each set's own circle fit: the median over the sets of
/// their RMS distance to their best circle. Arcs that are not line images fit circles too, so
/// it is robust to them.
double estimatePointNoise(const std::vector<Points2d>& sets);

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
    /// The sharper test once the camera is accurate: a set of m points whose best free circle
    /// leaves the squared distances circleCost, and its best line image lineImageCost, is a
    /// line image if the invariant costs what one degree of freedom of noise explains,
    /// lineImageCost - circleCost <= sigma^2 chi^2_999(1), and the circle fits,
    /// circleCost <= sigma^2 chi^2_999(m - 3). The invariant is what an arc of another circle
    /// violates, and this test does not dilute it over the m - 2 degrees of freedom of
    /// the distance test. A positive `quantile` replaces the 99.9 % one.
    bool acceptsInvariant(double invariantCost, double quantile = 0) const;
    bool acceptsCircle(double circleCost, size_t points) const;
    /// The residual norm in pixels at which CALIB_ROBUST's refinement switches from squares to
    /// Huber's loss: 1.345 sigma (95 % efficiency on Gaussian noise).
    double huberThreshold() const;
};

/// For each set, the sums of squared distances to its best free circle and to its best line
/// image for the intrinsics, both in the frame where line images are circles. A camera with
/// xi != 1 or distortion has its sets mapped first to the pixels of the ideal camera with the
/// same K (through their rays), where its line images are circles; distances there are
/// pixels to first order in the distortion.
struct SetCosts
{
    double circle = 0;
    double lineImage = 0;
};
std::vector<SetCosts> setCosts(const std::vector<Points2d>& sets, const Intrinsics& intrinsics);

/// RANSAC over line images (CALIB_ROBUST): three line images give the intrinsics in closed
/// form, every other one votes with its distance to the line image those intrinsics fit to it;
/// the best hypothesis is re-estimated from its inliers. Returns which sets are inliers.
/// Throws when fewer than three sets agree.
std::vector<bool> findConsistentLineImages(const std::vector<Points2d>& sets,
                                           const ClosedFormOptions& options,
                                           const InlierTest& test, uint64 seed);

/// The items (sets, or a value per set) where mask is true, in their order.
template <typename T>
std::vector<T> selected(const std::vector<T>& items, const std::vector<bool>& mask)
{
    std::vector<T> out;
    for (size_t i = 0; i < items.size(); ++i)
        if (mask[i])
            out.push_back(items[i]);
    return out;
}

/// The RMS distance over all the points of `sets` from each set's own RMS distance, `rms`
/// (one value a set, in their order).
double pooledRms(const std::vector<Points2d>& sets, const std::vector<double>& rms);

/// The refinement of the sets in `inliers`, from `start`.
struct MaskedRefinement
{
    std::vector<bool> inliers;
    LineImageBundle bundle;  ///< over the inlier sets, in their order
    RefinementResult result;
};

MaskedRefinement refineMasked(const std::vector<Points2d>& sets, const std::vector<bool>& inliers,
                              const Intrinsics& start, const FreeIntrinsics& free,
                              const TermCriteria& criteria, double huberThreshold = 0);

/// CALIB_ROBUST after RANSAC: refines with Huber's loss, drops the sets the refined camera
/// rejects until none is left to drop, then readmits each rejected set whose joint refinement
/// raises the cost by no more than its noise explains (a likelihood-ratio test; a set can fail
/// the distance test against a camera that its own absence has biased), and last confirms each
/// kept set against the camera refined without it.
MaskedRefinement refineRobustly(const std::vector<Points2d>& sets, const std::vector<bool>& inliers,
                                const Intrinsics& start, const FreeIntrinsics& free,
                                const TermCriteria& criteria, const InlierTest& test);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_ROBUST_HPP
