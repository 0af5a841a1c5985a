// calibrateParacatadioptric with xi and lens distortion: noise-free recovery,
// the refusals, the simulator's new fields, and the Cramer-Rao bound of the unified model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>
#include <opencv2/omnipara/detail/annulus_scene.hpp>

#include "measured.hpp"

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;
using op::detail::AnnulusParams;
using op::detail::AnnulusScene;
using op::detail::annulusScene;
using op::detail::parametersOf;

const int kKnownAspect = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;
const int kFull = op::CALIB_RADIAL_DISTORTION | op::CALIB_TANGENTIAL_DISTORTION;
const cv::TermCriteria kTight(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-15);

/// Calibrates the noise-free points of a scene and checks every parameter within 1e-6 (pixels
/// for f and the center).
void expectRecovery(const AnnulusParams& params, int flags)
{
    AnnulusParams p = params;
    p.sigma = 0;
    const AnnulusScene s = annulusScene(p);
    cv::Matx33d K;
    cv::Mat D, sd;
    double xi = 1;
    const double rms = op::calibrateParacatadioptric(s.clean, K, D, xi, flags, kTight, sd);
    EXPECT_LT(rms, 1e-8);
    ASSERT_EQ(D.rows, 1);
    ASSERT_EQ(D.cols, 4);
    ASSERT_EQ(D.type(), CV_64F);
    ASSERT_EQ(sd.rows, 10);
    const cv::Vec<double, 10> estimate = parametersOf(K, D, xi);
    const cv::Vec<double, 10> truth = parametersOf(s.K, cv::Mat(s.distortion), s.xi);
    for (int k = 0; k < 10; ++k)
        EXPECT_NEAR(estimate[k], truth[k], 1e-6) << "parameter " << k;
}

TEST(DistortionCalibration, RecoversFullDistortionWithoutNoise)
{
    AnnulusParams p;
    p.distortion = cv::Vec4d(-0.06, 0.01, 0.002, -0.0015);
    expectRecovery(p, kKnownAspect | kFull);
}

TEST(DistortionCalibration, RecoversRadialDistortionWithAspectAndSkew)
{
    AnnulusParams p;
    p.distortion = cv::Vec4d(-0.05, 0.008, 0, 0);
    p.seed = 3;
    // The ideal closed form estimates the aspect ratio and skew too (1 and 0 here).
    expectRecovery(p, op::CALIB_RADIAL_DISTORTION);
}

TEST(DistortionCalibration, RecoversXiWithoutNoise)
{
    AnnulusParams p;
    p.distortion = cv::Vec4d(0, 0, 0, 0);
    p.xi = 0.85;
    expectRecovery(p, kKnownAspect | op::CALIB_ESTIMATE_XI);
}

TEST(DistortionCalibration, RecoversXiAndTangentialDistortionWithoutNoise)
{
    AnnulusParams p;
    p.distortion = cv::Vec4d(0, 0, 0.003, 0.002);
    p.xi = 1.1;
    p.seed = 5;
    expectRecovery(p, kKnownAspect | op::CALIB_ESTIMATE_XI | op::CALIB_TANGENTIAL_DISTORTION);
}

TEST(DistortionCalibration, KeepsFixedGuessedDistortionAndXi)
{
    // With CALIB_USE_INTRINSIC_GUESS the fixed xi and D are the guess's: a camera with a known
    // xi = 0.9 and k1 = -0.04 is recovered when only f and the center are free, and the
    // outputs carry the guess unchanged.
    AnnulusParams p;
    p.sigma = 0;
    p.xi = 0.9;
    p.distortion = cv::Vec4d(-0.04, 0, 0, 0);
    const AnnulusScene s = annulusScene(p);
    cv::Matx33d K = s.K;
    cv::Mat D = cv::Mat(s.distortion).t();
    double xi = p.xi;
    op::calibrateParacatadioptric(s.clean, K, D, xi, kKnownAspect | op::CALIB_USE_INTRINSIC_GUESS,
                                  kTight);
    EXPECT_EQ(xi, 0.9);
    EXPECT_EQ(D.at<double>(0), -0.04);
    EXPECT_LT(cv::norm(K - s.K), 1e-6);
    // Without the guess the fixed values are xi = 1 and D = 0: another camera.
    cv::Matx33d ideal;
    cv::Mat D0;
    double xi0 = 0.5;
    op::calibrateParacatadioptric(s.clean, ideal, D0, xi0, kKnownAspect);
    EXPECT_EQ(xi0, 1.0);
    EXPECT_EQ(cv::countNonZero(D0), 0);
    EXPECT_GT(cv::norm(ideal - s.K), 1.0);
}

TEST(DistortionCalibration, IdealOverloadsAgree)
{
    // On an ideal camera with nothing extra free, the overload with D and xi is the other one.
    op::SimulationParams p;
    p.seed = 7;
    std::vector<cv::Mat> lines;
    cv::Mat trueK, normals;
    op::simulateLineImages(p, lines, trueK, normals);
    cv::Matx33d K1, K2;
    cv::Mat sd1, sd2, D;
    double xi = 1;
    const double rms1 = op::calibrateParacatadioptric(lines, K1, kKnownAspect, kTight, sd1);
    const double rms2 = op::calibrateParacatadioptric(lines, K2, D, xi, kKnownAspect, kTight, sd2);
    EXPECT_EQ(rms1, rms2);
    EXPECT_EQ(cv::norm(K1 - K2), 0);
    ASSERT_EQ(sd1.rows, 5);
    ASSERT_EQ(sd2.rows, 10);
    EXPECT_EQ(cv::norm(sd1 - sd2.rowRange(0, 5)), 0);
    EXPECT_EQ(cv::countNonZero(sd2.rowRange(5, 10)), 0);
}

void expectThrowWith(const std::function<void()>& call, const std::string& text)
{
    try
    {
        call();
        ADD_FAILURE() << "no exception; expected one saying: " << text;
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
}

TEST(DistortionCalibration, RejectsBadInput)
{
    AnnulusParams p;
    p.sigma = 0.3;
    const AnnulusScene s = annulusScene(p);
    cv::Matx33d K = s.K;
    cv::Mat D;
    double xi = 1;
    // The new flags need the outputs D and xi.
    for (int flag : {int(op::CALIB_ESTIMATE_XI), int(op::CALIB_RADIAL_DISTORTION),
                     int(op::CALIB_TANGENTIAL_DISTORTION)})
        expectThrowWith([&] { op::calibrateParacatadioptric(s.noisy, K, kKnownAspect | flag); },
                        "need the overload with the outputs D and xi");
    // xi and the radial distortion together are not determined.
    expectThrowWith([&] {
        op::calibrateParacatadioptric(s.noisy, K, D, xi, op::CALIB_ESTIMATE_XI |
                                      op::CALIB_RADIAL_DISTORTION | kKnownAspect);
    }, "do not determine xi together with the radial distortion");
    // The closed form is the ideal model's.
    expectThrowWith([&] {
        op::calibrateParacatadioptric(s.noisy, K, D, xi, op::CALIB_CLOSED_FORM |
                                      op::CALIB_TANGENTIAL_DISTORTION | kKnownAspect);
    }, "CALIB_CLOSED_FORM is the ideal model's");
    // A guessed D of the wrong size, NaN in D, a NaN or negative xi.
    const int guess = kKnownAspect | op::CALIB_USE_INTRINSIC_GUESS | op::CALIB_RADIAL_DISTORTION;
    cv::Mat three = (cv::Mat_<double>(1, 3) << 0, 0, 0);
    expectThrowWith([&] { op::calibrateParacatadioptric(s.noisy, K, three, xi, guess); },
                    "distortion D must hold 4 values");
    cv::Mat nan = (cv::Mat_<double>(1, 4) << 0, NAN, 0, 0);
    expectThrowWith([&] { op::calibrateParacatadioptric(s.noisy, K, nan, xi, guess); },
                    "distortion D contains NaN or Inf");
    cv::Mat zero = cv::Mat::zeros(1, 4, CV_64F);
    double nanXi = NAN, negativeXi = -0.5;
    expectThrowWith([&] { op::calibrateParacatadioptric(s.noisy, K, zero, nanXi, guess); },
                    "xi must be finite and >= 0");
    expectThrowWith([&] { op::calibrateParacatadioptric(s.noisy, K, zero, negativeXi, guess); },
                    "xi must be finite and >= 0");
    // A fixed-size output that cannot hold 4 coefficients.
    cv::Vec3d small;
    expectThrowWith([&] { op::calibrateParacatadioptric(s.noisy, K, small, xi, kKnownAspect); },
                    "distortion D must hold 4 values");
    // A Vec4d works, and a Vec4f.
    cv::Vec4d d4;
    cv::Vec4f f4;
    EXPECT_NO_THROW(op::calibrateParacatadioptric(s.noisy, K, d4, xi, kKnownAspect | kFull));
    EXPECT_NO_THROW(op::calibrateParacatadioptric(s.noisy, K, f4, xi, kKnownAspect | kFull));
    EXPECT_NEAR(d4[0], -0.06, 0.05);
    EXPECT_NEAR(f4[0], d4[0], 1e-6);
}

TEST(DistortionCramerRaoBound, CoversTheNewParametersAndRefusesTheSingularCombination)
{
    AnnulusParams p;
    p.sigma = 0;
    const AnnulusScene s = annulusScene(p);
    cv::Mat sd, cov;
    op::computeCramerRaoBound(s.clean, s.K, s.distortion, s.xi, 1.0, kKnownAspect | kFull, sd, cov);
    ASSERT_EQ(sd.rows, 10);
    ASSERT_EQ(cov.rows, 10);
    ASSERT_EQ(cov.cols, 10);
    for (int k : {0, 1, 2, 6, 7, 8, 9})
        EXPECT_GT(sd.at<double>(k), 0) << k;
    for (int k : {3, 4, 5})
        EXPECT_EQ(sd.at<double>(k), 0) << k;
    // Distortion free costs accuracy in f: the ideal model's bound on the same scene is smaller.
    cv::Mat sdFixed;
    op::computeCramerRaoBound(s.clean, s.K, s.distortion, s.xi, 1.0, kKnownAspect, sdFixed);
    EXPECT_LT(sdFixed.at<double>(0), 0.5 * sd.at<double>(0));
    // At xi = 1 and D = 0, xi with k1 is exactly one of f: the bound refuses, naming them.
    AnnulusParams ideal = p;
    ideal.distortion = cv::Vec4d(0, 0, 0, 0);
    const AnnulusScene si = annulusScene(ideal);
    expectThrowWith([&] {
        op::computeCramerRaoBound(si.clean, si.K, cv::noArray(), 1.0, 1.0,
                                  kKnownAspect | op::CALIB_ESTIMATE_XI | op::CALIB_RADIAL_DISTORTION,
                                  sd);
    }, "do not determine the combination of f, xi, k1");
    expectThrowWith([&] {
        op::computeCramerRaoBound(si.clean, si.K, cv::noArray(), 1.0, 1.0, op::CALIB_ROBUST, sd);
    }, "only CALIB_FIX_ASPECT_RATIO");
    expectThrowWith([&] {
        op::computeCramerRaoBound(si.clean, si.K, cv::noArray(), NAN, 1.0, kKnownAspect, sd);
    }, "xi must be finite");
}

TEST(DistortionSimulation, ProjectsThroughXiAndDistortion)
{
    // The same seed draws the same rays: the distorted scene is the ideal one's rays through
    // the distorted camera.
    op::SimulationParams p;
    p.seed = 11;
    p.numLines = 5;
    std::vector<cv::Mat> ideal, distorted;
    cv::Mat K, normals, normals2, idealClean, clean;
    std::vector<cv::Mat> idealFree, distortedFree;
    op::simulateLineImages(p, ideal, K, normals, idealFree);
    p.xi = 0.9;
    p.distortion = cv::Vec4d(-0.05, 0.01, 0.001, -0.002);
    cv::Mat K2;
    op::simulateLineImages(p, distorted, K2, normals2, distortedFree);
    EXPECT_EQ(cv::norm(K, K2), 0);
    EXPECT_EQ(cv::norm(normals, normals2), 0);
    for (size_t i = 0; i < idealFree.size(); ++i)
    {
        std::vector<cv::Vec3d> rays;
        op::backprojectPoints(idealFree[i], rays, K);
        cv::Mat expected;
        op::projectPoints(rays, expected, K, p.distortion, p.xi);
        EXPECT_LT(cv::norm(expected.reshape(1, idealFree[i].rows), distortedFree[i], cv::NORM_INF), 1e-9);
        EXPECT_GT(cv::norm(idealFree[i], distortedFree[i], cv::NORM_INF), 1.0);
    }
}

TEST(DistortionSimulation, RefusesCamerasThatAreNotOneToOne)
{
    op::SimulationParams p;
    std::vector<cv::Mat> lines;
    cv::Mat K, normals;
    p.distortion = cv::Vec4d(-0.4, 0, 0, 0);  // 1 + 3 k1 r^2 < 0 before r = 1 (the horizon)
    expectThrowWith([&] { op::simulateLineImages(p, lines, K, normals); },
                    "folds the image over within the field of view");
    p.distortion = cv::Vec4d(-0.3, 0, 0, 0);  // folds at r = 1.05, beyond the 180 degrees
    EXPECT_NO_THROW(op::simulateLineImages(p, lines, K, normals));
    p.distortion = cv::Vec4d(0, 0, 0, 0);
    p.xi = 0.5;
    p.fieldOfView = 260;  // 130 degrees off the axis: cos = -0.64 < -xi
    expectThrowWith([&] { op::simulateLineImages(p, lines, K, normals); },
                    "do not project one to one");
    p.xi = 2;
    p.fieldOfView = 200;  // 1 + 2 cos(100 deg) = 0.65 > 0
    EXPECT_NO_THROW(op::simulateLineImages(p, lines, K, normals));
    p.fieldOfView = 250;  // 1 + 2 cos(125 deg) < 0: the sphere's outline folds
    expectThrowWith([&] { op::simulateLineImages(p, lines, K, normals); },
                    "do not project one to one");
    p.xi = NAN;
    expectThrowWith([&] { op::simulateLineImages(p, lines, K, normals); },
                    "xi must be finite");
}

/// RMS over trials of (estimate - truth) / sd, per parameter, against the scene's bound and
/// against the deviations the calibration reports.
struct Efficiency
{
    cv::Vec<double, 10> bound = cv::Vec<double, 10>::all(0), reported = cv::Vec<double, 10>::all(0);
    int trials = 0;
};

Efficiency measureEfficiency(AnnulusParams p, int flags, int trials, int firstSeed)
{
    Efficiency e;
    for (int t = 0; t < trials; ++t)
    {
        p.seed = firstSeed + t;
        const AnnulusScene s = annulusScene(p);
        cv::Mat bound, reported, D;
        op::computeCramerRaoBound(s.clean, s.K, s.distortion, s.xi, p.sigma, flags, bound);
        cv::Matx33d K;
        double xi = 1;
        op::calibrateParacatadioptric(s.noisy, K, D, xi, flags,
                                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                                       100, 1e-10),
                                      reported);
        const cv::Vec<double, 10> error =
                parametersOf(K, D, xi) - parametersOf(s.K, cv::Mat(s.distortion), s.xi);
        for (int k = 0; k < 10; ++k)
            if (bound.at<double>(k) > 0)
            {
                e.bound[k] += std::pow(error[k] / bound.at<double>(k), 2);
                e.reported[k] += std::pow(error[k] / reported.at<double>(k), 2);
            }
        ++e.trials;
    }
    for (int k = 0; k < 10; ++k)
    {
        e.bound[k] = std::sqrt(e.bound[k] / trials);
        e.reported[k] = std::sqrt(e.reported[k] / trials);
    }
    return e;
}

// Efficiency at the Cramer-Rao bound, and honest deviations, on 100 or 200 scenes of a real
// device. The RMS of 100 standard normals has a spread of 0.071: [0.78, 1.22] is a band of 3 of
// them around 1, which a 1.5x loss of accuracy (or deviations 1.5x off) leaves with a
// probability above 99 %. omnipara_accuracy --distortion runs 1000 trials: there the RMS errors of xi and
// (p1, p2) at sigma = 1 px are 0.96 to 1.02 times their bound, and those of f, k1 and k2 with
// the radial distortion free are 1.22 to 1.33 times it at 1 px and 40 points a line (the
// estimator is not yet linear along the valley of f and k1; the same from a start at the
// truth) and 0.91 to 0.96 at 0.3 and 0.5 px: that case is held here at 0.3 px, and at 1 px on
// lines of 160 points, as dense as a real picture's.
const double kLow = 0.78, kHigh = 1.22;

void expectEfficient(const Efficiency& e, int flags)
{
    const char* const names[10] = {"f", "cx", "cy", "a", "beta", "xi", "k1", "k2", "p1", "p2"};
    std::vector<int> free = {0, 1, 2};
    if (flags & op::CALIB_ESTIMATE_XI)
        free.push_back(5);
    if (flags & op::CALIB_RADIAL_DISTORTION)
        free.insert(free.end(), {6, 7});
    if (flags & op::CALIB_TANGENTIAL_DISTORTION)
        free.insert(free.end(), {8, 9});
    for (int k : free)
    {
        measured("%-3s RMS of error / bound %.3f, / reported deviation %.3f", names[k],
                 e.bound[k], e.reported[k]);
        EXPECT_GT(e.bound[k], kLow) << names[k] << " beats the bound";
        EXPECT_LT(e.bound[k], kHigh) << names[k] << " is less accurate than the bound";
        EXPECT_GT(e.reported[k], kLow) << names[k] << "'s reported deviation is too large";
        EXPECT_LT(e.reported[k], kHigh) << names[k] << "'s reported deviation is too small";
    }
}

TEST(DistortionCalibration, ReachesTheBoundWithXiAndTangentialDistortionAtOnePixel)
{
    AnnulusParams p;
    p.sigma = 1;
    p.xi = 0.9;
    p.distortion = cv::Vec4d(0, 0, 0.001, -0.0007);
    const int flags = kKnownAspect | op::CALIB_ESTIMATE_XI | op::CALIB_TANGENTIAL_DISTORTION;
    expectEfficient(measureEfficiency(p, flags, 100, 30000000), flags);
}

TEST(DistortionCalibration, ReachesTheBoundWithFullDistortion)
{
    AnnulusParams p;
    p.sigma = 0.3;
    p.distortion = cv::Vec4d(-0.06, 0.005, 0.001, -0.0007);
    const int flags = kKnownAspect | kFull;
    // 200 scenes: this case sits below 1 (0.91 on 200 other scenes), nearer the lower limit.
    expectEfficient(measureEfficiency(p, flags, 200, 31000000), flags);
}

TEST(DistortionCalibration, ReachesTheBoundWithFullDistortionAtOnePixelOnDenseLines)
{
    AnnulusParams p;
    p.sigma = 1;
    p.pointsPerLine = 160;
    p.distortion = cv::Vec4d(-0.06, 0.005, 0.001, -0.0007);
    const int flags = kKnownAspect | kFull;
    expectEfficient(measureEfficiency(p, flags, 200, 32000000), flags);
}

TEST(DistortionCalibration, RobustCalibrationKeepsDistortedLineImagesAndRejectsArcs)
{
    // CALIB_ROBUST with the distortion free: RANSAC on the ideal model, then the robust
    // refinement with the distortion, its tests on the undistorted sets. 4 of 20 sets are
    // arcs of random circles.
    AnnulusParams p;
    p.sigma = 0.3;
    p.seed = 9;
    const AnnulusScene s = annulusScene(p);
    std::vector<cv::Mat> data = s.noisy;
    cv::RNG rng(9);
    const std::vector<int> impostors = {2, 7, 12, 17};
    for (int i : impostors)
    {
        const cv::Point2d c(640 + rng.uniform(-300.0, 300.0), 512 + rng.uniform(-300.0, 300.0));
        const double radius = rng.uniform(60.0, 300.0), start = rng.uniform(0.0, 2 * CV_PI);
        cv::Mat arc(40, 2, CV_64F);
        for (int j = 0; j < 40; ++j)
        {
            const double t = start + 1.2 * j / 39;
            arc.at<double>(j, 0) = c.x + radius * std::cos(t) + rng.gaussian(0.3);
            arc.at<double>(j, 1) = c.y + radius * std::sin(t) + rng.gaussian(0.3);
        }
        data[i] = arc;
    }
    cv::Matx33d K;
    cv::Mat D, mask, sd;
    double xi = 1;
    op::calibrateParacatadioptric(data, K, D, xi, kKnownAspect | kFull | op::CALIB_ROBUST,
                                  kTight, sd, cv::noArray(), mask);
    int kept = 0, flagged = 0;
    for (int i = 0; i < 20; ++i)
    {
        const bool impostor = std::find(impostors.begin(), impostors.end(), i) != impostors.end();
        (impostor ? flagged : kept) += impostor ? mask.at<uchar>(i) == 0 : mask.at<uchar>(i) == 1;
    }
    EXPECT_EQ(flagged, 4);
    EXPECT_GE(kept, 15);
    // The estimate is as good as its deviations say.
    const cv::Vec<double, 10> error = parametersOf(K, D, xi) - parametersOf(s.K, cv::Mat(s.distortion), 1);
    for (int k : {0, 1, 2, 6, 7})
        EXPECT_LT(std::abs(error[k]), 4 * sd.at<double>(k)) << k;
}

}  // namespace
