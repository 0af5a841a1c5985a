// Input contracts of every public entry point: each accepted layout of an argument (float or
// double, continuous or not, row or column, 2-channel or Nx2, empty) gives exactly what the
// canonical one gives, and each refused one throws a cv::Exception whose message names the
// function and what it expected. No files are read or written.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// The message of the cv::Exception that f throws ("" and a failure when it throws none).
std::string errorOf(const std::function<void()>& f)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        return e.err;
    }
    ADD_FAILURE() << "no cv::Exception";
    return "";
}

/// f throws a cv::Exception whose own message (not OpenCV's file and function decoration)
/// holds every word.
void expectErrorMentions(const std::function<void()>& f, std::initializer_list<const char*> words)
{
    const std::string message = errorOf(f);
    for (const char* word : words)
        EXPECT_NE(message.find(word), std::string::npos) << "'" << word << "' not in: " << message;
}

void expectSameMat(const cv::Mat& a, const cv::Mat& b)
{
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.type(), b.type());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
}

const cv::Matx33d kK = op::composeCameraMatrix(120, cv::Point2d(322.5, 241.25), 1.1, 0.02);

/// 12 pixels on an arc of a line image of kK, Nx2 CV_64F, with coordinates exact in float so
/// that the float layouts hold the same numbers.
cv::Mat canonicalPoints()
{
    std::vector<cv::Vec3d> rays;
    for (int j = 0; j < 12; ++j)
    {
        const double phi = 0.15 * j;
        rays.emplace_back(std::cos(phi), 0.3, std::sin(phi) + 0.4);
    }
    cv::Mat pixels;
    op::projectPoints(rays, pixels, kK);
    cv::Mat rounded;
    pixels.reshape(1, 12).convertTo(rounded, CV_32F);
    rounded.convertTo(rounded, CV_64F);
    return rounded;
}

/// The same points in every layout that the point arguments accept.
struct PointLayout
{
    std::string name;
    cv::Mat points;
};

std::vector<PointLayout> acceptedLayouts(const cv::Mat& P)
{
    const int n = P.rows;
    std::vector<PointLayout> out;
    cv::Mat f32;
    P.convertTo(f32, CV_32F);
    out.push_back({"Nx2 CV_32F", f32});
    out.push_back({"Nx1 CV_64FC2", P.reshape(2, n)});
    out.push_back({"1xN CV_64FC2", P.reshape(2, 1)});
    out.push_back({"1xN CV_32FC2", f32.reshape(2, 1)});
    // Columns 1 and 2 of an Nx4 matrix: rows not continuous.
    cv::Mat wide(n, 4, CV_64F, cv::Scalar(-7));
    P.copyTo(wide.colRange(1, 3));
    out.push_back({"Nx2 columns of Nx4", wide.colRange(1, 3)});
    // Column 1 of an Nx3 2-channel matrix: an Nx1 2-channel array that is not continuous.
    cv::Mat wide2(n, 3, CV_64FC2, cv::Scalar(-7, -7));
    P.reshape(2, n).copyTo(wide2.col(1));
    out.push_back({"Nx1 CV_64FC2 column of Nx3", wide2.col(1)});
    // Every other row of a 2N x 2 matrix, as numpy's a[::2] (a step of two rows): the first
    // two columns of the same memory seen as N x 4.
    cv::Mat tall(2 * n, 2, CV_32F, cv::Scalar(-7));
    for (int i = 0; i < n; ++i)
        f32.row(i).copyTo(tall.row(2 * i));
    out.push_back({"every other row", tall.reshape(1, n).colRange(0, 2)});
    return out;
}

std::vector<cv::Point2f> asPoint2f(const cv::Mat& P)
{
    std::vector<cv::Point2f> v;
    for (int i = 0; i < P.rows; ++i)
        v.emplace_back(static_cast<float>(P.at<double>(i, 0)), static_cast<float>(P.at<double>(i, 1)));
    return v;
}

// ---------------------------------------------------------------------------------------------
// Points: every layout gives the canonical result

TEST(Contracts, PointLayoutsAreNotContinuousWhereIntended)
{
    // The layouts below test what they say only if these hold.
    const std::vector<PointLayout> layouts = acceptedLayouts(canonicalPoints());
    EXPECT_FALSE(layouts[4].points.isContinuous());
    EXPECT_FALSE(layouts[5].points.isContinuous());
    EXPECT_FALSE(layouts[6].points.isContinuous());
}

TEST(Contracts, FitCircleGivesTheSameCircleForEveryPointLayout)
{
    const cv::Mat P = canonicalPoints();
    const cv::Vec4d canonical = op::fitCircle(P);
    for (const PointLayout& layout : acceptedLayouts(P))
        EXPECT_EQ(op::fitCircle(layout.points), canonical) << layout.name;
    EXPECT_EQ(op::fitCircle(asPoint2f(P)), canonical) << "vector<Point2f>";
}

TEST(Contracts, FitLineImageGivesTheSameNormalForEveryPointLayout)
{
    const cv::Mat P = canonicalPoints();
    const cv::Vec3d canonical = op::fitLineImage(P, kK);
    for (const PointLayout& layout : acceptedLayouts(P))
        EXPECT_EQ(op::fitLineImage(layout.points, kK), canonical) << layout.name;
    EXPECT_EQ(op::fitLineImage(asPoint2f(P), kK), canonical) << "vector<Point2f>";
}

TEST(Contracts, LineImageDistancesAreTheSameForEveryPointLayout)
{
    const cv::Mat P = canonicalPoints();
    const cv::Vec3d n(0.3, -0.2, 0.9);
    cv::Mat canonical;
    const double rms = op::lineImageDistances(P, n, kK, cv::noArray(), 1.0, canonical);
    for (const PointLayout& layout : acceptedLayouts(P))
    {
        cv::Mat d;
        EXPECT_EQ(op::lineImageDistances(layout.points, n, kK, cv::noArray(), 1.0, d), rms) << layout.name;
        expectSameMat(d, canonical);
    }
}

TEST(Contracts, BackprojectPointsGivesTheSameRaysForEveryPointLayout)
{
    const cv::Mat P = canonicalPoints();
    cv::Mat canonical, canonical32;
    op::backprojectPoints(P, canonical, kK);
    canonical.convertTo(canonical32, CV_32F);
    for (const PointLayout& layout : acceptedLayouts(P))
    {
        cv::Mat rays;
        op::backprojectPoints(layout.points, rays, kK);
        SCOPED_TRACE(layout.name);
        // Rays have the depth of the points.
        expectSameMat(rays, layout.points.depth() == CV_32F ? canonical32 : canonical);
    }
}

TEST(Contracts, ProjectPointsGivesTheSamePixelsForEveryPointLayout)
{
    cv::Mat X(7, 3, CV_64F);
    cv::randu(X, -1, 1);
    X.convertTo(X, CV_32F);
    X.convertTo(X, CV_64F);
    cv::Mat canonical, J0;
    op::projectPoints(X, canonical, kK, cv::noArray(), 1.0, J0);
    cv::Mat wide(7, 5, CV_64F, cv::Scalar(3));
    X.copyTo(wide.colRange(2, 5));
    cv::Mat wide3(7, 2, CV_64FC3, cv::Scalar::all(3));
    X.reshape(3, 7).copyTo(wide3.col(1));
    cv::Mat f32;
    X.convertTo(f32, CV_32F);
    const std::vector<std::pair<std::string, cv::Mat>> layouts = {
        {"Nx1 CV_64FC3", X.reshape(3, 7)}, {"1xN CV_64FC3", X.reshape(3, 1)},
        {"Nx3 columns of Nx5", wide.colRange(2, 5)}, {"column of Nx2 CV_64FC3", wide3.col(1)}};
    for (const auto& layout : layouts)
    {
        cv::Mat pixels, J;
        op::projectPoints(layout.second, pixels, kK, cv::noArray(), 1.0, J);
        SCOPED_TRACE(layout.first);
        expectSameMat(pixels, canonical);
        expectSameMat(J, J0);
    }
    cv::Mat pixels32, canonical32;
    op::projectPoints(f32, pixels32, kK);
    canonical.convertTo(canonical32, CV_32F);
    expectSameMat(pixels32, canonical32);
}

TEST(Contracts, EmptyPointArraysGiveEmptyOutputs)
{
    cv::Mat rays, pixels, J, mask, d;
    op::backprojectPoints(cv::Mat(0, 2, CV_64F), rays, kK);
    EXPECT_TRUE(rays.empty());
    op::projectPoints(cv::Mat(), pixels, kK, cv::noArray(), 1.0, J, mask);
    EXPECT_TRUE(pixels.empty());
    EXPECT_TRUE(mask.empty());
    EXPECT_EQ(op::lineImageDistances(std::vector<cv::Point2f>(), cv::Vec3d(0, 0, 1), kK, cv::noArray(), 1.0, d), 0);
    EXPECT_TRUE(d.empty());
}

TEST(Contracts, EmptyPointArraysAreRefusedWhereAFitNeedsPoints)
{
    expectErrorMentions([] { op::fitCircle(cv::Mat()); }, {"fitCircle", "3"});
    expectErrorMentions([] { op::fitLineImage(std::vector<cv::Point2d>(), kK); },
                        {"fitLineImage", "at least 2 points"});
}

TEST(Contracts, TransposedPointsAreRefusedWithTheExpectedLayout)
{
    const cv::Mat P = canonicalPoints();
    const cv::Mat T = P.t();  // 2xN
    expectErrorMentions([&] { op::fitCircle(T); }, {"fitCircle", "Nx2", "2x12"});
    expectErrorMentions([&] { op::fitLineImage(T, kK); }, {"fitLineImage", "Nx2"});
    expectErrorMentions([&] { op::lineImageDistances(T, cv::Vec3d(0, 0, 1), kK); },
                        {"lineImageDistances", "Nx2"});
    cv::Mat rays;
    expectErrorMentions([&] { op::backprojectPoints(T, rays, kK); }, {"backprojectPoints", "Nx2"});
    cv::Mat pixels;
    expectErrorMentions([&] { op::projectPoints(cv::Mat(3, 7, CV_64F, 1.0), pixels, kK); },
                        {"projectPoints", "Nx3"});
}

TEST(Contracts, IntegerAndThreeChannelPointsAreRefused)
{
    cv::Mat rays;
    expectErrorMentions([] { op::fitCircle(cv::Mat(5, 2, CV_32S, cv::Scalar(1))); },
                        {"fitCircle", "CV_32F or CV_64F"});
    expectErrorMentions([&] { op::backprojectPoints(cv::Mat(5, 1, CV_64FC3), rays, kK); },
                        {"backprojectPoints", "2-channel", "3 channels"});
}

TEST(Contracts, NonFinitePointsAreRefused)
{
    cv::Mat P = canonicalPoints();
    P.at<double>(3, 1) = kNaN;
    expectErrorMentions([&] { op::fitLineImage(P, kK); }, {"fitLineImage", "NaN or Inf"});
    P.at<double>(3, 1) = kInf;
    cv::Mat rays;
    expectErrorMentions([&] { op::backprojectPoints(P, rays, kK); },
                        {"backprojectPoints", "NaN or Inf"});
}

// ---------------------------------------------------------------------------------------------
// Camera matrices

TEST(Contracts, CameraMatrixLayoutsGiveTheSameResult)
{
    const cv::Mat P = canonicalPoints();
    cv::Matx33f k32;
    cv::Mat(kK).convertTo(k32, CV_32F);
    const cv::Matx33d k32as64 = k32;
    cv::Mat big(5, 5, CV_64F, cv::Scalar(9));
    cv::Mat(kK).copyTo(big(cv::Rect(1, 2, 3, 3)));
    const cv::Mat roi = big(cv::Rect(1, 2, 3, 3));
    ASSERT_FALSE(roi.isContinuous());
    EXPECT_EQ(op::fitLineImage(P, roi), op::fitLineImage(P, kK));
    EXPECT_EQ(op::fitLineImage(P, cv::Mat(kK)), op::fitLineImage(P, kK));
    EXPECT_EQ(op::fitLineImage(P, k32), op::fitLineImage(P, k32as64));
    EXPECT_EQ(op::lineImageConic(cv::Vec3d(0.1, 0.2, 0.9), roi),
              op::lineImageConic(cv::Vec3d(0.1, 0.2, 0.9), kK));
    double f, aspect, skew, f2, aspect2, skew2;
    cv::Point2d c, c2;
    op::decomposeCameraMatrix(roi, f, c, aspect, skew);
    op::decomposeCameraMatrix(kK, f2, c2, aspect2, skew2);
    EXPECT_EQ(f, f2);
    EXPECT_EQ(c, c2);
    EXPECT_EQ(aspect, aspect2);
    EXPECT_EQ(skew, skew2);
}

/// Each public function that takes a camera matrix, called with `K`.
std::vector<std::pair<std::string, std::function<void()>>> callsWithCameraMatrix(const cv::Mat& K)
{
    const cv::Mat P = canonicalPoints();
    std::vector<std::pair<std::string, std::function<void()>>> calls;
    calls.emplace_back("decomposeCameraMatrix", [=] {
        double f, a, s;
        cv::Point2d c;
        op::decomposeCameraMatrix(K, f, c, a, s);
    });
    calls.emplace_back("projectPoints", [=] {
        cv::Mat out;
        op::projectPoints(std::vector<cv::Vec3d>{{0, 0, 1}}, out, K);
    });
    calls.emplace_back("backprojectPoints", [=] {
        cv::Mat out;
        op::backprojectPoints(P, out, K);
    });
    calls.emplace_back("fitLineImage", [=] { op::fitLineImage(P, K); });
    calls.emplace_back("lineImageConic", [=] { op::lineImageConic(cv::Vec3d(0, 0, 1), K); });
    calls.emplace_back("lineImageNormal", [=] { op::lineImageNormal(cv::Matx33d::eye(), K); });
    calls.emplace_back("lineImageDistances",
                       [=] { op::lineImageDistances(P, cv::Vec3d(0, 0, 1), K); });
    calls.emplace_back("writeCameraFile",
                       [=] { op::writeCameraFile("/nonexistent-dir/never-written.yml", K); });
    calls.emplace_back("calibrateParacatadioptric", [=] {
        cv::Mat k = K.clone();
        op::calibrateParacatadioptric(std::vector<cv::Mat>{P, P, P}, k,
                                      op::CALIB_USE_INTRINSIC_GUESS | op::CALIB_FIX_ASPECT_RATIO |
                                              op::CALIB_FIX_SKEW);
    });
    calls.emplace_back("computeCramerRaoBound", [=] {
        cv::Mat sd;
        op::computeCramerRaoBound(std::vector<cv::Mat>{P, P, P}, K, 1, 0, sd);
    });
    return calls;
}

void expectEveryCallRefuses(const cv::Mat& K, const char* expected)
{
    for (const auto& call : callsWithCameraMatrix(K))
    {
        SCOPED_TRACE(call.first);
        expectErrorMentions(call.second, {call.first.c_str(), expected});
    }
}

TEST(Contracts, WrongSizeCameraMatrixIsRefusedNamingTheFunction)
{
    expectEveryCallRefuses(cv::Mat::eye(2, 3, CV_64F), "3x3");
    expectEveryCallRefuses(cv::Mat(cv::Matx33d(kK)).reshape(1, 1), "3x3");
    expectEveryCallRefuses(cv::Mat(), "3x3");
}

TEST(Contracts, IntegerOrMultiChannelCameraMatrixIsRefusedNamingTheFunction)
{
    cv::Mat k32s;
    cv::Mat(kK).convertTo(k32s, CV_32S);
    expectEveryCallRefuses(k32s, "CV_32F or CV_64F");
    expectEveryCallRefuses(cv::Mat(3, 3, CV_64FC2, cv::Scalar(1, 0)), "single-channel");
}

TEST(Contracts, NonFiniteCameraMatrixIsRefusedNamingTheFunction)
{
    for (const double bad : {kNaN, kInf, -kInf})
    {
        cv::Mat K(kK);
        K.at<double>(0, 2) = bad;
        expectEveryCallRefuses(K, "NaN or Inf");
    }
}

TEST(Contracts, SingularCameraMatrixIsRefusedNamingTheFunction)
{
    cv::Mat K(kK);
    K.at<double>(1, 1) = 0;
    expectEveryCallRefuses(K, "positive K(0,0) and K(1,1)");
    K = cv::Mat(kK);
    K.at<double>(2, 2) = 0;
    expectEveryCallRefuses(K, "last row (0, 0, 1)");
}

// ---------------------------------------------------------------------------------------------
// Calibration inputs

std::vector<cv::Mat> simulatedLines(cv::Mat& trueK)
{
    op::SimulationParams scene;
    scene.numLines = 6;
    scene.pointsPerLine = 10;
    scene.noiseSigma = 0.5;
    scene.seed = 11;
    std::vector<cv::Mat> lines;
    cv::Mat normals;
    op::simulateLineImages(scene, lines, trueK, normals);
    for (cv::Mat& m : lines)  // exact in float, so that float layouts hold the same numbers
    {
        m.convertTo(m, CV_32F);
        m.convertTo(m, CV_64F);
    }
    return lines;
}

TEST(Contracts, CalibrationGivesTheSameCameraForMixedLayoutsOfLineImages)
{
    cv::Mat trueK;
    const std::vector<cv::Mat> lines = simulatedLines(trueK);
    cv::Mat K0, sd0;
    const double rms0 = op::calibrateParacatadioptric(
            lines, K0, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW,
            cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0), sd0);
    // Each line image in another layout: float, 2-channel column and row, a ROI, a column of a
    // 2-channel matrix, every other row.
    std::vector<cv::Mat> mixed;
    for (size_t i = 0; i < lines.size(); ++i)
        mixed.push_back(acceptedLayouts(lines[i])[i % 7].points);
    cv::Mat K1, sd1;
    const double rms1 = op::calibrateParacatadioptric(
            mixed, K1, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW,
            cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0), sd1);
    EXPECT_EQ(rms1, rms0);
    expectSameMat(K1, K0);
    expectSameMat(sd1, sd0);

    std::vector<std::vector<cv::Point2f>> vectors;
    for (const cv::Mat& m : lines)
        vectors.push_back(asPoint2f(m));
    cv::Mat K2;
    EXPECT_EQ(op::calibrateParacatadioptric(vectors, K2, op::CALIB_FIX_ASPECT_RATIO |
                                                                 op::CALIB_FIX_SKEW,
                                            cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0)),
              rms0);
    expectSameMat(K2, K0);
}

TEST(Contracts, CalibrationWritesAFixedTypeFloatCameraMatrix)
{
    // A Matx33f cannot become CV_64F: K is written in its own type.
    cv::Mat trueK;
    const std::vector<cv::Mat> lines = simulatedLines(trueK);
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT, 20, 0);
    cv::Mat K64;
    const double rms64 = op::calibrateParacatadioptric(lines, K64, op::CALIB_FIX_ASPECT_RATIO |
                                                                           op::CALIB_FIX_SKEW,
                                                       criteria);
    cv::Matx33f K32;
    const double rms32 = op::calibrateParacatadioptric(lines, K32, op::CALIB_FIX_ASPECT_RATIO |
                                                                           op::CALIB_FIX_SKEW,
                                                       criteria);
    EXPECT_EQ(rms32, rms64);
    cv::Mat expected;
    K64.convertTo(expected, CV_32F);
    expectSameMat(cv::Mat(K32), expected);
}

TEST(Contracts, CramerRaoBoundIsTheSameForMixedLayouts)
{
    cv::Mat trueK;
    const std::vector<cv::Mat> lines = simulatedLines(trueK);
    std::vector<cv::Mat> mixed;
    for (size_t i = 0; i < lines.size(); ++i)
        mixed.push_back(acceptedLayouts(lines[i])[(i + 3) % 7].points);
    cv::Mat sd0, sd1;
    op::computeCramerRaoBound(lines, trueK, 1, 0, sd0);
    op::computeCramerRaoBound(mixed, trueK, 1, 0, sd1);
    expectSameMat(sd1, sd0);
}

TEST(Contracts, CalibrationRefusesABadLineImageNamingIt)
{
    cv::Mat trueK, K;
    std::vector<cv::Mat> lines = simulatedLines(trueK);
    lines[4] = cv::Mat(10, 2, CV_32S, cv::Scalar(3));
    expectErrorMentions([&] { op::calibrateParacatadioptric(lines, K); },
                        {"calibrateParacatadioptric", "line image 4", "CV_32F or CV_64F"});
    lines[4] = cv::Mat();
    expectErrorMentions([&] { op::calibrateParacatadioptric(lines, K); },
                        {"calibrateParacatadioptric", "line image 4", "0 points"});
    lines[4] = cv::Mat(2, 10, CV_64F, cv::Scalar(3));
    expectErrorMentions([&] { op::calibrateParacatadioptric(lines, K); },
                        {"line image 4", "Nx2"});
}

TEST(Contracts, CalibrationRefusesNoLineImagesOrASingleMatrix)
{
    cv::Mat K;
    expectErrorMentions([&] { op::calibrateParacatadioptric(std::vector<cv::Mat>(), K); },
                        {"calibrateParacatadioptric", "at least 3 line images", "got 0"});
    expectErrorMentions([&] { op::calibrateParacatadioptric(canonicalPoints(), K); },
                        {"calibrateParacatadioptric", "vector of point arrays"});
}

TEST(Contracts, SimulationRefusesAnAbsurdSceneBeforeAllocatingIt)
{
    op::SimulationParams scene;
    scene.numLines = 100000;
    scene.pointsPerLine = 100000;
    std::vector<cv::Mat> lines;
    cv::Mat K, normals;
    expectErrorMentions([&] { op::simulateLineImages(scene, lines, K, normals); },
                        {"simulateLineImages", "numLines x pointsPerLine", "100000 x 100000"});
}

TEST(Contracts, StdDeviationsOfWriteCameraFileMustHaveFiveValues)
{
    expectErrorMentions([] { op::writeCameraFile("/nonexistent-dir/x.yml", kK, cv::Size(),
                                                 -1, cv::Mat::ones(4, 1, CV_64F)); },
                        {"writeCameraFile", "5 elements"});
}

// ---------------------------------------------------------------------------------------------
// Unwarping

struct View
{
    cv::Mat K = cv::Mat(op::composeCameraMatrix(100, cv::Point2d(160, 120)));
    cv::Vec4d D{0.01, -0.002, 0.001, 0.0005};
    cv::Vec3d rvec{0.3, -0.5, 0.2};
    cv::Size size{48, 36};
    cv::Matx33d newK = op::perspectiveViewMatrix(cv::Size(48, 36), 100);

    cv::Mat maps(cv::InputArray K_, cv::InputArray D_, cv::InputArray R, cv::InputArray newK_) const
    {
        cv::Mat m1, m2;
        op::initUnwarpMaps(K_, D_, 1.0, R, newK_, size, CV_32FC2, m1, m2);
        return m1;
    }
    cv::Mat canonical() const { return maps(K, D, rvec, newK); }
};

TEST(Contracts, InitUnwarpMapsTakesDistortionInAnyLayout)
{
    const View v;
    const cv::Mat canonical = v.canonical();
    cv::Mat tall(4, 2, CV_64F, cv::Scalar(5));
    cv::Mat(v.D).copyTo(tall.col(1));
    ASSERT_FALSE(tall.col(1).isContinuous());
    const cv::Mat layouts[] = {cv::Mat(v.D), cv::Mat(v.D).t(), cv::Mat(v.D).reshape(4, 1),
                               tall.col(1)};
    for (const cv::Mat& D : layouts)
        expectSameMat(v.maps(v.K, D, v.rvec, v.newK), canonical);
}

TEST(Contracts, InitUnwarpMapsTakesARotationVectorInAnyLayout)
{
    const View v;
    const cv::Mat canonical = v.canonical();
    cv::Mat wide(3, 3, CV_64F, cv::Scalar(5));
    cv::Mat(v.rvec).copyTo(wide.col(2));
    ASSERT_FALSE(wide.col(2).isContinuous());
    const cv::Mat layouts[] = {cv::Mat(v.rvec).t(), cv::Mat(v.rvec).reshape(3, 1), wide.col(2)};
    for (const cv::Mat& R : layouts)
        expectSameMat(v.maps(v.K, v.D, R, v.newK), canonical);
}

TEST(Contracts, InitUnwarpMapsTakesMatricesThatAreViewsOfLargerOnes)
{
    const View v;
    cv::Matx33d R;
    cv::Rodrigues(v.rvec, R);
    const cv::Mat canonical = v.maps(v.K, v.D, R, v.newK);
    cv::Mat big(8, 8, CV_64F, cv::Scalar(2));
    v.K.copyTo(big(cv::Rect(0, 0, 3, 3)));
    cv::Mat(R).copyTo(big(cv::Rect(4, 0, 3, 3)));
    cv::Mat(v.newK).copyTo(big(cv::Rect(2, 4, 3, 3)));
    expectSameMat(v.maps(big(cv::Rect(0, 0, 3, 3)), v.D, big(cv::Rect(4, 0, 3, 3)),
                         big(cv::Rect(2, 4, 3, 3))),
                  canonical);
}

TEST(Contracts, InitUnwarpMapsRefusesBadMatricesNamingThem)
{
    const View v;
    cv::Mat K = v.K.clone();
    K.at<double>(0, 0) = kNaN;
    expectErrorMentions([&] { v.maps(K, v.D, v.rvec, v.newK); },
                        {"initUnwarpMaps", "camera matrix K", "NaN or Inf"});
    K = v.K.clone();
    K.at<double>(1, 1) = 0;
    expectErrorMentions([&] { v.maps(K, v.D, v.rvec, v.newK); }, {"initUnwarpMaps", "K(1,1)"});
    expectErrorMentions([&] { v.maps(cv::Mat::eye(4, 4, CV_64F), v.D, v.rvec, v.newK); },
                        {"initUnwarpMaps", "3x3", "4x4"});
    expectErrorMentions([&] { v.maps(v.K, cv::Mat::zeros(1, 5, CV_64F), v.rvec, v.newK); },
                        {"initUnwarpMaps", "(k1, k2, p1, p2)", "5 values"});
    expectErrorMentions([&] { v.maps(v.K, v.D, cv::Vec3d(kInf, 0, 0), v.newK); },
                        {"initUnwarpMaps", "R contains NaN or Inf"});
    expectErrorMentions([&] { v.maps(v.K, v.D, cv::Mat::eye(2, 2, CV_64F), v.newK); },
                        {"initUnwarpMaps", "R (3x3 or a 3-vector)"});
    expectErrorMentions([&] { v.maps(v.K, v.D, 2 * cv::Mat::eye(3, 3, CV_64F), v.newK); },
                        {"initUnwarpMaps", "rotation"});
    expectErrorMentions([&] { v.maps(v.K, v.D, v.rvec, cv::Mat::zeros(3, 3, CV_64F)); },
                        {"initUnwarpMaps", "newK must be invertible"});
    expectErrorMentions([&] { v.maps(v.K, v.D, cv::Mat(3, 1, CV_32S, cv::Scalar(0)), v.newK); },
                        {"initUnwarpMaps", "R must be CV_32F or CV_64F"});
}

TEST(Contracts, AbsurdViewSizesAreRefusedByEveryFunctionTakingOne)
{
    const View v;
    for (const cv::Size size : {cv::Size(100000, 100000), cv::Size(32768, 10),
                                cv::Size(10, 100000)})
    {
        SCOPED_TRACE(size);
        cv::Mat m1, m2;
        expectErrorMentions([&] {
            op::initUnwarpMaps(v.K, v.D, 1, v.rvec, v.newK, size, CV_16SC2, m1, m2);
        }, {"initUnwarpMaps", "sides in [1, 32767]"});
        EXPECT_TRUE(m1.empty());
        expectErrorMentions([&] {
            op::Unwarper::createView(v.K, v.D, 1, op::VIEW_PERSPECTIVE, v.newK, size,
                                     cv::Size(320, 240), CV_8UC3);
        }, {"Unwarper::createView", "sides in [1, 32767]"});
        expectErrorMentions([&] { op::perspectiveViewMatrix(size, 90); },
                            {"perspectiveViewMatrix", "sides in [1, 32767]"});
        expectErrorMentions([&] { op::panoramaViewMatrix(size, -60, 0); },
                            {"panoramaViewMatrix", "sides in [1, 32767]"});
    }
}

TEST(Contracts, InitUnwarpMapsRefusesMapsOfMoreThanTwoToThe27PixelsBeforeAllocating)
{
    // Within the sides but 4 to 8.6 GB of maps: refused, while a view of that size (computed
    // row by row) is not.
    const View v;
    for (const cv::Size size : {cv::Size(32767, 32767), cv::Size(20000, 8000)})
    {
        SCOPED_TRACE(size);
        cv::Mat m1, m2;
        expectErrorMentions([&] {
            op::initUnwarpMaps(v.K, v.D, 1, v.rvec, op::perspectiveViewMatrix(size, 90), size,
                               CV_32FC1, m1, m2);
        }, {"initUnwarpMaps", "the maps' size must have at most 134217728 pixels"});
        EXPECT_TRUE(m1.empty());
        EXPECT_NO_THROW(op::Unwarper::createView(v.K, v.D, 1, op::VIEW_PERSPECTIVE,
                                                 op::perspectiveViewMatrix(size, 90), size,
                                                 cv::Size(320, 240), CV_8UC3));
    }
}

TEST(Contracts, UnwarperTakesMapsThatAreViewsOfLargerOnes)
{
    const View v;
    const cv::Mat m = v.canonical();
    cv::Mat big(m.rows + 5, m.cols + 9, CV_32FC2, cv::Scalar(-1, -1));
    m.copyTo(big(cv::Rect(4, 3, m.cols, m.rows)));
    const cv::Mat roi = big(cv::Rect(4, 3, m.cols, m.rows));
    ASSERT_FALSE(roi.isContinuous());
    cv::Mat src(240, 320, CV_8UC3);
    cv::randu(src, 0, 256);
    cv::Mat a, b;
    op::Unwarper::create(m, cv::noArray(), src.size(), CV_8UC3)->apply(src, a);
    op::Unwarper::create(roi, cv::noArray(), src.size(), CV_8UC3)->apply(src, b);
    expectSameMat(b, a);
}

TEST(Contracts, UnwarperApplyTakesASourceThatIsAViewOfALargerImage)
{
    const View v;
    cv::Mat big(260, 350, CV_8UC3);
    cv::randu(big, 0, 256);
    const cv::Mat roi = big(cv::Rect(17, 11, 320, 240));
    const cv::Mat copy = roi.clone();
    for (const cv::Ptr<op::Unwarper>& u :
         {op::Unwarper::create(v.canonical(), cv::noArray(), copy.size(), CV_8UC3),
          op::Unwarper::createView(v.K, v.D, 1, op::VIEW_PERSPECTIVE, v.newK, v.size, copy.size(),
                                   CV_8UC3)})
    {
        cv::Mat a, b;
        u->apply(copy, a);
        u->apply(roi, b);
        expectSameMat(b, a);
    }
}

TEST(Contracts, UnwarperApplyRefusesASourceOfAnotherSizeOrType)
{
    const View v;
    const cv::Ptr<op::Unwarper> u =
            op::Unwarper::create(v.canonical(), cv::noArray(), cv::Size(320, 240), CV_8UC3);
    cv::Mat dst;
    expectErrorMentions([&] { u->apply(cv::Mat(240, 321, CV_8UC3), dst); },
                        {"Unwarper::apply", "320x240", "321x240"});
    expectErrorMentions([&] { u->apply(cv::Mat(240, 320, CV_8UC1), dst); },
                        {"Unwarper::apply", "CV_8UC3", "CV_8UC1"});
    expectErrorMentions([&] { u->apply(cv::Mat(240, 320, CV_16UC3), dst); },
                        {"Unwarper::apply", "CV_16UC3"});
    expectErrorMentions([&] { u->apply(cv::Mat(), dst); }, {"Unwarper::apply", "0x0"});
}

TEST(Contracts, UnwarperCreateRefusesMapsOfTheWrongTypes)
{
    const cv::Size src(320, 240);
    const cv::Mat f1(10, 12, CV_32FC1, cv::Scalar(1));
    expectErrorMentions([&] { op::Unwarper::create(cv::Mat(10, 12, CV_64FC2), cv::noArray(), src,
                                                   CV_8UC1); },
                        {"Unwarper::create", "CV_32FC1, CV_32FC2 or CV_16SC2", "CV_64FC2"});
    expectErrorMentions([&] { op::Unwarper::create(f1, cv::Mat(10, 12, CV_64FC1), src, CV_8UC1); },
                        {"Unwarper::create", "CV_32FC1 map2"});
    expectErrorMentions([&] { op::Unwarper::create(f1, cv::Mat(10, 11, CV_32FC1), src, CV_8UC1); },
                        {"Unwarper::create", "same size"});
    expectErrorMentions([&] { op::Unwarper::create(f1, f1, src, CV_16UC1); },
                        {"Unwarper::create", "CV_8UC1, CV_8UC3 or CV_8UC4"});
    expectErrorMentions([&] { op::Unwarper::create(cv::Mat(10, 12, CV_16SC2),
                                                   cv::Mat(10, 12, CV_32FC1), src, CV_8UC1); },
                        {"Unwarper::create", "CV_16UC1"});
}

TEST(Contracts, InitUnwarpMapsRefusesAnUnknownMapType)
{
    const View v;
    cv::Mat m1, m2;
    expectErrorMentions([&] {
        op::initUnwarpMaps(v.K, v.D, 1, v.rvec, v.newK, v.size, CV_16SC1, m1, m2);
    }, {"initUnwarpMaps", "m1type", "CV_16SC1"});
}

}  // namespace
