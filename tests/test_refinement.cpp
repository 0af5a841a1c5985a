// The maximum-likelihood refinement, its standard deviations, the Cramer-Rao bound and the
// robust path of calibrateParacatadioptric, on the paper's simulated scenes.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

#include "scene.hpp"

namespace {

namespace op = cv::omnipara;

const int kKnownAspect = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;
const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);

struct Scene
{
    std::vector<cv::Mat> noisy, clean;
    cv::Matx33d K;
};

Scene simulate(int seed, double aspect = 1, int lines = 20, int points = 20, double noise = 1)
{
    op::SimulationParams p;
    p.seed = seed;
    p.aspectRatio = aspect;
    p.numLines = lines;
    p.pointsPerLine = points;
    p.noiseSigma = noise;
    Scene s;
    cv::Mat K, normals;
    op::simulateLineImages(p, s.noisy, K, normals, s.clean);
    s.K = cv::Matx33d(K);
    return s;
}

/// (f, cx, cy, a, beta) of a camera matrix.
cv::Vec<double, 5> intrinsics(const cv::Matx33d& K)
{
    double f, aspect, skew;
    cv::Point2d c;
    op::decomposeCameraMatrix(K, f, c, aspect, skew);
    return cv::Vec<double, 5>(f, c.x, c.y, aspect, skew);
}

/// Mean over trials of the squared errors of the estimated intrinsics divided by a variance
/// per trial: near 1 when that variance is the estimator's.
struct NormalisedErrors
{
    cv::Vec<double, 5> sum = cv::Vec<double, 5>::all(0);
    int trials = 0;

    void add(const cv::Vec<double, 5>& error, const cv::Mat& deviations)
    {
        for (int k = 0; k < 5; ++k)
        {
            const double sd = deviations.at<double>(k);
            if (sd > 0)
                sum[k] += error[k] * error[k] / (sd * sd);
        }
        ++trials;
    }

    double mean(int k) const
    {
        return sum[k] / trials;
    }
};

// With 150 trials the mean of 150 squared standard normals has a standard deviation of
// sqrt(2 / 150) = 0.115; [0.6, 1.5] is a band of more than 3.5 of them, wide enough for the
// slight bias and non-Gaussian tails of a nonlinear estimator, narrow enough to catch a
// deviation off by 25 % (which moves the mean by 0.56 or more).
const int kTrials = 150;
const double kLow = 0.6, kHigh = 1.5;

void checkEfficiencyAndHonesty(double aspect, int flags)
{
    NormalisedErrors againstBound, againstReported;
    for (int t = 0; t < kTrials; ++t)
    {
        const Scene s = simulate(100 + t, aspect);
        cv::Matx33d K;
        cv::Mat reported, bound;
        op::calibrateParacatadioptric(s.noisy, K, flags, kCriteria, reported);
        op::computeCramerRaoBound(s.clean, s.K, 1.0, flags, bound);
        const cv::Vec<double, 5> error = intrinsics(K) - intrinsics(s.K);
        againstBound.add(error, bound);
        againstReported.add(error, reported);
    }
    const int estimated = (flags & op::CALIB_FIX_ASPECT_RATIO) ? 3 : 4;
    for (int k = 0; k < estimated; ++k)
    {
        SCOPED_TRACE(k);
        // Efficiency: the refined estimate's mean squared error is the bound's.
        EXPECT_GT(againstBound.mean(k), kLow);
        EXPECT_LT(againstBound.mean(k), kHigh);
        // Honesty: the reported deviations are the errors' spread.
        EXPECT_GT(againstReported.mean(k), kLow);
        EXPECT_LT(againstReported.mean(k), kHigh);
    }
}

TEST(Refinement, ReachesTheCramerRaoBoundWithHonestDeviations)
{
    checkEfficiencyAndHonesty(1.0, kKnownAspect);
}

TEST(Refinement, ReachesTheCramerRaoBoundWhenEstimatingTheAspectRatio)
{
    checkEfficiencyAndHonesty(1.1, op::CALIB_FIX_SKEW);
}

TEST(Calibration, EscapesAFalseBasinOfTheFirstAspectEstimate)
{
    // Five line images (seed 1000635, aspect ratio 1.1) with a false basin at an aspect ratio
    // near 0 and a focal length of several hundred pixels, which fits them almost as well as
    // the truth, and into which the first aspect estimate (section 3.1, step 2) leads. The
    // closed form's second start, the passes with the invariant from the fixed aspect ratio 1,
    // fits better, and both the closed form and the refinement end near the truth.
    const Scene s = simulate(1000635, 1.1, 5);
    const std::vector<cv::Mat>& lines = s.noisy;
    const cv::Matx33d trueK = s.K;
    cv::Matx33d closed, refined;
    cv::Mat sd;
    const double closedRms =
            op::calibrateParacatadioptric(lines, closed, op::CALIB_FIX_SKEW | op::CALIB_CLOSED_FORM);
    op::calibrateParacatadioptric(lines, refined, op::CALIB_FIX_SKEW, kCriteria, sd);

    // The first estimate leads into the false basin: with the second start moved to aspect
    // ratio 2 (CALIB_USE_INTRINSIC_GUESS), both starts end there, and the better of the two
    // (measured: a = 0.044, f = 671, RMS 1.0384 px against 1.0084 px for the default closed
    // form) fits worse than the default's escape. Were the first estimate's passes near the
    // truth, their fit (1.01 to 1.02 px there) would have won.
    cv::Matx33d trapped = op::composeCameraMatrix(120, cv::Point2d(0, 0), 2.0, 0);
    const double trappedRms = op::calibrateParacatadioptric(
            lines, trapped,
            op::CALIB_FIX_SKEW | op::CALIB_CLOSED_FORM | op::CALIB_USE_INTRINSIC_GUESS);
    const cv::Vec<double, 5> trappedIntrinsics = intrinsics(trapped);
    EXPECT_LT(trappedIntrinsics[3], 0.1);
    EXPECT_GT(trappedIntrinsics[0], 4 * 120.0);
    EXPECT_GT(trappedRms, closedRms);
    const cv::Vec<double, 5> truth = intrinsics(trueK);
    const cv::Vec<double, 5> closedError = intrinsics(closed) - truth;
    const cv::Vec<double, 5> refinedError = intrinsics(refined) - truth;
    for (int k = 0; k < 4; ++k)
    {
        EXPECT_LT(std::abs(closedError[k]), 5 * sd.at<double>(k)) << k;
        EXPECT_LT(std::abs(refinedError[k]), 3 * sd.at<double>(k)) << k;
    }
}

TEST(Refinement, ReachesTheMinimumThatTheTruthLeadsTo)
{
    // Started from the closed form, the refinement must end where the same refinement started
    // from the true camera ends: the maximum-likelihood camera, not merely a better fit than its
    // start (a loop that stops early, a damping that stalls, a step that ignores a parameter or
    // a line's angles all fail this).
    for (int seed = 0; seed < 20; ++seed)
    {
        const Scene s = simulate(seed);
        cv::Matx33d fromClosedForm, fromTruth = s.K;
        const double rms = op::calibrateParacatadioptric(s.noisy, fromClosedForm, kKnownAspect,
                                                         kCriteria);
        const double rmsFromTruth = op::calibrateParacatadioptric(
                s.noisy, fromTruth, kKnownAspect | op::CALIB_USE_INTRINSIC_GUESS, kCriteria);
        EXPECT_NEAR(rms, rmsFromTruth, 1e-9) << "seed " << seed;
        const cv::Vec<double, 5> a = intrinsics(fromClosedForm), b = intrinsics(fromTruth);
        EXPECT_NEAR(a[0], b[0], 1e-5 * b[0]) << "seed " << seed;
        EXPECT_NEAR(a[1], b[1], 1e-4) << "seed " << seed;
        EXPECT_NEAR(a[2], b[2], 1e-4) << "seed " << seed;
    }
}

TEST(Refinement, ReportsZeroDeviationForFixedParameters)
{
    const Scene s = simulate(3);
    cv::Matx33d K;
    cv::Mat sd;
    op::calibrateParacatadioptric(s.noisy, K, kKnownAspect, kCriteria, sd);
    ASSERT_EQ(sd.rows, 5);
    ASSERT_EQ(sd.type(), CV_64F);
    EXPECT_GT(sd.at<double>(0), 0);
    EXPECT_GT(sd.at<double>(1), 0);
    EXPECT_GT(sd.at<double>(2), 0);
    EXPECT_EQ(sd.at<double>(3), 0);
    EXPECT_EQ(sd.at<double>(4), 0);
    op::calibrateParacatadioptric(s.noisy, K, 0, kCriteria, sd);
    EXPECT_GT(sd.at<double>(3), 0);
    EXPECT_GT(sd.at<double>(4), 0);
}

TEST(Refinement, ReportsNaNDeviationsWithoutRedundantMeasurements)
{
    // Three line images of three points: 9 points, 9 unknowns (3 intrinsics, 2 angles a line):
    // nothing is left to estimate the noise from. (Noise-free: with noise, so few points often
    // leave no real focal length.)
    const Scene s = simulate(12, 1, 3, 3, 0);
    cv::Matx33d K;
    cv::Mat sd;
    op::calibrateParacatadioptric(s.noisy, K, kKnownAspect, kCriteria, sd);
    for (int k = 0; k < 3; ++k)
        EXPECT_TRUE(std::isnan(sd.at<double>(k))) << k;
}

TEST(Refinement, LeavesDeviationsEmptyWithoutRefinement)
{
    // The closed form has no deviations to give: a requested output is released, not refused
    // (OpenCV's Python bindings request every output).
    const Scene s = simulate(3);
    cv::Matx33d K;
    cv::Mat sd = cv::Mat::ones(5, 1, CV_64F);
    EXPECT_NO_THROW(op::calibrateParacatadioptric(s.noisy, K, kKnownAspect | op::CALIB_CLOSED_FORM,
                                                  kCriteria, sd));
    EXPECT_TRUE(sd.empty());
}

TEST(Refinement, HonoursTheIterationCount)
{
    // No iteration leaves the closed form; the default criteria move away from it.
    const Scene s = simulate(4, 1.1);
    const int flags = op::CALIB_FIX_SKEW;
    cv::Matx33d closed, none, full;
    op::calibrateParacatadioptric(s.noisy, closed, flags | op::CALIB_CLOSED_FORM);
    op::calibrateParacatadioptric(s.noisy, none, flags, cv::TermCriteria(cv::TermCriteria::COUNT, 0, 0));
    op::calibrateParacatadioptric(s.noisy, full, flags, kCriteria);
    EXPECT_EQ(cv::norm(none - closed), 0);
    EXPECT_GT(cv::norm(full - closed), 1e-3);
}

TEST(CramerRaoBound, ScalesWithTheNoiseAndShrinksWithMoreLines)
{
    const Scene s = simulate(5);
    cv::Mat sd1, sd2, cov;
    op::computeCramerRaoBound(s.clean, s.K, 1.0, kKnownAspect, sd1, cov);
    op::computeCramerRaoBound(s.clean, s.K, 2.0, kKnownAspect, sd2);
    EXPECT_LT(cv::norm(sd2 - 2 * sd1), 1e-9 * cv::norm(sd1));
    ASSERT_EQ(cov.rows, 5);
    ASSERT_EQ(cov.cols, 5);
    EXPECT_NEAR(std::sqrt(cov.at<double>(0, 0)), sd1.at<double>(0), 1e-12);
    EXPECT_EQ(sd1.at<double>(3), 0);
    const std::vector<cv::Mat> fewer(s.clean.begin(), s.clean.begin() + 10);
    cv::Mat sdFewer;
    op::computeCramerRaoBound(fewer, s.K, 1.0, kKnownAspect, sdFewer);
    for (int k = 0; k < 3; ++k)
        EXPECT_GT(sdFewer.at<double>(k), sd1.at<double>(k));
}

TEST(CramerRaoBound, RejectsBadArguments)
{
    const Scene s = simulate(5);
    cv::Mat sd;
    EXPECT_THROW(op::computeCramerRaoBound(s.clean, s.K, 0.0, kKnownAspect, sd), cv::Exception);
    EXPECT_THROW(op::computeCramerRaoBound(s.clean, s.K, 1.0, op::CALIB_ROBUST, sd), cv::Exception);
    const std::vector<cv::Mat> two(s.clean.begin(), s.clean.begin() + 2);
    EXPECT_THROW(op::computeCramerRaoBound(two, s.K, 1.0, kKnownAspect, sd), cv::Exception);
}

/// 20 line images of which the sets listed in `impostors` are replaced by random arcs.
std::vector<cv::Mat> contaminate(const Scene& s, const std::vector<int>& impostors, int seed)
{
    cv::RNG rng(seed);
    const cv::Vec<double, 5> truth = intrinsics(s.K);
    std::vector<cv::Mat> out = s.noisy;
    for (int i : impostors)
        out[i] = omnipara_test::impostorArc(rng, cv::Point2d(truth[1], truth[2]), 20, 1.0);
    return out;
}

TEST(RobustCalibration, RejectsArcsThatAreNotLineImages)
{
    const std::vector<int> impostors = {0, 3, 6, 9, 12, 15};  // 30 %
    int flagged = 0, wronglyRejected = 0;
    double robustErr2 = 0, cleanErr2 = 0;
    const int trials = 30;
    for (int t = 0; t < trials; ++t)
    {
        const Scene s = simulate(300 + t);
        const std::vector<cv::Mat> data = contaminate(s, impostors, t);
        cv::Matx33d robust, clean;
        cv::Mat mask;
        op::calibrateParacatadioptric(data, robust, kKnownAspect | op::CALIB_ROBUST, kCriteria,
                                      cv::noArray(), cv::noArray(), mask);
        std::vector<cv::Mat> genuine;
        for (int i = 0; i < 20; ++i)
        {
            const bool impostor = std::find(impostors.begin(), impostors.end(), i) != impostors.end();
            if (impostor)
                flagged += mask.at<uchar>(i) == 0;
            else
            {
                wronglyRejected += mask.at<uchar>(i) == 0;
                genuine.push_back(data[i]);
            }
        }
        op::calibrateParacatadioptric(genuine, clean, kKnownAspect);
        const cv::Vec<double, 5> truth = intrinsics(s.K);
        const cv::Vec<double, 5> r = intrinsics(robust) - truth, c = intrinsics(clean) - truth;
        robustErr2 += r[1] * r[1] + r[2] * r[2];
        cleanErr2 += c[1] * c[1] + c[2] * c[2];
    }
    // Some random arcs are line images to within the noise, and no test can tell them from
    // real ones; over 180 impostors, more than 85 % are flagged (the bench measures the rate
    // on 1000 trials). A genuine set is rejected about 1 % of the time by design (the final
    // leave-one-out test at 99 %): about 4 of these 420, and more than 12 would happen with a
    // probability below 0.1 %.
    EXPECT_GT(flagged, 0.85 * trials * impostors.size());
    EXPECT_LE(wronglyRejected, 12);
    // The estimate is about as good as without the impostors: 1.3 allows for the spread of
    // 30 trials.
    EXPECT_LT(std::sqrt(robustErr2 / cleanErr2), 1.3);
}

TEST(RobustCalibration, WorksWithTheClosedFormAlone)
{
    const std::vector<int> impostors = {1, 4, 7, 10, 13, 16};
    const Scene s = simulate(400);
    const std::vector<cv::Mat> data = contaminate(s, impostors, 400);
    cv::Matx33d K;
    cv::Mat mask;
    op::calibrateParacatadioptric(data, K, kKnownAspect | op::CALIB_ROBUST | op::CALIB_CLOSED_FORM,
                                  kCriteria, cv::noArray(), cv::noArray(), mask);
    int flagged = 0;
    for (int i : impostors)
        flagged += mask.at<uchar>(i) == 0;
    EXPECT_GE(flagged, 5);
    // 14 genuine line images, 1 px noise: the closed form is within a few pixels.
    const cv::Vec<double, 5> error = intrinsics(K) - intrinsics(s.K);
    EXPECT_LT(std::hypot(error[1], error[2]), 15);
    EXPECT_LT(std::abs(error[0]), 5);
}

TEST(RobustCalibration, RefusesWhenNoHypothesisExplainsALineImage)
{
    // Noise-free line images under an aspect ratio fixed 5 % off: the first hypothesis explains
    // none of them, and no three agree on a camera. The search must go on drawing and refuse
    // with its message. For a best hypothesis with no inliers the adaptive bound is about 7e12
    // draws, which must be capped before it becomes an int (an overflowing cast is a report
    // under the sanitizers, and on x86 without them INT_MIN: a search of one draw).
    const Scene s = simulate(8);
    cv::Matx33d K = s.K;
    K(1, 1) /= 0.95 * 0.95;
    try
    {
        op::calibrateParacatadioptric(s.clean, K, kKnownAspect | op::CALIB_ROBUST |
                                                          op::CALIB_USE_INTRINSIC_GUESS);
        ADD_FAILURE() << "a camera was returned";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("found no three line images that agree"), std::string::npos) << e.err;
    }
}

TEST(RobustCalibration, KeepsEverythingOnCleanData)
{
    const Scene s = simulate(8);
    cv::Matx33d robust, plain;
    cv::Mat mask;
    op::calibrateParacatadioptric(s.noisy, robust, kKnownAspect | op::CALIB_ROBUST, kCriteria,
                                  cv::noArray(), cv::noArray(), mask);
    op::calibrateParacatadioptric(s.noisy, plain, kKnownAspect);
    ASSERT_EQ(mask.rows, 20);
    ASSERT_EQ(mask.type(), CV_8U);
    EXPECT_EQ(cv::countNonZero(mask), 20);
    // Same data, but Huber's loss instead of squares: nearly the same camera.
    const cv::Vec<double, 5> d = intrinsics(robust) - intrinsics(plain);
    EXPECT_LT(cv::norm(d), 0.5);
}

TEST(RobustCalibration, ReportsAllKeptWithoutTheFlag)
{
    const Scene s = simulate(9);
    cv::Matx33d K;
    cv::Mat mask;
    op::calibrateParacatadioptric(s.noisy, K, kKnownAspect, kCriteria, cv::noArray(), cv::noArray(), mask);
    EXPECT_EQ(cv::countNonZero(mask), 20);
}

}  // namespace
