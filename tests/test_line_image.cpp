// Tests of circle fitting and line images (line_image.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara/camera.hpp>
#include <opencv2/omnipara/line_image.hpp>

namespace {

namespace op = cv::omnipara;

/// Noise-free data is exact up to the rounding of its coordinates (eps times their magnitude);
/// each computation below amplifies that by at most a few hundred for the geometries used, so
/// 1e-9 relative leaves a wide margin and still catches any error of the method itself.
const double kRelTol = 1e-9;

const int kMethods[] = {op::CIRCLE_FIT_ALGEBRAIC, op::CIRCLE_FIT_HYPER};

const char* methodName(int method)
{
    return method == op::CIRCLE_FIT_ALGEBRAIC ? "CIRCLE_FIT_ALGEBRAIC" : "CIRCLE_FIT_HYPER";
}

/// n points evenly spaced over an arc of `span` radians from angle t0, as Nx2 CV_64F.
cv::Mat arcPoints(const cv::Point2d& center, double radius, double t0, double span, int n)
{
    cv::Mat points(n, 2, CV_64F);
    for (int i = 0; i < n; ++i)
    {
        const double t = t0 + span * i / (n - 1);
        points.at<double>(i, 0) = center.x + radius * std::cos(t);
        points.at<double>(i, 1) = center.y + radius * std::sin(t);
    }
    return points;
}

/// Checks the documented normalisation D^2 + E^2 - 4AF = 1, A >= 0.
void expectNormalised(const cv::Vec4d& c)
{
    EXPECT_GE(c[0], 0);
    // The terms are O((|center| / r)^2) at most 1e3 here: rounding leaves ~1e-13.
    EXPECT_NEAR(c[1] * c[1] + c[2] * c[2] - 4 * c[0] * c[3], 1.0, kRelTol);
}

/// Checks that `c` is the circle of the given center and radius, to `tolerance` relative to
/// the radius.
void expectCircle(const cv::Vec4d& c, const cv::Point2d& center, double radius,
                  double tolerance = kRelTol)
{
    expectNormalised(c);
    ASSERT_GT(c[0], 0);
    const cv::Point2d fitCenter(-c[1] / (2 * c[0]), -c[2] / (2 * c[0]));
    // Relative to the radius before the norm, whose squares would overflow at 1e300.
    EXPECT_LE(cv::norm((fitCenter - center) / radius), tolerance) << "center " << fitCenter;
    EXPECT_NEAR(1 / (2 * c[0]), radius, tolerance * radius);
}

/// Points exactly on the line through p0 with direction (cos phi, sin phi), offsets t given.
cv::Mat linePoints(const cv::Point2d& p0, double phi, const std::vector<double>& t)
{
    cv::Mat points(static_cast<int>(t.size()), 2, CV_64F);
    for (int i = 0; i < points.rows; ++i)
    {
        points.at<double>(i, 0) = p0.x + t[i] * std::cos(phi);
        points.at<double>(i, 1) = p0.y + t[i] * std::sin(phi);
    }
    return points;
}

/// The largest |A |p|^2 + D p_x + E p_y + F| over the points: the distance to first order.
double maxResidual(const cv::Vec4d& c, const cv::Mat& points)
{
    double worst = 0;
    for (int i = 0; i < points.rows; ++i)
    {
        const double x = points.at<double>(i, 0), y = points.at<double>(i, 1);
        worst = std::max(worst, std::abs(c[0] * (x * x + y * y) + c[1] * x + c[2] * y + c[3]));
    }
    return worst;
}

/// Mean and standard error of the mean.
std::pair<double, double> meanAndStandardError(const std::vector<double>& x)
{
    double sum = 0, sum2 = 0;
    for (double v : x)
        sum += v;
    const double mean = sum / x.size();
    for (double v : x)
        sum2 += (v - mean) * (v - mean);
    return {mean, std::sqrt(sum2 / (x.size() - 1) / x.size())};
}

/// Random intrinsics as for test_camera.cpp; aspect 1 and skew 0 unless `general`.
cv::Matx33d randomCameraMatrix(cv::RNG& rng, bool general)
{
    const double f = rng.uniform(50.0, 500.0);
    const cv::Point2d center(rng.uniform(-500.0, 500.0), rng.uniform(-500.0, 500.0));
    return general ? op::composeCameraMatrix(f, center, rng.uniform(0.8, 1.25),
                                             rng.uniform(-0.05, 0.05))
                   : op::composeCameraMatrix(f, center);
}

cv::Vec3d randomUnitNormal(cv::RNG& rng)
{
    const cv::Vec3d n(rng.gaussian(1), rng.gaussian(1), rng.gaussian(1));
    return n / cv::norm(n);
}

/// The normal with n_z >= 0, the sign the functions return.
cv::Vec3d canonical(const cv::Vec3d& n)
{
    return n[2] < 0 ? -n : n;
}

/// `count` pixels (Nx1 CV_64FC2) of the image of the line whose plane has unit normal n: rays
/// at random angles on the great circle orthogonal to n, kept at z >= -0.9 so that none is
/// near the half axis behind the mirror, projected with projectPoints.
cv::Mat lineImagePoints(const cv::Vec3d& n, const cv::Matx33d& K, cv::RNG& rng, int count)
{
    const cv::Vec3d helper = std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0);
    const cv::Vec3d e1 = cv::normalize(n.cross(helper));
    const cv::Vec3d e2 = n.cross(e1);
    std::vector<cv::Vec3d> rays;
    while (static_cast<int>(rays.size()) < count)
    {
        const double t = rng.uniform(0.0, 2 * CV_PI);
        const cv::Vec3d ray = std::cos(t) * e1 + std::sin(t) * e2;
        if (ray[2] >= -0.9)
            rays.push_back(ray);
    }
    cv::Mat pixels;
    op::projectPoints(rays, pixels, K);
    return pixels;
}

/// The largest pixel coordinate magnitude, the scale of the rounding errors in pixels.
double pixelScale(const cv::Mat& pixels)
{
    return cv::norm(pixels, cv::NORM_INF);
}

/// The line image of n as a circle (aspect 1, skew 0): center c + 2f n_xy / n_z, radius 2f / |n_z|.
std::pair<cv::Point2d, double> lineImageCircle(const cv::Vec3d& n, const cv::Matx33d& K)
{
    const double twoF = K(0, 0);
    return {cv::Point2d(K(0, 2) + twoF * n[0] / n[2], K(1, 2) + twoF * n[1] / n[2]),
            twoF / std::abs(n[2])};
}

/// A random unit normal with |n_z| >= minNz.
cv::Vec3d randomNormalWithNzAtLeast(cv::RNG& rng, double minNz)
{
    cv::Vec3d n;
    do
        n = randomUnitNormal(rng);
    while (std::abs(n[2]) < minNz);
    return n;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// fitCircle

TEST(FitCircle, RecoversExactCircle)
{
    cv::RNG rng(1);
    for (int trial = 0; trial < 20; ++trial)
    {
        const cv::Point2d center(rng.uniform(-300.0, 300.0), rng.uniform(-300.0, 300.0));
        const double radius = rng.uniform(10.0, 500.0);
        const cv::Mat points = arcPoints(center, radius, rng.uniform(0.0, 2 * CV_PI),
                                         rng.uniform(0.5, 2 * CV_PI), 12);
        for (int method : kMethods)
        {
            SCOPED_TRACE(methodName(method));
            expectCircle(op::fitCircle(points, method), center, radius);
        }
    }
}

TEST(FitCircle, RecoversTheCircleThroughThreePoints)
{
    // The minimum: three points determine the circle exactly, for both fits.
    const cv::Point2d center(120, -40);
    const cv::Mat points = arcPoints(center, 75, 0.2, 1.5, 3);
    for (int method : kMethods)
    {
        SCOPED_TRACE(methodName(method));
        expectCircle(op::fitCircle(points, method), center, 75);
    }
}

TEST(FitCircle, RecoversExactCircleFarFromOrigin)
{
    const cv::Point2d center(1e4, -1e4);
    for (double radius : {20.0, 300.0})
    {
        const cv::Mat points = arcPoints(center, radius, 0.3, 2.0, 15);
        for (int method : kMethods)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << " radius " << radius);
            expectCircle(op::fitCircle(points, method), center, radius);
        }
    }
}

TEST(FitCircle, RecoversTheCircleAtTheEndsOfTheDoubleRange)
{
    // The squares of the spread underflow at 1e-300 and overflow at 1e300: the frame of the
    // fit must still be found, and the circle given back in the coordinates of the points.
    for (double scale : {1e-300, 1e300})
    {
        const cv::Point2d center(3 * scale, -4 * scale);
        const double radius = 2 * scale;
        const cv::Mat points = arcPoints(center, radius, 0.3, 2.0, 15);
        for (int method : kMethods)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << " scale " << scale);
            expectCircle(op::fitCircle(points, method), center, radius);
        }
    }
}

TEST(FitCircle, RecoversCircleFromPointsWithTinyNoise)
{
    // Noise of 1e-9 of the radius moves the fit by about that much: 1e-6 is 1000 times more.
    const double noise = 1e-9, tolerance = 1e-6;
    const cv::Point2d center(300, -100);
    const double radius = 200;
    for (int seed = 1; seed <= 20; ++seed)
    {
        cv::RNG rng(seed);
        cv::Mat points = arcPoints(center, radius, rng.uniform(0.0, 2 * CV_PI), 2 * CV_PI * 0.95, 20);
        cv::Mat perturbation(points.size(), CV_64F);
        rng.fill(perturbation, cv::RNG::NORMAL, 0, noise * radius);
        points += perturbation;
        for (int method : kMethods)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << " seed " << seed);
            expectCircle(op::fitCircle(points, method), center, radius, tolerance);
        }
    }
}

TEST(FitCircle, AcceptsFloatAndTwoChannelLayouts)
{
    // Integer points of the circle of center (3, -2) and radius 5: exact in float too.
    const std::vector<cv::Point2f> points = {{8, -2}, {-2, -2}, {3, 3}, {6, 2}, {7, -5}, {0, -6}};
    const cv::Mat nx2 = cv::Mat(points).reshape(1);
    cv::Mat nx2Double, oneByN;
    nx2.convertTo(nx2Double, CV_64F);
    cv::Mat(points).reshape(2, 1).convertTo(oneByN, CV_64F);
    for (int method : kMethods)
    {
        SCOPED_TRACE(methodName(method));
        for (const cv::Mat& input : {cv::Mat(points), nx2, nx2Double, oneByN})
            expectCircle(op::fitCircle(input, method), {3, -2}, 5);
    }
}

TEST(FitCircle, ReturnsLineForExactlyCollinearPoints)
{
    // Coordinates that are exact in double: the points lie on the lines exactly.
    const std::vector<std::pair<cv::Mat, cv::Vec2d>> lines = {
            {(cv::Mat_<double>(5, 2) << -4, 1, -2, 2, 0, 3, 2, 4, 6, 6), cv::Vec2d(-1, 2)},
            {(cv::Mat_<double>(4, 2) << 7, -3, 7, 0, 7, 2.5, 7, 40), cv::Vec2d(1, 0)},
            {(cv::Mat_<double>(4, 2) << 1e4, -1e4, 1e4 + 1, -1e4 + 2, 1e4 + 3, -1e4 + 6,
              1e4 + 8, -1e4 + 16), cv::Vec2d(2, -1)}};
    for (const auto& [points, normal] : lines)
        for (int method : kMethods)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << " normal " << normal);
            const cv::Vec4d c = op::fitCircle(points, method);
            EXPECT_EQ(c[0], 0);
            // Unit normal (D, E) parallel to the line's, and every point on the line.
            EXPECT_NEAR(std::abs(c[1] * normal[0] + c[2] * normal[1]) / cv::norm(normal), 1.0,
                        kRelTol);
            EXPECT_LE(maxResidual(c, points), kRelTol * cv::norm(points, cv::NORM_INF));
        }
}

TEST(FitCircle, ReturnsLineOrHugeCircleForNearlyCollinearPoints)
{
    // Points within delta of a line through p0, spread over 2L: no circle through them has a
    // sagitta above 2 delta, so its radius is at least L^2 / (4 delta) (we require 1/100 of it);
    // and the fit stays within a few delta of the points (we allow 10).
    const double delta = 1e-7, L = 100;
    for (int seed = 1; seed <= 20; ++seed)
    {
        cv::RNG rng(seed);
        std::vector<double> t(12);
        for (double& ti : t)
            ti = rng.uniform(-L, L);
        const double phi = rng.uniform(0.0, CV_PI);
        cv::Mat points = linePoints({rng.uniform(-500.0, 500.0), rng.uniform(-500.0, 500.0)}, phi, t);
        for (int i = 0; i < points.rows; ++i)
        {
            const double offset = rng.uniform(-delta, delta);
            points.at<double>(i, 0) -= offset * std::sin(phi);
            points.at<double>(i, 1) += offset * std::cos(phi);
        }
        for (int method : kMethods)
        {
            SCOPED_TRACE(::testing::Message() << methodName(method) << " seed " << seed);
            cv::Vec4d c;
            ASSERT_NO_THROW(c = op::fitCircle(points, method));
            expectNormalised(c);
            if (c[0] != 0)
            {
                EXPECT_GT(1 / (2 * c[0]), 0.01 * L * L / (4 * delta)) << c;
            }
            EXPECT_LE(maxResidual(c, points), 10 * delta) << c;
        }
    }
}

TEST(FitCircle, AlgebraicFitShrinksShortArcsAndHyperFitDoesNot)
{
    // 30 degree arcs of radius 200 with 20 points and unit noise, many independent draws.
    const double radius = 200, sigma = 1;
    const int trials = 1000, n = 20;
    std::vector<double> algebraic, hyper;
    for (int seed = 1; seed <= trials; ++seed)
    {
        cv::RNG rng(seed);
        cv::Mat points = arcPoints({300, -100}, radius, rng.uniform(0.0, 2 * CV_PI), CV_PI / 6, n);
        cv::Mat noise(points.size(), CV_64F);
        rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
        points += noise;
        const cv::Vec4d a = op::fitCircle(points, op::CIRCLE_FIT_ALGEBRAIC);
        const cv::Vec4d h = op::fitCircle(points, op::CIRCLE_FIT_HYPER);
        ASSERT_GT(a[0], 0);
        ASSERT_GT(h[0], 0);
        algebraic.push_back(1 / (2 * a[0]));
        hyper.push_back(1 / (2 * h[0]));
    }
    const auto [meanA, seA] = meanAndStandardError(algebraic);
    const auto [meanH, seH] = meanAndStandardError(hyper);
    // Four standard errors: a chance below 1e-4 that chance alone decides either verdict.
    const double k = 4;
    EXPECT_LT(meanA + k * seA, radius) << "algebraic mean " << meanA << " +- " << seA;
    EXPECT_LT(std::abs(meanH - radius) + k * std::hypot(seA, seH), radius - meanA)
            << "hyper mean " << meanH << " +- " << seH << ", algebraic mean " << meanA
            << " +- " << seA;
}

TEST(FitCircle, RejectsBadInput)
{
    cv::Mat withNaN = arcPoints({0, 0}, 10, 0, 2, 5);
    withNaN.at<double>(2, 1) = std::numeric_limits<double>::quiet_NaN();
    cv::Mat withInf = arcPoints({0, 0}, 10, 0, 2, 5);
    withInf.at<double>(0, 0) = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<const char*, cv::Mat>> bad = {
            {"two points", arcPoints({0, 0}, 10, 0, 2, 2)},
            {"all points equal", cv::Mat(5, 2, CV_64F, cv::Scalar(3))},
            {"NaN", withNaN},
            {"Inf", withInf},
            {"three channels", cv::Mat(5, 1, CV_64FC3, cv::Scalar(1, 2, 3))},
            {"CV_8U", cv::Mat(5, 2, CV_8U, cv::Scalar(1))}};
    for (int method : kMethods)
        for (const auto& [what, points] : bad)
            EXPECT_THROW(op::fitCircle(points, method), cv::Exception)
                    << what << " " << methodName(method);
    EXPECT_THROW(op::fitCircle(arcPoints({0, 0}, 10, 0, 2, 5), 7), cv::Exception);
}

// ---------------------------------------------------------------------------------------------
// fitLineImage

TEST(FitLineImage, RecoversPlaneNormalFromExactPoints)
{
    cv::RNG rng(2);
    for (bool general : {false, true})
        for (int trial = 0; trial < 20; ++trial)
        {
            SCOPED_TRACE(::testing::Message() << (general ? "aspect and skew" : "square pixels")
                                              << " trial " << trial);
            const cv::Matx33d K = randomCameraMatrix(rng, general);
            const cv::Vec3d n = randomUnitNormal(rng);
            const cv::Vec3d fit = op::fitLineImage(lineImagePoints(n, K, rng, 30), K);
            EXPECT_LE(cv::norm(fit - canonical(n)), kRelTol) << "n " << n << " fit " << fit;
        }
}

TEST(FitLineImage, ReturnsNormalWithNonNegativeZ)
{
    cv::RNG rng(3);
    const cv::Matx33d K = randomCameraMatrix(rng, true);
    const cv::Vec3d n = -randomNormalWithNzAtLeast(rng, 0.3);
    ASSERT_LT(n[2], 0);
    const cv::Vec3d fit = op::fitLineImage(lineImagePoints(n, K, rng, 30), K);
    EXPECT_GT(fit[2], 0);
    EXPECT_LE(cv::norm(fit + n), kRelTol) << fit;
}

TEST(FitLineImage, RecoversStraightLineImageThroughCenter)
{
    cv::RNG rng(4);
    for (bool general : {false, true})
        for (int trial = 0; trial < 10; ++trial)
        {
            const cv::Matx33d K = randomCameraMatrix(rng, general);
            const double phi = rng.uniform(0.0, 2 * CV_PI);
            const cv::Vec3d n(std::cos(phi), std::sin(phi), 0);
            const cv::Vec3d fit = op::fitLineImage(lineImagePoints(n, K, rng, 30), K);
            // n_z = 0: both signs satisfy n_z >= 0.
            EXPECT_GE(fit[2], 0);
            EXPECT_LE(std::min(cv::norm(fit - n), cv::norm(fit + n)), kRelTol)
                    << "n " << n << " fit " << fit;
        }
}

TEST(FitLineImage, RecoversNormalFromTwoPoints)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {300, 200}, 1.1, 0.02);
    const std::vector<cv::Vec3d> rays = {{0.6, 0.0, 0.8}, {0.0, -0.28, 0.96}};
    cv::Mat pixels;
    op::projectPoints(rays, pixels, K);
    const cv::Vec3d n = canonical(cv::normalize(rays[0].cross(rays[1])));
    EXPECT_LE(cv::norm(op::fitLineImage(pixels, K) - n), kRelTol);
}

TEST(FitLineImage, RejectsBadInput)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {300, 200});
    cv::Mat withNaN = arcPoints({300, 200}, 100, 0, 2, 5);
    withNaN.at<double>(1, 0) = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::pair<const char*, cv::Mat>> bad = {
            {"one point", (cv::Mat_<double>(1, 2) << 310, 220)},
            {"all points equal", cv::Mat(4, 2, CV_64F, cv::Scalar(310))},
            {"NaN", withNaN}};
    for (const auto& [what, points] : bad)
        EXPECT_THROW(op::fitLineImage(points, K), cv::Exception) << what;
}

// ---------------------------------------------------------------------------------------------
// lineImageConic and lineImageNormal

TEST(LineImageConic, VanishesOnProjectedPointsOfTheLine)
{
    cv::RNG rng(5);
    for (int trial = 0; trial < 40; ++trial)
    {
        const cv::Matx33d K = randomCameraMatrix(rng, true);
        const cv::Vec3d n = randomUnitNormal(rng);
        const cv::Matx33d C = op::lineImageConic(n, K);
        // Symmetric with unit Frobenius norm, as documented.
        EXPECT_NEAR(cv::norm(C), 1.0, 1e-14);  // a few ulps of a 9-term sum
        EXPECT_LE(cv::norm(C - C.t()), 1e-15);
        const cv::Mat pixels = lineImagePoints(n, K, rng, 20);
        for (int i = 0; i < pixels.rows; ++i)
        {
            const cv::Vec2d q = pixels.at<cv::Vec2d>(i);
            const cv::Vec3d qh(q[0], q[1], 1);
            // |C| = 1, so the relative residual is q~^T C q~ / |q~|^2.
            EXPECT_LE(std::abs(qh.dot(C * qh)), kRelTol * qh.dot(qh)) << "n " << n << " q " << q;
        }
    }
}

TEST(LineImageConic, IsCircleSatisfyingEquationThreeForSquarePixels)
{
    cv::RNG rng(6);
    for (int trial = 0; trial < 40; ++trial)
    {
        const cv::Matx33d K = randomCameraMatrix(rng, false);
        const double f = K(0, 0) / 2;
        // |n_z| >= 0.2 keeps r^2 - d^2 from cancelling by more than 1 / n_z^2 = 25.
        const cv::Vec3d n = randomNormalWithNzAtLeast(rng, 0.2);
        const cv::Matx33d C = op::lineImageConic(n, K);
        EXPECT_NEAR(C(0, 0), C(1, 1), kRelTol * std::abs(C(0, 0)));
        EXPECT_NEAR(C(0, 1), 0, kRelTol * std::abs(C(0, 0)));
        const cv::Point2d center(-C(0, 2) / C(0, 0), -C(1, 2) / C(0, 0));
        const double r2 = center.dot(center) - C(2, 2) / C(0, 0);
        const cv::Point2d mirrorCenter(K(0, 2), K(1, 2));
        const double d2 = (center - mirrorCenter).dot(center - mirrorCenter);
        EXPECT_NEAR(r2 - d2, 4 * f * f, kRelTol * 4 * f * f) << "n " << n;
        // And it is the circle of the paper: center c + 2f n_xy / n_z, radius 2f / |n_z|.
        const auto [expectedCenter, expectedRadius] = lineImageCircle(n, K);
        EXPECT_LE(cv::norm(center - expectedCenter), kRelTol * expectedRadius);
        EXPECT_NEAR(std::sqrt(r2), expectedRadius, kRelTol * expectedRadius);
    }
}

TEST(LineImageConic, IsStraightLineThroughCenterForHorizontalNormal)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {300, 200}, 1.1, 0.02);
    const cv::Matx33d C = op::lineImageConic(cv::Vec3d(0.6, -0.8, 0), K);
    // Unit norm, so absolute tolerances are relative ones; rounding leaves a few ulps.
    EXPECT_LE(cv::norm(C.get_minor<2, 2>(0, 0)), 1e-15);
    const cv::Vec3d center(K(0, 2), K(1, 2), 1);
    EXPECT_LE(std::abs(center.dot(C * center)), kRelTol * center.dot(center));
}

TEST(LineImageNormal, InvertsLineImageConic)
{
    cv::RNG rng(7);
    for (int trial = 0; trial < 40; ++trial)
    {
        const cv::Matx33d K = randomCameraMatrix(rng, trial % 2 == 1);
        const cv::Vec3d n = randomUnitNormal(rng);
        const cv::Vec3d back = op::lineImageNormal(op::lineImageConic(n, K), K);
        EXPECT_LE(cv::norm(back - canonical(n)), kRelTol) << "n " << n << " back " << back;
    }
}

TEST(LineImageNormal, IgnoresScaleAndSignOfConic)
{
    cv::RNG rng(8);
    const cv::Matx33d K = randomCameraMatrix(rng, true);
    const cv::Vec3d n = randomUnitNormal(rng);
    const cv::Matx33d C = op::lineImageConic(n, K);
    for (double scale : {-1.0, 1e-6, -3e5})
        EXPECT_LE(cv::norm(op::lineImageNormal(scale * C, K) - canonical(n)), kRelTol) << scale;
}

TEST(LineImageConic, RejectsZeroNormal)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {300, 200});
    EXPECT_THROW(op::lineImageConic(cv::Vec3d(0, 0, 0), K), cv::Exception);
    EXPECT_THROW(op::lineImageConic(cv::Vec3d(std::numeric_limits<double>::quiet_NaN(), 0, 1), K),
                 cv::Exception);
}

// ---------------------------------------------------------------------------------------------
// lineImageDistances

TEST(LineImageDistances, AreZeroOnTheLineImage)
{
    cv::RNG rng(9);
    for (int trial = 0; trial < 40; ++trial)
    {
        const cv::Matx33d K = randomCameraMatrix(rng, trial % 2 == 1);
        const cv::Vec3d n = randomUnitNormal(rng);
        const cv::Mat pixels = lineImagePoints(n, K, rng, 20);
        cv::Mat distances;
        const double rms = op::lineImageDistances(pixels, n, K, cv::noArray(), 1.0, distances);
        ASSERT_EQ(distances.type(), CV_64F);
        ASSERT_EQ(distances.size(), cv::Size(1, pixels.rows));
        // Pixel distances: relative to the magnitude of the pixel coordinates.
        const double tolerance = kRelTol * pixelScale(pixels);
        EXPECT_LE(cv::norm(distances, cv::NORM_INF), tolerance) << "n " << n;
        EXPECT_LE(rms, tolerance);
    }
}

TEST(LineImageDistances, AreExactSignedRadialOffsetsForSquarePixels)
{
    cv::RNG rng(10);
    for (int trial = 0; trial < 20; ++trial)
    {
        const cv::Matx33d K = randomCameraMatrix(rng, false);
        const cv::Vec3d n = randomNormalWithNzAtLeast(rng, 0.2);
        const auto [center, radius] = lineImageCircle(n, K);
        // Offsets inside (negative) and outside (positive), small and large: the distance is
        // exact, not only to first order. (Not at the center itself, where the radial
        // direction is undefined.)
        const std::vector<double> deltas = {-0.9 * radius, -0.5 * radius, -3, -1e-3, 0,
                                            1e-3,          3,             radius, 4 * radius};
        cv::Mat pixels(static_cast<int>(deltas.size()), 1, CV_64FC2);
        for (int i = 0; i < pixels.rows; ++i)
        {
            const double t = rng.uniform(0.0, 2 * CV_PI);
            pixels.at<cv::Vec2d>(i) = cv::Vec2d(center.x, center.y) +
                                      (radius + deltas[i]) * cv::Vec2d(std::cos(t), std::sin(t));
        }
        cv::Mat distances;
        op::lineImageDistances(pixels, n, K, cv::noArray(), 1.0, distances);
        for (int i = 0; i < pixels.rows; ++i)
            EXPECT_NEAR(distances.at<double>(i), deltas[i], kRelTol * radius)
                    << "delta " << deltas[i] << " radius " << radius;
    }
}

TEST(LineImageDistances, DoNotDependOnSignOfNormal)
{
    cv::RNG rng(11);
    const cv::Matx33d K = randomCameraMatrix(rng, true);
    const cv::Vec3d n = randomNormalWithNzAtLeast(rng, 0.2);
    cv::Mat pixels(10, 2, CV_64F);
    rng.fill(pixels, cv::RNG::UNIFORM, -1000, 1000);
    cv::Mat plus, minus;
    op::lineImageDistances(pixels, n, K, cv::noArray(), 1.0, plus);
    op::lineImageDistances(pixels, -n, K, cv::noArray(), 1.0, minus);
    EXPECT_LE(cv::norm(plus - minus, cv::NORM_INF), kRelTol * cv::norm(plus, cv::NORM_INF));
}

TEST(LineImageDistances, ReturnsRootMeanSquareOfDistances)
{
    const cv::Matx33d K = op::composeCameraMatrix(200, {320, 240});
    const cv::Vec3d n(0.36, 0.48, 0.8);
    const auto [center, radius] = lineImageCircle(n, K);
    const std::vector<double> deltas = {2, -1, 0.5, 4};
    std::vector<cv::Point2d> pixels;
    double sum2 = 0;
    for (size_t i = 0; i < deltas.size(); ++i)
    {
        const double t = 0.7 * i;
        pixels.push_back(center + (radius + deltas[i]) * cv::Point2d(std::cos(t), std::sin(t)));
        sum2 += deltas[i] * deltas[i];
    }
    cv::Mat distances;
    const double rms = op::lineImageDistances(pixels, n, K, cv::noArray(), 1.0, distances);
    EXPECT_NEAR(rms, std::sqrt(cv::norm(distances, cv::NORM_L2SQR) / distances.total()),
                1e-15 * rms);  // the same sum, to rounding
    EXPECT_NEAR(rms, std::sqrt(sum2 / deltas.size()), kRelTol * radius);
}

TEST(LineImageDistances, RejectsZeroNormal)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {300, 200});
    const cv::Mat pixels = arcPoints({300, 200}, 100, 0, 2, 5);
    EXPECT_THROW(op::lineImageDistances(pixels, cv::Vec3d(0, 0, 0), K), cv::Exception);
}
