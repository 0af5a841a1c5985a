// Accuracy, not only exactness: seeded Monte-Carlo runs of the paper's protocol (section 4.1)
// hold the closed form and the refinement against the Cramer-Rao bound, and the reported
// standard deviations against the errors, on the cases omnipara_accuracy prints (5 and 20
// lines; aspect ratio known, estimated, and estimated with the skew).
//
// The measure. For every trial and every estimated parameter p of (f, cx, cy, a, beta),
// z = (estimate - truth) / sd, with sd the square root of the bound's diagonal for that scene
// (computeCramerRaoBound on its noise-free points and the true camera): scenes of every
// conditioning weigh alike. Per parameter, the statistic is the RMS of z over the trials with
// every z^2 capped at kCap^2. Uncapped, at 5 lines the RMS is decided by the two or three scenes
// in a hundred whose closed form lands in a far basin (|z| well beyond 5): it varied by up to
// 1.6x between blocks of seeds. Capped at |z| = 5 it varies by at most 1.24x, and a 1.5x loss
// of a Gaussian error pushes only 0.1 % of the trials past the cap.
//
// The limits. Each statistic has a reference: the value it has on these seeds with the code as
// it is (measured, in the cases below). The test fails when a statistic exceeds kMargin = 1.3
// times its reference. Why 1.3:
// - other seeds: with every seed moved by 10000, 20000, 30000, 40000 and 50000
//   (OMNIPARA_ACCURACY_SEED_OFFSET, to check it again), no statistic rose above 1.16 times its
//   reference nor fell below 1 / 1.19 of it (on other disjoint blocks, 5 of 400 trials at 5
//   lines and 3 of 200 at 20 lines: at most 1.24 between the largest and smallest value), so the
//   limit does not rely on a lucky seed;
// - a 1.5x loss: multiplying the refinement's errors by 1.5 (noise of 1.25 times the reported
//   variance added to its result) moved the refined statistics by 1.36 to 1.61, every one above
//   1.3, and failed every case.
// The refinement must not beat the bound either: its statistics stay above reference / 1.3
// (a bound grown too large would flatter every comparison). Honesty: the same capped RMS of
// (estimate - truth) / reported sd is within 0.2 of 1 at 5 lines and 0.15 at 20 (measured
// over the six seed offsets: 0.93 to 1.16 at 5 lines, 0.90 to 1.11 at 20; with 200 trials the
// RMS of standard normals has a spread of 0.035, and deviations 25 % off move it by 0.2 or more).
//
// What the closed form's statistics catch (each change made and the tests run): without the
// spheres' variance weights, the 20-line f and center are 1.54 to 2.37 times their references;
// with unit weights in the aspect step, the 20-line closed form with the aspect ratio estimated
// is 1.85 to 2.89 times; without the second start of the invariant pass, the 5-line closed form
// with the skew is 1.34 to 1.56 times and fails on 18 of the 400 scenes. The refinement hides
// all three: its statistics do not move.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

#include "measured.hpp"

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;

const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);
const double kCap = 5;
const double kMargin = 1.3;
const char* const kParameterNames[5] = {"f", "cx", "cy", "a", "beta"};

enum Method { CLOSED = 0, REFINED = 1, kNumMethods = 2 };
const char* const kMethodNames[kNumMethods] = {"closed form", "refinement"};

/// One configuration of the accuracy program, its seeds and the references measured on them.
struct Case
{
    int lines;
    double aspect, skew;  // of the true camera
    int flags;            // CALIB_FIX_ASPECT_RATIO and CALIB_FIX_SKEW as the case says
    int trials;
    int firstSeed;        // trial t uses firstSeed + t
    double closed[5];     // references: capped RMS of z against the bound, closed form
    double refined[5];    // the same, refinement
    double honestTolerance;
};

/// (f, cx, cy, a, beta) of a camera matrix.
cv::Vec<double, 5> parametersOf(const cv::Matx33d& K)
{
    double f, aspect, skew;
    cv::Point2d c;
    op::decomposeCameraMatrix(K, f, c, aspect, skew);
    return cv::Vec<double, 5>(f, c.x, c.y, aspect, skew);
}

/// Sums of capped squared z over the trials where a method succeeded.
struct CappedRms
{
    double sum[5] = {0, 0, 0, 0, 0};
    int trials = 0;
    int failures = 0;

    void add(const cv::Vec<double, 5>& error, const cv::Vec<double, 5>& sd, int estimated)
    {
        for (int p = 0; p < estimated; ++p)
        {
            const double z = error[p] / sd[p];
            sum[p] += std::min(z * z, kCap * kCap);
        }
        ++trials;
    }

    double value(int p) const { return std::sqrt(sum[p] / trials); }
};

int seedOffset()
{
    const char* offset = std::getenv("OMNIPARA_ACCURACY_SEED_OFFSET");
    return offset ? std::atoi(offset) : 0;
}

void checkCase(const Case& c)
{
    // The parameters are estimated in the order (f, cx, cy, a, beta): the first `estimated`.
    const bool aspect = !(c.flags & op::CALIB_FIX_ASPECT_RATIO);
    const bool skew = !(c.flags & op::CALIB_FIX_SKEW);
    ASSERT_TRUE(aspect || !skew);
    const int estimated = 3 + aspect + skew;

    CappedRms againstBound[kNumMethods], honesty;
    int boundFailures = 0;
    const int offset = seedOffset();
    for (int t = 0; t < c.trials; ++t)
    {
        op::SimulationParams scene;  // the paper's: 20 points per line, f = 120, 1 px, 180 deg
        scene.numLines = c.lines;
        scene.aspectRatio = c.aspect;
        scene.skew = c.skew;
        scene.seed = c.firstSeed + offset + t;
        std::vector<cv::Mat> noisy, clean;
        cv::Mat trueK, normals;
        op::simulateLineImages(scene, noisy, trueK, normals, clean);
        const cv::Vec<double, 5> truth = parametersOf(cv::Matx33d(trueK));

        cv::Mat boundSd;
        try
        {
            op::computeCramerRaoBound(clean, trueK, scene.noiseSigma, c.flags, boundSd);
        }
        catch (const cv::Exception&)
        {
            ++boundFailures;  // a scene that does not determine the intrinsics
            continue;
        }
        const cv::Vec<double, 5> bound(boundSd.ptr<double>());
        for (int m = 0; m < kNumMethods; ++m)
        {
            cv::Matx33d K;
            cv::Mat reported;
            cv::Vec<double, 5> error;
            try
            {
                if (m == CLOSED)
                    op::calibrateParacatadioptric(noisy, K, c.flags | op::CALIB_CLOSED_FORM);
                else
                    op::calibrateParacatadioptric(noisy, K, c.flags, kCriteria, reported);
                error = parametersOf(K) - truth;  // throws for a K that is no camera
            }
            catch (const cv::Exception&)
            {
                ++againstBound[m].failures;
                continue;
            }
            againstBound[m].add(error, bound, estimated);
            if (m == REFINED)
                honesty.add(error, cv::Vec<double, 5>(reported.ptr<double>()), estimated);
        }
    }

    // The cases are well posed: almost every scene has a bound and an estimate.
    const int allowedFailures = c.trials / 100;
    EXPECT_LE(boundFailures, allowedFailures);
    for (int m = 0; m < kNumMethods; ++m)
        EXPECT_LE(againstBound[m].failures, allowedFailures)
                << kMethodNames[m] << " failed on " << againstBound[m].failures << " of "
                << c.trials << " scenes";

    for (int p = 0; p < estimated; ++p)
    {
        const double closed = againstBound[CLOSED].value(p);
        const double refined = againstBound[REFINED].value(p);
        const double honest = honesty.value(p);
        measured("%-5s closed %.3f (reference %.3f)  refined %.3f (reference %.3f)  "
                 "against reported sd %.3f",
                 kParameterNames[p], closed, c.closed[p], refined, c.refined[p], honest);
        EXPECT_LE(closed, kMargin * c.closed[p])
                << "the closed form's " << kParameterNames[p] << " is " << closed / c.closed[p]
                << " times less accurate than its reference (capped RMS " << closed
                << " bound sds, reference " << c.closed[p] << ")";
        EXPECT_LE(refined, kMargin * c.refined[p])
                << "the refinement's " << kParameterNames[p] << " is " << refined / c.refined[p]
                << " times less accurate than its reference (capped RMS " << refined
                << " bound sds, reference " << c.refined[p] << ")";
        EXPECT_GE(refined, c.refined[p] / kMargin)
                << "the refinement's " << kParameterNames[p] << " beats the Cramer-Rao bound: "
                << refined << " bound sds, reference " << c.refined[p];
        EXPECT_NEAR(honest, 1.0, c.honestTolerance)
                << "the reported sd of " << kParameterNames[p] << " is off: the errors' "
                << "capped RMS is " << honest << " reported sds";
    }
}

const int kKnown = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;
const int kAspect = op::CALIB_FIX_SKEW;
const int kAspectAndSkew = 0;

TEST(CalibrationAccuracy, FiveLinesAspectKnown)
{
    checkCase({5, 1.0, 0.0, kKnown, 400, 7000000,
              {1.026, 1.021, 1.004}, {1.033, 1.034, 1.012}, 0.2});
}

TEST(CalibrationAccuracy, FiveLinesAspectEstimated)
{
    checkCase({5, 1.1, 0.0, kAspect, 400, 7100000,
              {1.440, 1.156, 1.192, 1.595}, {1.086, 0.975, 1.044, 1.050}, 0.2});
}

TEST(CalibrationAccuracy, FiveLinesAspectAndSkewEstimated)
{
    checkCase({5, 1.1, 0.02, kAspectAndSkew, 400, 7200000,
              {1.461, 1.169, 1.015, 1.293, 1.309}, {1.188, 1.106, 1.061, 1.050, 1.107}, 0.2});
}

TEST(CalibrationAccuracy, TwentyLinesAspectKnown)
{
    checkCase({20, 1.0, 0.0, kKnown, 200, 7300000,
              {0.948, 0.994, 1.017}, {0.922, 0.998, 1.019}, 0.15});
}

TEST(CalibrationAccuracy, TwentyLinesAspectEstimated)
{
    checkCase({20, 1.1, 0.0, kAspect, 200, 7400000,
              {1.063, 1.107, 1.051, 1.509}, {0.917, 1.063, 0.995, 1.010}, 0.15});
}

TEST(CalibrationAccuracy, TwentyLinesAspectAndSkewEstimated)
{
    checkCase({20, 1.1, 0.02, kAspectAndSkew, 200, 7500000,
              {1.170, 1.033, 1.104, 1.372, 1.212}, {1.020, 0.990, 1.045, 1.014, 1.019}, 0.15});
}

}  // namespace
