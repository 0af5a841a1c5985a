// Tests of the unified model in projectPoints and backprojectPoints (camera.hpp): a free xi and
// the lens distortion (k1, k2, p1, p2) of cv::omnidir, against cv::omnidir::projectPoints, the
// Jacobian's 13 columns against central differences, back-projection against projection, and
// line-image fitting and distances through distortion and xi.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/omnipara/camera.hpp>
#include <opencv2/omnipara/line_image.hpp>

namespace {

namespace op = cv::omnipara;

/// A camera of the unified model: K from (f, center, aspect, skew), D and xi.
struct Camera
{
    cv::Matx33d K;
    cv::Vec4d D;
    double xi;
    double f;
};

/// Random cameras like real devices: xi within 0.15 of 1, distortion of up to a few percent at
/// the horizon (|m| = 1), aspect and skew near 1 and 0. Up to 105 degrees off the axis (|m| up
/// to 1.63) the distortion stays one-to-one: d(r (1 + k1 r^2 + k2 r^4))/dr >= 0.16.
Camera randomCamera(cv::RNG& rng)
{
    Camera c;
    c.f = rng.uniform(100.0, 400.0);
    c.K = op::composeCameraMatrix(c.f, {rng.uniform(200.0, 800.0), rng.uniform(200.0, 600.0)},
                                  rng.uniform(0.9, 1.1), rng.uniform(-0.02, 0.02));
    c.D = cv::Vec4d(rng.uniform(-0.06, 0.06), rng.uniform(-0.01, 0.01),
                    rng.uniform(-0.003, 0.003), rng.uniform(-0.003, 0.003));
    c.xi = rng.uniform(0.85, 1.15);
    return c;
}

/// A random direction at most maxAngle (radians) from the mirror axis +z.
cv::Vec3d randomDirection(cv::RNG& rng, double maxAngle)
{
    const double theta = rng.uniform(0.0, maxAngle), phi = rng.uniform(0.0, 2 * CV_PI);
    return cv::Vec3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                     std::cos(theta));
}

/// Directions up to 105 degrees off the axis, where the cameras above are one-to-one.
cv::Mat randomDirections(cv::RNG& rng, int n)
{
    cv::Mat X(n, 1, CV_64FC3);
    for (int i = 0; i < n; ++i)
        X.at<cv::Vec3d>(i) = randomDirection(rng, 105 * CV_PI / 180) * rng.uniform(0.1, 10.0);
    return X;
}

cv::Vec2d projectOne(const cv::Vec3d& X, const cv::Matx33d& K, const cv::Vec4d& D, double xi)
{
    cv::Mat pixel;
    op::projectPoints(cv::Mat(1, 1, CV_64FC3, cv::Scalar(X[0], X[1], X[2])), pixel, K, D, xi);
    return pixel.at<cv::Vec2d>(0);
}

}  // namespace

TEST(UnifiedModel, ProjectionAgreesWithOmnidir)
{
    cv::RNG rng(11);
    for (int trial = 0; trial < 50; ++trial)
    {
        const Camera c = randomCamera(rng);
        const cv::Mat X = randomDirections(rng, 200);
        cv::Mat ours, reference;
        op::projectPoints(X, ours, c.K, c.D, c.xi);
        cv::omnidir::projectPoints(X, reference, cv::Vec3d::all(0), cv::Vec3d::all(0),
                                   cv::Mat(c.K), c.xi, cv::Mat(c.D));
        for (int i = 0; i < X.rows; ++i)
            EXPECT_LE(cv::norm(ours.at<cv::Vec2d>(i) - reference.at<cv::Vec2d>(i)), 1e-9 * c.f)
                    << "point " << X.at<cv::Vec3d>(i) << " D " << c.D << " xi " << c.xi;
    }
}

TEST(UnifiedModel, DistortionAndXiChangeTheProjection)
{
    // The parameters are not ignored: each of them alone moves an off-axis point.
    const cv::Matx33d K = op::composeCameraMatrix(200, {500, 400});
    const cv::Vec3d X(0.6, -0.5, 0.2);
    const cv::Vec2d ideal = projectOne(X, K, cv::Vec4d::all(0), 1.0);
    for (int k = 0; k < 5; ++k)
    {
        cv::Vec4d D = cv::Vec4d::all(0);
        double xi = 1;
        if (k < 4)
            D[k] = 0.01;
        else
            xi = 1.01;
        EXPECT_GT(cv::norm(projectOne(X, K, D, xi) - ideal), 0.1) << "parameter " << k;
    }
}

TEST(UnifiedModel, JacobianMatchesCentralDifferences)
{
    cv::RNG rng(12);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Camera c = randomCamera(rng);
        double f, aspect, skew;
        cv::Point2d center;
        op::decomposeCameraMatrix(c.K, f, center, aspect, skew);
        const cv::Mat X = randomDirections(rng, 10);
        cv::Mat pixels, J;
        op::projectPoints(X, pixels, c.K, c.D, c.xi, J);
        ASSERT_EQ(J.type(), CV_64F);
        ASSERT_EQ(J.size(), cv::Size(13, 2 * X.rows));
        using Vec13 = std::array<double, 13>;
        // The pixel as a function of (x, y, z, f, cx, cy, a, beta, xi, k1, k2, p1, p2).
        const auto pixelAt = [](const Vec13& q) {
            return projectOne(cv::Vec3d(q[0], q[1], q[2]),
                              op::composeCameraMatrix(q[3], {q[4], q[5]}, q[6], q[7]),
                              cv::Vec4d(q[9], q[10], q[11], q[12]), q[8]);
        };
        for (int i = 0; i < X.rows; ++i)
        {
            const cv::Vec3d Xi = X.at<cv::Vec3d>(i);
            const Vec13 q0 = {Xi[0], Xi[1], Xi[2], f, center.x, center.y, aspect, skew, c.xi,
                              c.D[0], c.D[1], c.D[2], c.D[3]};
            // Steps of 1e-6 of each parameter's natural scale (see test_camera.cpp), except for
            // the distortion: the pixel is linear in (k1, k2, p1, p2), so central differences
            // are exact at any step, and a step of 0.01 keeps the rounding error small.
            const double rho = cv::norm(Xi);
            const Vec13 scale = {rho, rho, rho, f, f, f, aspect, 1, 1, 1e4, 1e4, 1e4, 1e4};
            for (int k = 0; k < 13; ++k)
            {
                const double h = 1e-6 * scale[k];
                Vec13 plus = q0, minus = q0;
                plus[k] += h;
                minus[k] -= h;
                const cv::Vec2d numeric = (pixelAt(plus) - pixelAt(minus)) / (2 * h);
                const cv::Vec2d analytic(J.at<double>(2 * i, k), J.at<double>(2 * i + 1, k));
                EXPECT_LE(cv::norm(analytic - numeric), 1e-6 * std::max(cv::norm(numeric), 1e-3))
                        << "column " << k << " point " << Xi << " analytic " << analytic
                        << " numeric " << numeric;
            }
        }
    }
}

TEST(UnifiedModel, BackprojectionInvertsProjection)
{
    cv::RNG rng(13);
    for (int trial = 0; trial < 30; ++trial)
    {
        const Camera c = randomCamera(rng);
        const cv::Mat X = randomDirections(rng, 100);
        cv::Mat pixels, rays, reprojected;
        op::projectPoints(X, pixels, c.K, c.D, c.xi);
        op::backprojectPoints(pixels, rays, c.K, c.D, c.xi);
        op::projectPoints(rays, reprojected, c.K, c.D, c.xi);
        for (int i = 0; i < X.rows; ++i)
        {
            const cv::Vec3d direction = X.at<cv::Vec3d>(i) / cv::norm(X.at<cv::Vec3d>(i));
            EXPECT_LE(cv::norm(rays.at<cv::Vec3d>(i) - direction), 1e-9)
                    << direction << " D " << c.D << " xi " << c.xi;
            EXPECT_LE(cv::norm(reprojected.at<cv::Vec2d>(i) - pixels.at<cv::Vec2d>(i)), 1e-9 * c.f);
        }
    }
}

TEST(UnifiedModel, PixelsThatDoNotBackprojectGetNaN)
{
    const cv::Matx33d K = op::composeCameraMatrix(100, {0, 0});
    cv::Mat rays;
    // Strong barrel distortion folds over at |m| = 1 / sqrt(3 |k1|) = 1.83: farther distorted
    // points have no inverse.
    op::backprojectPoints(std::vector<cv::Vec2d>{{100, 0}, {2000, 0}}, rays, K,
                          cv::Vec4d(-0.1, 0, 0, 0), 1.0);
    EXPECT_TRUE(cv::checkRange(rays.row(0)));
    EXPECT_TRUE(std::isnan(rays.at<cv::Vec3d>(1)[0]));
    // xi = 2: the sphere's outline images at |m| = 1 / sqrt(xi^2 - 1) = 0.577.
    op::backprojectPoints(std::vector<cv::Vec2d>{{100, 0}, {250, 0}}, rays, K, cv::noArray(), 2.0);
    EXPECT_TRUE(cv::checkRange(rays.row(0)));
    EXPECT_TRUE(std::isnan(rays.at<cv::Vec3d>(1)[0]));
}

TEST(UnifiedModel, DefaultsAreTheIdealParacatadioptricCamera)
{
    cv::RNG rng(14);
    const cv::Matx33d K = op::composeCameraMatrix(250, {400, 300}, 1.05, 0.01);
    const cv::Mat X = randomDirections(rng, 50);
    cv::Mat byDefault, explicitIdeal, withEmptyD;
    op::projectPoints(X, byDefault, K);
    op::projectPoints(X, explicitIdeal, K, cv::Vec4d::all(0), 1.0);
    op::projectPoints(X, withEmptyD, K, cv::Mat(), 1.0);
    EXPECT_EQ(cv::norm(byDefault, explicitIdeal, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(byDefault, withEmptyD, cv::NORM_INF), 0);
}

TEST(UnifiedModel, AcceptsDistortionInEveryLayout)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {400, 300});
    const cv::Vec3d X(0.3, 0.4, 0.5);
    const cv::Vec4d D(0.02, -0.01, 0.001, -0.002);
    const cv::Vec2d reference = projectOne(X, K, D, 0.9);
    cv::Mat wide(4, 3, CV_64F, cv::Scalar(7));
    cv::Mat(D).copyTo(wide.col(1));
    cv::Mat asFloat;
    cv::Mat(D).convertTo(asFloat, CV_32F);
    const std::vector<std::pair<const char*, cv::Mat>> layouts = {
            {"1x4", cv::Mat(D).t()},
            {"4x1", cv::Mat(D)},
            {"1x1 4-channel", cv::Mat(1, 1, CV_64FC4, cv::Scalar(D[0], D[1], D[2], D[3]))},
            {"2x2", cv::Mat(D).reshape(1, 2)},
            {"column of a wider matrix", wide.col(1)},
            {"CV_32F", asFloat}};
    for (const auto& [what, d] : layouts)
    {
        const double tol = d.depth() == CV_32F ? 1e-4 : 1e-12;  // D rounded to float
        cv::Mat pixel;
        op::projectPoints(cv::Mat(1, 1, CV_64FC3, cv::Scalar(X[0], X[1], X[2])), pixel, K, d, 0.9);
        EXPECT_LE(cv::norm(pixel.at<cv::Vec2d>(0) - reference), tol) << what;
    }
}

TEST(UnifiedModel, RejectsBadDistortionAndXi)
{
    const cv::Matx33d K = op::composeCameraMatrix(250, {400, 300});
    const std::vector<cv::Vec3d> X = {{0, 0, 1}};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<cv::Mat, double>> bad = {
            {cv::Mat(1, 5, CV_64F, cv::Scalar(0)), 1.0},
            {cv::Mat(1, 3, CV_64F, cv::Scalar(0)), 1.0},
            {cv::Mat(1, 4, CV_8U, cv::Scalar(0)), 1.0},
            {(cv::Mat_<double>(1, 4) << 0, nan, 0, 0), 1.0},
            {(cv::Mat_<double>(1, 4) << 0, 0, inf, 0), 1.0},
            {cv::Mat(), -0.1},
            {cv::Mat(), nan},
            {cv::Mat(), inf}};
    for (const auto& [D, xi] : bad)
    {
        cv::Mat pixels, rays;
        for (int which = 0; which < 2; ++which)
        {
            const std::string caller = which == 0 ? "projectPoints" : "backprojectPoints";
            try
            {
                if (which == 0)
                    op::projectPoints(X, pixels, K, D, xi);
                else
                    op::backprojectPoints(std::vector<cv::Vec2d>{{1, 2}}, rays, K, D, xi);
                ADD_FAILURE() << caller << " accepted D " << D << " xi " << xi;
            }
            catch (const cv::Exception& e)
            {
                const std::string message = e.what();
                EXPECT_NE(message.find(caller), std::string::npos) << message;
                EXPECT_TRUE(message.find(D.empty() ? "xi" : "distortion") != std::string::npos)
                        << message;
            }
        }
    }
}

namespace {

/// Noise-free pixels of the line whose plane has unit normal n: rays at angles over an arc of
/// `arc` radians in the plane, starting at the ray closest to the mirror axis.
std::vector<cv::Vec2d> linePixels(const Camera& c, const cv::Vec3d& n, double arc, int count)
{
    cv::Vec3d e1 = cv::Vec3d(0, 0, 1) - n[2] * n;
    e1 /= cv::norm(e1);
    const cv::Vec3d e2 = n.cross(e1);
    std::vector<cv::Vec3d> rays;
    for (int j = 0; j < count; ++j)
    {
        const double t = arc * (j / (count - 1.0) - 0.5);
        rays.push_back(std::cos(t) * e1 + std::sin(t) * e2);
    }
    cv::Mat pixels;
    op::projectPoints(rays, pixels, c.K, c.D, c.xi);
    return std::vector<cv::Vec2d>(pixels.begin<cv::Vec2d>(), pixels.end<cv::Vec2d>());
}

}  // namespace

TEST(UnifiedModel, FitLineImageRecoversThePlaneThroughDistortionAndXi)
{
    cv::RNG rng(15);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Camera c = randomCamera(rng);
        cv::Vec3d n = randomDirection(rng, 80 * CV_PI / 180);  // planes that cross the view
        const std::vector<cv::Vec2d> pixels = linePixels(c, n, 2.0, 30);
        const cv::Vec3d fitted = op::fitLineImage(pixels, c.K, c.D, c.xi);
        EXPECT_LE(cv::norm(fitted - n), 1e-9) << "D " << c.D << " xi " << c.xi;
        EXPECT_LE(op::lineImageDistances(pixels, n, c.K, c.D, c.xi), 1e-9);
        // The ideal camera with the same K does not explain these points: the parameters are used.
        const cv::Vec3d ideal = op::fitLineImage(pixels, c.K);
        EXPECT_GT(op::lineImageDistances(pixels, ideal, c.K), 0.05) << "D " << c.D << " xi " << c.xi;
    }
}

TEST(UnifiedModel, LineImageDistancesAreSignedPixelDistancesToFirstOrder)
{
    cv::RNG rng(16);
    for (int trial = 0; trial < 20; ++trial)
    {
        const Camera c = randomCamera(rng);
        const cv::Vec3d n = randomDirection(rng, 80 * CV_PI / 180);
        const std::vector<cv::Vec2d> onCurve = linePixels(c, n, 2.0, 31);
        // Move each point by 0.2 px across the curve (the normal from its neighbours); the
        // distance must be 0.2 px to first order, with the same sign as the ideal camera's
        // (positive away from the side where n . X > 0).
        for (int j = 1; j + 1 < static_cast<int>(onCurve.size()); ++j)
        {
            const cv::Vec2d tangent = onCurve[j + 1] - onCurve[j - 1];
            cv::Vec2d normal(-tangent[1], tangent[0]);
            normal /= cv::norm(normal);
            std::vector<double> d;
            op::lineImageDistances(std::vector<cv::Vec2d>{onCurve[j] + 0.2 * normal,
                                                          onCurve[j] - 0.2 * normal},
                                   n, c.K, c.D, c.xi, d);
            EXPECT_NEAR(std::abs(d[0]), 0.2, 2e-3) << "point " << j;
            EXPECT_NEAR(d[0], -d[1], 2e-3) << "point " << j;
            // The sign: the side where the ray leans against n is positive.
            cv::Mat ray;
            op::backprojectPoints(std::vector<cv::Vec2d>{onCurve[j] + 0.2 * normal}, ray, c.K,
                                  c.D, c.xi);
            EXPECT_EQ(d[0] > 0, ray.at<cv::Vec3d>(0).dot(n) < 0) << "point " << j;
        }
    }
}

TEST(UnifiedModel, FitLineImageRefusesPointsThatDoNotBackproject)
{
    // Beyond the fold of a strong barrel distortion (|m| > 1.83 for k1 = -0.1) no pixel
    // back-projects: the fit says so instead of fitting the ideal camera silently.
    const cv::Matx33d K = op::composeCameraMatrix(100, {0, 0});
    const std::vector<cv::Vec2d> far = {{2000, 0}, {2000, 50}, {1990, 100}};
    try
    {
        op::fitLineImage(far, K, cv::Vec4d(-0.1, 0, 0, 0), 1.0);
        ADD_FAILURE() << "fitLineImage accepted points that do not back-project";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("back-project"), std::string::npos) << e.what();
    }
    EXPECT_THROW(op::lineImageDistances(far, cv::Vec3d(0, 0, 1), K, cv::Vec4d(-0.1, 0, 0, 0), 1.0),
                 cv::Exception);
}
