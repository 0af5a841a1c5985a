// Tests of the plane rectification (rectification.hpp, §3.2 of the paper): the plane's normal
// from sets of parallel lines, exact without noise and with honest deviations under noise, the
// automatic grouping, the rectifying maps, on simulated planes and on the rendered ceiling,
// and the errors.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

#ifdef OMNIPARA_HAVE_RENDERER
#include <omnipara/renderer.hpp>

#include "measured.hpp"
#include "sample_run.hpp"
#endif

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;

double angleDeg(const cv::Vec3d& a, const cv::Vec3d& b)
{
    const double c = a.dot(b) / (cv::norm(a) * cv::norm(b));
    return std::acos(std::max(-1.0, std::min(1.0, c))) * 180 / CV_PI;
}

/// A plane {X : N . X = -d} with two families of parallel lines, seen by a camera of 180
/// degrees: the pixels of each visible line, its family, the true directions.
struct PlaneScene
{
    cv::Matx33d K;
    cv::Vec4d D = cv::Vec4d(0, 0, 0, 0);  ///< the camera's lens distortion (k1, k2, p1, p2)
    double xi = 1;                        ///< and its xi (the unified model)
    cv::Vec3d N, u1, u2;  ///< camera frame (of projectPoints), where the lines are made
    std::vector<cv::Mat> lines;
    std::vector<int> groups;

    /// The normal in the scene frame, as estimatePlaneOrientation reports it and
    /// initRectifyMaps takes it: the camera frame with y reversed.
    cv::Vec3d sceneN() const { return {N[0], -N[1], N[2]}; }
};

cv::Vec3d rotate(const cv::Vec3d& v, const cv::Vec3d& axisAngle)
{
    cv::Matx33d R;
    cv::Rodrigues(axisAngle, R);
    return R * v;
}

/// Lines of direction u on the plane through -d N, offsets k * spacing along w (the other
/// in-plane direction), sampled every `step` meters out to `reach` from the foot.
void addFamily(PlaneScene& s, const cv::Vec3d& u, const cv::Vec3d& w, int label, int count,
               double spacing, double shift, double d, double reach, int points, cv::RNG& rng,
               double sigma)
{
    const cv::Vec3d foot = -d * s.N;
    for (int k = 0; k < count; ++k)
    {
        const cv::Vec3d base = foot + (shift + (k - count / 2) * spacing) * w;
        std::vector<cv::Vec3d> X;
        for (int i = 0; i < points; ++i)
        {
            const cv::Vec3d p = base + (-reach + 2 * reach * i / (points - 1)) * u;
            // Within the camera's 180 degrees.
            if (p[2] > 0.05 * cv::norm(p))
                X.push_back(p);
        }
        if (X.size() < 5)
            continue;
        cv::Mat pixels;
        op::projectPoints(X, pixels, s.K, s.D, s.xi);
        pixels = pixels.reshape(1, static_cast<int>(X.size())).clone();
        for (int i = 0; i < pixels.rows; ++i)
            for (int c = 0; c < 2; ++c)
                pixels.at<double>(i, c) += sigma > 0 ? rng.gaussian(sigma) : 0.0;
        s.lines.push_back(pixels);
        s.groups.push_back(label);
    }
}

/// A plane tilted `tilt` degrees from facing the camera's +z, with families meeting at
/// `between` degrees (not 90, so nothing can lean on perpendicularity).
PlaneScene planeScene(double sigma, cv::RNG& rng, double tilt = 25, double between = 70,
                      int perFamily = 6, int points = 40, const cv::Vec4d& D = cv::Vec4d(0, 0, 0, 0),
                      double xi = 1)
{
    PlaneScene s;
    s.K = op::composeCameraMatrix(150, cv::Point2d(320.4, 239.7));
    s.D = D;
    s.xi = xi;
    s.N = rotate(cv::Vec3d(0, 0, -1), cv::Vec3d(tilt * CV_PI / 180, 0.3 * tilt * CV_PI / 180, 0));
    const cv::Vec3d e1 = cv::normalize(cv::Vec3d(1, 0, 0) - cv::Vec3d(1, 0, 0).dot(s.N) * s.N);
    const cv::Vec3d e2 = s.N.cross(e1);
    const double b = between * CV_PI / 180, a = 0.4;
    s.u1 = std::cos(a) * e1 + std::sin(a) * e2;
    s.u2 = std::cos(a + b) * e1 + std::sin(a + b) * e2;
    const cv::Vec3d w1 = cv::normalize(s.N.cross(s.u1)), w2 = cv::normalize(s.N.cross(s.u2));
    addFamily(s, s.u1, w1, 0, perFamily, 0.6, 0.13, 1.5, 6, points, rng, sigma);
    addFamily(s, s.u2, w2, 1, perFamily, 0.6, 0.21, 1.5, 6, points, rng, sigma);
    return s;
}

cv::Vec3d toVec(const cv::Mat& m)
{
    return cv::Vec3d(m.reshape(1, 3));
}

/// The scene frame is the camera frame with y reversed (and back).
cv::Vec3d flipY(const cv::Vec3d& X) { return {X[0], -X[1], X[2]}; }

/// The pixels of `pixels` of the camera K, D, xi in the rectified view (R from the scene
/// frame, newK), by the view's own model.
std::vector<cv::Point2d> toRectified(const cv::Mat& pixels, const cv::Matx33d& K,
                                     cv::InputArray D, double xi, const cv::Matx33d& R,
                                     const cv::Matx33d& newK)
{
    cv::Mat rays;
    op::backprojectPoints(pixels, rays, K, D, xi);
    std::vector<cv::Point2d> out;
    for (int i = 0; i < static_cast<int>(rays.total()); ++i)
    {
        const cv::Vec3d v = newK * (R * flipY(rays.at<cv::Vec3d>(i)));
        out.emplace_back(v[0] / v[2], v[1] / v[2]);
    }
    return out;
}

/// The angle in degrees between the two families in the rectified view: a straight line
/// fitted to each line in the view, the mean direction of each family (axial, so doubled
/// angles), then their difference. Also the largest RMS distance of a line's points from its
/// straight line. With a view size, only the points inside the view count, and only the lines
/// with at least 10 of them.
double rectifiedAngle(const std::vector<cv::Mat>& lines, const std::vector<int>& groups,
                      int g0, int g1, const cv::Matx33d& K, cv::InputArray D, double xi,
                      const cv::Matx33d& R, const cv::Matx33d& newK,
                      double* worstStraightness = nullptr, const cv::Size& view = cv::Size())
{
    double c[2] = {0, 0}, s[2] = {0, 0};
    double worst = 0;
    for (size_t j = 0; j < lines.size(); ++j)
    {
        const int slot = groups[j] == g0 ? 0 : groups[j] == g1 ? 1 : -1;
        if (slot < 0)
            continue;
        std::vector<cv::Point2d> q = toRectified(lines[j], K, D, xi, R, newK);
        if (!view.empty())
        {
            const cv::Rect2d inside(0, 0, view.width, view.height);
            q.erase(std::remove_if(q.begin(), q.end(),
                                   [&](const cv::Point2d& p) { return !inside.contains(p); }),
                    q.end());
            if (q.size() < 10)
                continue;
        }
        cv::Vec4d line;
        cv::fitLine(q, line, cv::DIST_L2, 0, 1e-9, 1e-9);
        double sum2 = 0;
        for (const cv::Point2d& p : q)
            sum2 += std::pow((p.x - line[2]) * line[1] - (p.y - line[3]) * line[0], 2);
        worst = std::max(worst, std::sqrt(sum2 / q.size()));
        const double t = std::atan2(line[1], line[0]);
        c[slot] += std::cos(2 * t) * q.size();
        s[slot] += std::sin(2 * t) * q.size();
    }
    if (worstStraightness)
        *worstStraightness = worst;
    double diff = std::abs(std::atan2(s[0], c[0]) - std::atan2(s[1], c[1])) / 2 * 180 / CV_PI;
    if (diff > 90)
        diff = 180 - diff;
    return diff;
}

/// The two dominant edge orientations of an 8-bit image, in radians modulo pi, measured from
/// its gradients alone over the pixels where `valid` is set: the histogram of gradient
/// orientations (weighted by magnitude), its two highest peaks at least 30 degrees apart, each
/// refined to the weighted mean orientation within 10 degrees of it, over the whole image and
/// over each of its four quadrants.
struct EdgeFamilies
{
    double whole[2];
    double quadrant[4][2];
};

EdgeFamilies edgeFamilies(const cv::Mat& gray, const cv::Mat& valid)
{
    cv::Mat gx, gy, f;
    gray.convertTo(f, CV_32F);
    // Smoothed, then Scharr's kernel: a 3x3 Sobel alone bends orientations by up to a degree.
    cv::GaussianBlur(f, f, cv::Size(0, 0), 1.5);
    cv::Scharr(f, gx, CV_32F, 1, 0);
    cv::Scharr(f, gy, CV_32F, 0, 1);
    const int bins = 720;
    std::vector<double> hist(bins, 0.0);
    std::vector<double> theta, weight;
    std::vector<int> quadrant;
    for (int y = 0; y < gray.rows; ++y)
        for (int x = 0; x < gray.cols; ++x)
        {
            if (!valid.at<uchar>(y, x))
                continue;
            const double a = gx.at<float>(y, x), b = gy.at<float>(y, x);
            const double m = std::sqrt(a * a + b * b);
            if (m < 100)
                continue;
            double t = std::atan2(b, a);
            if (t < 0)
                t += CV_PI;
            if (t >= CV_PI)
                t -= CV_PI;
            theta.push_back(t);
            weight.push_back(m);
            quadrant.push_back((2 * y >= gray.rows ? 2 : 0) + (2 * x >= gray.cols ? 1 : 0));
            hist[std::min(bins - 1, static_cast<int>(t / CV_PI * bins))] += m;
        }
    std::vector<double> smooth(bins, 0.0);
    for (int i = 0; i < bins; ++i)
        for (int k = -8; k <= 8; ++k)
            smooth[i] += std::exp(-k * k / 32.0) * hist[(i + k + bins) % bins];
    auto binDistance = [&](int a, int b) {
        const int d = std::abs(a - b) % bins;
        return std::min(d, bins - d);
    };
    const int p1 = static_cast<int>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
    int p2 = -1;
    for (int i = 0; i < bins; ++i)
        if (binDistance(i, p1) >= bins / 6 && (p2 < 0 || smooth[i] > smooth[p2]))
            p2 = i;
    auto refinePeak = [&](double center, int which) {
        for (int pass = 0; pass < 3; ++pass)
        {
            double sw = 0, st = 0;
            for (size_t i = 0; i < theta.size(); ++i)
            {
                if (which >= 0 && quadrant[i] != which)
                    continue;
                double d = theta[i] - center;
                d -= CV_PI * std::round(d / CV_PI);
                if (std::abs(d) < 10 * CV_PI / 180)
                {
                    sw += weight[i];
                    st += weight[i] * d;
                }
            }
            center += sw > 0 ? st / sw : 0.0;
        }
        return center;
    };
    EdgeFamilies out;
    const int peaks[2] = {p1, p2};
    for (int k = 0; k < 2; ++k)
    {
        out.whole[k] = refinePeak((peaks[k] + 0.5) * CV_PI / bins, -1);
        for (int q = 0; q < 4; ++q)
            out.quadrant[q][k] = refinePeak(out.whole[k], q);
    }
    return out;
}

/// The angle in degrees between two orientations modulo pi, in [0, 90].
double orientationAngle(double a, double b)
{
    double d = std::fmod(std::abs(a - b) * 180 / CV_PI, 180.0);
    return d > 90 ? 180 - d : d;
}

/// The pixels of a rectified view (CV_32FC1 maps) that show the mirror well: away from the
/// lens disc on the axis and from the rim, where the source's pixels are stretched most.
cv::Mat rectifiedValid(const cv::Mat& map1, const cv::Mat& map2, const cv::Matx33d& K)
{
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(K, f, center, aspect, skew);
    cv::Mat valid(map1.size(), CV_8U);
    for (int y = 0; y < map1.rows; ++y)
        for (int x = 0; x < map1.cols; ++x)
        {
            const double r = std::hypot(map1.at<float>(y, x) - center.x,
                                        map2.at<float>(y, x) - center.y) / (2 * f);
            valid.at<uchar>(y, x) = map1.at<float>(y, x) >= 0 && r > 0.25 && r < 0.9 ? 255 : 0;
        }
    cv::erode(valid, valid, cv::Mat(), cv::Point(-1, -1), 3);
    return valid;
}

TEST(EstimatePlaneOrientation, ExactWithoutNoise)
{
    cv::RNG rng(1);
    const PlaneScene s = planeScene(0, rng);
    ASSERT_GE(s.lines.size(), 8u);
    for (int flags : {0, static_cast<int>(op::PLANE_CLOSED_FORM)})
    {
        cv::Mat normal, vps, horizon, stdDev;
        const double rms = op::estimatePlaneOrientation(s.lines, s.groups, s.K, normal, stdDev,
                                                        vps, horizon, flags);
        EXPECT_LT(rms, 1e-8);
        // Sign included: the normal faces the viewpoint.
        EXPECT_LT(angleDeg(toVec(normal), s.sceneN()), 1e-7) << flags;
        ASSERT_EQ(vps.rows, 4);
        ASSERT_EQ(vps.type(), CV_64FC2);
        // The vanishing points are the images of +-u, the first of each pair with u_z >= 0.
        for (int g = 0; g < 2; ++g)
        {
            cv::Vec3d u = g == 0 ? s.u1 : s.u2;
            if (u[2] < 0)
                u = -u;
            cv::Mat expected;
            op::projectPoints(std::vector<cv::Vec3d>{u, -u}, expected, s.K);
            for (int k = 0; k < 2; ++k)
                EXPECT_LT(cv::norm(vps.at<cv::Vec2d>(2 * g + k) - expected.at<cv::Vec2d>(k)),
                          1e-6 * (1 + cv::norm(expected.at<cv::Vec2d>(k))));
        }
        // The horizon passes through the vanishing points and is the normal's line image.
        const cv::Matx33d H(horizon);
        const cv::Matx33d expectedH = op::lineImageConic(s.N, s.K);
        EXPECT_LT(std::min(cv::norm(H - expectedH), cv::norm(H + expectedH)), 1e-8);
        if (flags == 0)
        {
            ASSERT_EQ(stdDev.total(), 3u);
            EXPECT_LT(cv::norm(stdDev), 1e-8);
        }
        else
            EXPECT_TRUE(stdDev.empty());
    }
}

TEST(EstimatePlaneOrientation, NormalFacesTheViewpointForPlanesOnEitherSide)
{
    cv::RNG rng(2);
    // A floor below a camera looking up at its mirror sees the plane near the horizon circle:
    // the plane z = -0.3 (normal +z) seen within 180 degrees needs rays with z >= 0, so use a
    // wall beside the camera instead: plane x = 1, normal (-1, 0, 0).
    PlaneScene s;
    s.K = op::composeCameraMatrix(150, cv::Point2d(320, 240));
    s.N = cv::Vec3d(-1, 0, 0);
    s.u1 = cv::normalize(cv::Vec3d(0, 1, 1));
    s.u2 = cv::normalize(cv::Vec3d(0, 1, -0.3));
    addFamily(s, s.u1, cv::normalize(s.N.cross(s.u1)), 0, 6, 0.4, 0.1, 1.0, 5, 40, rng, 0);
    addFamily(s, s.u2, cv::normalize(s.N.cross(s.u2)), 1, 6, 0.4, 0.1, 1.0, 5, 40, rng, 0);
    cv::Mat normal;
    op::estimatePlaneOrientation(s.lines, s.groups, s.K, normal);
    EXPECT_LT(angleDeg(toVec(normal), s.sceneN()), 1e-6);
}

TEST(EstimatePlaneOrientation, DeviationsAreHonestUnderNoise)
{
    // Monte Carlo: the RMS angle between estimate and truth against the predicted RMS angle
    // (the root sum of squares of the three deviations), and the refinement no worse than
    // the paper's closed form.
    cv::RNG rng(12345);
    const int trials = 150;
    const double sigma = 0.5;
    double sumErr2 = 0, sumPred2 = 0, sumClosed2 = 0;
    for (int t = 0; t < trials; ++t)
    {
        const PlaneScene s = planeScene(sigma, rng, 30, 70, 5, 30);
        cv::Mat normal, stdDev, closed;
        op::estimatePlaneOrientation(s.lines, s.groups, s.K, normal, stdDev);
        op::estimatePlaneOrientation(s.lines, s.groups, s.K, closed, cv::noArray(), cv::noArray(),
                                     cv::noArray(), op::PLANE_CLOSED_FORM);
        sumErr2 += std::pow(angleDeg(toVec(normal), s.sceneN()) * CV_PI / 180, 2);
        sumClosed2 += std::pow(angleDeg(toVec(closed), s.sceneN()) * CV_PI / 180, 2);
        sumPred2 += std::pow(cv::norm(stdDev), 2);
    }
    const double rmsErr = std::sqrt(sumErr2 / trials), rmsPred = std::sqrt(sumPred2 / trials);
    // 150 trials of a 2-degree-of-freedom error: the RMS is known to about +-6 %.
    EXPECT_GT(rmsErr / rmsPred, 0.8) << rmsErr << " vs predicted " << rmsPred;
    EXPECT_LT(rmsErr / rmsPred, 1.25) << rmsErr << " vs predicted " << rmsPred;
    EXPECT_LE(rmsErr, 1.05 * std::sqrt(sumClosed2 / trials));
    measured("sigma %.2f px, %d trials: RMS normal error %.5f deg (closed form "
             "%.5f deg), predicted %.5f deg", sigma, trials, rmsErr * 180 / CV_PI,
             std::sqrt(sumClosed2 / trials) * 180 / CV_PI, rmsPred * 180 / CV_PI);
}

TEST(EstimatePlaneOrientation, MoreThanTwoSetsShareOneHorizon)
{
    cv::RNG rng(3);
    PlaneScene s = planeScene(0, rng);
    const double a = 2.0;
    const cv::Vec3d e1 = cv::normalize(s.u1), e2 = cv::normalize(s.N.cross(e1));
    const cv::Vec3d u3 = std::cos(a) * e1 + std::sin(a) * e2;
    addFamily(s, u3, cv::normalize(s.N.cross(u3)), 7, 4, 0.5, 0.05, 1.5, 6, 40, rng, 0);
    cv::Mat normal, vps;
    op::estimatePlaneOrientation(s.lines, s.groups, s.K, normal, cv::noArray(), vps);
    EXPECT_LT(angleDeg(toVec(normal), s.sceneN()), 1e-7);
    EXPECT_EQ(vps.rows, 6);
}

TEST(GroupParallelLineImages, FindsTheFamiliesWithoutLabels)
{
    cv::RNG rng(4);
    const PlaneScene s = planeScene(0.3, rng);
    // A line image of neither family is left out.
    std::vector<cv::Mat> lines = s.lines;
    std::vector<cv::Vec3d> odd = {cv::Vec3d(0.5, 0.2, 1), cv::Vec3d(0.9, -0.4, 1.5)};
    cv::Mat oddPixels;
    op::projectPoints(odd, oddPixels, s.K);
    std::vector<cv::Vec3d> oddDense;
    for (int i = 0; i < 30; ++i)
        oddDense.push_back(odd[0] + (odd[1] - odd[0]) * (i / 29.0));
    op::projectPoints(oddDense, oddPixels, s.K);
    lines.push_back(oddPixels.reshape(1, 30).clone());

    cv::Mat groups, directions;
    const int count = op::groupParallelLineImages(lines, s.K, groups, directions);
    ASSERT_EQ(count, 2);
    ASSERT_EQ(groups.total(), lines.size());
    ASSERT_EQ(groups.type(), CV_32S);
    EXPECT_EQ(groups.at<int>(static_cast<int>(lines.size()) - 1), -1);
    // The found sets are the families, up to their numbering.
    const int first = groups.at<int>(0);
    for (size_t j = 0; j < s.lines.size(); ++j)
        EXPECT_EQ(groups.at<int>(static_cast<int>(j)) == first, s.groups[j] == s.groups[0]) << j;
    for (int g = 0; g < 2; ++g)
    {
        const cv::Vec3d u = directions.at<cv::Vec3d>(g);
        EXPECT_GE(u[2], 0);
        EXPECT_LT(std::min(angleDeg(u, s.u1), std::min(angleDeg(u, -s.u1),
                  std::min(angleDeg(u, s.u2), angleDeg(u, -s.u2)))), 0.5);
    }
    // The labels go straight into estimatePlaneOrientation.
    cv::Mat normal;
    op::estimatePlaneOrientation(lines, groups, s.K, normal);
    EXPECT_LT(angleDeg(toVec(normal), s.sceneN()), 0.5);

    op::LineGroupingParams params;
    params.maxGroups = 1;
    EXPECT_EQ(op::groupParallelLineImages(lines, s.K, groups, cv::noArray(), params), 1);
    params.minLines = 100;
    params.maxGroups = 0;
    EXPECT_EQ(op::groupParallelLineImages(lines, s.K, groups, cv::noArray(), params), 0);
    EXPECT_EQ(cv::countNonZero(groups == -1), static_cast<int>(lines.size()));
}

// ---------------------------------------------------------------------------------------------
// A camera with lens distortion and xi != 1 (the unified model), like a real device.

const cv::Vec4d kRealD(-0.06, 0.005, 0.0015, -0.001);
const double kRealXi = 0.93;

PlaneScene distortedPlaneScene(double sigma, cv::RNG& rng)
{
    return planeScene(sigma, rng, 25, 70, 6, 40, kRealD, kRealXi);
}

TEST(RectifyDistorted, ExactWithoutNoiseThroughDistortionAndXi)
{
    cv::RNG rng(1);
    const PlaneScene s = distortedPlaneScene(0, rng);
    ASSERT_GE(s.lines.size(), 8u);
    for (int flags : {0, static_cast<int>(op::PLANE_CLOSED_FORM)})
    {
        SCOPED_TRACE(flags);
        cv::Mat normal, vps, horizon = cv::Mat::eye(3, 3, CV_64F), stdDev;
        const double rms = op::estimatePlaneOrientation(s.lines, s.groups, s.K, s.D, s.xi, normal,
                                                        stdDev, vps, horizon, flags);
        EXPECT_LT(rms, 1e-7);
        EXPECT_LT(angleDeg(toVec(normal), s.sceneN()), 1e-6);
        // The vanishing points through the same camera.
        ASSERT_EQ(vps.rows, 4);
        for (int g = 0; g < 2; ++g)
        {
            cv::Vec3d u = g == 0 ? s.u1 : s.u2;
            if (u[2] < 0)
                u = -u;
            cv::Mat expected;
            op::projectPoints(std::vector<cv::Vec3d>{u}, expected, s.K, s.D, s.xi);
            EXPECT_LT(cv::norm(vps.at<cv::Vec2d>(2 * g) - expected.at<cv::Vec2d>(0)), 1e-5);
        }
        // The horizon is no conic through distortion: left empty.
        EXPECT_TRUE(horizon.empty());
    }
    // Ignoring the distortion and xi bends every line image: the ideal camera's fit is off.
    cv::Mat ignoring;
    const double rmsIgnoring = op::estimatePlaneOrientation(s.lines, s.groups, s.K, ignoring);
    EXPECT_GT(angleDeg(toVec(ignoring), s.sceneN()), 0.5);
    EXPECT_GT(rmsIgnoring, 0.1);
    // An empty D and xi = 1 is the form without them, to the last bit.
    cv::RNG rng2(1);
    const PlaneScene ideal = planeScene(0.3, rng2);
    cv::Mat a, b, sa, sb;
    const double ra = op::estimatePlaneOrientation(ideal.lines, ideal.groups, ideal.K, a, sa);
    const double rb = op::estimatePlaneOrientation(ideal.lines, ideal.groups, ideal.K, cv::noArray(),
                                                   1.0, b, sb);
    EXPECT_EQ(ra, rb);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(sa, sb, cv::NORM_INF), 0);
}

TEST(RectifyDistorted, NoisyNormalAsGoodAsWithoutDistortionAndBetterThanIgnoringIt)
{
    // The same planes and noise, seen by the ideal camera and by the distorted one: with K, D
    // and xi the normal is as accurate as the ideal camera's (the distortion moves the pixels,
    // not the information), and its deviations are honest; with K alone it is biased.
    const double sigma = 0.5;
    const int trials = 40;
    double sumIdeal = 0, sumWith = 0, sumIgnoring = 0, sumPredicted = 0;
    for (int t = 0; t < trials; ++t)
    {
        cv::RNG rngA(100 + t), rngB(100 + t);
        const PlaneScene ideal = planeScene(sigma, rngA);
        const PlaneScene dist = distortedPlaneScene(sigma, rngB);
        cv::Mat nIdeal, nWith, nIgnoring, sd;
        op::estimatePlaneOrientation(ideal.lines, ideal.groups, ideal.K, nIdeal);
        op::estimatePlaneOrientation(dist.lines, dist.groups, dist.K, dist.D, dist.xi, nWith, sd);
        op::estimatePlaneOrientation(dist.lines, dist.groups, dist.K, nIgnoring);
        sumIdeal += std::pow(angleDeg(toVec(nIdeal), ideal.sceneN()), 2);
        sumWith += std::pow(angleDeg(toVec(nWith), dist.sceneN()), 2);
        sumIgnoring += std::pow(angleDeg(toVec(nIgnoring), dist.sceneN()), 2);
        sumPredicted += std::pow(cv::norm(sd) * 180 / CV_PI, 2);
    }
    const double rmsIdeal = std::sqrt(sumIdeal / trials), rmsWith = std::sqrt(sumWith / trials),
                 rmsIgnoring = std::sqrt(sumIgnoring / trials),
                 predicted = std::sqrt(sumPredicted / trials);
    measured("normal RMS error (deg): ideal camera %.4f, distorted with D and xi %.4f "
             "(predicted %.4f), ignoring them %.4f", rmsIdeal, rmsWith, predicted,
             rmsIgnoring);
    EXPECT_LT(rmsWith, 1.5 * rmsIdeal);
    EXPECT_GT(rmsWith, rmsIdeal / 1.5);
    EXPECT_NEAR(predicted, rmsWith, 0.3 * rmsWith);
    EXPECT_GT(rmsIgnoring, 5 * rmsWith);
}

TEST(RectifyDistorted, GroupsTheFamiliesThroughDistortionAndXi)
{
    cv::RNG rng(4);
    const PlaneScene s = distortedPlaneScene(0.3, rng);
    cv::Mat groups, directions;
    const int count = op::groupParallelLineImages(s.lines, s.K, s.D, s.xi, groups, directions);
    ASSERT_EQ(count, 2);
    ASSERT_EQ(groups.total(), s.lines.size());
    const int first = groups.at<int>(0);
    for (size_t j = 0; j < s.lines.size(); ++j)
    {
        EXPECT_GE(groups.at<int>(static_cast<int>(j)), 0) << j;
        EXPECT_EQ(groups.at<int>(static_cast<int>(j)) == first, s.groups[j] == s.groups[0]) << j;
    }
    for (int g = 0; g < 2; ++g)
    {
        const cv::Vec3d u = directions.at<cv::Vec3d>(g);
        EXPECT_LT(std::min(std::min(angleDeg(u, s.u1), angleDeg(u, -s.u1)),
                           std::min(angleDeg(u, s.u2), angleDeg(u, -s.u2))), 0.3);
    }
    // With K alone the sets' directions are biased (the bent line images still group at the
    // default tolerance of 0.5 degrees).
    cv::Mat ignoringGroups, ignoringDirections;
    ASSERT_EQ(op::groupParallelLineImages(s.lines, s.K, ignoringGroups, ignoringDirections), 2);
    auto worstError = [&](const cv::Mat& dirs) {
        double worst = 0;
        for (int g = 0; g < 2; ++g)
        {
            const cv::Vec3d u = dirs.at<cv::Vec3d>(g);
            worst = std::max(worst, std::min(std::min(angleDeg(u, s.u1), angleDeg(u, -s.u1)),
                                             std::min(angleDeg(u, s.u2), angleDeg(u, -s.u2))));
        }
        return worst;
    };
    measured("worst set direction error (deg): with D and xi %.4f, ignoring them %.4f",
             worstError(directions), worstError(ignoringDirections));
    EXPECT_GT(worstError(ignoringDirections), 3 * worstError(directions));
    // Bad D and xi are refused.
    EXPECT_THROW(op::groupParallelLineImages(s.lines, s.K, cv::Mat::zeros(1, 3, CV_64F), 1.0,
                                             groups), cv::Exception);
    EXPECT_THROW(op::estimatePlaneOrientation(s.lines, s.groups, s.K, s.D, -1.0, groups),
                 cv::Exception);
}

TEST(RectifyDistorted, InitRectifyMapsTakesTheDistortionAndXi)
{
    cv::RNG rng(7);
    const PlaneScene s = distortedPlaneScene(0, rng);
    const cv::Size size(400, 300);
    const double scale = 120;
    cv::Mat map1, map2, newK, R;
    op::initRectifyMaps(s.K, s.D, s.xi, s.sceneN(), size, scale, CV_32FC1, map1, map2, 20,
                        cv::Point2d(0.1, -0.2), 360, newK, R);
    const cv::Matx33d Rm(R), Km(newK);
    // The map at a view pixel is the camera pixel of its ray, through D and xi.
    for (int y : {10, 150, 290})
        for (int x : {10, 200, 390})
        {
            const cv::Vec3d X = flipY(Rm.t() * (Km.inv() * cv::Vec3d(x, y, 1)));
            cv::Mat pix;
            op::projectPoints(std::vector<cv::Vec3d>{X}, pix, s.K, s.D, s.xi);
            EXPECT_NEAR(map1.at<float>(y, x), pix.at<cv::Vec2d>(0)[0], 1e-3);
            EXPECT_NEAR(map2.at<float>(y, x), pix.at<cv::Vec2d>(0)[1], 1e-3);
        }
    // The maps of initUnwarpMaps with that camera, and not those of the ideal one.
    cv::Mat u1, u2, i1, i2;
    op::initUnwarpMaps(s.K, s.D, s.xi, R, newK, size, CV_32FC1, u1, u2);
    EXPECT_EQ(cv::norm(u1, map1, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(u2, map2, cv::NORM_INF), 0);
    op::initRectifyMaps(s.K, s.sceneN(), size, scale, CV_32FC1, i1, i2, 20, cv::Point2d(0.1, -0.2));
    EXPECT_GT(cv::norm(i1, map1, cv::NORM_INF), 1.0);
    EXPECT_THROW(op::initRectifyMaps(s.K, cv::Vec4d(0, 0, 0, 0), std::nan(""), s.sceneN(), size, scale,
                                     CV_32FC1, map1, map2), cv::Exception);
}

TEST(EstimatePlaneOrientation, RejectsBadInput)
{
    cv::RNG rng(5);
    const PlaneScene s = planeScene(0, rng);
    cv::Mat normal;
    auto message = [&](const std::vector<cv::Mat>& lines, const std::vector<int>& groups,
                       int flags = 0) {
        try
        {
            op::estimatePlaneOrientation(lines, groups, s.K, normal, cv::noArray(),
                                         cv::noArray(), cv::noArray(), flags);
        }
        catch (const cv::Exception& e)
        {
            return std::string(e.what());
        }
        return std::string();
    };
    // One set only.
    std::vector<int> oneSet(s.groups.size(), 0);
    EXPECT_NE(message(s.lines, oneSet).find("at least two sets"), std::string::npos);
    // A set of one line image.
    std::vector<int> single = s.groups;
    for (size_t j = 0; j < single.size(); ++j)
        if (single[j] == 1)
            single[j] = -1;
    single[s.groups.size() - 1] = 1;
    EXPECT_NE(message(s.lines, single).find("set 1 has one line image"), std::string::npos);
    // Two sets of the same family: their directions coincide.
    std::vector<cv::Mat> family;
    std::vector<int> split;
    for (size_t j = 0; j < s.lines.size(); ++j)
        if (s.groups[j] == 0)
        {
            family.push_back(s.lines[j]);
            split.push_back(static_cast<int>(family.size()) % 2);
        }
    EXPECT_NE(message(family, split).find("directions of the sets coincide"), std::string::npos);
    // A set whose line images coincide: no axis.
    std::vector<cv::Mat> twice = {s.lines[0], s.lines[0].clone(), s.lines.back(),
                                  s.lines[s.lines.size() - 2]};
    EXPECT_NE(message(twice, {0, 0, 1, 1}).find("coincide, so the axis"), std::string::npos);
    // Labels that do not match the line images, unknown flags, too few points.
    EXPECT_NE(message(s.lines, {0, 1}).find("one label per line image"), std::string::npos);
    EXPECT_NE(message(s.lines, s.groups, 8).find("unknown flags"), std::string::npos);
    std::vector<cv::Mat> shortLine = s.lines;
    shortLine[0] = s.lines[0].rowRange(0, 2).clone();
    EXPECT_NE(message(shortLine, s.groups).find("line image 0 has 2 distinct points"),
              std::string::npos);
    EXPECT_THROW(op::estimatePlaneOrientation(s.lines[0], s.groups, s.K, normal), cv::Exception);
}

TEST(GroupParallelLineImages, RejectsBadParameters)
{
    cv::RNG rng(6);
    const PlaneScene s = planeScene(0, rng);
    cv::Mat groups;
    op::LineGroupingParams params;
    params.minLines = 2;
    EXPECT_THROW(op::groupParallelLineImages(s.lines, s.K, groups, cv::noArray(), params),
                 cv::Exception);
    params = op::LineGroupingParams();
    params.angleTolerance = 0;
    EXPECT_THROW(op::groupParallelLineImages(s.lines, s.K, groups, cv::noArray(), params),
                 cv::Exception);
    params = op::LineGroupingParams();
    params.maxGroups = -1;
    EXPECT_THROW(op::groupParallelLineImages(s.lines, s.K, groups, cv::noArray(), params),
                 cv::Exception);
}

TEST(PlaneViewRotation, LooksAtThePlaneAndTurnsAboutItsNormal)
{
    const cv::Vec3d N = cv::normalize(cv::Vec3d(0.2, -0.3, -0.9));
    const cv::Matx33d R = op::planeViewRotation(N);
    EXPECT_LT(cv::norm(R * R.t() - cv::Matx33d::eye()), 1e-12);
    EXPECT_NEAR(cv::determinant(R), 1, 1e-12);
    // Its z axis (third row) goes towards the plane; its x axis is the camera's x on the plane.
    EXPECT_LT(cv::norm(cv::Vec3d(R(2, 0), R(2, 1), R(2, 2)) + N), 1e-12);
    EXPECT_NEAR(R(0, 0), cv::norm(cv::Vec3d(1, 0, 0) - N[0] * N), 1e-12);
    const cv::Matx33d R30 = op::planeViewRotation(N, 30);
    // Turning by 30 degrees: the same z axis, x turned towards y.
    const cv::Vec3d x(R(0, 0), R(0, 1), R(0, 2)), y(R(1, 0), R(1, 1), R(1, 2));
    const cv::Vec3d x30(R30(0, 0), R30(0, 1), R30(0, 2));
    EXPECT_LT(cv::norm(x30 - (std::cos(CV_PI / 6) * x + std::sin(CV_PI / 6) * y)), 1e-12);
    // A normal along the camera's x axis still gives a rotation.
    const cv::Matx33d Rx = op::planeViewRotation(cv::Vec3d(-2, 0, 0));
    EXPECT_LT(cv::norm(Rx * Rx.t() - cv::Matx33d::eye()), 1e-12);
    EXPECT_THROW(op::planeViewRotation(cv::Vec3d(0, 0, 0)), cv::Exception);
    EXPECT_THROW(op::planeViewRotation(cv::Mat::zeros(2, 1, CV_64F)), cv::Exception);
}

TEST(InitRectifyMaps, MapsPlanePointsToTheirPixels)
{
    cv::RNG rng(7);
    const PlaneScene s = planeScene(0, rng);
    const cv::Size size(400, 300);
    const double scale = 120;
    cv::Mat map1, map2, newK, R;
    op::initRectifyMaps(s.K, s.sceneN(), size, scale, CV_32FC1, map1, map2, 20, cv::Point2d(0.1, -0.2),
                        360, newK, R);
    ASSERT_EQ(map1.size(), size);
    // A plane point at (x, y) from the foot, in the view's axes, at distance d.
    const cv::Matx33d Rm(R), Km(newK);
    EXPECT_NEAR(Km(0, 0), scale, 0);
    EXPECT_NEAR(Km(0, 2), (size.width - 1) / 2.0 - scale * 0.1, 1e-12);
    const double d = 1.5;
    for (double x : {-0.3, 0.0, 0.4})
        for (double y : {-0.2, 0.1, 0.3})
        {
            const cv::Vec3d X = Rm.t() * cv::Vec3d(x * d, y * d, d);  // scene frame
            EXPECT_NEAR(X.dot(s.sceneN()), -d, 1e-12);  // on the plane
            cv::Mat pix;
            op::projectPoints(std::vector<cv::Vec3d>{flipY(X)}, pix, s.K);
            const cv::Point2d q(Km(0, 2) + scale * x, Km(1, 2) + scale * y);
            const cv::Point2d p(pix.at<cv::Vec2d>(0)[0], pix.at<cv::Vec2d>(0)[1]);
            // The map at the integer pixel nearest q, against the pixel of its own ray.
            const cv::Point qi(cvRound(q.x), cvRound(q.y));
            const cv::Vec3d Xi = flipY(Rm.t() * (Km.inv() * cv::Vec3d(qi.x, qi.y, 1)));
            op::projectPoints(std::vector<cv::Vec3d>{Xi}, pix, s.K);
            EXPECT_NEAR(map1.at<float>(qi), pix.at<cv::Vec2d>(0)[0], 1e-3);
            EXPECT_NEAR(map2.at<float>(qi), pix.at<cv::Vec2d>(0)[1], 1e-3);
            EXPECT_LT(cv::norm(cv::Point2d(map1.at<float>(qi), map2.at<float>(qi)) - p), 3.0);
        }
    // The same maps as initUnwarpMaps with that rotation and matrix.
    cv::Mat u1, u2;
    op::initUnwarpMaps(s.K, cv::noArray(), 1.0, R, newK, size, CV_32FC1, u1, u2);
    EXPECT_EQ(cv::norm(u1, map1, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(u2, map2, cv::NORM_INF), 0);
    EXPECT_THROW(op::initRectifyMaps(s.K, s.sceneN(), size, 0, CV_32FC1, map1, map2), cv::Exception);
    EXPECT_THROW(op::initRectifyMaps(s.K, cv::Vec3d(0, 0, 0), size, 10, CV_32FC1, map1, map2),
                 cv::Exception);
}

TEST(InitRectifyMaps, UnwarperViewMakesTheSameImage)
{
    const cv::Matx33d K = op::composeCameraMatrix(60, cv::Point2d(127.5, 127.5));
    cv::Mat src(256, 256, CV_8UC1);
    cv::RNG rng(8);
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(src, src, cv::Size(0, 0), 2);
    const cv::Vec3d N = cv::normalize(cv::Vec3d(0.3, 0.1, -1));
    const cv::Size size(200, 160);
    cv::Mat map1, map2, newK, R, viaMaps, viaView;
    op::initRectifyMaps(K, N, size, 80, CV_16SC2, map1, map2, 15, cv::Point2d(), 360, newK, R);
    op::Unwarper::create(map1, map2, src.size(), CV_8UC1)->apply(src, viaMaps);
    cv::Ptr<op::Unwarper> view = op::Unwarper::createView(K, cv::noArray(), 1.0,
                                                          op::VIEW_PERSPECTIVE, newK, size,
                                                          src.size(), CV_8UC1);
    view->setRotation(R);
    view->apply(src, viaView);
    EXPECT_LE(cv::norm(viaMaps, viaView, cv::NORM_INF), 8);
    cv::Mat diff;
    cv::absdiff(viaMaps, viaView, diff);
    EXPECT_LT(cv::mean(diff)[0], 0.2);
    cv::Mat reference;
    cv::remap(src, reference, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    EXPECT_LE(cv::norm(reference, viaMaps, cv::NORM_INF), 1);
}

/// The edges of a ground truth: points, and the family from the 3D direction (x or y bars).
struct CeilingLines
{
    cv::Matx33d K;
    cv::Vec3d N;
    std::vector<cv::Mat> lines;
    std::vector<int> groups;
};

#ifdef OMNIPARA_HAVE_RENDERER
CeilingLines fromTruth(const cv::omnipara::render::GroundTruth& truth, const cv::Matx33d& K,
                       const cv::Vec3d& worldX, int minPoints)
{
    CeilingLines c;
    c.K = K;
    for (const auto& plane : truth.planes)
        if (plane.name == "ceiling")
            c.N = plane.normal;
    for (const auto& e : truth.edges)
    {
        if (e.points.rows < minPoints)
            continue;
        const cv::Vec3d d = cv::normalize(e.edge.b - e.edge.a);
        c.lines.push_back(e.points);
        c.groups.push_back(std::abs(d.dot(worldX)) > 0.7 ? 0 : 1);
    }
    return c;
}
#endif

CeilingLines bundledCeiling()
{
    CeilingLines c;
    cv::FileStorage fs(std::string(OMNIPARA_DATA_DIR) + "/render/ceiling.yml.gz",
                       cv::FileStorage::READ);
    if (!fs.isOpened())
        return c;
    cv::Mat K, n;
    fs["camera_matrix"] >> K;
    c.K = cv::Matx33d(K);
    fs["planes"][0]["normal"] >> n;
    c.N = toVec(n);
    for (const cv::FileNode& e : fs["edges"])
    {
        cv::Mat points, p0, p1;
        e["points"] >> points;
        e["p0"] >> p0;
        e["p1"] >> p1;
        if (points.rows < 10)
            continue;
        const cv::Vec3d d = cv::normalize(toVec(p1) - toVec(p0));
        c.lines.push_back(points);
        c.groups.push_back(std::abs(d[0]) > 0.7 ? 0 : 1);
    }
    return c;
}

/// Gaussian noise of sigma pixels on every point (seeded).
std::vector<cv::Mat> noisy(const std::vector<cv::Mat>& lines, double sigma, uint64 seed)
{
    cv::RNG rng(seed);
    std::vector<cv::Mat> out;
    for (const cv::Mat& l : lines)
    {
        cv::Mat n;
        l.reshape(1, l.rows).convertTo(n, CV_64F);
        cv::Mat noise(n.size(), CV_64F);
        rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
        out.push_back(n + noise);
    }
    return out;
}

void checkCeiling(const CeilingLines& c, const std::string& what)
{
    SCOPED_TRACE(what);
    ASSERT_GE(c.lines.size(), 10u);
    // Half a pixel of noise on the ground truth's points, the precision of an edge detector.
    const std::vector<cv::Mat> lines = noisy(c.lines, 0.5, 11);
    cv::Mat normal, stdDev;
    op::estimatePlaneOrientation(lines, c.groups, c.K, normal, stdDev);
    EXPECT_LT(angleDeg(toVec(normal), c.N), 0.5);
    // The predicted deviation agrees with the error to a few sigma.
    EXPECT_LT(angleDeg(toVec(normal), c.N) * CV_PI / 180, 4 * cv::norm(stdDev) + 1e-6);

    // In the rectified view the families meet at 90 degrees (the bars are perpendicular; the
    // estimate did not use it) and every line is straight.
    cv::Mat newK, R, map1, map2;
    op::initRectifyMaps(c.K, normal, cv::Size(400, 400), 100, CV_32FC1, map1, map2, 0,
                        cv::Point2d(), 360, newK, R);
    const double angle = rectifiedAngle(lines, c.groups, 0, 1, c.K, cv::noArray(), 1,
                                        cv::Matx33d(R), cv::Matx33d(newK));
    EXPECT_NEAR(angle, 90, 0.5);

    // The same through the automatic grouping.
    cv::Mat groups;
    const int count = op::groupParallelLineImages(lines, c.K, groups);
    ASSERT_GE(count, 2);
    cv::Mat autoNormal;
    op::estimatePlaneOrientation(lines, groups, c.K, autoNormal);
    EXPECT_LT(angleDeg(toVec(autoNormal), c.N), 0.5);
    std::vector<int> g(groups.begin<int>(), groups.end<int>());
    op::initRectifyMaps(c.K, autoNormal, cv::Size(400, 400), 100, CV_32FC1, map1, map2, 0,
                        cv::Point2d(), 360, newK, R);
    const double autoAngle = rectifiedAngle(lines, g, 0, 1, c.K, cv::noArray(), 1,
                                            cv::Matx33d(R), cv::Matx33d(newK));
    EXPECT_NEAR(autoAngle, 90, 0.5);
    measured("%s: %zu line images; labelled: normal error %.4f deg (predicted "
             "std %.4f deg), families at %.4f deg; grouped automatically into %d sets: normal "
             "error %.4f deg, families at %.4f deg", what.c_str(), lines.size(),
             angleDeg(toVec(normal), c.N), cv::norm(stdDev) * 180 / CV_PI, angle, count,
             angleDeg(toVec(autoNormal), c.N), autoAngle);
}

TEST(RectifyCeiling, BundledRenderFacingTheCeiling)
{
    const CeilingLines c = bundledCeiling();
    checkCeiling(c, "data/render/ceiling");
}

#ifdef OMNIPARA_HAVE_RENDERER
TEST(RectifyCeiling, RenderedTiltedPoses)
{
    namespace r = cv::omnipara::render;
    const r::Scene scene = r::makeScene("ceiling");
    const r::Renderer renderer(scene);
    r::Device device;
    device.imageSize = cv::Size(512, 512);
    device.f = 110;
    device.center = cv::Point2d(255.3, 256.8);
    for (int pose : {1, 2})
    {
        const r::Pose p = scene.posePresets[pose];
        const r::GroundTruth truth = renderer.groundTruth(device, p);
        // The world's x axis in the camera frame of the edges.
        const cv::Vec3d worldX = flipY(p.R.t() * cv::Vec3d(1, 0, 0));
        checkCeiling(fromTruth(truth, device.cameraMatrix(), worldX, 10),
                     "pose " + std::to_string(pose));
    }
}
#endif

/// The ground truth of a bundled render: its camera, the ceiling's normal, its edge points.
CeilingLines bundledTruth(const std::string& name)
{
    CeilingLines c;
    cv::FileStorage fs(std::string(OMNIPARA_DATA_DIR) + "/render/" + name + ".yml.gz",
                       cv::FileStorage::READ);
    if (!fs.isOpened())
        return c;
    cv::Mat K, n;
    fs["camera_matrix"] >> K;
    c.K = cv::Matx33d(K);
    fs["planes"][0]["normal"] >> n;
    c.N = toVec(n);
    for (const cv::FileNode& e : fs["edges"])
    {
        cv::Mat points;
        e["points"] >> points;
        if (points.rows >= 10)
            c.lines.push_back(points);
    }
    return c;
}

TEST(RectifyCeiling, RenderedPicturesRectifyToRightAngles)
{
    // The picture itself, remapped to the plane: the bars' edge directions are measured from
    // the rectified image's gradients, not from the line images.
    for (const std::string name : {"ceiling", "ceiling_tilted"})
    {
        SCOPED_TRACE(name);
        const CeilingLines c = bundledTruth(name);
        ASSERT_GE(c.lines.size(), 10u);
        const cv::Mat picture = cv::imread(std::string(OMNIPARA_DATA_DIR) + "/render/" + name +
                                           ".png", cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(picture.empty());
        const std::vector<cv::Mat> lines = noisy(c.lines, 0.5, 21);
        cv::Mat groups, normal;
        ASSERT_GE(op::groupParallelLineImages(lines, c.K, groups), 2);
        op::estimatePlaneOrientation(lines, groups, c.K, normal);
        EXPECT_LT(angleDeg(toVec(normal), c.N), 0.5);

        const cv::Size size(400, 400);
        auto measure = [&](const cv::Vec3d& n) {
            cv::Mat map1, map2, rectified;
            op::initRectifyMaps(c.K, n, size, 200, CV_32FC1, map1, map2);
            cv::remap(picture, rectified, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
            const EdgeFamilies e = edgeFamilies(rectified, rectifiedValid(map1, map2, c.K));
            return orientationAngle(e.whole[0], e.whole[1]);
        };
        const double angle = measure(toVec(normal));
        EXPECT_NEAR(angle, 90, 0.5);
        // The measurement sees a wrong normal: 3 degrees off about an axis between the
        // families, the tilted view's families are not square. (Facing the ceiling, a tilt
        // makes each family converge symmetrically and leaves the mean angle near 90.)
        const cv::Vec3d wrong = cv::Matx33d(op::viewRotation(30, 3, 0)).t() * toVec(normal);
        const double wrongAngle = measure(wrong);
        if (name == "ceiling_tilted")
        {
            EXPECT_GT(std::abs(wrongAngle - 90), 1.0);
        }
        measured("%s.png rectified: edge families at %.3f deg (with the normal "
                 "3 deg off: %.3f deg)", name.c_str(), angle, wrongAngle);
    }
}

using omnipara_test::runSample;
using omnipara_test::SampleRun;
using omnipara_test::slurp;
using omnipara_test::tempPath;

SampleRun runRectify(const std::string& args)
{
    return runSample("omnipara_rectify", args);
}

TEST(OmniparaRectify, WritesTheRectifiedImageAndTheStepsOfFigure5)
{
    const std::string data = std::string(OMNIPARA_DATA_DIR) + "/render/ceiling_tilted";
    const std::string output = tempPath("rectified.png"), steps = tempPath("fig5");
    const SampleRun run = runRectify("--image=" + data + ".png --camera=" + data + ".yml.gz" +
                                     " --points=" + data + ".yml.gz --output=" + output +
                                     " --size=300x200 --steps=" + steps);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("2 sets of parallel lines"), std::string::npos) << run.out;
    // The printed normal is the ground truth's.
    const size_t at = run.out.find("plane normal (");
    ASSERT_NE(at, std::string::npos) << run.out;
    cv::Vec3d n;
    ASSERT_EQ(std::sscanf(run.out.c_str() + at, "plane normal (%lf, %lf, %lf)", &n[0], &n[1], &n[2]), 3);
    EXPECT_LT(angleDeg(n, bundledTruth("ceiling_tilted").N), 0.01);
    const cv::Mat rectified = cv::imread(output);
    EXPECT_EQ(rectified.size(), cv::Size(300, 200));
    for (const char* step : {"_b_circles", "_c_line_images", "_d_vanishing_points", "_e_horizon",
                             "_f_rectified"})
        EXPECT_FALSE(cv::imread(steps + step + ".png").empty()) << step;
    EXPECT_EQ(cv::norm(cv::imread(steps + "_f_rectified.png"), rectified, cv::NORM_INF), 0);
}

TEST(OmniparaRectify, UsesTheDistortionAndXiOfTheCameraFile)
{
    // Exact line images of a plane through a camera with distortion and xi != 1: the sample
    // reads D and xi from the camera file, finds the true normal, and rectifies exactly as
    // initRectifyMaps(K, D, xi, ...); the same K written without them (the ideal camera)
    // gives another normal and another picture.
    cv::RNG rng(1);
    const PlaneScene s = distortedPlaneScene(0, rng);
    const std::string points = tempPath("points.yml"), picturePath = tempPath("picture.png");
    {
        cv::FileStorage fs(points, cv::FileStorage::WRITE);
        fs << "lines" << "[";
        for (const cv::Mat& l : s.lines)
            fs << l;
        fs << "]" << "groups" << s.groups;
    }
    cv::Mat picture(480, 640, CV_8UC3);
    cv::RNG prng(3);
    prng.fill(picture, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(picture, picture, cv::Size(5, 5), 1.5);
    ASSERT_TRUE(cv::imwrite(picturePath, picture));

    auto rectify = [&](const std::string& camera, cv::Vec3d& normal) {
        const std::string output = tempPath("rectified_" + camera + ".png");
        const SampleRun run = runRectify("--image=" + picturePath + " --camera=" +
                                         tempPath(camera) + " --points=" + points +
                                         " --output=" + output + " --size=200x150");
        EXPECT_EQ(run.status, 0) << run.err;
        const size_t at = run.out.find("plane normal (");
        EXPECT_NE(at, std::string::npos) << run.out;
        if (at != std::string::npos)
        {
            EXPECT_EQ(std::sscanf(run.out.c_str() + at, "plane normal (%lf, %lf, %lf)",
                                  &normal[0], &normal[1], &normal[2]), 3);
        }
        return cv::imread(output);
    };
    op::writeCameraFile(tempPath("distorted.yml"), s.K, s.D, s.xi, picture.size());
    op::writeCameraFile(tempPath("ideal.yml"), s.K, picture.size());
    cv::Vec3d withD, ideal;
    const cv::Mat rectified = rectify("distorted.yml", withD);
    const cv::Mat idealRectified = rectify("ideal.yml", ideal);
    ASSERT_FALSE(rectified.empty());
    // Printed with 6 decimals.
    EXPECT_LT(angleDeg(withD, s.sceneN()), 1e-3);
    EXPECT_GT(angleDeg(ideal, s.sceneN()), 0.5);

    const double scale = 100 / std::tan(60 * CV_PI / 180);  // --fov 120 over 200 pixels
    cv::Mat map1, map2, expected;
    op::initRectifyMaps(s.K, s.D, s.xi, withD, cv::Size(200, 150), scale, CV_16SC2, map1, map2);
    cv::remap(picture, expected, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    EXPECT_LE(cv::norm(rectified, expected, cv::NORM_INF), 1);
    EXPECT_GT(cv::norm(idealRectified, rectified, cv::NORM_INF), 50);
}

TEST(OmniparaRectify, FailsWithOneLineOnBadInput)
{
    const std::string data = std::string(OMNIPARA_DATA_DIR) + "/render/ceiling_tilted";
    const std::string good = "--image=" + data + ".png --camera=" + data + ".yml.gz --points=" +
                             data + ".yml.gz --output=" + tempPath("out.png");
    auto expectOneLine = [](const SampleRun& run, const std::string& what) {
        EXPECT_NE(run.status, 0);
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
        EXPECT_NE(run.err.find(what), std::string::npos) << run.err;
    };
    expectOneLine(runRectify("--image=" + data + ".png"), "are required");
    expectOneLine(runRectify(good + " --size=0x10"), "--size must be");
    expectOneLine(runRectify(good + " --fov=180"), "--fov must be");
    expectOneLine(runRectify(good + " --bogus=1"), "unknown option");
    expectOneLine(runRectify(good + " --sets=0,5"), "--sets must list set numbers from 0 to 1");
    expectOneLine(runRectify("--image=" + tempPath("missing.png") + " --camera=" + data +
                             ".yml.gz --output=" + tempPath("o.png")), "cannot read the image");
    // The bundled ceiling's camera is for 256x256 pictures, not the tilted one's 384x384.
    expectOneLine(runRectify("--image=" + data + ".png --camera=" + std::string(OMNIPARA_DATA_DIR) +
                             "/render/ceiling.yml.gz --output=" + tempPath("o.png")),
                  "but the camera is for 256x256");
    // Points of one family only: no second set.
    const std::string one = tempPath("one_family.yml");
    {
        const CeilingLines c = bundledTruth("ceiling_tilted");
        cv::Mat groups;
        op::groupParallelLineImages(c.lines, c.K, groups);
        cv::FileStorage fs(one, cv::FileStorage::WRITE);
        fs << "lines" << "[";
        for (size_t j = 0; j < c.lines.size(); ++j)
            if (groups.at<int>(static_cast<int>(j)) == 0)
                fs << c.lines[j];
        fs << "]";
    }
    expectOneLine(runRectify("--image=" + data + ".png --camera=" + data + ".yml.gz --points=" +
                             one + " --output=" + tempPath("o.png")), "found 1 set(s)");
    std::remove(one.c_str());
}

TEST(RectifyCeiling, DetectedLineImagesOfTheTiltedRender)
{
    // The whole chain from the picture: line images detected with the true camera, grouped
    // automatically, the ceiling's normal, the families in the rectified view.
    const CeilingLines truth = bundledTruth("ceiling_tilted");
    ASSERT_GE(truth.lines.size(), 10u);
    const cv::Mat picture = cv::imread(std::string(OMNIPARA_DATA_DIR) +
                                       "/render/ceiling_tilted.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(picture.empty());
    std::vector<cv::Mat> lines;
    op::detectLineImages(picture, cv::noArray(), lines, truth.K);
    ASSERT_GE(lines.size(), 20u);
    cv::Mat groups, normal, stdDev;
    ASSERT_EQ(op::groupParallelLineImages(lines, truth.K, groups), 2);
    op::estimatePlaneOrientation(lines, groups, truth.K, normal, stdDev);
    const double error = angleDeg(toVec(normal), truth.N);
    EXPECT_LT(error, 0.5);
    cv::Mat newK, R, map1, map2;
    op::initRectifyMaps(truth.K, normal, cv::Size(400, 400), 100, CV_32FC1, map1, map2, 0,
                        cv::Point2d(), 360, newK, R);
    std::vector<int> g(groups.begin<int>(), groups.end<int>());
    const double angle = rectifiedAngle(lines, g, 0, 1, truth.K, cv::noArray(), 1,
                                        cv::Matx33d(R), cv::Matx33d(newK));
    EXPECT_NEAR(angle, 90, 0.5);
    measured("ceiling_tilted.png, %zu detected line images: normal error %.4f deg "
             "(predicted std %.4f deg), families at %.4f deg", lines.size(), error,
             cv::norm(stdDev) * 180 / CV_PI, angle);
}

TEST(RectifyRealPictures, CorridorFloorTilesMeetAtRightAngles)
{
    // C. Mei's corridor pictures (../shared/real/, not part of the repository): calibrated from
    // their own line images, the floor's two families of tile joints rectified. The joints
    // are perpendicular; the estimate does not use it. The floor is below the viewpoint, on
    // the side of the lens (+z, the image center, where the camera's holder stands).
    const std::string dir = OMNIPARA_REAL_DIR;
    for (const std::string name : {"img_para_002.png", "img_para_005.png"})
    {
        const cv::Mat gray = cv::imread(dir + "/" + name, cv::IMREAD_GRAYSCALE);
        if (gray.empty())
            GTEST_SKIP() << dir << "/" << name << " is not there";
        SCOPED_TRACE(name);
        // The camera with the radial distortion that a real lens has
        // (docs/calibrating_real_devices.md), and the line images of its last detection.
        op::PictureCalibrationParams params;
        params.flags |= op::CALIB_RADIAL_DISTORTION;
        const op::PictureCalibration calibration =
                op::calibrateFromPictures(std::vector<cv::Mat>{gray}, cv::noArray(), params);
        const cv::Matx33d K = calibration.K;
        const cv::Mat& D = calibration.D;
        const double xi = calibration.xi;
        const std::vector<cv::Mat>& lines = calibration.lineImages;

        cv::Mat groups, directions;
        const int count = op::groupParallelLineImages(lines, K, D, xi, groups, directions);
        ASSERT_GE(count, 2);
        // The floor's families: the two largest sets whose direction is across the mirror
        // axis (the camera stands upright; the largest set of all is the vertical edges).
        std::vector<int> chosen;
        for (int g = 0; g < count && chosen.size() < 2; ++g)
            if (std::abs(directions.at<cv::Vec3d>(g)[2]) < 0.2)
                chosen.push_back(g);
        ASSERT_EQ(chosen.size(), 2u);
        for (int j = 0; j < static_cast<int>(groups.total()); ++j)
        {
            int& label = groups.at<int>(j);
            if (label != chosen[0] && label != chosen[1])
                label = -1;
        }
        cv::Mat normal, stdDev, vps;
        op::estimatePlaneOrientation(lines, groups, K, D, xi, normal, stdDev, vps);
        // From the floor up towards the viewpoint: along -z.
        EXPECT_LT(normal.at<double>(2), -0.9);
        // The families' directions on the plane, from their vanishing points.
        cv::Mat rays;
        op::backprojectPoints(vps, rays, K, D, xi);
        const double angle = angleDeg(rays.at<cv::Vec3d>(0), rays.at<cv::Vec3d>(2));
        EXPECT_NEAR(std::min(angle, 180 - angle), 90, 0.5);
        // The same measured in the rectified view, from the line images' points that it shows
        // (beyond it, towards the plane's horizon, a pixel of the picture spans many of the
        // view's, and the joints seen there are no straighter than the ideal model is true).
        const cv::Size view(800, 800);
        cv::Mat newK, R, map1, map2;
        op::initRectifyMaps(K, D, xi, normal, view, 107, CV_32FC1, map1, map2, 0, cv::Point2d(),
                            360, newK, R);
        std::vector<int> g(groups.begin<int>(), groups.end<int>());
        const double viewAngle = rectifiedAngle(lines, g, chosen[0], chosen[1], K, D, xi,
                                                cv::Matx33d(R), cv::Matx33d(newK), nullptr, view);
        EXPECT_NEAR(viewAngle, 90, 0.5);
        measured("%s: normal %.3f deg from the mirror axis (std %.3f deg), tile "
                 "joints at %.3f deg (vanishing points), %.3f deg (rectified points)",
                 name.c_str(), std::acos(std::abs(normal.at<double>(2))) * 180 / CV_PI,
                 cv::norm(stdDev) * 180 / CV_PI, std::min(angle, 180 - angle), viewAngle);
    }
}

TEST(OmniparaRectify, OnARealPictureAsksForThePlanesSetsAndRectifiesTheOnesItSuggests)
{
    // The corridor of img_para_002.png holds the lines of several planes: without --sets the
    // program refuses in one line and names the two largest sets across the mirror axis, the
    // floor's tile joints, whose plane is then found across the axis.
    const std::string picture = std::string(OMNIPARA_REAL_DIR) + "/img_para_002.png";
    if (cv::imread(picture, cv::IMREAD_GRAYSCALE).empty())
        GTEST_SKIP() << picture << " is not there";
    const std::string camera = tempPath("camera.yml"), output = tempPath("floor.png");
    const std::string args = "--image=" + picture + " --camera=" + camera + " --output=" + output;
    const SampleRun refused = runRectify(args + " --calibrate");
    EXPECT_NE(refused.status, 0);
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    const size_t at = refused.err.find("--sets=");
    ASSERT_NE(at, std::string::npos) << refused.err;
    int a = -1, b = -1;
    ASSERT_EQ(std::sscanf(refused.err.c_str() + at, "--sets=%d,%d", &a, &b), 2) << refused.err;
    EXPECT_TRUE(cv::imread(output).empty()) << "a refused run wrote the rectified view";

    const SampleRun run = runRectify(args + cv::format(" --sets=%d,%d", a, b));
    ASSERT_EQ(run.status, 0) << run.err;
    const size_t n = run.out.find("plane normal (");
    ASSERT_NE(n, std::string::npos) << run.out;
    cv::Vec3d normal;
    ASSERT_EQ(std::sscanf(run.out.c_str() + n, "plane normal (%lf, %lf, %lf)", &normal[0],
                          &normal[1], &normal[2]), 3);
    EXPECT_LT(std::acos(std::abs(normal[2])) * 180 / CV_PI, 3.0) << normal;
    EXPECT_FALSE(cv::imread(output).empty());
}

TEST(OmniparaRectifyNoise, TheRefinementsErrorIsWhatItPredicts)
{
    // The noise study's table, a row per noise level: the ML's RMS error against its predicted
    // RMS. A truth compared in the wrong frame gives errors of tens of degrees at any noise.
    const SampleRun run = runSample("omnipara_rectify_noise", "--trials=40");
    ASSERT_EQ(run.status, 0) << run.err;
    std::istringstream table(run.out);
    std::string line;
    int rows = 0;
    while (std::getline(table, line))
    {
        double noise, closed, ml, predicted, ratio;
        if (std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf", &noise, &closed, &ml, &predicted,
                        &ratio) != 5)
            continue;
        ++rows;
        SCOPED_TRACE(line);
        EXPECT_LT(ml, 1.0);  // degrees: 6 lines of 30 points a set, up to 4 px of noise
        EXPECT_GT(ratio, 0.7);
        EXPECT_LT(ratio, 1.5);
        EXPECT_LE(ml, 1.1 * closed);
    }
    EXPECT_EQ(rows, 6) << run.out;
}

}  // namespace
