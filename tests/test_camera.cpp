// Tests of the camera model (camera.hpp): projection against cv::omnidir, back-projection,
// the Jacobian, the camera matrix and the camera file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/omnipara/camera.hpp>

#include "temp_dir.hpp"

namespace {

namespace op = cv::omnipara;

/// Double evaluations of the closed-form model (ours and cv::omnidir's) agree to a few hundred
/// ulps for the directions used here: the worst case is the cancellation in z + |X|, at most a
/// factor 1 / (1 + kMinCosZ) = 20 on eps. 1e-9 leaves a wide margin and still catches any
/// modelling error, which shows at 1e-3 or worse.
const double kRelTol = 1e-9;

/// Random directions stay this far (cos of the angle to +z) from the half axis behind the mirror,
/// where the projection goes to infinity.
const double kMinCosZ = -0.95;

struct Intrinsics
{
    double f;
    cv::Point2d center;
    double aspect;
    double skew;

    cv::Matx33d K() const { return op::composeCameraMatrix(f, center, aspect, skew); }
};

Intrinsics randomIntrinsics(cv::RNG& rng)
{
    return {rng.uniform(50.0, 500.0),
            cv::Point2d(rng.uniform(-500.0, 500.0), rng.uniform(-500.0, 500.0)),
            rng.uniform(0.8, 1.25), rng.uniform(-0.05, 0.05)};
}

/// A random direction with z / |X| >= kMinCosZ, scaled to a random length in [0.01, 100].
cv::Vec3d randomPoint(cv::RNG& rng)
{
    cv::Vec3d v;
    do
        v = cv::Vec3d(rng.gaussian(1), rng.gaussian(1), rng.gaussian(1));
    while (cv::norm(v) < 1e-3 || v[2] / cv::norm(v) < kMinCosZ);
    return v / cv::norm(v) * std::exp(rng.uniform(std::log(0.01), std::log(100.0)));
}

/// N random points as an Nx1 CV_64FC3 array.
cv::Mat randomPoints(cv::RNG& rng, int n)
{
    cv::Mat X(n, 1, CV_64FC3);
    for (int i = 0; i < n; ++i)
        X.at<cv::Vec3d>(i) = randomPoint(rng);
    return X;
}

/// cv::omnidir::projectPoints as the paracatadioptric camera: xi = 1, no distortion, no motion.
cv::Mat omnidirProject(const cv::Mat& points64FC3, const cv::Matx33d& K)
{
    cv::Mat pixels;
    cv::omnidir::projectPoints(points64FC3, pixels, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                               cv::Mat(K), 1.0, cv::Mat::zeros(1, 4, CV_64F));
    return pixels;
}

/// The scale against which a pixel's error is relative: its distance from the origin, or the
/// focal length when the pixel happens to be near the origin.
double pixelScale(const cv::Vec2d& pixel, double f)
{
    return std::max(cv::norm(pixel), f);
}

/// projectPoints of a single point, in double.
cv::Vec2d projectOne(const cv::Vec3d& X, const cv::Matx33d& K)
{
    cv::Mat pixel;
    op::projectPoints(cv::Mat(1, 1, CV_64FC3, cv::Scalar(X[0], X[1], X[2])), pixel, K);
    return pixel.at<cv::Vec2d>(0);
}

/// Checks projectPoints(points) against cv::omnidir on the same (double) values, pixel by
/// pixel; `floatUlps` > 0 is the allowance, in float ulps of the pixel scale, of a float result.
void expectAgreesWithOmnidir(const cv::Mat& points, const Intrinsics& in, double floatUlps = 0)
{
    cv::Mat points64FC3;
    points.reshape(3, static_cast<int>(points.total() * points.channels() / 3))
            .convertTo(points64FC3, CV_64F);
    const cv::Mat reference = omnidirProject(points64FC3, in.K());

    cv::Mat pixels;
    op::projectPoints(points, pixels, in.K());
    const int n = points64FC3.rows;
    ASSERT_EQ(pixels.type(), CV_MAKETYPE(points.depth(), 2));
    ASSERT_EQ(pixels.size(), cv::Size(1, n));
    cv::Mat pixels64;
    pixels.convertTo(pixels64, CV_64F);
    for (int i = 0; i < n; ++i)
    {
        const cv::Vec2d ref = reference.at<cv::Vec2d>(i);
        const double scale = pixelScale(ref, in.f);
        const double tol = kRelTol * scale + floatUlps * FLT_EPSILON * scale;
        EXPECT_LE(cv::norm(pixels64.at<cv::Vec2d>(i) - ref), tol)
                << "point " << points64FC3.at<cv::Vec3d>(i) << " f " << in.f << " center "
                << in.center << " aspect " << in.aspect << " skew " << in.skew;
    }
}

/// Removes the file on destruction; it lies in the running test's own directory.
struct TempFile
{
    std::string path;

    explicit TempFile(const std::string& extension)
        : path(omnipara_test::tempPath("camera" + extension))
    {
        std::remove(path.c_str());
    }
    ~TempFile() { std::remove(path.c_str()); }
};

/// A camera file written by hand with FileStorage, for the reader's error paths.
void writeHandMadeFile(const std::string& path, const std::string& model, bool withMatrix)
{
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "camera_model" << model;
    if (withMatrix)
        fs << "camera_matrix" << cv::Mat(op::composeCameraMatrix(300, cv::Point2d(320, 240)));
    fs << "f" << 300.0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// projectPoints

TEST(ProjectPoints, AgreesWithOmnidir)
{
    cv::RNG rng(1);
    for (int trial = 0; trial < 50; ++trial)
        expectAgreesWithOmnidir(randomPoints(rng, 200), randomIntrinsics(rng));
}

TEST(ProjectPoints, AgreesWithOmnidirForFloatPoints)
{
    cv::RNG rng(2);
    for (int trial = 0; trial < 50; ++trial)
    {
        cv::Mat points32;
        randomPoints(rng, 200).convertTo(points32, CV_32F);
        // The float points are exact in double too, so the only loss allowed is rounding the
        // pixel to float: half an ulp of its magnitude; we allow one ulp of the pixel scale.
        expectAgreesWithOmnidir(points32, randomIntrinsics(rng), 1.0);
    }
}

TEST(ProjectPoints, AcceptsNx3SingleChannelPoints)
{
    cv::RNG rng(3);
    const cv::Mat points = randomPoints(rng, 100).reshape(1);
    ASSERT_EQ(points.cols, 3);
    expectAgreesWithOmnidir(points, randomIntrinsics(rng));
    cv::Mat points32;
    points.convertTo(points32, CV_32F);
    expectAgreesWithOmnidir(points32, randomIntrinsics(rng), 1.0);  // as in the float test
}

TEST(ProjectPoints, ImagesOpticalAxisAtMirrorCenter)
{
    cv::RNG rng(4);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Intrinsics in = randomIntrinsics(rng);
        const cv::Vec2d pixel = projectOne(cv::Vec3d(0, 0, rng.uniform(0.1, 10.0)), in.K());
        // m = 0 exactly, so u = cx and v = cy with no rounding.
        EXPECT_EQ(pixel[0], in.center.x);
        EXPECT_EQ(pixel[1], in.center.y);
    }
}

TEST(ProjectPoints, ImagesHorizonOnCircleOfRadiusTwiceFocalLength)
{
    cv::RNG rng(5);
    for (int trial = 0; trial < 20; ++trial)
    {
        Intrinsics in = randomIntrinsics(rng);
        in.aspect = 1;
        in.skew = 0;
        const double theta = rng.uniform(0.0, 2 * CV_PI);
        const double length = rng.uniform(0.1, 10.0);
        const cv::Vec2d pixel = projectOne(
                cv::Vec3d(length * std::cos(theta), length * std::sin(theta), 0), in.K());
        const double d = cv::norm(pixel - cv::Vec2d(in.center.x, in.center.y));
        EXPECT_NEAR(d, 2 * in.f, kRelTol * 2 * in.f) << "theta " << theta;
    }
}

TEST(ProjectPoints, MarksPointsThatDoNotProjectWithNaNAndZeroMask)
{
    const std::vector<cv::Vec3d> X = {{1, 2, 3}, {0, 0, -1}, {0, 0, 0}, {0.3, -0.2, -0.1},
                                      {0, 0, -5}, {0, 1, 0}};
    const std::vector<bool> projects = {true, false, false, true, false, true};
    cv::Mat pixels, mask;
    ASSERT_NO_THROW(op::projectPoints(X, pixels, op::composeCameraMatrix(300, {320, 240}),
                                      cv::noArray(), 1.0, cv::noArray(), mask));
    ASSERT_EQ(mask.type(), CV_8U);
    ASSERT_EQ(mask.total(), X.size());
    for (size_t i = 0; i < X.size(); ++i)
    {
        SCOPED_TRACE(::testing::Message() << "point " << X[i]);
        const cv::Vec2d p = pixels.at<cv::Vec2d>(static_cast<int>(i));
        EXPECT_EQ(mask.at<uchar>(static_cast<int>(i)), projects[i] ? 255 : 0);
        EXPECT_EQ(std::isnan(p[0]), !projects[i]);
        EXPECT_EQ(std::isnan(p[1]), !projects[i]);
    }
}

TEST(ProjectPoints, JacobianMatchesCentralDifferences)
{
    cv::RNG rng(6);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Intrinsics in = randomIntrinsics(rng);
        const cv::Mat X = randomPoints(rng, 10);
        cv::Mat pixels, J;
        op::projectPoints(X, pixels, in.K(), cv::noArray(), 1.0, J);
        ASSERT_EQ(J.type(), CV_64F);
        ASSERT_EQ(J.size(), cv::Size(13, 2 * X.rows));
        for (int i = 0; i < X.rows; ++i)
        {
            const cv::Vec3d Xi = X.at<cv::Vec3d>(i);
            // The pixel as a function of (x, y, z, f, cx, cy, a, beta).
            const auto pixelAt = [&](const cv::Vec<double, 8>& q) {
                return projectOne(cv::Vec3d(q[0], q[1], q[2]),
                                  op::composeCameraMatrix(q[3], {q[4], q[5]}, q[6], q[7]));
            };
            const cv::Vec<double, 8> q0(Xi[0], Xi[1], Xi[2], in.f, in.center.x, in.center.y,
                                        in.aspect, in.skew);
            // Steps of 1e-6 of each parameter's natural scale: the truncation error (h^2) and
            // the rounding error (eps |u| / h) of central differences then stay below 1e-8 of
            // the derivatives, so 1e-6 relative separates them from a wrong derivative.
            const double rho = cv::norm(Xi);
            const cv::Vec<double, 8> scale(rho, rho, rho, in.f, in.f, in.f, in.aspect, 1);
            for (int k = 0; k < 8; ++k)
            {
                cv::Vec<double, 8> dq;
                dq[k] = 1e-6 * scale[k];
                const cv::Vec2d numeric = (pixelAt(q0 + dq) - pixelAt(q0 - dq)) / (2 * dq[k]);
                const cv::Vec2d analytic(J.at<double>(2 * i, k), J.at<double>(2 * i + 1, k));
                EXPECT_LE(cv::norm(analytic - numeric), 1e-6 * cv::norm(numeric))
                        << "column " << k << " point " << Xi << " analytic " << analytic
                        << " numeric " << numeric;
            }
        }
    }
}

TEST(ProjectPoints, ZeroesJacobianRowsOfPointsThatDoNotProject)
{
    const std::vector<cv::Vec3d> X = {{0, 0, -1}, {1, 2, 3}};
    cv::Mat pixels, J;
    op::projectPoints(X, pixels, op::composeCameraMatrix(300, {320, 240}), cv::noArray(), 1.0, J);
    ASSERT_EQ(J.size(), cv::Size(13, 4));
    EXPECT_EQ(cv::countNonZero(J.rowRange(0, 2)), 0);
    EXPECT_GT(cv::countNonZero(J.rowRange(2, 4)), 0);
}

TEST(ProjectPoints, RejectsBadPointArrays)
{
    const cv::Matx33d K = op::composeCameraMatrix(300, {320, 240});
    cv::Mat withNaN(4, 1, CV_64FC3, cv::Scalar(1, 2, 3));
    withNaN.at<cv::Vec3d>(2)[1] = std::numeric_limits<double>::quiet_NaN();
    cv::Mat withInf(4, 3, CV_32F, cv::Scalar(1));
    withInf.at<float>(1, 2) = std::numeric_limits<float>::infinity();
    const std::vector<std::pair<const char*, cv::Mat>> bad = {
            {"Nx1 two-channel", cv::Mat(4, 1, CV_64FC2, cv::Scalar(1, 2))},
            {"Nx1 four-channel", cv::Mat(4, 1, CV_64FC4, cv::Scalar(1, 2, 3, 4))},
            {"Nx2 single-channel", cv::Mat(4, 2, CV_64F, cv::Scalar(1))},
            {"Nx4 single-channel", cv::Mat(4, 4, CV_64F, cv::Scalar(1))},
            {"CV_8UC3", cv::Mat(4, 1, CV_8UC3, cv::Scalar(1, 2, 3))},
            {"CV_32SC3", cv::Mat(4, 1, CV_32SC3, cv::Scalar(1, 2, 3))},
            {"NaN", withNaN},
            {"Inf", withInf}};
    for (const auto& [what, points] : bad)
    {
        cv::Mat pixels;
        EXPECT_THROW(op::projectPoints(points, pixels, K), cv::Exception) << what;
    }
}

// ---------------------------------------------------------------------------------------------
// backprojectPoints

TEST(BackprojectPoints, InvertsProjectPoints)
{
    cv::RNG rng(7);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Intrinsics in = randomIntrinsics(rng);
        const cv::Mat X = randomPoints(rng, 100);
        cv::Mat pixels, rays;
        op::projectPoints(X, pixels, in.K());
        op::backprojectPoints(pixels, rays, in.K());
        ASSERT_EQ(rays.type(), CV_64FC3);
        ASSERT_EQ(rays.size(), cv::Size(1, X.rows));
        for (int i = 0; i < X.rows; ++i)
        {
            const cv::Vec3d direction = X.at<cv::Vec3d>(i) / cv::norm(X.at<cv::Vec3d>(i));
            // Unit vectors: the rounding of the pixel (eps of up to ~1e4 px) maps to ~1e-15.
            EXPECT_LE(cv::norm(rays.at<cv::Vec3d>(i) - direction), kRelTol) << direction;
        }
    }
}

TEST(BackprojectPoints, IsInvertedByProjectPoints)
{
    cv::RNG rng(8);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Intrinsics in = randomIntrinsics(rng);
        // Pixels within 10 f of the mirror center: |m| <= ~5, rays with z >= -0.93.
        cv::Mat pixels(100, 1, CV_64FC2);
        for (int i = 0; i < pixels.rows; ++i)
            pixels.at<cv::Vec2d>(i) = cv::Vec2d(in.center.x, in.center.y) +
                                      cv::Vec2d(rng.uniform(-7.0, 7.0), rng.uniform(-7.0, 7.0)) * in.f;
        cv::Mat rays, reprojected;
        op::backprojectPoints(pixels, rays, in.K());
        op::projectPoints(rays, reprojected, in.K());
        for (int i = 0; i < pixels.rows; ++i)
        {
            const cv::Vec2d p = pixels.at<cv::Vec2d>(i);
            EXPECT_LE(cv::norm(reprojected.at<cv::Vec2d>(i) - p), kRelTol * pixelScale(p, in.f))
                    << p;
        }
    }
}

TEST(BackprojectPoints, ReturnsUnitRaysOfTheInputDepth)
{
    const cv::Matx33d K = op::composeCameraMatrix(200, {10, -30}, 1.1, 0.02);
    const cv::Mat pixels = (cv::Mat_<float>(3, 2) << 0, 0, 400, -300, -1000, 2000);
    cv::Mat rays;
    op::backprojectPoints(pixels, rays, K);
    ASSERT_EQ(rays.type(), CV_32FC3);
    ASSERT_EQ(rays.size(), cv::Size(1, 3));
    for (int i = 0; i < rays.rows; ++i)
        EXPECT_NEAR(cv::norm(rays.at<cv::Vec3f>(i)), 1.0, 4 * FLT_EPSILON);  // float rounding
}

TEST(BackprojectPoints, RejectsBadPointArrays)
{
    const cv::Matx33d K = op::composeCameraMatrix(300, {320, 240});
    cv::Mat withNaN(4, 2, CV_64F, cv::Scalar(1));
    withNaN.at<double>(3, 0) = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::pair<const char*, cv::Mat>> bad = {
            {"Nx1 three-channel", cv::Mat(4, 1, CV_64FC3, cv::Scalar(1, 2, 3))},
            {"Nx3 single-channel", cv::Mat(4, 3, CV_64F, cv::Scalar(1))},
            {"CV_8UC2", cv::Mat(4, 1, CV_8UC2, cv::Scalar(1, 2))},
            {"NaN", withNaN}};
    for (const auto& [what, points] : bad)
    {
        cv::Mat rays;
        EXPECT_THROW(op::backprojectPoints(points, rays, K), cv::Exception) << what;
    }
}

// ---------------------------------------------------------------------------------------------
// composeCameraMatrix and decomposeCameraMatrix

TEST(ComposeCameraMatrix, FollowsEquationTwo)
{
    const double f = 250, a = 1.21, beta = 0.03;  // alpha = sqrt(a) = 1.1
    const cv::Matx33d K = op::composeCameraMatrix(f, {-40, 75}, a, beta);
    const cv::Matx33d expected(2 * f * 1.1, 2 * f * beta, -40,
                               0, 2 * f / 1.1, 75,
                               0, 0, 1);
    // sqrt(1.21) is 1.1 to an ulp, so each entry is within a few ulps.
    EXPECT_LE(cv::norm(K - expected, cv::NORM_INF), 1e-15 * cv::norm(expected, cv::NORM_INF));
    EXPECT_EQ(K(1, 0), 0);
    EXPECT_EQ(K(2, 0), 0);
    EXPECT_EQ(K(2, 1), 0);
    EXPECT_EQ(K(2, 2), 1);
}

TEST(DecomposeCameraMatrix, InvertsComposeCameraMatrix)
{
    cv::RNG rng(9);
    for (int trial = 0; trial < 50; ++trial)
    {
        const Intrinsics in = randomIntrinsics(rng);
        double f, aspect, skew;
        cv::Point2d center;
        op::decomposeCameraMatrix(in.K(), f, center, aspect, skew);
        // A square root, a product and a quotient: a few ulps.
        EXPECT_NEAR(f, in.f, 1e-14 * in.f);
        EXPECT_EQ(center, in.center);
        EXPECT_NEAR(aspect, in.aspect, 1e-14 * in.aspect);
        EXPECT_NEAR(skew, in.skew, 1e-14);
    }
}

TEST(DecomposeCameraMatrix, AcceptsFloatMatrix)
{
    const Intrinsics in{321.5, {-12.25, 480.5}, 0.9, -0.02};
    cv::Mat K32;
    cv::Mat(in.K()).convertTo(K32, CV_32F);
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(K32, f, center, aspect, skew);
    // The entries were rounded to float: relative FLT_EPSILON / 2 each, a few for the results.
    EXPECT_NEAR(f, in.f, 2 * FLT_EPSILON * in.f);
    EXPECT_EQ(center, in.center);  // exactly representable in float
    EXPECT_NEAR(aspect, in.aspect, 2 * FLT_EPSILON * in.aspect);
    EXPECT_NEAR(skew, in.skew, 2 * FLT_EPSILON * std::abs(in.skew));
}

TEST(DecomposeCameraMatrix, RejectsMalformedMatrix)
{
    const cv::Mat good(op::composeCameraMatrix(300, {320, 240}, 1.1, 0.01));
    const auto modified = [&](int r, int c, double value) {
        cv::Mat K = good.clone();
        K.at<double>(r, c) = value;
        return K;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::pair<const char*, cv::Mat>> bad = {
            {"2x2", good(cv::Rect(0, 0, 2, 2)).clone()},
            {"3x4", cv::Mat::eye(3, 4, CV_64F)},
            {"4x4", cv::Mat::eye(4, 4, CV_64F)},
            {"CV_32S", cv::Mat::eye(3, 3, CV_32S)},
            {"K(1,0) != 0", modified(1, 0, 1e-3)},
            {"K(2,0) != 0", modified(2, 0, 1)},
            {"K(2,1) != 0", modified(2, 1, 1)},
            {"K(2,2) != 1", modified(2, 2, 2)},
            {"negative K(0,0)", modified(0, 0, -600)},
            {"negative K(1,1)", modified(1, 1, -600)},
            {"zero K(0,0)", modified(0, 0, 0)},
            {"NaN K(0,2)", modified(0, 2, nan)},
            {"NaN K(0,0)", modified(0, 0, nan)}};
    for (const auto& [what, K] : bad)
    {
        double f, aspect, skew;
        cv::Point2d center;
        EXPECT_THROW(op::decomposeCameraMatrix(K, f, center, aspect, skew), cv::Exception)
                << what;
        cv::Mat pixels;
        EXPECT_THROW(op::projectPoints(std::vector<cv::Vec3d>{{0, 0, 1}}, pixels, K),
                     cv::Exception)
                << what;
    }
}

TEST(ComposeCameraMatrix, RejectsNonPositiveFocalLengthOrAspect)
{
    EXPECT_THROW(op::composeCameraMatrix(0, {0, 0}), cv::Exception);
    EXPECT_THROW(op::composeCameraMatrix(-100, {0, 0}), cv::Exception);
    EXPECT_THROW(op::composeCameraMatrix(100, {0, 0}, 0), cv::Exception);
    EXPECT_THROW(op::composeCameraMatrix(100, {0, 0}, -1), cv::Exception);
}

// ---------------------------------------------------------------------------------------------
// rayDistance

TEST(RayDistance, IsZeroForOneCameraAndTheShiftForAMovedCenter)
{
    const cv::Matx33d K = op::composeCameraMatrix(148.6, cv::Point2d(643.9, 520.8));
    const cv::Vec4d D(-0.064, 0.0042, 0.00076, -0.00047);
    EXPECT_EQ(op::rayDistance(K, D, 1, K, D, 1), 0);
    // A moved center moves every ray by the same offset, distorted or not.
    const cv::Matx33d moved = op::composeCameraMatrix(148.6, cv::Point2d(646.9, 524.8));
    EXPECT_NEAR(op::rayDistance(K, D, 1, moved, D, 1), 5, 1e-9);
    EXPECT_NEAR(op::rayDistance(K, cv::noArray(), 1, moved, cv::noArray(), 1, 0, 180), 5, 1e-9);
}

TEST(RayDistance, IsTheRmsOverTheDirectionsOfItsRange)
{
    // Without distortion a ray theta off the axis lands 2 f tan(theta / 2) from the center, so
    // two focal lengths put it 2 (f2 - f1) tan(theta / 2) apart, at every azimuth: the RMS over
    // whole degrees of the range. A range in radians or a wrong step gives another number.
    const cv::Point2d center(320, 240);
    const double f1 = 150, f2 = 153;
    for (const cv::Vec2d& range : {cv::Vec2d(30, 95), cv::Vec2d(0, 60), cv::Vec2d(45, 45)})
    {
        double sum2 = 0;
        int count = 0;
        for (int theta = static_cast<int>(range[0]); theta <= range[1]; ++theta, ++count)
            sum2 += std::pow(2 * (f2 - f1) * std::tan(theta * CV_PI / 360), 2);
        EXPECT_NEAR(op::rayDistance(op::composeCameraMatrix(f1, center), cv::noArray(), 1,
                                    op::composeCameraMatrix(f2, center), cv::noArray(), 1,
                                    range[0], range[1]),
                    std::sqrt(sum2 / count), 1e-9)
                << range;
    }
}

TEST(RayDistance, CoversEveryAzimuth)
{
    // Cameras whose centers and radial distortions differ put the rays apart by amounts that
    // depend on the azimuth (the radial change points outwards, the center's shift one way):
    // the distance is the RMS over the whole grid of its documentation, every degree off the
    // axis from 30 to 95 and every 2 degrees of azimuth from 0 to 358, and half the azimuths
    // give another number.
    const cv::Matx33d Ka = op::composeCameraMatrix(148.6, cv::Point2d(643.9, 520.8));
    const cv::Matx33d Kb = op::composeCameraMatrix(148.6, cv::Point2d(643.9, 522.8));
    const cv::Vec4d Da(-0.064, 0.0042, 0.0, 0.0), Db(-0.054, 0.0042, 0.0, 0.0);
    std::vector<cv::Vec3d> rays[2];  // azimuths below and above 180 degrees
    for (int theta = 30; theta <= 95; ++theta)
        for (int phi = 0; phi < 360; phi += 2)
        {
            const double t = theta * CV_PI / 180, p = phi * CV_PI / 180;
            rays[phi >= 180].emplace_back(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p),
                                          std::cos(t));
        }
    double half2[2];
    for (int h = 0; h < 2; ++h)
    {
        std::vector<cv::Point2d> a, b;
        op::projectPoints(rays[h], a, Ka, Da);
        op::projectPoints(rays[h], b, Kb, Db);
        half2[h] = 0;
        for (size_t i = 0; i < a.size(); ++i)
            half2[h] += std::pow(cv::norm(a[i] - b[i]), 2) / a.size();
    }
    ASSERT_EQ(rays[0].size(), rays[1].size());
    const double whole = std::sqrt((half2[0] + half2[1]) / 2);
    EXPECT_NEAR(op::rayDistance(Ka, Da, 1, Kb, Db, 1), whole, 1e-9);
    EXPECT_GT(std::abs(std::sqrt(half2[0]) - whole), 1e-3) << "the halves must differ";
}

TEST(RayDistance, RefusesBadAnglesAndCameras)
{
    const cv::Matx33d K = op::composeCameraMatrix(150, cv::Point2d(320, 240));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const cv::Vec2d& range : {cv::Vec2d(95, 30), cv::Vec2d(-1, 30), cv::Vec2d(30, 181),
                                  cv::Vec2d(nan, 95), cv::Vec2d(30, nan)})
        EXPECT_THROW(op::rayDistance(K, cv::noArray(), 1, K, cv::noArray(), 1, range[0], range[1]),
                     cv::Exception)
                << range;
    EXPECT_THROW(op::rayDistance(cv::Matx33d::zeros(), cv::noArray(), 1, K, cv::noArray(), 1),
                 cv::Exception);
    EXPECT_THROW(op::rayDistance(K, cv::Mat::zeros(1, 3, CV_64F), 1, K, cv::noArray(), 1),
                 cv::Exception);
    // xi = 0.5 projects no ray beyond acos(-1/2) = 120 degrees off the axis (z + xi |X| <= 0):
    // none from 150 to 180.
    EXPECT_THROW(op::rayDistance(K, cv::noArray(), 0.5, K, cv::noArray(), 0.5, 150, 180),
                 cv::Exception);
}

// ---------------------------------------------------------------------------------------------
// writeCameraFile and readCameraFile

TEST(CameraFile, RoundTripsThroughYamlAndJson)
{
    const cv::Matx33d K = op::composeCameraMatrix(287.123456789, {311.5, 244.25}, 1.0123, -0.0042);
    for (const char* extension : {".yml", ".json"})
    {
        SCOPED_TRACE(extension);
        const TempFile file(extension);
        op::writeCameraFile(file.path, K, cv::Size(640, 480), 0.37);
        cv::Mat read;
        cv::Size size;
        op::readCameraFile(file.path, read, size);
        ASSERT_EQ(read.type(), CV_64F);
        ASSERT_EQ(read.size(), cv::Size(3, 3));
        // FileStorage prints doubles with 17 significant digits, which round-trips exactly.
        EXPECT_EQ(cv::norm(read - cv::Mat(K), cv::NORM_INF), 0);
        EXPECT_EQ(size, cv::Size(640, 480));
    }
}

TEST(CameraFile, HoldsTheDocumentedKeys)
{
    const double f = 287.5, cx = 311.5, cy = 244.25, aspect = 1.0123, skew = -0.0042;
    const cv::Matx33d K = op::composeCameraMatrix(f, {cx, cy}, aspect, skew);
    const TempFile file(".yml");
    op::writeCameraFile(file.path, K, cv::Size(640, 480), 0.37);

    cv::FileStorage fs(file.path, cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    EXPECT_EQ(static_cast<std::string>(fs["camera_model"]), "paracatadioptric");
    EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
    EXPECT_EQ(static_cast<int>(fs["image_height"]), 480);
    cv::Mat matrix, distortion;
    fs["camera_matrix"] >> matrix;
    ASSERT_EQ(matrix.size(), cv::Size(3, 3));
    EXPECT_EQ(cv::norm(matrix - cv::Mat(K), cv::NORM_INF), 0);  // 17 digits: exact
    // The scalars come from decomposing K: a few ulps.
    EXPECT_NEAR(static_cast<double>(fs["f"]), f, 1e-14 * f);
    EXPECT_EQ(static_cast<double>(fs["cx"]), cx);
    EXPECT_EQ(static_cast<double>(fs["cy"]), cy);
    EXPECT_NEAR(static_cast<double>(fs["aspect_ratio"]), aspect, 1e-14 * aspect);
    EXPECT_NEAR(static_cast<double>(fs["skew"]), skew, 1e-14);
    EXPECT_EQ(static_cast<double>(fs["rms"]), 0.37);
    EXPECT_EQ(static_cast<double>(fs["xi"]), 1.0);
    fs["distortion_coefficients"] >> distortion;
    EXPECT_EQ(distortion.total(), 4u);
    EXPECT_EQ(cv::countNonZero(distortion), 0);
}

TEST(CameraFile, OmitsImageSizeAndRmsWhenNotGiven)
{
    const TempFile file(".json");
    op::writeCameraFile(file.path, op::composeCameraMatrix(300, {320, 240}));
    {
        cv::FileStorage fs(file.path, cv::FileStorage::READ);
        ASSERT_TRUE(fs.isOpened());
        EXPECT_TRUE(fs["image_width"].empty());
        EXPECT_TRUE(fs["image_height"].empty());
        EXPECT_TRUE(fs["rms"].empty());
    }
    cv::Mat K;
    cv::Size size(1, 1);
    op::readCameraFile(file.path, K, size);
    EXPECT_EQ(size, cv::Size());
}

TEST(CameraFile, ReadingMissingFileThrows)
{
    const TempFile file(".yml");  // removed on construction
    cv::Mat K;
    cv::Size size;
    EXPECT_THROW(op::readCameraFile(file.path, K, size), cv::Exception);
}

TEST(CameraFile, ReadsHandMadeFileWithModelAndMatrix)
{
    // The control for the two tests below: only the key they change makes them throw.
    const TempFile file(".yml");
    writeHandMadeFile(file.path, "paracatadioptric", true);
    cv::Mat K;
    cv::Size size;
    ASSERT_NO_THROW(op::readCameraFile(file.path, K, size));
    EXPECT_EQ(cv::norm(K - cv::Mat(op::composeCameraMatrix(300, {320, 240})), cv::NORM_INF), 0);
}

TEST(CameraFile, ReadingOtherCameraModelThrows)
{
    const TempFile file(".yml");
    writeHandMadeFile(file.path, "pinhole", true);
    cv::Mat K;
    cv::Size size;
    EXPECT_THROW(op::readCameraFile(file.path, K, size), cv::Exception);
}

TEST(CameraFile, ReadingFileWithoutCameraMatrixThrows)
{
    const TempFile file(".yml");
    writeHandMadeFile(file.path, "paracatadioptric", false);
    cv::Mat K;
    cv::Size size;
    EXPECT_THROW(op::readCameraFile(file.path, K, size), cv::Exception);
}
