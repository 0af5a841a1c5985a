// simulateLineImages follows the protocol of section 4.1.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

struct Scene
{
    std::vector<cv::Mat> noisy, clean;
    cv::Mat K, normals;
};

Scene simulate(const op::SimulationParams& p)
{
    Scene s;
    op::simulateLineImages(p, s.noisy, s.K, s.normals, s.clean);
    return s;
}

double angleDegrees(const cv::Vec3d& a, const cv::Vec3d& b)
{
    return std::acos(std::max(-1.0, std::min(1.0, a.dot(b)))) * 180 / CV_PI;
}

/// The rays of a line image's pixels.
std::vector<cv::Vec3d> raysOf(const cv::Mat& pixels, const cv::Matx33d& K)
{
    std::vector<cv::Vec3d> rays;
    op::backprojectPoints(pixels, rays, K);
    return rays;
}

/// The largest angle between two of the rays, in degrees.
double widestAngle(const std::vector<cv::Vec3d>& rays)
{
    double widest = 0;
    for (const cv::Vec3d& r : rays)
        for (const cv::Vec3d& t : rays)
            widest = std::max(widest, angleDegrees(r, t));
    return widest;
}

TEST(SimulateLineImages, IsReproducibleFromItsSeed)
{
    op::SimulationParams p;
    p.seed = 17;
    const Scene a = simulate(p), b = simulate(p);
    p.seed = 18;
    const Scene c = simulate(p);
    ASSERT_EQ(a.noisy.size(), 20u);
    for (size_t i = 0; i < a.noisy.size(); ++i)
        EXPECT_EQ(cv::norm(a.noisy[i], b.noisy[i], cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(a.noisy[0], c.noisy[0], cv::NORM_INF), 0.0);
}

TEST(SimulateLineImages, HasThePapersCamera)
{
    op::SimulationParams p;
    for (p.seed = 0; p.seed < 50; ++p.seed)
    {
        const Scene s = simulate(p);
        double f, aspect, skew;
        cv::Point2d center;
        op::decomposeCameraMatrix(s.K, f, center, aspect, skew);
        EXPECT_DOUBLE_EQ(f, 120);
        EXPECT_LE(std::abs(center.x), 240);
        EXPECT_LE(std::abs(center.y), 240);
        EXPECT_DOUBLE_EQ(aspect, 1);
        EXPECT_EQ(skew, 0);
    }
}

TEST(SimulateLineImages, PutsNoiseFreePointsOnTheTrueLineImages)
{
    op::SimulationParams p;
    p.aspectRatio = 1.1;
    p.skew = 0.02;
    const Scene s = simulate(p);
    for (int i = 0; i < p.numLines; ++i)
    {
        const cv::Vec3d n(s.normals.ptr<double>(i));
        EXPECT_NEAR(cv::norm(n), 1.0, 1e-12);
        EXPECT_GE(n[2], 0.0);
        // Pixels of a few hundred: rounding leaves about 1e-13 px.
        EXPECT_LT(op::lineImageDistances(s.clean[i], n, s.K), 1e-9);
    }
}

TEST(SimulateLineImages, KeepsRaysInTheFieldOfViewAndWithinTheSubtendedAngle)
{
    // The maximum subtended angle is drawn from N(90, 28) truncated here to [45, 100]: about a
    // third of the draws would exceed 100 without the truncation, so a simulation that ignored
    // subtendedMax (or spread the rays over more than the drawn angle) fails this on many of
    // the 60 lines. Below 180 degrees the widest angle between two rays of a great circle is
    // the arc they span.
    op::SimulationParams p;
    p.subtendedMax = 100;
    for (double fov : {90.0, 180.0, 270.0})
    {
        p.fieldOfView = fov;
        const Scene s = simulate(p);
        for (const cv::Mat& points : s.clean)
        {
            const std::vector<cv::Vec3d> rays = raysOf(points, cv::Matx33d(s.K));
            for (const cv::Vec3d& r : rays)
                EXPECT_LE(angleDegrees(r, cv::Vec3d(0, 0, 1)), fov / 2 + 1e-9);
            EXPECT_LE(widestAngle(rays), p.subtendedMax + 1e-9);
        }
    }
}

TEST(SimulateLineImages, SpreadsMostLinesOverTheDrawnAngle)
{
    // The maximum subtended angle is drawn from N(90, 28) truncated to [45, 180]; 20 points
    // spread uniformly within it cover most of it, so the widest pair of a line's rays
    // averages well above 45 and below 110 degrees.
    op::SimulationParams p;
    p.numLines = 200;
    const Scene s = simulate(p);
    double sum = 0;
    for (const cv::Mat& points : s.clean)
        sum += widestAngle(raysOf(points, cv::Matx33d(s.K)));
    const double mean = sum / p.numLines;
    EXPECT_GT(mean, 60);
    EXPECT_LT(mean, 110);
}

TEST(SimulateLineImages, AddsGaussianNoiseOfTheGivenSigma)
{
    op::SimulationParams p;
    p.noiseSigma = 2.5;
    p.numLines = 50;
    const Scene s = simulate(p);
    double sum = 0, sum2 = 0;
    int count = 0;
    for (size_t i = 0; i < s.noisy.size(); ++i)
    {
        const cv::Mat d = s.noisy[i] - s.clean[i];
        for (int k = 0; k < d.rows * d.cols; ++k)
        {
            const double x = d.at<double>(k);
            sum += x;
            sum2 += x * x;
            ++count;
        }
    }
    // 2000 samples: the sample deviation is within 5 % of sigma with overwhelming probability
    // (its standard error is 1.6 %), the mean within 0.25 px (standard error 0.056 px).
    EXPECT_NEAR(std::sqrt(sum2 / count), 2.5, 0.125);
    EXPECT_NEAR(sum / count, 0.0, 0.25);
}

TEST(SimulateLineImages, RejectsImpossibleParameters)
{
    std::vector<cv::Mat> lines;
    cv::Mat K, normals;
    auto expectThrow = [&](void (*change)(op::SimulationParams&)) {
        op::SimulationParams p;
        change(p);
        EXPECT_THROW(op::simulateLineImages(p, lines, K, normals), cv::Exception);
    };
    expectThrow([](op::SimulationParams& p) { p.numLines = 0; });
    expectThrow([](op::SimulationParams& p) { p.pointsPerLine = 0; });
    expectThrow([](op::SimulationParams& p) { p.focalLength = -1; });
    expectThrow([](op::SimulationParams& p) { p.noiseSigma = std::nan(""); });
    expectThrow([](op::SimulationParams& p) { p.fieldOfView = 0; });
    expectThrow([](op::SimulationParams& p) { p.fieldOfView = 360; });
    expectThrow([](op::SimulationParams& p) { p.fieldOfView = 40; });  // < subtendedMin
    expectThrow([](op::SimulationParams& p) { p.subtendedMax = 200; });
    // Truncation that the distribution almost never reaches must fail, not hang.
    expectThrow([](op::SimulationParams& p) {
        p.subtendedMean = 10;
        p.subtendedStddev = 0.1;
        p.subtendedMin = 170;
    });
}

}  // namespace
