// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
//
// The mirror-boundary baseline (the paper's section 4.2): the rim circle of the mirror, found
// as the edge of the bright disc, and the camera matrix it gives with a known field of view.
#include "precomp.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cv {
namespace omnipara {

namespace {

/// The image as one grey CV_32F channel.
Mat greyImage(const Mat& image)
{
    const int depth = image.depth(), channels = image.channels();
    if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
        CV_Error(Error::StsUnsupportedFormat,
                 "detectMirrorBoundary: the image must be 8-bit, 16-bit or 32-bit float");
    if (channels != 1 && channels != 3 && channels != 4)
        CV_Error(Error::StsUnsupportedFormat,
                 "detectMirrorBoundary: the image must have 1, 3 or 4 channels");
    Mat grey;
    if (channels == 1)
        grey = image;
    else
        cvtColor(image, grey, channels == 3 ? COLOR_BGR2GRAY : COLOR_BGRA2GRAY);
    Mat out;
    grey.convertTo(out, CV_32F);
    return out;
}

/// Geometric least-squares circle (cx, cy, r) through points, Gauss-Newton from `start`.
Vec3d fitCircleGeometric(const std::vector<Point2d>& points, Vec3d start)
{
    Vec3d c = start;
    for (int iteration = 0; iteration < 20; ++iteration)
    {
        Matx33d JtJ = Matx33d::zeros();
        Vec3d Jtr(0, 0, 0);
        for (const Point2d& p : points)
        {
            const double dx = p.x - c[0], dy = p.y - c[1], d = std::hypot(dx, dy);
            if (d < 1e-12)
                continue;
            const Vec3d J(-dx / d, -dy / d, -1);
            const double r = d - c[2];
            JtJ += J * J.t();
            Jtr += r * J;
        }
        Vec3d step;
        if (!solve(JtJ, -Jtr, step, DECOMP_CHOLESKY))
            break;
        c += step;
        if (norm(step) < 1e-9)
            break;
    }
    return c;
}

/// The circle through three points, or false when they are (nearly) collinear.
bool circleThrough(const Point2d& a, const Point2d& b, const Point2d& c, Vec3d& circle)
{
    const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
    const double d = 2 * (bx * cy - by * cx);
    const double scale = (bx * bx + by * by) * (cx * cx + cy * cy);
    if (!(std::abs(d) > 1e-9 * std::sqrt(scale)))
        return false;
    const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    const double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
    circle = Vec3d(a.x + ux, a.y + uy, std::hypot(ux, uy));
    return true;
}

/// RANSAC over triples (a fixed seed: the result is deterministic), then least squares on the
/// inliers, trimmed once more at three robust standard deviations.
Vec3d fitCircleRobust(const std::vector<Point2d>& points, double threshold, const Vec3d& guess)
{
    const int n = static_cast<int>(points.size());
    RNG rng(0x6d6972);
    Vec3d best = guess;
    int bestCount = -1;
    for (int trial = 0; trial < 300; ++trial)
    {
        const int i = rng.uniform(0, n), j = rng.uniform(0, n), k = rng.uniform(0, n);
        Vec3d circle;
        if (i == j || j == k || i == k || !circleThrough(points[i], points[j], points[k], circle))
            continue;
        int count = 0;
        for (const Point2d& p : points)
            count += std::abs(std::hypot(p.x - circle[0], p.y - circle[1]) - circle[2]) < threshold;
        if (count > bestCount)
        {
            bestCount = count;
            best = circle;
        }
    }
    std::vector<Point2d> inliers;
    for (int pass = 0; pass < 2; ++pass)
    {
        inliers.clear();
        std::vector<double> residuals;
        for (const Point2d& p : points)
        {
            const double e = std::abs(std::hypot(p.x - best[0], p.y - best[1]) - best[2]);
            residuals.push_back(e);
        }
        double bound = threshold;
        if (pass > 0)
        {
            std::vector<double> sorted = residuals;
            std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
            bound = std::min(threshold, std::max(0.05, 3 * 1.4826 * sorted[sorted.size() / 2]));
        }
        for (int i = 0; i < n; ++i)
            if (residuals[i] < bound)
                inliers.push_back(points[i]);
        if (inliers.size() < 3)
            break;
        best = fitCircleGeometric(inliers, best);
    }
    return best;
}

/// Bilinear sample of a CV_32F image (the caller keeps (x, y) inside).
inline float sampleAt(const Mat& image, double x, double y)
{
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
    const float* r0 = image.ptr<float>(y0);
    const float* r1 = image.ptr<float>(std::min(y0 + 1, image.rows - 1));
    const int x1 = std::min(x0 + 1, image.cols - 1);
    return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x1]);
}

/// Otsu's threshold of the 8-bit values in [lo, hi] (the histogram restricted to them).
int otsuLevel(const std::vector<double>& histogram, int lo, int hi)
{
    double total = 0, sum = 0;
    for (int v = lo; v <= hi; ++v)
    {
        total += histogram[v];
        sum += v * histogram[v];
    }
    double below = 0, belowSum = 0, best = -1;
    int level = (lo + hi) / 2;
    for (int v = lo; v < hi; ++v)
    {
        below += histogram[v];
        belowSum += v * histogram[v];
        const double above = total - below;
        if (below == 0 || above == 0)
            continue;
        const double m0 = belowSum / below, m1 = (sum - belowSum) / above;
        const double between = below * above * (m0 - m1) * (m0 - m1);
        if (between > best)
        {
            best = between;
            level = v;
        }
    }
    return level;
}

/// The circle of the largest region of `bright` from the points of its outline on its convex
/// hull and away from the image border (the rim may leave the image), with a score: the
/// fraction of those points on the circle times the fraction of the circle (inside the image)
/// that the region covers. False when there is no such region.
bool regionCircle(const Mat& bright, Vec3d& circle, double& score)
{
    std::vector<std::vector<Point>> contours;
    findContours(bright.clone(), contours, RETR_EXTERNAL, CHAIN_APPROX_NONE);
    if (contours.empty())
        return false;
    size_t largest = 0;
    for (size_t i = 1; i < contours.size(); ++i)
        if (contourArea(contours[i]) > contourArea(contours[largest]))
            largest = i;
    const std::vector<Point>& outline = contours[largest];
    std::vector<Point> hull;
    convexHull(outline, hull);
    std::vector<Point2d> rim;
    for (const Point& p : outline)
    {
        if (p.x <= 1 || p.y <= 1 || p.x >= bright.cols - 2 || p.y >= bright.rows - 2)
            continue;
        if (pointPolygonTest(hull, Point2f(static_cast<float>(p.x), static_cast<float>(p.y)), true) < 1.5)
            rim.push_back(Point2d(p.x, p.y));
    }
    if (rim.size() < 10)
        return false;
    const Vec4d c = fitCircle(rim, CIRCLE_FIT_HYPER);
    if (!(c[0] > 0))
        return false;
    circle = Vec3d(-c[1] / (2 * c[0]), -c[2] / (2 * c[0]), 1 / (2 * c[0]));
    circle = fitCircleRobust(rim, std::max(2.0, 0.02 * circle[2]), circle);
    if (!(circle[2] > 0.1 * std::min(bright.cols, bright.rows)) || !std::isfinite(circle[0]) ||
        !std::isfinite(circle[1]))
        return false;
    const double tolerance = std::max(2.0, 0.02 * circle[2]);
    int on = 0;
    for (const Point2d& p : rim)
        on += std::abs(std::hypot(p.x - circle[0], p.y - circle[1]) - circle[2]) < tolerance;
    Mat disc(bright.size(), CV_8U, Scalar(0));
    cv::circle(disc, Point(cvRound(circle[0] * 16), cvRound(circle[1] * 16)), cvRound(circle[2] * 16),
               Scalar(255), -1, LINE_8, 4);
    Mat region(bright.size(), CV_8U, Scalar(0));
    drawContours(region, contours, static_cast<int>(largest), Scalar(255), FILLED);
    const double inside = countNonZero(disc);
    if (inside == 0)
        return false;
    score = static_cast<double>(on) / rim.size() * countNonZero(disc & region) / inside;
    return true;
}

/// Stage 1: a circle from the outline of the bright disc, on a reduced image. The disc is
/// neither the brightest nor the darkest part of every picture (a white target on a grey
/// scene, a grey housing around a black mount): three thresholds are tried, Otsu's and Otsu's
/// within each of its two classes, and the roundest, fullest region wins.
Vec3d initialCircle(const Mat& grey, const Mat& mask)
{
    const double scale = std::min(1.0, 512.0 / std::max(grey.cols, grey.rows));
    Mat small, smallMask;
    resize(grey, small, Size(), scale, scale, INTER_AREA);
    GaussianBlur(small, small, Size(0, 0), 1.5);
    double lo, hi;
    minMaxLoc(small, &lo, &hi);
    if (!(hi > lo))
        CV_Error(Error::StsError, "detectMirrorBoundary: the image is uniform: no mirror disc");
    Mat bytes;
    small.convertTo(bytes, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
    if (!mask.empty())
        resize(mask, smallMask, small.size(), 0, 0, INTER_NEAREST);
    std::vector<double> histogram(256, 0);
    for (int y = 0; y < bytes.rows; ++y)
        for (int x = 0; x < bytes.cols; ++x)
            if (smallMask.empty() || smallMask.at<uchar>(y, x))
                histogram[bytes.at<uchar>(y, x)] += 1;
    const int middle = otsuLevel(histogram, 0, 255);
    const int levels[] = {middle, otsuLevel(histogram, 0, middle), otsuLevel(histogram, middle + 1, 255)};

    Vec3d best(0, 0, 0);
    double bestScore = -1;
    for (int level : levels)
    {
        Mat bright = bytes > level;
        if (!smallMask.empty())
            bright &= smallMask != 0;
        morphologyEx(bright, bright, MORPH_OPEN, getStructuringElement(MORPH_ELLIPSE, Size(5, 5)));
        Vec3d circle;
        double score = 0;
        if (regionCircle(bright, circle, score) && score > bestScore)
        {
            bestScore = score;
            best = circle;
        }
    }
    if (bestScore < 0)
        CV_Error(Error::StsError, "detectMirrorBoundary: no round bright disc found in the image");
    return Vec3d(best[0] / scale, best[1] / scale, best[2] / scale);
}

/// Stage 2: one pass of the subpixel search along rays, within `window` pixels of the circle.
bool refineCircle(const Mat& smooth, Vec3d& circle, double window)
{
    const int rays = 720;
    const double step = 0.25;
    std::vector<Point2d> points;
    std::vector<float> profile, slopes;
    for (int k = 0; k < rays; ++k)
    {
        const double phi = 2 * CV_PI * k / rays, dx = std::cos(phi), dy = std::sin(phi);
        const double t0 = circle[2] - window, t1 = circle[2] + window;
        if (t0 <= 0)
            continue;
        const double xa = circle[0] + t0 * dx, ya = circle[1] + t0 * dy;
        const double xb = circle[0] + t1 * dx, yb = circle[1] + t1 * dy;
        const double margin = 1;
        if (std::min(xa, xb) < margin || std::min(ya, yb) < margin ||
            std::max(xa, xb) > smooth.cols - 1 - margin || std::max(ya, yb) > smooth.rows - 1 - margin)
            continue;
        const int n = static_cast<int>((t1 - t0) / step) + 1;
        profile.resize(n);
        for (int i = 0; i < n; ++i)
            profile[i] = sampleAt(smooth, circle[0] + (t0 + i * step) * dx,
                                  circle[1] + (t0 + i * step) * dy);
        // Bright inside, dark outside: the outermost local minimum of the derivative (central
        // differences) that reaches a third of the steepest one along the ray. Beyond the rim
        // lies the dark mount, with no bright-to-dark step: a stronger edge of the scene
        // inside the rim (a white target on grey) is not taken.
        slopes.assign(n, 0.f);
        float steepest = 0;
        for (int i = 1; i + 1 < n; ++i)
        {
            slopes[i] = profile[i + 1] - profile[i - 1];
            steepest = std::min(steepest, slopes[i]);
        }
        if (!(steepest < 0))
            continue;
        int best = -1;
        for (int i = n - 3; i >= 2; --i)
            if (slopes[i] <= steepest / 3 && slopes[i] <= slopes[i - 1] && slopes[i] <= slopes[i + 1])
            {
                best = i;
                break;
            }
        if (best < 2 || best > n - 3)
            continue;
        const float bestSlope = slopes[best];
        const double sm = profile[best] - profile[best - 2], s0 = bestSlope,
                     sp = profile[best + 2] - profile[best];
        const double denominator = sm - 2 * s0 + sp;
        const double offset = denominator != 0 ? std::max(-0.5, std::min(0.5, 0.5 * (sm - sp) / denominator)) : 0;
        const double t = t0 + (best + offset) * step;
        points.push_back(Point2d(circle[0] + t * dx, circle[1] + t * dy));
    }
    if (points.size() < static_cast<size_t>(rays / 20))
        return false;
    circle = fitCircleRobust(points, std::max(1.0, window / 4), circle);
    return true;
}

}  // namespace

Vec3d detectMirrorBoundary(InputArray _image, InputArray _mask)
{
    const Mat image = _image.getMat();
    if (image.empty())
        CV_Error(Error::StsBadArg, "detectMirrorBoundary: the image is empty");
    const Mat grey = greyImage(image);
    Mat mask;
    if (!_mask.empty())
    {
        mask = _mask.getMat();
        if (mask.type() != CV_8UC1)
            CV_Error(Error::StsBadArg, "detectMirrorBoundary: the mask must be 8-bit single-channel");
        if (mask.size() != image.size())
            CV_Error(Error::StsBadSize,
                     cv::format("detectMirrorBoundary: the mask is %dx%d, the image %dx%d",
                                mask.cols, mask.rows, image.cols, image.rows));
    }
    Vec3d circle = initialCircle(grey, mask);

    Mat smooth;
    GaussianBlur(grey, smooth, Size(0, 0), 1.0);
    const double windows[] = {0.1 * circle[2], 12, 6, 3};
    for (double window : windows)
        if (!refineCircle(smooth, circle, std::max(window, 3.0)))
            CV_Error(Error::StsError,
                     "detectMirrorBoundary: too few rim points inside the image (fewer than 36 rays)");
    if (!(circle[2] > 0) || !std::isfinite(circle[0]) || !std::isfinite(circle[1]))
        CV_Error(Error::StsError, "detectMirrorBoundary: the rim fit failed");
    return circle;
}

Matx33d calibrateFromMirrorBoundary(Vec3d boundary, double fieldOfView)
{
    if (!(fieldOfView > 0 && fieldOfView < 360))
        CV_Error(Error::StsOutOfRange,
                 cv::format("calibrateFromMirrorBoundary: the field of view must be in (0, 360) "
                            "degrees, got %g", fieldOfView));
    if (!(boundary[2] > 0) || !std::isfinite(boundary[2]) || !std::isfinite(boundary[0]) ||
        !std::isfinite(boundary[1]))
        CV_Error(Error::StsOutOfRange,
                 cv::format("calibrateFromMirrorBoundary: the rim needs a finite center and a "
                            "positive radius, got (%g, %g, %g)", boundary[0], boundary[1], boundary[2]));
    // r = 2f tan(fov / 4): the rim is at fov / 2 from the axis, imaged at 2f tan(theta / 2).
    const double f = boundary[2] / (2 * std::tan(fieldOfView * CV_PI / 720));
    return composeCameraMatrix(f, Point2d(boundary[0], boundary[1]));
}

}  // namespace omnipara
}  // namespace cv
