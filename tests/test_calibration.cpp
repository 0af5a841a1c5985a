// calibrateParacatadioptric: exact recovery on noise-free data, in every mode, and the
// errors it raises on input that does not determine a camera.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

#include "scene.hpp"

namespace {

using cv::omnipara::calibrateParacatadioptric;
using cv::omnipara::composeCameraMatrix;
namespace op = cv::omnipara;

const int kKnownAspect = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;

struct Camera
{
    double f;
    cv::Point2d center;
    double aspect, skew;
};

Camera decompose(const cv::Matx33d& K)
{
    Camera c;
    op::decomposeCameraMatrix(K, c.f, c.center, c.aspect, c.skew);
    return c;
}

/// Every intrinsic within `tolerance` relative to f (the center) or absolute (aspect, skew).
void expectSameCamera(const cv::Matx33d& truth, const cv::Matx33d& estimate, double tolerance)
{
    const Camera t = decompose(truth), e = decompose(estimate);
    EXPECT_NEAR(e.f / t.f, 1.0, tolerance);
    EXPECT_NEAR(cv::norm(e.center - t.center) / t.f, 0.0, tolerance);
    EXPECT_NEAR(e.aspect, t.aspect, tolerance);
    EXPECT_NEAR(e.skew, t.skew, tolerance);
}

std::vector<cv::Mat> noiseFreeScene(int seed, double aspect = 1, double skew = 0, int lines = 20,
                                    cv::Matx33d* K = nullptr)
{
    op::SimulationParams p;
    p.noiseSigma = 0;
    p.aspectRatio = aspect;
    p.skew = skew;
    p.numLines = lines;
    p.seed = seed;
    std::vector<cv::Mat> points;
    cv::Mat trueK, normals;
    op::simulateLineImages(p, points, trueK, normals);
    if (K)
        *K = cv::Matx33d(trueK);
    return points;
}

/// Expects calibrateParacatadioptric to throw a cv::Exception whose message contains `what`.
/// `guess` is the K passed in (a zero Matx33d by default).
void expectRejected(const std::vector<cv::Mat>& lines, int flags, const std::string& what,
                    cv::Mat guess = cv::Mat(cv::Matx33d()))
{
    try
    {
        calibrateParacatadioptric(lines, guess, flags);
        ADD_FAILURE() << "no exception; expected one about '" << what << "'";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find(what), std::string::npos) << "message: " << e.err;
    }
}

// Noise-free data determines the camera up to rounding: 1e-6 relative is the requirement,
// and the closed form's linear algebra is far more accurate than that.
const double kExact = 1e-6;

/// The closed form alone, and followed by the maximum-likelihood refinement.
const int kMethods[] = {op::CALIB_CLOSED_FORM, 0};

TEST(CalibrateParacatadioptric, RecoversNoiseFreeCameraWithKnownAspect)
{
    for (int method : kMethods)
        for (int seed = 0; seed < 20; ++seed)
        {
            cv::Matx33d truth, K;
            const std::vector<cv::Mat> lines = noiseFreeScene(seed, 1, 0, 20, &truth);
            const double rms = calibrateParacatadioptric(lines, K, kKnownAspect | method);
            expectSameCamera(truth, K, kExact);
            EXPECT_LT(rms, 1e-6);
        }
}

TEST(CalibrateParacatadioptric, RecoversNoiseFreeCameraFromThreeLines)
{
    for (int method : kMethods)
        for (int seed = 0; seed < 20; ++seed)
        {
            cv::Matx33d truth, K;
            const std::vector<cv::Mat> lines = noiseFreeScene(seed, 1, 0, 3, &truth);
            calibrateParacatadioptric(lines, K, kKnownAspect | method);
            expectSameCamera(truth, K, kExact);
        }
}

TEST(CalibrateParacatadioptric, RecoversNoiseFreeAspectRatio)
{
    for (int method : kMethods)
        for (int seed = 0; seed < 20; ++seed)
        {
            cv::Matx33d truth, K;
            const std::vector<cv::Mat> lines = noiseFreeScene(seed, 1.1, 0, 20, &truth);
            calibrateParacatadioptric(lines, K, op::CALIB_FIX_SKEW | method);
            expectSameCamera(truth, K, kExact);
        }
}

TEST(CalibrateParacatadioptric, RecoversNoiseFreeAspectRatioAndSkew)
{
    for (int method : kMethods)
        for (int seed = 0; seed < 20; ++seed)
        {
            cv::Matx33d truth, K;
            const std::vector<cv::Mat> lines = noiseFreeScene(seed, 0.9, 0.03, 20, &truth);
            calibrateParacatadioptric(lines, K, method);
            expectSameCamera(truth, K, kExact);
        }
}

TEST(CalibrateParacatadioptric, RecoversSkewWithAspectFixedAtGuess)
{
    cv::Matx33d truth;
    const std::vector<cv::Mat> lines = noiseFreeScene(7, 1.1, -0.04, 20, &truth);
    // The guess holds the true aspect ratio and wrong f, center and skew: only the aspect
    // ratio is read from it.
    for (int method : kMethods)
    {
        cv::Matx33d K = composeCameraMatrix(300, cv::Point2d(1, 2), 1.1, 0.2);
        calibrateParacatadioptric(lines, K, op::CALIB_USE_INTRINSIC_GUESS |
                                            op::CALIB_FIX_ASPECT_RATIO | method);
        expectSameCamera(truth, K, kExact);
    }
}

TEST(CalibrateParacatadioptric, RecoversAspectWithSkewFixedAtGuess)
{
    cv::Matx33d truth;
    const std::vector<cv::Mat> lines = noiseFreeScene(8, 0.95, 0.02, 20, &truth);
    for (int method : kMethods)
    {
        cv::Matx33d K = composeCameraMatrix(50, cv::Point2d(-7, 9), 1.3, 0.02);
        calibrateParacatadioptric(lines, K, op::CALIB_USE_INTRINSIC_GUESS | op::CALIB_FIX_SKEW | method);
        expectSameCamera(truth, K, kExact);
    }
}

TEST(CalibrateParacatadioptric, FixedParametersKeepTheirGuess)
{
    const std::vector<cv::Mat> lines = noiseFreeScene(9, 1.0, 0.0);
    cv::Matx33d K = composeCameraMatrix(100, cv::Point2d(0, 0), 1.2, 0.05);
    calibrateParacatadioptric(lines, K, op::CALIB_USE_INTRINSIC_GUESS | kKnownAspect);
    const Camera c = decompose(K);
    EXPECT_DOUBLE_EQ(c.aspect, 1.2);
    EXPECT_NEAR(c.skew, 0.05, 1e-15);
}

/// Twenty line images of which four are straight (their 3D lines meet the mirror axis), on a
/// camera with the given aspect ratio and skew.
std::vector<cv::Mat> sceneWithStraightLineImages(const cv::Matx33d& K)
{
    cv::RNG rng(42);
    std::vector<cv::Mat> lines;
    for (int i = 0; i < 20; ++i)
    {
        cv::Vec3d n = omnipara_test::randomUnit(rng);
        if (i % 5 == 0)
            n[2] = 0;  // the plane contains the mirror axis
        lines.push_back(omnipara_test::lineImagePoints(n, K, 100, 12, rng.uniform(-60.0, 60.0)));
    }
    return lines;
}

TEST(CalibrateParacatadioptric, AcceptsStraightLineImages)
{
    const cv::Matx33d truth = composeCameraMatrix(130, cv::Point2d(310, 250), 1.08, 0.02);
    const std::vector<cv::Mat> lines = sceneWithStraightLineImages(truth);
    for (int method : kMethods)
        for (int flags : {0, int(op::CALIB_FIX_SKEW), kKnownAspect})
        {
            SCOPED_TRACE(flags | method);
            cv::Matx33d K = truth;
            calibrateParacatadioptric(lines, K, flags | method | op::CALIB_USE_INTRINSIC_GUESS);
            expectSameCamera(truth, K, kExact);
        }
}

TEST(CalibrateParacatadioptric, PaperAlgorithmRecoversNoiseFreeCamera)
{
    for (int flags : {0, int(op::CALIB_FIX_SKEW), kKnownAspect})
    {
        SCOPED_TRACE(flags);
        cv::Matx33d truth, K;
        const bool known = flags == kKnownAspect;
        const std::vector<cv::Mat> lines =
                noiseFreeScene(3, known ? 1.0 : 1.1, flags == 0 ? 0.03 : 0.0, 20, &truth);
        calibrateParacatadioptric(lines, K, flags | op::CALIB_PAPER_ALGEBRAIC | op::CALIB_CLOSED_FORM);
        expectSameCamera(truth, K, kExact);
    }
}

TEST(CalibrateParacatadioptric, PaperAlgorithmRejectsStraightLineImages)
{
    const cv::Matx33d truth = composeCameraMatrix(130, cv::Point2d(310, 250));
    expectRejected(sceneWithStraightLineImages(truth), kKnownAspect | op::CALIB_PAPER_ALGEBRAIC,
                   "straight");
}

TEST(CalibrateParacatadioptric, ReturnsRmsDistanceNearTheNoiseLevel)
{
    op::SimulationParams p;
    p.noiseSigma = 1;
    p.seed = 11;
    std::vector<cv::Mat> lines;
    cv::Mat K, normals;
    op::simulateLineImages(p, lines, K, normals);
    cv::Mat perLine;
    cv::Matx33d estimate;
    const double rms = calibrateParacatadioptric(lines, estimate, kKnownAspect, cv::TermCriteria(),
                                                 cv::noArray(), perLine);
    // 400 points, 2 parameters per line and 3 intrinsics fitted: the residual RMS is
    // sigma * sqrt(1 - 43/400) = 0.945 sigma on average, with a spread of about 0.035.
    EXPECT_GT(rms, 0.8);
    EXPECT_LT(rms, 1.1);
    ASSERT_EQ(perLine.rows, 20);
    ASSERT_EQ(perLine.type(), CV_64F);
    // Every line image has 20 points, so the total RMS is the RMS of the per-line values.
    EXPECT_NEAR(std::sqrt(cv::mean(perLine.mul(perLine))[0]), rms, 1e-12);
}

TEST(CalibrateParacatadioptric, ReturnsTheRmsOverThePointsNotOverTheLines)
{
    // Line images of 5 to 43 points: the returned RMS weighs each line's squared RMS by its
    // points, sqrt(sum n_i e_i^2 / sum n_i). The mean over the lines would differ here, as the
    // short lines fit their few points more closely.
    op::SimulationParams p;
    p.noiseSigma = 1;
    p.seed = 5;
    p.pointsPerLine = 43;
    std::vector<cv::Mat> lines;
    cv::Mat K, normals;
    op::simulateLineImages(p, lines, K, normals);
    for (size_t i = 0; i < lines.size(); ++i)
        lines[i] = lines[i].rowRange(0, 5 + 2 * static_cast<int>(i)).clone();
    cv::Mat perLine;
    cv::Matx33d estimate;
    const double rms = calibrateParacatadioptric(lines, estimate, kKnownAspect, cv::TermCriteria(),
                                                 cv::noArray(), perLine);
    double sum2 = 0, lineMean2 = 0;
    int points = 0;
    for (size_t i = 0; i < lines.size(); ++i)
    {
        const double e = perLine.at<double>(static_cast<int>(i));
        sum2 += e * e * lines[i].rows;
        lineMean2 += e * e / lines.size();
        points += lines[i].rows;
    }
    EXPECT_NEAR(rms, std::sqrt(sum2 / points), 1e-12);
    EXPECT_GT(std::abs(rms - std::sqrt(lineMean2)), 1e-3) << "the test cannot tell the two apart";
}

TEST(CalibrateParacatadioptric, AcceptsFloatAndTwoChannelPoints)
{
    cv::Matx33d truth, reference;
    const std::vector<cv::Mat> lines = noiseFreeScene(5, 1, 0, 20, &truth);
    calibrateParacatadioptric(lines, reference);
    std::vector<cv::Mat> asFloat, asTwoChannel;
    for (const cv::Mat& m : lines)
    {
        cv::Mat f;
        m.convertTo(f, CV_32F);
        asFloat.push_back(f);
        asTwoChannel.push_back(m.reshape(2, m.rows));
    }
    cv::Mat K;
    calibrateParacatadioptric(asTwoChannel, K);
    expectSameCamera(reference, cv::Matx33d(K), 1e-12);
    ASSERT_EQ(K.type(), CV_64F);
    calibrateParacatadioptric(asFloat, K);
    // Float coordinates of a few hundred pixels are rounded by about 1e-5 px.
    expectSameCamera(reference, cv::Matx33d(K), 1e-5);
}

TEST(CalibrateParacatadioptric, RejectsFewerThanThreeLineImages)
{
    std::vector<cv::Mat> lines = noiseFreeScene(1);
    lines.resize(2);
    expectRejected(lines, kKnownAspect, "at least 3 line images");
}

TEST(CalibrateParacatadioptric, RejectsLineImagesWithTooFewPoints)
{
    std::vector<cv::Mat> lines = noiseFreeScene(1);
    lines[4] = lines[4].rowRange(0, 2).clone();
    expectRejected(lines, kKnownAspect, "line image 4 has 2 points, needs at least 3");
    lines[4] = noiseFreeScene(1)[4].rowRange(0, 4).clone();
    // Four points suffice for known intrinsics but not for an estimated aspect ratio.
    cv::Matx33d K;
    EXPECT_NO_THROW(calibrateParacatadioptric(lines, K, kKnownAspect));
    expectRejected(lines, op::CALIB_FIX_SKEW, "line image 4 has 4 points, needs at least 5");
    expectRejected(lines, op::CALIB_FIX_ASPECT_RATIO, "needs at least 5");
}

TEST(CalibrateParacatadioptric, RejectsNonFiniteCoordinates)
{
    for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL})
    {
        std::vector<cv::Mat> lines = noiseFreeScene(1);
        lines[2].at<double>(3, 1) = bad;
        expectRejected(lines, kKnownAspect, "line image 2: points contain NaN or Inf");
    }
}

TEST(CalibrateParacatadioptric, RejectsRepeatedPoints)
{
    std::vector<cv::Mat> lines = noiseFreeScene(1);
    lines[6].row(0).copyTo(lines[6].row(7));
    expectRejected(lines, kKnownAspect, "line image 6 has a repeated point");
}

TEST(CalibrateParacatadioptric, RejectsBadArrays)
{
    std::vector<cv::Mat> lines = noiseFreeScene(1);
    lines[1] = cv::Mat::zeros(20, 3, CV_64F);
    expectRejected(lines, kKnownAspect, "line image 1: points must be Nx2");
    lines[1] = cv::Mat::zeros(20, 2, CV_8U);
    expectRejected(lines, kKnownAspect, "CV_32F or CV_64F");
    cv::Matx33d K;
    EXPECT_THROW(calibrateParacatadioptric(cv::Mat::zeros(20, 2, CV_64F), K), cv::Exception);
}

TEST(CalibrateParacatadioptric, RejectsUnknownFlagsAndBadGuess)
{
    const std::vector<cv::Mat> lines = noiseFreeScene(1);
    expectRejected(lines, 1 << 20, "unknown flags");
    cv::Mat badGuess = cv::Mat::eye(3, 3, CV_64F);
    badGuess.at<double>(1, 1) = -1;
    expectRejected(lines, op::CALIB_USE_INTRINSIC_GUESS | kKnownAspect, "positive", badGuess);
    cv::Mat empty;
    expectRejected(lines, op::CALIB_USE_INTRINSIC_GUESS | kKnownAspect, "3x3", empty);
}

/// Line images of parallel 3D lines: their planes through the viewpoint all contain the common
/// direction d, and their images are coaxal circles (section 3.1).
std::vector<cv::Mat> coaxalScene(const cv::Matx33d& K, int count)
{
    cv::RNG rng(3);
    const cv::Vec3d d = cv::normalize(cv::Vec3d(0.3, -0.2, 0.5));
    std::vector<cv::Mat> lines;
    for (int i = 0; i < count; ++i)
    {
        const cv::Vec3d n = d.cross(omnipara_test::randomUnit(rng));
        lines.push_back(omnipara_test::lineImagePoints(n, K, 120, 15, rng.uniform(-40.0, 40.0)));
    }
    return lines;
}

TEST(CalibrateParacatadioptric, RejectsCoaxalLineImages)
{
    const cv::Matx33d K = composeCameraMatrix(120, cv::Point2d(320, 240));
    for (int count : {3, 10})
        expectRejected(coaxalScene(K, count), kKnownAspect, "coaxal");
}

TEST(CalibrateParacatadioptric, RejectsAspectFromStraightLineImagesOnly)
{
    // Straight line images carry no information about the pixel grid's shape.
    const cv::Matx33d K = composeCameraMatrix(120, cv::Point2d(320, 240));
    cv::RNG rng(5);
    std::vector<cv::Mat> lines;
    for (int i = 0; i < 6; ++i)
    {
        cv::Vec3d n = omnipara_test::randomUnit(rng);
        n[2] = 0;
        lines.push_back(omnipara_test::lineImagePoints(n, K, 90, 10, rng.uniform(-30.0, 30.0)));
    }
    expectRejected(lines, op::CALIB_FIX_SKEW, "do not determine the aspect ratio");
    expectRejected(lines, op::CALIB_FIX_ASPECT_RATIO, "do not determine the skew");
    expectRejected(lines, 0, "do not determine the aspect ratio and skew");
    // With the aspect ratio known they still say nothing about f: their planes share the axis.
    expectRejected(lines, kKnownAspect, "coaxal");
}

TEST(CalibrateParacatadioptric, RejectsCirclesThatAreNotLineImages)
{
    // Three small circles far from each other: r^2 - d^2 = 4 f^2 has no solution with f real.
    std::vector<cv::Mat> lines;
    const cv::Point2d centers[] = {{400, 0}, {0, 400}, {-300, -300}};
    for (const cv::Point2d& c : centers)
    {
        cv::Mat points(12, 2, CV_64F);
        for (int j = 0; j < 12; ++j)
        {
            points.at<double>(j, 0) = c.x + 50 * std::cos(j * CV_PI / 6);
            points.at<double>(j, 1) = c.y + 50 * std::sin(j * CV_PI / 6);
        }
        lines.push_back(points);
    }
    expectRejected(lines, kKnownAspect, "no real focal length");
}

}  // namespace
