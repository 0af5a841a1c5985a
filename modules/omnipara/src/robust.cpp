// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "robust.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "circle_fit.hpp"
#include "intrinsics.hpp"
#include "line_image_fit.hpp"
#include "paracatadioptric_model.hpp"
#include "ransac.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

const int kMaxHypotheses = 500;
const double kConfidence = 0.999;
/// Local optimisation: re-estimations from the inliers of a new best hypothesis.
const int kLocalSteps = 3;
/// CALIB_ROBUST's refinement switches from squares to Huber's loss at this many noise
/// deviations (95 % efficiency on Gaussian noise).
const double kHuberThreshold = 1.345;
/// Rounds of dropping the sets that the refined camera rejects.
const int kMaxDropRounds = 3;
/// The 99 % quantile of chi-square with one degree of freedom.
const double kLeaveOneOutQuantile = 6.635;

struct Hypothesis
{
    double cost = std::numeric_limits<double>::infinity();
    std::vector<bool> inliers;
    int count = 0;
};

/// MSAC's truncated cost of the intrinsics over all sets: squared distances, capped per set at
/// the test's limit.
Hypothesis score(const std::vector<Points2d>& sets, const Intrinsics& intrinsics,
                 const InlierTest& test)
{
    Hypothesis h;
    h.cost = 0;
    h.inliers.resize(sets.size());
    const std::vector<double> rms = lineImageRms(sets, intrinsics);
    for (size_t i = 0; i < sets.size(); ++i)
    {
        const double limit = test.maxRms(sets[i].size());
        h.inliers[i] = rms[i] <= limit;
        h.count += h.inliers[i];
        h.cost += std::min(rms[i] * rms[i], limit * limit) * sets[i].size();
    }
    return h;
}


/// The closed form on the chosen sets, or false when they do not determine a camera.
bool estimate(const std::vector<Points2d>& sets, const std::vector<bool>& chosen,
              const ClosedFormOptions& options, Intrinsics& intrinsics)
{
    const std::vector<Points2d> subset = selected(sets, chosen);
    if (subset.size() < 3)
        return false;
    try
    {
        intrinsics = closedFormCalibration(subset, options);
        return true;
    }
    catch (const cv::Exception&)
    {
        return false;  // a degenerate sample: draw another
    }
}

}  // namespace

double pooledRms(const std::vector<Points2d>& sets, const std::vector<double>& rms)
{
    double sum2 = 0;
    size_t count = 0;
    for (size_t i = 0; i < sets.size(); ++i)
    {
        sum2 += rms[i] * rms[i] * sets[i].size();
        count += sets[i].size();
    }
    return std::sqrt(sum2 / count);
}

namespace {

/// The 99.9 % quantile of chi-square with k degrees of freedom, by Wilson and Hilferty's
/// approximation (z = 3.09); exact for k = 1.
double chiSquare999(double k)
{
    if (k <= 1)
        return 10.828;
    const double z = 3.09, a = 2 / (9 * k);
    return k * std::pow(1 - a + z * std::sqrt(a), 3);
}

}  // namespace

double InlierTest::maxRms(size_t points) const
{
    return sigma * std::sqrt(chiSquare999(static_cast<double>(points) - 2) / points);
}

bool InlierTest::acceptsInvariant(double invariantCost, double quantile) const
{
    return invariantCost <= sigma * sigma * (quantile > 0 ? quantile : chiSquare999(1));
}

double InlierTest::huberThreshold() const
{
    return kHuberThreshold * sigma;
}

bool InlierTest::acceptsCircle(double circleCost, size_t points) const
{
    return circleCost <= sigma * sigma * chiSquare999(static_cast<double>(points) - 3);
}

namespace {

/// The sets as the ideal camera with the same K would have imaged their rays: where line
/// images are circles again, at nearly the same scale when the distortion is small. Pixels that
/// the camera does not back-project are left out.
std::vector<Points2d> asIdealImages(const std::vector<Points2d>& sets, const Intrinsics& intrinsics,
                                    Intrinsics& ideal)
{
    using Model = ParacatadioptricModel<double>;
    ideal = intrinsics;
    ideal.xi = 1;
    ideal.distortion.setZero();
    const Model::Params params = intrinsics.params(), idealParams = ideal.params();
    std::vector<Points2d> out(sets.size());
    for (size_t i = 0; i < sets.size(); ++i)
        for (const Eigen::Vector2d& q : sets[i])
        {
            Eigen::Vector2d pixel;
            const Eigen::Vector3d X = Model::unproject(params, q);
            if (X.allFinite() && Model::project(idealParams, X, pixel))
                out[i].push_back(pixel);
        }
    return out;
}

}  // namespace

std::vector<SetCosts> setCosts(const std::vector<Points2d>& allSets, const Intrinsics& camera)
{
    // The tests below are the ideal model's: a distorted camera's sets are first undistorted.
    Intrinsics intrinsics = camera;
    std::vector<Points2d> undistorted;
    if (!camera.isIdeal())
        undistorted = asIdealImages(allSets, camera, intrinsics);
    const std::vector<Points2d>& sets = camera.isIdeal() ? allSets : undistorted;
    const Eigen::Matrix2d Tinv = intrinsics.affine().inverse();
    const double f = intrinsics.f;
    std::vector<SetCosts> costs(sets.size());
    for (size_t i = 0; i < sets.size(); ++i)
    {
        if (sets[i].size() < 3)
        {
            // Too few pixels back-project for a circle: the set cannot pass the tests.
            costs[i].circle = costs[i].lineImage = std::numeric_limits<double>::infinity();
            continue;
        }
        Points2d u;
        for (const Eigen::Vector2d& q : sets[i])
            u.push_back(Tinv * (q - intrinsics.center));
        // The line image of normal n in u, normalised as fitCircle's circles (eq. 5).
        const Eigen::Vector3d n = fitLineImage(sets[i], intrinsics);
        const Circle lineImage(n.z() / (4 * f), -n.x(), -n.y(), -f * n.z());
        const Circle circle = fitCircle(u, CIRCLE_FIT_HYPER);
        for (const Eigen::Vector2d& p : u)
        {
            costs[i].circle += std::pow(circleDistance(circle, p), 2);
            costs[i].lineImage += std::pow(circleDistance(lineImage, p), 2);
        }
    }
    return costs;
}

double estimatePointNoise(const std::vector<Points2d>& sets)
{
    std::vector<double> rms;
    for (const Points2d& set : sets)
    {
        const Circle c = fitCircle(set, CIRCLE_FIT_HYPER);
        double sum2 = 0;
        for (const Eigen::Vector2d& p : set)
            sum2 += std::pow(circleDistance(c, p), 2);
        // A circle has 3 parameters: m squared distances sum to sigma^2 chi^2(m - 3).
        rms.push_back(std::sqrt(sum2 / std::max<double>(1, set.size() - 3.0)));
    }
    std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
    return rms[rms.size() / 2];
}

std::vector<bool> findConsistentLineImages(const std::vector<Points2d>& sets,
                                           const ClosedFormOptions& options,
                                           const InlierTest& test, uint64 seed)
{
    const int n = static_cast<int>(sets.size());
    RNG rng(seed);
    Hypothesis best;
    int needed = kMaxHypotheses;
    for (int it = 0; it < needed; ++it)
    {
        std::vector<bool> sample(n, false);
        for (int drawn = 0; drawn < 3;)
        {
            const int i = rng.uniform(0, n);
            if (!sample[i])
            {
                sample[i] = true;
                ++drawn;
            }
        }
        Intrinsics intrinsics;
        if (!estimate(sets, sample, options, intrinsics))
            continue;
        Hypothesis h = score(sets, intrinsics, test);
        if (!(h.cost < best.cost))
            continue;
        // A hypothesis from three noisy line images is rough: re-estimate from its inliers.
        for (int step = 0; step < kLocalSteps; ++step)
        {
            Intrinsics refined;
            if (!estimate(sets, h.inliers, options, refined))
                break;
            Hypothesis next = score(sets, refined, test);
            if (!(next.cost < h.cost))
                break;
            h = std::move(next);
        }
        best = std::move(h);
        const double allInliers = std::pow(static_cast<double>(best.count) / n, 3);
        if (allInliers >= 1)
            break;
        needed = ransacDraws(allInliers, 1 - kConfidence, kMaxHypotheses);
    }
    if (best.count < 3)
        CV_Error(Error::StsNoConv, "calibrateParacatadioptric: CALIB_ROBUST found no three line "
                                   "images that agree on a camera");
    return best.inliers;
}

MaskedRefinement refineMasked(const std::vector<Points2d>& sets, const std::vector<bool>& inliers,
                              const Intrinsics& start, const FreeIntrinsics& free,
                              const TermCriteria& criteria, double huberThreshold)
{
    MaskedRefinement m;
    m.inliers = inliers;
    const std::vector<Points2d> used = selected(sets, inliers);
    m.bundle = LineImageBundle::initialize(used, start);
    m.result = refine(m.bundle, used, free, criteria, huberThreshold);
    return m;
}

MaskedRefinement refineRobustly(const std::vector<Points2d>& sets, const std::vector<bool>& inliers,
                                const Intrinsics& start, const FreeIntrinsics& free,
                                const TermCriteria& criteria, const InlierTest& test)
{
    const double huber = test.huberThreshold();
    MaskedRefinement current = refineMasked(sets, inliers, start, free, criteria, huber);
    const size_t n = sets.size();

    for (int round = 0; round < kMaxDropRounds; ++round)
    {
        const std::vector<SetCosts> costs = setCosts(sets, current.bundle.intrinsics);
        std::vector<bool> kept = current.inliers;
        for (size_t i = 0; i < n; ++i)
            kept[i] = kept[i] && test.acceptsCircle(costs[i].circle, sets[i].size()) &&
                      test.acceptsInvariant(costs[i].lineImage - costs[i].circle);
        if (kept == current.inliers || std::count(kept.begin(), kept.end(), true) < 3)
            break;
        current = refineMasked(sets, kept, current.bundle.intrinsics, free, criteria, huber);
    }

    // Readmission, the closest candidates first: the joint refinement's cost increase beyond
    // the set's own circle is what its invariant costs, camera adjustment included.
    const std::vector<SetCosts> costs = setCosts(sets, current.bundle.intrinsics);
    std::vector<size_t> rejected;
    for (size_t i = 0; i < n; ++i)
        if (!current.inliers[i] && test.acceptsCircle(costs[i].circle, sets[i].size()))
            rejected.push_back(i);
    std::sort(rejected.begin(), rejected.end(), [&](size_t a, size_t b) {
        return costs[a].lineImage - costs[a].circle < costs[b].lineImage - costs[b].circle;
    });
    for (size_t i : rejected)
    {
        std::vector<bool> withIt = current.inliers;
        withIt[i] = true;
        MaskedRefinement candidate =
                refineMasked(sets, withIt, current.bundle.intrinsics, free, criteria, huber);
        if (test.acceptsInvariant(candidate.result.cost - current.result.cost - costs[i].circle))
            current = std::move(candidate);
    }

    // Last, each kept set against the camera refined without it: a set that pulled the camera
    // towards itself passes the tests above more easily than it should. The 99 % quantile
    // here: a genuine set lost costs a little variance, an arc kept biases the camera.
    const std::vector<SetCosts> last = setCosts(sets, current.bundle.intrinsics);
    const std::vector<double> increase = leaveOneOutCosts(
            current.bundle, selected(sets, current.inliers), free, huber);
    std::vector<bool> confirmed = current.inliers;
    for (size_t i = 0, k = 0; i < n; ++i)
        if (current.inliers[i])
            confirmed[i] = test.acceptsInvariant(increase[k++] - last[i].circle, kLeaveOneOutQuantile);
    if (confirmed != current.inliers && std::count(confirmed.begin(), confirmed.end(), true) >= 3)
        current = refineMasked(sets, confirmed, current.bundle.intrinsics, free, criteria, huber);
    return current;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
