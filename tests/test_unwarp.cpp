// Tests of the unwarping API (unwarp.hpp), written from the header's contract: the maps against
// cv::omnidir::initUndistortRectifyMap and the header's ray formulas, the view helpers against
// their formulas, Unwarper against cv::remap, the re-aimed view against remapping with the
// maps, bad input, and apply() from two threads. No files are read or written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara/camera.hpp>
#include <opencv2/omnipara/unwarp.hpp>

#include "measured.hpp"

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;

const int kViews[] = {op::VIEW_PERSPECTIVE, op::VIEW_CYLINDRICAL, op::VIEW_LONGLAT,
                      op::VIEW_STEREOGRAPHIC};
const int kSourceTypes[] = {CV_8UC1, CV_8UC3, CV_8UC4};

/// Map tolerance: 1e-3 px, or two float ulps of the coordinate where that is more (beyond
/// 8192 px): both maps are floats, and omnidir's is its double rounded once, so 1e-3 px is
/// what the stored type allows up to there.
double mapTolerance(double u, double v)
{
    const double m = std::max(std::abs(u), std::abs(v));
    int e = 0;
    std::frexp(m, &e);  // m = f 2^e, f in [0.5, 1): one ulp of a float is 2^(e - 24)
    return std::max(1e-3, 2 * std::ldexp(1.0, e - 24));
}

/// Omnidir's maps are compared where they are finite and inside this window.
const double kMapWindow = 1e5;

std::string viewName(int view)
{
    switch (view)
    {
    case op::VIEW_PERSPECTIVE: return "perspective";
    case op::VIEW_CYLINDRICAL: return "cylindrical";
    case op::VIEW_LONGLAT: return "longlat";
    case op::VIEW_STEREOGRAPHIC: return "stereographic";
    }
    return "view " + std::to_string(view);
}

/// The camera of the source image and the parameters of one view of it.
struct ViewCase
{
    cv::Matx33d K = cv::Matx33d::eye();
    cv::Vec4d D = cv::Vec4d::all(0);
    double xi = 1;
    int view = op::VIEW_PERSPECTIVE;
    cv::Matx33d newK = cv::Matx33d::eye();
    cv::Size size{160, 120};
    cv::Matx33d R = cv::Matx33d::eye();
    double fov = 360;
    /// Pass K, D, R, newK as CV_32F (rounded here, so that the references see the same values).
    bool useFloat = false;
    /// Pass R as a Rodrigues vector.
    bool useRotationVector = false;
    /// R is taken from the camera frame (VIEW_CAMERA_FRAME, cv::omnidir's maps) rather than the
    /// scene frame, whose views omnidir makes with R diag(1, -1, 1).
    bool cameraFrame = true;

    std::string describe() const
    {
        std::ostringstream s;
        s << viewName(view) << " " << size << " xi=" << xi << " D=" << D << " fov=" << fov
          << (useFloat ? " CV_32F" : " CV_64F") << (useRotationVector ? " rvec" : " R 3x3")
          << (cameraFrame ? " camera frame" : " scene frame")
          << "\nK=" << K << "\nnewK=" << newK << "\nR=" << R;
        return s.str();
    }
};

cv::Matx33d roundToFloat(const cv::Matx33d& m)
{
    cv::Matx33f f = m;
    return f;
}

/// Makes the matrices of a setup exactly representable in float when it passes them as float.
void applyPrecision(ViewCase& s)
{
    if (s.useRotationVector)
    {
        cv::Vec3d rvec;
        cv::Rodrigues(s.R, rvec);
        if (s.useFloat)
            rvec = cv::Vec3d(cv::Vec3f(rvec));
        cv::Rodrigues(rvec, s.R);
    }
    if (s.useFloat)
    {
        s.K = roundToFloat(s.K);
        s.newK = roundToFloat(s.newK);
        s.D = cv::Vec4d(cv::Vec4f(s.D));
        if (!s.useRotationVector)
            s.R = roundToFloat(s.R);
    }
}

cv::Mat asInput(const cv::Matx33d& m, bool useFloat)
{
    cv::Mat out(m);
    if (useFloat)
        out.convertTo(out, CV_32F);
    return out.clone();
}

cv::Mat distortionInput(const ViewCase& s)
{
    cv::Mat d(1, 4, CV_64F, const_cast<double*>(s.D.val));
    d = d.clone();
    if (s.useFloat)
        d.convertTo(d, CV_32F);
    return d;
}

cv::Mat rotationInput(const ViewCase& s)
{
    if (s.useRotationVector)
    {
        cv::Vec3d rvec;
        cv::Rodrigues(s.R, rvec);
        cv::Mat r(rvec);
        if (s.useFloat)
            r.convertTo(r, CV_32F);
        return r.clone();
    }
    return asInput(s.R, s.useFloat);
}

/// The reflection between the camera frame and the scene frame.
const cv::Matx33d kFlipY(1, 0, 0, 0, -1, 0, 0, 0, 1);

void ourMaps(const ViewCase& s, int m1type, cv::Mat& map1, cv::Mat& map2)
{
    op::initUnwarpMaps(asInput(s.K, s.useFloat), distortionInput(s), s.xi, rotationInput(s),
                       asInput(s.newK, s.useFloat), s.size, m1type, map1, map2,
                       s.view | (s.cameraFrame ? op::VIEW_CAMERA_FRAME : 0), s.fov);
}

void omnidirMaps(const ViewCase& s, cv::Mat& mapX, cv::Mat& mapY)
{
    cv::Mat xi(1, 1, CV_64F, cv::Scalar(s.xi));
    // The scene frame's views are omnidir's with R diag(1, -1, 1) (its inverse takes the view's
    // rays to diag(1, -1, 1) R^-1 X_v), a 3x3 matrix of the values ours gets: a reflection has
    // no Rodrigues vector.
    cv::Mat R = rotationInput(s);
    if (!s.cameraFrame)
    {
        CV_Assert(!s.useRotationVector);
        R = cv::Mat(cv::Matx33d(R) * kFlipY);
        if (s.useFloat)
            R.convertTo(R, CV_32F);
    }
    cv::omnidir::initUndistortRectifyMap(asInput(s.K, s.useFloat), distortionInput(s), xi, R,
                                         asInput(s.newK, s.useFloat), s.size, CV_32FC1, mapX,
                                         mapY, s.view);
}

/// The ray of view pixel (u, v) in the view's frame, from the formulas of UnwarpViews.
cv::Vec3d viewRay(int view, const cv::Matx33d& newK, double u, double v)
{
    const cv::Vec3d pqw = newK.inv() * cv::Vec3d(u, v, 1);
    const double p = pqw[0], q = pqw[1];
    switch (view)
    {
    case op::VIEW_PERSPECTIVE: return pqw;
    case op::VIEW_CYLINDRICAL: return {std::cos(p), std::sin(p), q};
    case op::VIEW_LONGLAT:
        return {-std::cos(p), -std::sin(p) * std::cos(q), std::sin(p) * std::sin(q)};
    case op::VIEW_STEREOGRAPHIC:
    {
        // |((1 - t)p/2, t, (1 - t)q/2)| = 1 is (s + 1)t^2 - 2st + s - 1 = 0, s = (p^2 + q^2)/4:
        // the roots are (s - 1)/(s + 1) and 1.
        const double s = (p * p + q * q) / 4;
        const double t = (s - 1) / (s + 1);
        return {(1 - t) * p / 2, t, (1 - t) * q / 2};
    }
    }
    return {};
}

/// What initUnwarpMaps must decide for one pixel, from the header's formulas.
struct PixelTruth
{
    cv::Vec3d ray;         // in the camera frame: R^T X_v, or diag(1, -1, 1) R^T X_v
    bool valid;            // projects, is inside the field of view and short of the fold radius
    bool nearBoundary;     // within numerical reach of a condition's boundary
};

PixelTruth pixelTruth(const ViewCase& s, int u, int v)
{
    PixelTruth t;
    t.ray = (s.cameraFrame ? s.R.t() : kFlipY * s.R.t()) * viewRay(s.view, s.newK, u, v);
    const double n = cv::norm(t.ray);
    const double projects = (t.ray[2] + s.xi * n) / n;  // sign of z + xi |X|
    const double angle = std::acos(std::max(-1.0, std::min(1.0, t.ray[2] / n))) * 180 / CV_PI;
    // The normalised radius against the one where the radial distortion folds over.
    const double r = std::hypot(t.ray[0], t.ray[1]) / (t.ray[2] + s.xi * n);
    const double fold = op::distortionMonotonicRadius(s.D);
    t.valid = projects > 0 && angle <= s.fov / 2 && r < fold;
    t.nearBoundary = std::abs(projects) < 1e-6 || std::abs(angle - s.fov / 2) < 1e-4 ||
                     (std::isfinite(fold) && projects > 0 && std::abs(r - fold) < 1e-6 * fold);
    return t;
}

bool isOutsideMarker(float u, float v) { return u == -1.f && v == -1.f; }

struct MapComparison
{
    int compared = 0;
    int total = 0;
    double worstExcess = 0;  // max of error / tolerance
    double worstError = 0;
    cv::Point worst{-1, -1};
    cv::Point2d oursAtWorst, refAtWorst;
    double worstErrorInside4096 = 0;  // where |u|, |v| < 4096, the size of large sources
};

MapComparison compareWithOmnidir(const cv::Mat& ourX, const cv::Mat& ourY, const cv::Mat& refX,
                                 const cv::Mat& refY)
{
    MapComparison c;
    for (int y = 0; y < ourX.rows; ++y)
        for (int x = 0; x < ourX.cols; ++x)
        {
            ++c.total;
            const float u = ourX.at<float>(y, x), v = ourY.at<float>(y, x);
            const double ru = refX.at<float>(y, x), rv = refY.at<float>(y, x);
            if (isOutsideMarker(u, v) || !std::isfinite(ru) || !std::isfinite(rv) ||
                std::abs(ru) >= kMapWindow || std::abs(rv) >= kMapWindow)
                continue;
            ++c.compared;
            const double error = std::max(std::abs(u - ru), std::abs(v - rv));
            if (std::abs(ru) < 4096 && std::abs(rv) < 4096)
                c.worstErrorInside4096 = std::max(c.worstErrorInside4096, error);
            const double excess = error / mapTolerance(ru, rv);
            if (!(excess <= c.worstExcess))  // NaN in ours counts as worst
            {
                c.worstExcess =
                        std::isnan(excess) ? std::numeric_limits<double>::infinity() : excess;
                c.worstError = error;
                c.worst = {x, y};
                c.oursAtWorst = {u, v};
                c.refAtWorst = {ru, rv};
            }
        }
    return c;
}

cv::Matx33d randomRotation(cv::RNG& rng, double maxAngle)
{
    cv::Vec3d axis(rng.gaussian(1), rng.gaussian(1), rng.gaussian(1));
    axis /= cv::norm(axis);
    cv::Matx33d R;
    cv::Rodrigues(axis * rng.uniform(0.0, maxAngle), R);
    return R;
}

cv::Matx33d randomCameraMatrix(cv::RNG& rng, bool highResolution = false)
{
    if (highResolution)  // sources of 2000 to 4000 pixels across
    {
        const cv::Point2d center(rng.uniform(1000.0, 2000.0), rng.uniform(1000.0, 2000.0));
        return op::composeCameraMatrix(rng.uniform(400.0, 1000.0), center,
                                       rng.uniform(0.8, 1.25), rng.uniform(-0.05, 0.05));
    }
    const cv::Point2d center(rng.uniform(200.0, 440.0), rng.uniform(150.0, 330.0));
    return op::composeCameraMatrix(rng.uniform(80.0, 300.0), center, rng.uniform(0.8, 1.25),
                                   rng.uniform(-0.05, 0.05));
}

/// A newK of the kind each view is used with, randomised around it (the last row is (0, 0, 1)).
cv::Matx33d randomViewMatrix(cv::RNG& rng, int view, cv::Size size)
{
    const double w = size.width, h = size.height;
    switch (view)
    {
    case op::VIEW_PERSPECTIVE:
    {
        const double f = w / 2 / std::tan(rng.uniform(30.0, 75.0) * CV_PI / 180);
        return {f, rng.uniform(-0.02, 0.02) * f, w / 2 + rng.uniform(-10.0, 10.0),
                0, f * rng.uniform(0.9, 1.1), h / 2 + rng.uniform(-10.0, 10.0), 0, 0, 1};
    }
    case op::VIEW_CYLINDRICAL:
    {
        const double fy = h / rng.uniform(1.0, 4.0);
        return {w / (2 * CV_PI) * rng.uniform(0.5, 1.5), 0, w / 2 + rng.uniform(-10.0, 10.0),
                0, fy, rng.uniform(0.0, h), 0, 0, 1};
    }
    case op::VIEW_LONGLAT:
        return {w / CV_PI * rng.uniform(0.9, 1.5), 0, rng.uniform(-10.0, 10.0),
                0, h / CV_PI * rng.uniform(0.9, 1.5), rng.uniform(-10.0, 10.0), 0, 0, 1};
    case op::VIEW_STEREOGRAPHIC:
    {
        const double scale = rng.uniform(0.15, 0.4);
        return {w * scale, 0, w / 2 + rng.uniform(-10.0, 10.0),
                0, w * scale * rng.uniform(0.9, 1.1), h / 2 + rng.uniform(-10.0, 10.0), 0, 0, 1};
    }
    }
    return cv::Matx33d::eye();
}

/// Case i of a seeded sequence: xi in {1, 0.8, 1.2}, distortion on every other case, float and
/// rotation-vector inputs in turn, fields of view from 180 to 360 degrees.
ViewCase randomSetup(cv::RNG& rng, int view, int i, bool highResolution = false)
{
    ViewCase s;
    s.view = view;
    s.K = randomCameraMatrix(rng, highResolution);
    const double xis[] = {1.0, 0.8, 1.2};
    s.xi = xis[i % 3];
    if (i % 2 == 1)
        s.D = cv::Vec4d(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05),
                        rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    s.newK = randomViewMatrix(rng, view, s.size);
    s.R = randomRotation(rng, i == 0 ? 0.0 : CV_PI);
    const double fovs[] = {360, 220, 180, 300};
    s.fov = fovs[i % 4];
    s.useFloat = (i / 2) % 2 == 1;
    s.useRotationVector = (i / 4) % 2 == 1;
    applyPrecision(s);
    return s;
}

/// Expects the CV_32FC1 maps of s (into ourX, ourY) to agree with omnidir's within
/// mapTolerance; c receives the comparison.
void expectCaseMatchesOmnidir(const ViewCase& s, cv::Mat& ourX, cv::Mat& ourY, MapComparison& c)
{
    cv::Mat refX, refY;
    ourMaps(s, CV_32FC1, ourX, ourY);
    ASSERT_EQ(ourX.type(), CV_32FC1);
    ASSERT_EQ(ourY.type(), CV_32FC1);
    ASSERT_EQ(ourX.size(), s.size);
    ASSERT_EQ(ourY.size(), s.size);
    omnidirMaps(s, refX, refY);
    c = compareWithOmnidir(ourX, ourY, refX, refY);
    EXPECT_LE(c.worstExcess, 1.0) << "error " << c.worstError << " px at view pixel " << c.worst
                                  << ": ours " << c.oursAtWorst << ", omnidir " << c.refAtWorst;
}

void expectMapsMatchOmnidir(int view, bool highResolution = false, bool cameraFrame = true)
{
    cv::RNG rng(1000 + view + (highResolution ? 100 : 0));
    long long compared = 0, total = 0;
    double worstError = 0, worstInside4096 = 0;
    for (int i = 0; i < 12; ++i)
    {
        ViewCase s = randomSetup(rng, view, i, highResolution);
        s.cameraFrame = cameraFrame;
        s.useRotationVector = s.useRotationVector && cameraFrame;  // see omnidirMaps
        SCOPED_TRACE("case " + std::to_string(i) + ": " + s.describe());
        cv::Mat ourX, ourY;
        MapComparison c;
        ASSERT_NO_FATAL_FAILURE(expectCaseMatchesOmnidir(s, ourX, ourY, c));
        compared += c.compared;
        total += c.total;
        worstError = std::max(worstError, c.worstError);
        worstInside4096 = std::max(worstInside4096, c.worstErrorInside4096);
    }
    measured("%s%s: worst map error against omnidir %.3g px (%.3g px where "
             "|u|, |v| < 4096)", viewName(view).c_str(),
             highResolution ? " (high resolution)" : "", worstError, worstInside4096);
    // Guards against a vacuous pass (a map that is (-1, -1) nearly everywhere); which pixels
    // must be valid is checked exactly by MarksExactlyTheRaysOutsideTheFieldOfView.
    EXPECT_GE(compared, total / 4) << "only " << compared << " of " << total << " pixels compared";
}

/// A random 8-bit image; noise makes any misweighting of the neighbours visible.
cv::Mat noiseImage(cv::Size size, int type, cv::RNG& rng)
{
    cv::Mat img(size, type);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    return img;
}

/// A smooth image (a few gray levels per pixel at most), not constant.
cv::Mat smoothImage(cv::Size size, int type)
{
    cv::Mat img(size, type);
    const int cn = img.channels();
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            for (int c = 0; c < cn; ++c)
                img.ptr<uchar>(y)[x * cn + c] = cv::saturate_cast<uchar>(
                        128 + 100 * std::sin(0.02 * x + 0.7 * c) * std::cos(0.015 * y - 0.3 * c));
    return img;
}

/// Random float maps in [-3, W + 3] x [-3, H + 3], with at random pixels each of the cases
/// a sampler gets wrong: exactly integer positions (borders included), (-1, -1), positions
/// within one pixel of each border and corner (partial neighbourhoods), negative positions and
/// positions far outside.
void handMadeMaps(cv::Size dst, cv::Size src, cv::RNG& rng, cv::Mat& mapX, cv::Mat& mapY)
{
    mapX.create(dst, CV_32FC1);
    mapY.create(dst, CV_32FC1);
    rng.fill(mapX, cv::RNG::UNIFORM, -3.0, src.width + 3.0);
    rng.fill(mapY, cv::RNG::UNIFORM, -3.0, src.height + 3.0);
    const float W = (float)src.width, H = (float)src.height;
    const float far[] = {-1e5f, -3e4f, -40.f, 3e4f, 1e5f};
    for (int y = 0; y < dst.height; ++y)
        for (int x = 0; x < dst.width; ++x)
        {
            float& u = mapX.at<float>(y, x);
            float& v = mapY.at<float>(y, x);
            switch (rng.uniform(0, 12))
            {
            case 0:  // exactly integer, from -2 to W + 1
                u = (float)rng.uniform(-2, src.width + 2);
                v = (float)rng.uniform(-2, src.height + 2);
                break;
            case 1: u = v = -1.f; break;
            case 2: u = rng.uniform(-1.f, 0.f); break;
            case 3: u = rng.uniform(W - 1, W); break;
            case 4: v = rng.uniform(-1.f, 0.f); break;
            case 5: v = rng.uniform(H - 1, H); break;
            case 6:  // a corner neighbourhood
                u = rng.uniform(0, 2) ? rng.uniform(-1.f, 0.f) : rng.uniform(W - 1, W);
                v = rng.uniform(0, 2) ? rng.uniform(-1.f, 0.f) : rng.uniform(H - 1, H);
                break;
            case 7:
                u = far[rng.uniform(0, 5)];
                v = rng.uniform(0, 2) ? far[rng.uniform(0, 5)] : v;
                break;
            case 8:  // the last column and row, exactly, and half-way past them
                u = rng.uniform(0, 2) ? W - 1 : W - 0.5f;
                v = rng.uniform(0, 2) ? H - 1 : H - 0.5f;
                break;
            default: break;  // random, fractional
            }
        }
}

cv::Mat remapReference(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2)
{
    cv::Mat dst;
    cv::remap(src, dst, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    return dst;
}

double maxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

/// Per-pixel statistics of |a - b| (the worst channel of each pixel).
struct DiffStats
{
    double maxDiff = 0;
    int over1 = 0;       // pixels differing by more than one gray level
    int pixels = 0;
    double meanSigned = 0;  // mean of a - b over all channels
    cv::Point worst{-1, -1};

    double over1Fraction() const { return pixels ? double(over1) / pixels : 0; }
};

DiffStats diffStats(const cv::Mat& a, const cv::Mat& b)
{
    DiffStats s;
    const int cn = a.channels();
    double sum = 0;
    for (int y = 0; y < a.rows; ++y)
        for (int x = 0; x < a.cols; ++x)
        {
            int worst = 0;
            for (int c = 0; c < cn; ++c)
            {
                const int d = int(a.ptr<uchar>(y)[x * cn + c]) - int(b.ptr<uchar>(y)[x * cn + c]);
                sum += d;
                worst = std::max(worst, std::abs(d));
            }
            ++s.pixels;
            if (worst > 1)
                ++s.over1;
            if (worst > s.maxDiff)
            {
                s.maxDiff = worst;
                s.worst = {x, y};
            }
        }
    s.meanSigned = sum / (double(s.pixels) * cn);
    return s;
}

std::string typeName(int type) { return cv::typeToString(type); }

/// Passes when f throws a cv::Exception that carries a message (and, when given, whose code is
/// not `forbiddenCode`).
template <typename F>
::testing::AssertionResult throwsCvException(F&& f,
                                             int forbiddenCode = std::numeric_limits<int>::min())
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        if (e.err.empty())
            return ::testing::AssertionFailure() << "cv::Exception without a message";
        if (e.code == forbiddenCode)
            return ::testing::AssertionFailure()
                   << "threw code " << e.code << " (" << e.err << "), not an argument check";
        return ::testing::AssertionSuccess() << e.err;
    }
    catch (const std::exception& e)
    {
        return ::testing::AssertionFailure() << "threw a non-cv exception: " << e.what();
    }
    catch (...)
    {
        return ::testing::AssertionFailure() << "threw something else";
    }
    return ::testing::AssertionFailure() << "did not throw";
}

/// Camera of the Unwarper tests: a 320x240 source, the horizon (radius 2f = 120) nearly fills
/// it and the 220-degree field of view crosses the source's borders, so views meet both.
struct SourceCamera
{
    cv::Size srcSize{320, 240};
    cv::Matx33d K = op::composeCameraMatrix(60, cv::Point2d(161.3, 118.7), 1.1, 0.02);
    cv::Vec4d D = cv::Vec4d::all(0);
    double xi = 1;
    double fov = 220;
};

/// The size of the test views of the Unwarper tests: a panorama is wide.
cv::Size viewSizeFor(int view)
{
    return view == op::VIEW_CYLINDRICAL ? cv::Size(361, 40) : cv::Size(157, 101);
}

/// A view of SourceCamera of each kind, aimed (for the perspective, longlat and stereographic
/// views) mostly at what the camera sees.
cv::Matx33d viewMatrixFor(int view, cv::Size size)
{
    switch (view)
    {
    case op::VIEW_PERSPECTIVE: return op::perspectiveViewMatrix(size, 100);
    case op::VIEW_CYLINDRICAL: return op::panoramaViewMatrix(size, -70, 30);
    case op::VIEW_LONGLAT:
        return {size.width / CV_PI, 0, 0, 0, size.height / CV_PI, 0, 0, 0, 1};
    case op::VIEW_STEREOGRAPHIC:
        return {size.width / 4.0, 0, size.width / 2.0, 0, size.width / 4.0, size.height / 2.0,
                0, 0, 1};
    }
    return cv::Matx33d::eye();
}

// ---------------------------------------------------------------------------------------------
// initUnwarpMaps against cv::omnidir

TEST(InitUnwarpMaps, MatchesOmnidirPerspective) { expectMapsMatchOmnidir(op::VIEW_PERSPECTIVE); }

TEST(InitUnwarpMaps, MatchesOmnidirCylindrical) { expectMapsMatchOmnidir(op::VIEW_CYLINDRICAL); }

TEST(InitUnwarpMaps, MatchesOmnidirLongLat) { expectMapsMatchOmnidir(op::VIEW_LONGLAT); }

// A panorama turned about the mirror axis only (R^-1 e_z = e_z: a 360-degree view and its
// turns, in the camera frame and reflected in the scene frame) is projected with one divisor
// per row, computed apart from the other views; against omnidir as they are, over turns, xi,
// aspect, skew and fields of view that put rows behind the mirror's horizon and outside the
// field of view.
TEST(InitUnwarpMaps, MatchesOmnidirOnPanoramasTurnedAboutTheAxis)
{
    cv::RNG rng(77);
    long long compared = 0, outside = 0, total = 0;
    for (int i = 0; i < 16; ++i)
    {
        ViewCase s = randomSetup(rng, op::VIEW_CYLINDRICAL, 2 * (i / 2));  // no distortion
        s.cameraFrame = i % 2 == 0;  // and the scene frame's reflection about the axis
        s.useFloat = s.useRotationVector = false;
        s.R = op::viewRotation(rng.uniform(-180.0, 180.0), 0, 0);
        const double fovs[] = {360, 220, 180, 250};
        s.fov = fovs[i % 4];
        // Elevations from -80 to 60 degrees: rows on both sides of the horizon, and beyond
        // the field of view where it is below 300 degrees.
        s.newK = op::panoramaViewMatrix(s.size, -80, 60);
        s.newK(0, 0) *= rng.uniform(0.5, 1.5);
        SCOPED_TRACE("case " + std::to_string(i) + ": " + s.describe());
        cv::Mat ourX, ourY;
        MapComparison c;
        ASSERT_NO_FATAL_FAILURE(expectCaseMatchesOmnidir(s, ourX, ourY, c));
        compared += c.compared;
        total += c.total;
        for (int y = 0; y < ourX.rows; ++y)
            outside += isOutsideMarker(ourX.at<float>(y, 0), ourY.at<float>(y, 0));
    }
    EXPECT_GE(compared, total / 2) << "only " << compared << " of " << total << " pixels compared";
    EXPECT_GT(outside, 0) << "no row left the field of view";
}

TEST(InitUnwarpMaps, MatchesOmnidirStereographic)
{
    expectMapsMatchOmnidir(op::VIEW_STEREOGRAPHIC);
}

// Cameras of 2000- to 4000-pixel sources: coordinates in the thousands, where a float
// evaluation of the model loses what a double one keeps.
TEST(InitUnwarpMaps, MatchesOmnidirPerspectiveForLargeImages)
{
    expectMapsMatchOmnidir(op::VIEW_PERSPECTIVE, true);
}

TEST(InitUnwarpMaps, MatchesOmnidirCylindricalForLargeImages)
{
    expectMapsMatchOmnidir(op::VIEW_CYLINDRICAL, true);
}

TEST(InitUnwarpMaps, MatchesOmnidirLongLatForLargeImages)
{
    expectMapsMatchOmnidir(op::VIEW_LONGLAT, true);
}

TEST(InitUnwarpMaps, MatchesOmnidirStereographicForLargeImages)
{
    expectMapsMatchOmnidir(op::VIEW_STEREOGRAPHIC, true);
}

// Rows of every length the kernels split differently (vectors of 8 and 16, steps of 32 with
// masked stores at the end): every pixel written (the maps start as NaN, which the comparison
// counts as the worst error) and equal to omnidir's.
TEST(InitUnwarpMaps, MatchesOmnidirAtEveryRowLength)
{
    const int widths[] = {1, 2, 7, 8, 9, 15, 16, 17, 24, 31, 32, 33, 40, 47, 63, 64, 65, 97};
    for (int view : kViews)
    {
        cv::RNG rng(77 + view);
        for (int i = 0; i < 4; ++i)
            for (int w : widths)
            {
                ViewCase s = randomSetup(rng, view, i);
                s.size = cv::Size(w, 5);
                s.newK = randomViewMatrix(rng, view, cv::Size(w + 40, 5));  // not too narrow
                SCOPED_TRACE("width " + std::to_string(w) + ", case " + std::to_string(i) + ": " +
                             s.describe());
                cv::Mat ourX(s.size, CV_32FC1, cv::Scalar(std::nan(""))), ourY = ourX.clone();
                const uchar* before = ourX.data;
                ourMaps(s, CV_32FC1, ourX, ourY);
                ASSERT_EQ(ourX.data, before);  // written in place, so the NaN test holds
                cv::Mat refX, refY;
                omnidirMaps(s, refX, refY);
                const MapComparison c = compareWithOmnidir(ourX, ourY, refX, refY);
                EXPECT_LE(c.worstExcess, 1.0)
                        << "error " << c.worstError << " px at view pixel " << c.worst << ": ours "
                        << c.oursAtWorst << ", omnidir " << c.refAtWorst;
                for (int y = 0; y < s.size.height; ++y)
                    for (int x = 0; x < w; ++x)
                        ASSERT_FALSE(std::isnan(ourX.at<float>(y, x)) || std::isnan(ourY.at<float>(y, x)))
                                << "pixel (" << x << ", " << y << ") not written";
            }
    }
}

TEST(InitUnwarpMaps, ViewValuesAreOmnidirRectifyFlags)
{
    EXPECT_EQ(int(op::VIEW_PERSPECTIVE), int(cv::omnidir::RECTIFY_PERSPECTIVE));
    EXPECT_EQ(int(op::VIEW_CYLINDRICAL), int(cv::omnidir::RECTIFY_CYLINDRICAL));
    EXPECT_EQ(int(op::VIEW_LONGLAT), int(cv::omnidir::RECTIFY_LONGLATI));
    EXPECT_EQ(int(op::VIEW_STEREOGRAPHIC), int(cv::omnidir::RECTIFY_STEREOGRAPHIC));
}

// Every pixel of random views: (-1, -1) exactly where the header's ray does not project or
// leaves the field of view (pixels within 1e-4 degree of the boundary are not judged).
/// Expects the maps of s to hold (-1, -1) exactly at the pixels whose rays leave the field of
/// view or do not project (away from the boundary, where rounding decides).
void expectMarksExactlyTheRaysOutside(const ViewCase& s)
{
    cv::Mat mapX, mapY;
    ourMaps(s, CV_32FC1, mapX, mapY);
    int wrong = 0, valid = 0, invalid = 0;
    std::string first;
    for (int y = 0; y < s.size.height; ++y)
        for (int x = 0; x < s.size.width; ++x)
        {
            const PixelTruth t = pixelTruth(s, x, y);
            if (t.nearBoundary)
                continue;
            const bool marked = isOutsideMarker(mapX.at<float>(y, x), mapY.at<float>(y, x));
            (t.valid ? valid : invalid)++;
            if (marked == t.valid)
            {
                if (wrong++ == 0)
                {
                    std::ostringstream m;
                    m << "pixel (" << x << ", " << y << ") ray " << t.ray << " should be "
                      << (t.valid ? "valid" : "(-1, -1)") << ", map holds ("
                      << mapX.at<float>(y, x) << ", " << mapY.at<float>(y, x) << ")";
                    first = m.str();
                }
            }
        }
    EXPECT_EQ(wrong, 0) << wrong << " pixels wrong (valid " << valid << ", invalid " << invalid
                        << "); first: " << first;
}

TEST(InitUnwarpMaps, MarksExactlyTheRaysOutsideTheFieldOfView)
{
    cv::RNG rng(7);
    const double fovs[] = {90, 180, 200, 250, 300, 359, 360, 140};
    const double xis[] = {1.0, 0.3, 0.8, 1.2, 0.0};  // 0: only z > 0 projects
    for (int view : kViews)
        for (int i = 0; i < 8; ++i)
        {
            ViewCase s = randomSetup(rng, view, i);
            s.fov = fovs[i];
            s.xi = xis[i % 5];
            SCOPED_TRACE("case " + std::to_string(i) + ": " + s.describe());
            expectMarksExactlyTheRaysOutside(s);
        }
    // Panoramas turned about the mirror axis, whose rows are projected apart (panoramaRow):
    // elevations from -85 to 85 degrees cross every field of view's boundary.
    for (int i = 0; i < 8; ++i)
    {
        ViewCase s = randomSetup(rng, op::VIEW_CYLINDRICAL, 2 * i);  // no distortion
        s.cameraFrame = i % 2 == 0;
        s.useFloat = s.useRotationVector = false;
        s.R = op::viewRotation(rng.uniform(-180.0, 180.0), 0, 0);
        s.newK = op::panoramaViewMatrix(s.size, -85, 85);
        s.fov = fovs[i];
        s.xi = xis[i % 5];
        SCOPED_TRACE("panorama case " + std::to_string(i) + ": " + s.describe());
        expectMarksExactlyTheRaysOutside(s);
    }
}

// The default views take R from the scene frame: omnidir's maps of R diag(1, -1, 1) (the
// panoramas turned about the mirror axis, whose R^-1 is then a reflection, are in
// MatchesOmnidirOnPanoramasTurnedAboutTheAxis).
TEST(InitUnwarpMaps, SceneFrameViewsAreOmnidirsOfTheReflectedRotation)
{
    for (int view : kViews)
        expectMapsMatchOmnidir(view, false, false);
}

// A radial distortion that folds over inside the field of view (1 + 3 k1 r^2 = 0 at r = 1.29,
// 104.4 degrees off the axis, under the 110 of a 220-degree camera) would show the rays beyond
// the fold a second time, inside the rim. A panorama up to 30 degrees above the horizon keeps
// only the rays before it: down its middle column the source radius grows with the elevation
// wherever the map is valid, and the rays past the fold are cut.
TEST(InitUnwarpMaps, CutsTheRaysBeyondTheDistortionsFold)
{
    ViewCase s;
    s.cameraFrame = false;
    s.view = op::VIEW_CYLINDRICAL;
    s.K = op::composeCameraMatrix(100, cv::Point2d(320, 240));
    s.D = cv::Vec4d(-0.2, 0, 0, 0);
    s.fov = 220;
    s.size = cv::Size(360, 400);
    s.newK = op::panoramaViewMatrix(s.size, -60, 30);
    const double foldDeg = 2 * std::atan(op::distortionMonotonicRadius(s.D)) * 180 / CV_PI;
    ASSERT_NEAR(foldDeg, 104.48, 0.01);
    cv::Mat mapX, mapY;
    ourMaps(s, CV_32FC1, mapX, mapY);
    const int mid = s.size.width / 2;
    double previous = -1;
    int valid = 0, cut = 0;
    for (int row = s.size.height - 1; row >= 0; --row)  // elevation increasing
    {
        const float x = mapX.at<float>(row, mid), y = mapY.at<float>(row, mid);
        // The elevation of the row: its angle off the mirror axis is 90 + elevation.
        const cv::Vec3d ray = viewRay(s.view, s.newK, mid, row);
        const double offAxis = 90 + std::atan(-ray[2]) * 180 / CV_PI;
        if (isOutsideMarker(x, y))
        {
            EXPECT_GT(offAxis, foldDeg - 1e-3) << "row " << row;
            ++cut;
            continue;
        }
        EXPECT_LT(offAxis, foldDeg + 1e-3) << "row " << row;
        const double radius = std::hypot(x - 320, y - 240);
        EXPECT_GT(radius, previous) << "row " << row;
        previous = radius;
        ++valid;
    }
    EXPECT_GT(valid, 100);
    EXPECT_GT(cut, 10);
    expectMarksExactlyTheRaysOutside(s);
}

// xi < 1: the rays in the cone around -z with z + xi |X| <= 0 do not project, even at 360 degrees.
TEST(InitUnwarpMaps, MarksRaysThatDoNotProjectWithSmallXi)
{
    ViewCase s;
    s.view = op::VIEW_LONGLAT;  // the whole sphere: p in [0, pi], q in [-pi, pi]
    s.size = cv::Size(160, 120);
    s.newK = cv::Matx33d(s.size.width / CV_PI, 0, 0, 0, s.size.height / (2 * CV_PI),
                         s.size.height / 2.0, 0, 0, 1);
    s.K = op::composeCameraMatrix(100, cv::Point2d(320, 240));
    s.xi = 0.5;  // no projection beyond 120 degrees from +z
    s.fov = 360;
    cv::Mat mapX, mapY;
    ourMaps(s, CV_32FC1, mapX, mapY);
    int mismatches = 0, nonProjecting = 0, projecting = 0;
    for (int y = 0; y < s.size.height; ++y)
        for (int x = 0; x < s.size.width; ++x)
        {
            const PixelTruth t = pixelTruth(s, x, y);
            if (t.nearBoundary)
                continue;
            (t.valid ? projecting : nonProjecting)++;
            if (isOutsideMarker(mapX.at<float>(y, x), mapY.at<float>(y, x)) == t.valid)
                ++mismatches;
        }
    EXPECT_GT(nonProjecting, 500);
    EXPECT_GT(projecting, 500);
    EXPECT_EQ(mismatches, 0);
}

// A view aimed at the horizon (pitch 90) with a 180-degree camera: the upper half of the view
// looks above the horizon (z < 0, towards -z) and is cut, the lower half is not.
TEST(InitUnwarpMaps, HemisphereCutsHorizonViewInHalf)
{
    ViewCase s;
    s.size = cv::Size(160, 121);
    s.newK = op::perspectiveViewMatrix(s.size, 90);
    s.R = op::viewRotation(0, 90, 0);
    s.K = op::composeCameraMatrix(100, cv::Point2d(320, 240));
    s.fov = 180;
    cv::Mat mapX, mapY;
    ourMaps(s, CV_32FC1, mapX, mapY);
    auto outside = [&](int row, int col) {
        return isOutsideMarker(mapX.at<float>(row, col), mapY.at<float>(row, col));
    };
    for (int x = 0; x < s.size.width; x += 13)
    {
        EXPECT_TRUE(outside(10, x)) << "column " << x;
        EXPECT_TRUE(outside(59, x)) << "column " << x;
        EXPECT_FALSE(outside(61, x)) << "column " << x;
        EXPECT_FALSE(outside(110, x)) << "column " << x;
    }
}

// The half angle decides: the center pixel of a view pitched by 60 (then 100) degrees looks 60
// (100) degrees from +z; a field of view 2 degrees too narrow cuts it, 2 degrees wider keeps it.
TEST(InitUnwarpMaps, FieldOfViewIsTheFullAngle)
{
    for (double pitch : {60.0, 100.0})
    {
        ViewCase s;
        s.size = cv::Size(41, 31);
        s.newK = op::perspectiveViewMatrix(s.size, 20);
        s.R = op::viewRotation(30, pitch, 0);
        s.K = op::composeCameraMatrix(100, cv::Point2d(320, 240));
        cv::Mat mapX, mapY;
        s.fov = 2 * pitch - 2;
        ourMaps(s, CV_32FC1, mapX, mapY);
        EXPECT_TRUE(isOutsideMarker(mapX.at<float>(15, 20), mapY.at<float>(15, 20)))
                << "pitch " << pitch;
        s.fov = 2 * pitch + 2;
        ourMaps(s, CV_32FC1, mapX, mapY);
        EXPECT_FALSE(isOutsideMarker(mapX.at<float>(15, 20), mapY.at<float>(15, 20)))
                << "pitch " << pitch;
    }
}

// With R = I the perspective view looks along +z at the mirror center with the scene frame's
// axes: right is the source's right and down is its up, the source reflected top to bottom (the
// mirror's reflection undone). With VIEW_CAMERA_FRAME, cv::omnidir's: right is right and down
// is down, the source as it is.
TEST(InitUnwarpMaps, IdentityViewReflectsTheSourceTopToBottom)
{
    for (bool cameraFrame : {false, true})
    {
        SCOPED_TRACE(cameraFrame ? "camera frame" : "scene frame");
        ViewCase s;
        s.cameraFrame = cameraFrame;
        s.size = cv::Size(41, 31);
        s.newK = op::perspectiveViewMatrix(s.size, 60);
        s.K = op::composeCameraMatrix(100, cv::Point2d(300, 200));
        cv::Mat mapX, mapY;
        ourMaps(s, CV_32FC1, mapX, mapY);
        EXPECT_NEAR(mapX.at<float>(15, 20), 300, 1e-3);
        EXPECT_NEAR(mapY.at<float>(15, 20), 200, 1e-3);
        EXPECT_GT(mapX.at<float>(15, 40), 300 + 10);
        EXPECT_NEAR(mapY.at<float>(15, 40), 200, 1e-3);
        if (cameraFrame)
            EXPECT_GT(mapY.at<float>(30, 20), 200 + 10);
        else
            EXPECT_LT(mapY.at<float>(30, 20), 200 - 10);
        EXPECT_NEAR(mapX.at<float>(30, 20), 300, 1e-3);
    }
}

// The panorama of panoramaViewMatrix, R = I: the middle column looks along +x (right of the
// mirror center), the top row lies farther from the center than the bottom row (elevation
// grows away from +z, which images at the center), and azimuth grows towards +y: the source's
// top in the scene frame, its bottom in the camera frame.
TEST(InitUnwarpMaps, PanoramaMiddleColumnIsRightOfMirrorCenter)
{
    for (bool cameraFrame : {false, true})
    {
        SCOPED_TRACE(cameraFrame ? "camera frame" : "scene frame");
        ViewCase s;
        s.cameraFrame = cameraFrame;
        s.view = op::VIEW_CYLINDRICAL;
        s.size = cv::Size(360, 60);
        s.newK = op::panoramaViewMatrix(s.size, -60, 20);
        const cv::Point2d c(300, 200);
        s.K = op::composeCameraMatrix(100, c);
        cv::Mat mapX, mapY;
        ourMaps(s, CV_32FC1, mapX, mapY);
        const int mid = s.size.width / 2;
        EXPECT_NEAR(mapY.at<float>(30, mid), c.y, 1e-3);
        EXPECT_GT(mapX.at<float>(30, mid), c.x);
        EXPECT_GT(mapX.at<float>(0, mid), mapX.at<float>(59, mid));  // top row farther out
        // Elevation 20 (top) images at radius 2f tan((90 + 20) / 2), the bottom (-60) at 2f tan(15).
        EXPECT_NEAR(mapX.at<float>(0, mid) - c.x, 200 * std::tan(55 * CV_PI / 180), 1e-2);
        EXPECT_NEAR(mapX.at<float>(59, mid) - c.x, 200 * std::tan(15 * CV_PI / 180), 1e-2);
        // A quarter turn to the right: azimuth +90 degrees, the direction +y.
        EXPECT_NEAR(mapX.at<float>(30, mid + 90), c.x, 1e-3);
        if (cameraFrame)
            EXPECT_GT(mapY.at<float>(30, mid + 90), c.y);
        else
            EXPECT_LT(mapY.at<float>(30, mid + 90), c.y);
    }
}

TEST(InitUnwarpMaps, LongLatRowsAreThePanoramaRowsOfTheSameElevation)
{
    // longLatViewMatrix and longLatViewRotation: a row of the longlat view shows the rays of
    // the panorama's row of the same elevation, at the same azimuths, turned alike by yaw.
    const cv::Point2d c(300, 200);
    const cv::Size size(360, 101);  // a degree a column, a degree a row
    auto maps = [&](int view, cv::Size viewSize, const cv::Matx33d& newK, const cv::Matx33d& R,
                    cv::Mat& x, cv::Mat& y) {
        ViewCase s;
        s.cameraFrame = false;
        s.K = op::composeCameraMatrix(100, c);
        s.view = view;
        s.size = viewSize;
        s.newK = newK;
        s.R = R;
        ourMaps(s, CV_32FC1, x, y);
    };
    cv::Mat panoX, panoY, llX, llY;
    for (double yaw : {0.0, 30.0})
    {
        SCOPED_TRACE(yaw);
        maps(op::VIEW_CYLINDRICAL, size, op::panoramaViewMatrix(size, -50, 50),
             op::viewRotation(yaw, 0, 0), panoX, panoY);
        maps(op::VIEW_LONGLAT, size, op::longLatViewMatrix(size, -50, 50),
             op::longLatViewRotation(yaw), llX, llY);
        // The rows of both views at +50, 0 and -50 degrees (between them the panorama spaces
        // its rows by the tangent of the elevation, the longlat view by the elevation).
        for (int row : {0, 50, 100})
        {
            EXPECT_LT(cv::norm(llX.row(row), panoX.row(row), cv::NORM_INF), 1e-2) << row;
            EXPECT_LT(cv::norm(llY.row(row), panoY.row(row), cv::NORM_INF), 1e-2) << row;
        }
    }
    // yaw = 30 puts the azimuth 30, 30 columns right of the middle of the unturned view, at
    // the middle column.
    cv::Mat x0, y0;
    maps(op::VIEW_LONGLAT, size, op::longLatViewMatrix(size, -50, 50), op::longLatViewRotation(0),
         x0, y0);
    EXPECT_LT(cv::norm(llX.col(180), x0.col(210), cv::NORM_INF), 1e-2);
    EXPECT_LT(cv::norm(llY.col(180), y0.col(210), cv::NORM_INF), 1e-2);
    // The rows reach the poles: elevation -90 (+z) images at the mirror center.
    const cv::Size poles(360, 181);
    maps(op::VIEW_LONGLAT, poles, op::longLatViewMatrix(poles, -90, 90), op::longLatViewRotation(0),
         llX, llY);
    for (int u = 0; u < 360; u += 7)
    {
        EXPECT_NEAR(llX.at<float>(180, u), c.x, 1e-3) << u;
        EXPECT_NEAR(llY.at<float>(180, u), c.y, 1e-3) << u;
    }
}

TEST(InitUnwarpMaps, LongLatViewMatrixRefusesWhatIsNoView)
{
    EXPECT_THROW(op::longLatViewMatrix(cv::Size(360, 1), -50, 50), cv::Exception);
    EXPECT_THROW(op::longLatViewMatrix(cv::Size(0, 100), -50, 50), cv::Exception);
    EXPECT_THROW(op::longLatViewMatrix(cv::Size(360, 100), -91, 50), cv::Exception);
    EXPECT_THROW(op::longLatViewMatrix(cv::Size(360, 100), 10, 10), cv::Exception);
    EXPECT_THROW(op::longLatViewMatrix(cv::Size(360, 100), -10, 90.5), cv::Exception);
    EXPECT_THROW(op::longLatViewMatrix(cv::Size(360, 100), std::nan(""), 10), cv::Exception);
    EXPECT_THROW(op::longLatViewRotation(std::nan("")), cv::Exception);
    EXPECT_NO_THROW(op::longLatViewMatrix(cv::Size(360, 2), -90, 90));
}

// R in every form that the header allows gives the same maps: 3x3, the Rodrigues vector as
// 3x1, 1x3 or one 3-channel element, CV_32F or CV_64F; empty is the identity.
TEST(InitUnwarpMaps, TakesRotationInEveryForm)
{
    ViewCase s;
    s.cameraFrame = false;  // the default of the calls below
    s.K = op::composeCameraMatrix(150, cv::Point2d(320, 240), 1.1, 0.02);
    s.newK = op::perspectiveViewMatrix(s.size, 90);
    s.fov = 220;
    s.R = op::viewRotation(20, 70, -10);
    cv::Mat refX, refY;
    ourMaps(s, CV_32FC1, refX, refY);
    cv::Vec3d rvec;
    cv::Rodrigues(s.R, rvec);
    cv::Mat rvecF, RF;
    cv::Mat(rvec).convertTo(rvecF, CV_32F);
    cv::Mat(s.R).convertTo(RF, CV_32F);
    const std::vector<std::pair<std::string, cv::Mat>> forms = {
            {"3x1 CV_64F", cv::Mat(rvec)}, {"1x3 CV_64F", cv::Mat(rvec).reshape(1, 1)},
            {"1x1 CV_64FC3", cv::Mat(1, 1, CV_64FC3, cv::Scalar(rvec[0], rvec[1], rvec[2]))},
            {"3x1 CV_32F", rvecF}, {"3x3 CV_32F", RF}};
    for (const auto& form : forms)
    {
        cv::Mat x, y;
        op::initUnwarpMaps(s.K, cv::noArray(), s.xi, form.second, s.newK, s.size, CV_32FC1, x, y,
                           s.view, s.fov);
        const MapComparison c = compareWithOmnidir(x, y, refX, refY);
        EXPECT_LE(c.worstError, 1e-2) << form.first;  // float R and rvec: about 1e-7 relative
        EXPECT_GT(c.compared, c.total / 2) << form.first;
    }
    cv::Mat idX, idY, emptyX, emptyY;
    op::initUnwarpMaps(s.K, cv::noArray(), s.xi, cv::Matx33d::eye(), s.newK, s.size, CV_32FC1,
                       idX, idY, s.view, s.fov);
    op::initUnwarpMaps(s.K, cv::noArray(), s.xi, cv::noArray(), s.newK, s.size, CV_32FC1, emptyX,
                       emptyY, s.view, s.fov);
    EXPECT_EQ(cv::norm(idX, emptyX, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(idY, emptyY, cv::NORM_INF), 0);
}

// ---------------------------------------------------------------------------------------------
// initUnwarpMaps: the three map types

TEST(InitUnwarpMaps, TwoChannelFloatMapEqualsTheFloatPair)
{
    cv::RNG rng(11);
    for (int view : kViews)
    {
        const ViewCase s = randomSetup(rng, view, 1);
        SCOPED_TRACE(s.describe());
        cv::Mat x, y, xy, none = cv::Mat::ones(3, 3, CV_8U);
        ourMaps(s, CV_32FC1, x, y);
        ourMaps(s, CV_32FC2, xy, none);
        ASSERT_EQ(xy.type(), CV_32FC2);
        ASSERT_EQ(xy.size(), s.size);
        EXPECT_TRUE(none.empty()) << "map2 is not released";
        cv::Mat merged;
        cv::merge(std::vector<cv::Mat>{x, y}, merged);
        EXPECT_EQ(cv::norm(xy, merged, cv::NORM_INF), 0);  // exactly the same floats
    }
}

// CV_16SC2 + CV_16UC1 against cv::convertMaps of our float maps, compared as the 1/32-pixel
// integers X = 32 * int + frac. A map computed in double and rounded to 1/32 directly may differ
// by one step from rounding the stored float, where the double lies within half a float ulp of
// a rounding boundary (about 1e-3 of the pixels at |u| ~ 300): so one step at most, at <= 1 % of
// the pixels; the (-1, -1) marker must be exactly (-1, -1) with fraction 0.
TEST(InitUnwarpMaps, FixedPointMapEqualsConvertMapsOfFloatMaps)
{
    cv::RNG rng(12);
    long long allCompared = 0, allOneStep = 0;
    for (int view : kViews)
        for (int i = 0; i < 4; ++i)
        {
            const ViewCase s = randomSetup(rng, view, i);
            SCOPED_TRACE(s.describe());
            cv::Mat x, y, fixed, frac;
            ourMaps(s, CV_32FC1, x, y);
            ourMaps(s, CV_16SC2, fixed, frac);
            ASSERT_EQ(fixed.type(), CV_16SC2);
            ASSERT_EQ(frac.type(), CV_16UC1);
            ASSERT_EQ(fixed.size(), s.size);
            ASSERT_EQ(frac.size(), s.size);
            cv::Mat refFixed, refFrac;
            cv::convertMaps(x, y, refFixed, refFrac, CV_16SC2);
            int compared = 0, oneStep = 0, worse = 0, badMarker = 0, badFrac = 0;
            std::string first;
            for (int r = 0; r < s.size.height; ++r)
                for (int c = 0; c < s.size.width; ++c)
                {
                    const cv::Vec2s a = fixed.at<cv::Vec2s>(r, c), b = refFixed.at<cv::Vec2s>(r, c);
                    const int fa = frac.at<ushort>(r, c), fb = refFrac.at<ushort>(r, c);
                    if (fa >= 1024)
                        ++badFrac;
                    if (isOutsideMarker(x.at<float>(r, c), y.at<float>(r, c)))
                    {
                        if (a != cv::Vec2s(-1, -1) || fa != 0)
                            ++badMarker;
                        continue;
                    }
                    if (std::abs(x.at<float>(r, c)) > 30000 || std::abs(y.at<float>(r, c)) > 30000)
                        continue;  // saturation is not compared
                    ++compared;
                    const int dx = (a[0] * 32 + (fa & 31)) - (b[0] * 32 + (fb & 31));
                    const int dy = (a[1] * 32 + (fa >> 5)) - (b[1] * 32 + (fb >> 5));
                    const int d = std::max(std::abs(dx), std::abs(dy));
                    if (d == 1)
                        ++oneStep;
                    else if (d > 1 && worse++ == 0)
                    {
                        std::ostringstream m;
                        m << "(" << c << ", " << r << "): float (" << x.at<float>(r, c) << ", "
                          << y.at<float>(r, c) << "), ours " << a << " frac " << fa
                          << ", convertMaps " << b << " frac " << fb;
                        first = m.str();
                    }
                }
            EXPECT_EQ(badFrac, 0) << "fraction indices >= 1024";
            EXPECT_EQ(badMarker, 0) << "(-1, -1) pixels not (-1, -1) with fraction 0";
            EXPECT_EQ(worse, 0) << worse << " pixels off by more than 1/32 px; first " << first;
            EXPECT_LE(oneStep, compared / 100)
                    << oneStep << " of " << compared << " off by 1/32 px";
            allCompared += compared;
            allOneStep += oneStep;
        }
    measured("CV_16SC2 maps against convertMaps: %lld of %lld pixels one 1/32 "
             "step apart, none more", allOneStep, allCompared);
}

// ---------------------------------------------------------------------------------------------
// The view helpers

TEST(PerspectiveViewMatrix, MatchesFormula)
{
    const cv::Size size(640, 481);
    const cv::Matx33d K = op::perspectiveViewMatrix(size, 90);
    const double f = 320 / std::tan(CV_PI / 4);
    const cv::Matx33d expected(f, 0, 319.5, 0, f, 240, 0, 0, 1);
    EXPECT_LT(cv::norm(K - expected, cv::NORM_INF), 1e-9) << K;
}

// The outer edges of the first and last columns (x = -0.5 and w - 0.5) span the field of view.
TEST(PerspectiveViewMatrix, PixelEdgesSpanTheHorizontalFieldOfView)
{
    for (double fov : {30.0, 90.0, 150.0})
    {
        const cv::Size size(157, 40);
        const cv::Matx33d K = op::perspectiveViewMatrix(size, fov);
        const cv::Vec3d left = K.inv() * cv::Vec3d(-0.5, K(1, 2), 1);
        const cv::Vec3d right = K.inv() * cv::Vec3d(size.width - 0.5, K(1, 2), 1);
        const double angle = std::acos(left.dot(right) / cv::norm(left) / cv::norm(right));
        EXPECT_NEAR(angle * 180 / CV_PI, fov, 1e-9);
        const cv::Vec3d center =
                K.inv() * cv::Vec3d((size.width - 1) / 2.0, (size.height - 1) / 2.0, 1);
        EXPECT_NEAR(center[0], 0, 1e-12);
        EXPECT_NEAR(center[1], 0, 1e-12);
        EXPECT_EQ(K(0, 0), K(1, 1));  // square pixels
    }
}

TEST(PerspectiveViewMatrix, RejectsFieldOfViewOutsideZeroTo180)
{
    for (double fov : {0.0, -30.0, 180.0, 200.0, std::nan("")})
        EXPECT_TRUE(throwsCvException([&] { op::perspectiveViewMatrix(cv::Size(64, 48), fov); }))
                << fov;
}

TEST(PanoramaViewMatrix, RejectsElevationsOutsideTheirRanges)
{
    const std::pair<double, double> bad[] = {{-90, 10}, {-100, 10}, {-20, 90}, {-20, 95},
                                             {10, 10},  {10, -20},  {std::nan(""), 10}};
    for (const auto& e : bad)
        EXPECT_TRUE(throwsCvException(
                [&] { op::panoramaViewMatrix(cv::Size(360, 90), e.first, e.second); }))
                << e.first << " .. " << e.second;
}

TEST(PanoramaViewMatrix, MatchesFormula)
{
    const cv::Size size(720, 181);
    const cv::Matx33d K = op::panoramaViewMatrix(size, -50, 10);
    const double te = std::tan(10 * CV_PI / 180), tm = std::tan(-50 * CV_PI / 180);
    const double fy = 180 / (te - tm);
    const cv::Matx33d expected(720 / (2 * CV_PI), 0, 360, 0, fy, fy * te, 0, 0, 1);
    EXPECT_LT(cv::norm(K - expected, cv::NORM_INF), 1e-9) << K;
}

/// Elevation of a camera-frame ray: the angle above z = 0, positive towards -z.
double elevationDeg(const cv::Vec3d& X)
{
    return std::atan2(-X[2], std::hypot(X[0], X[1])) * 180 / CV_PI;
}

double azimuthDeg(const cv::Vec3d& X) { return std::atan2(X[1], X[0]) * 180 / CV_PI; }

TEST(PanoramaViewMatrix, TopRowIsAtMaxElevationBottomRowAtMin)
{
    const cv::Size size(400, 101);
    const double minE = -75, maxE = 25;
    const cv::Matx33d K = op::panoramaViewMatrix(size, minE, maxE);
    const cv::Vec3d top = viewRay(op::VIEW_CYLINDRICAL, K, size.width / 2, 0);
    const cv::Vec3d bottom = viewRay(op::VIEW_CYLINDRICAL, K, size.width / 2, size.height - 1);
    EXPECT_NEAR(elevationDeg(top), maxE, 1e-9);
    EXPECT_NEAR(elevationDeg(bottom), minE, 1e-9);
}

TEST(PanoramaViewMatrix, MiddleColumnLooksAlongXAndAzimuthGrowsToTheRight)
{
    const cv::Size size(400, 101);
    const cv::Matx33d K = op::panoramaViewMatrix(size, -75, 25);
    const cv::Vec3d mid = viewRay(op::VIEW_CYLINDRICAL, K, size.width / 2, 50);
    EXPECT_NEAR(azimuthDeg(mid), 0, 1e-9);
    EXPECT_GT(mid[0], 0);
    // Towards +y to the right: a quarter of the width is +90 degrees.
    EXPECT_NEAR(azimuthDeg(viewRay(op::VIEW_CYLINDRICAL, K, size.width * 3 / 4, 50)), 90, 1e-9);
    // The first column is at -180, the last one column short of +180.
    const double first = azimuthDeg(viewRay(op::VIEW_CYLINDRICAL, K, 0, 50));
    EXPECT_NEAR(std::cos(first * CV_PI / 180), -1, 1e-12);
    EXPECT_NEAR(azimuthDeg(viewRay(op::VIEW_CYLINDRICAL, K, size.width - 1, 50)),
                180 - 360.0 / size.width, 1e-9);
}

cv::Matx33d Rx(double deg)
{
    const double a = deg * CV_PI / 180, c = std::cos(a), s = std::sin(a);
    return {1, 0, 0, 0, c, -s, 0, s, c};
}

cv::Matx33d Rz(double deg)
{
    const double a = deg * CV_PI / 180, c = std::cos(a), s = std::sin(a);
    return {c, -s, 0, s, c, 0, 0, 0, 1};
}

/// The optical axis of a view in the camera frame: the third column of R^T.
cv::Vec3d opticalAxis(const cv::Matx33d& R) { return R.t() * cv::Vec3d(0, 0, 1); }

TEST(ViewRotation, IsIdentityAtZero)
{
    EXPECT_LT(cv::norm(op::viewRotation(0, 0, 0) - cv::Matx33d::eye(), cv::NORM_INF), 1e-15);
}

TEST(ViewRotation, IsTheTransposeOfRzRxRz)
{
    cv::RNG rng(21);
    for (int i = 0; i < 20; ++i)
    {
        const double yaw = rng.uniform(-180.0, 180.0), pitch = rng.uniform(-180.0, 180.0),
                     roll = rng.uniform(-180.0, 180.0);
        const cv::Matx33d R = op::viewRotation(yaw, pitch, roll);
        const cv::Matx33d expected = (Rz(yaw) * Rx(pitch) * Rz(roll)).t();
        EXPECT_LT(cv::norm(R - expected, cv::NORM_INF), 1e-12)
                << "yaw " << yaw << " pitch " << pitch << " roll " << roll << "\n" << R;
    }
}

TEST(ViewRotation, IsAProperRotation)
{
    cv::RNG rng(22);
    for (int i = 0; i < 20; ++i)
    {
        const double yaw = rng.uniform(-360.0, 360.0), pitch = rng.uniform(-360.0, 360.0);
        const cv::Matx33d R = op::viewRotation(yaw, pitch, rng.uniform(-360.0, 360.0));
        EXPECT_LT(cv::norm(R * R.t() - cv::Matx33d::eye(), cv::NORM_INF), 1e-12);
        EXPECT_NEAR(cv::determinant(R), 1, 1e-12);
    }
}

// Pitch 90 with yaw 0 looks along -y (up in the source image); yaw 90 then turns it to +x.
TEST(ViewRotation, PitchTiltsTowardsMinusYAndYawTurnsFromXTowardsY)
{
    const cv::Vec3d a = opticalAxis(op::viewRotation(0, 90, 0));
    EXPECT_LT(cv::norm(a - cv::Vec3d(0, -1, 0)), 1e-12) << a;
    const cv::Vec3d b = opticalAxis(op::viewRotation(90, 90, 0));
    EXPECT_LT(cv::norm(b - cv::Vec3d(1, 0, 0)), 1e-12) << b;
    const cv::Vec3d c = opticalAxis(op::viewRotation(0, 30, 0));
    EXPECT_LT(cv::norm(c - cv::Vec3d(0, -0.5, std::sqrt(3.0) / 2)), 1e-12) << c;
    // A pitch of 90 keeps the view upright: the view's -y (up) is the camera's -z.
    const cv::Vec3d up = op::viewRotation(0, 90, 0).t() * cv::Vec3d(0, -1, 0);
    EXPECT_LT(cv::norm(up - cv::Vec3d(0, 0, -1)), 1e-12) << up;
}

TEST(ViewRotation, RollTurnsAboutTheOpticalAxis)
{
    const cv::Vec3d a = opticalAxis(op::viewRotation(40, 70, 0));
    const cv::Vec3d b = opticalAxis(op::viewRotation(40, 70, 33));
    EXPECT_LT(cv::norm(a - b), 1e-12);
    // At yaw = pitch = 0, roll 90 turns the view's x axis to the camera's +y.
    const cv::Vec3d x = op::viewRotation(0, 0, 90).t() * cv::Vec3d(1, 0, 0);
    EXPECT_LT(cv::norm(x - cv::Vec3d(0, 1, 0)), 1e-12) << x;
}

// ---------------------------------------------------------------------------------------------
// Unwarper::create against cv::remap

void expectApplyMatchesRemap(const cv::Mat& map1, const cv::Mat& map2, const cv::Mat& src,
                             const std::string& what)
{
    SCOPED_TRACE(what + " " + typeName(map1.type()) + " src " + typeName(src.type()));
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(map1, map2, src.size(), src.type());
    ASSERT_FALSE(unwarper.empty());
    cv::Mat dst;
    unwarper->apply(src, dst);
    const cv::Mat ref = remapReference(src, map1, map2);
    ASSERT_EQ(dst.type(), src.type());
    ASSERT_EQ(dst.size(), map1.size());
    const DiffStats d = diffStats(dst, ref);
    EXPECT_LE(d.maxDiff, 1) << "at " << d.worst << " (" << d.over1 << " pixels off by more)";
    // Both round to nearest: a truncating or biased sampler stays within one level but shifts
    // the mean by up to half a level (judged on enough samples only).
    if (d.pixels * src.channels() >= 5000)
    {
        EXPECT_LT(std::abs(d.meanSigned), 0.1) << "mean difference " << d.meanSigned;
    }
}

TEST(Unwarper, FromFloatMapsMatchesRemap)
{
    cv::RNG rng(31);
    const cv::Size srcSize(97, 83);
    for (int type : kSourceTypes)
    {
        cv::Mat x, y;
        handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
        expectApplyMatchesRemap(x, y, noiseImage(srcSize, type, rng), "hand-made");
    }
}

TEST(Unwarper, FromTwoChannelFloatMapMatchesRemap)
{
    cv::RNG rng(32);
    const cv::Size srcSize(97, 83);
    for (int type : kSourceTypes)
    {
        cv::Mat x, y, xy;
        handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
        cv::merge(std::vector<cv::Mat>{x, y}, xy);
        expectApplyMatchesRemap(xy, cv::Mat(), noiseImage(srcSize, type, rng), "hand-made");
    }
}

TEST(Unwarper, FromFixedPointMapsMatchesRemap)
{
    cv::RNG rng(33);
    const cv::Size srcSize(97, 83);
    for (int type : kSourceTypes)
    {
        cv::Mat x, y, fixed, frac;
        handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
        cv::convertMaps(x, y, fixed, frac, CV_16SC2);
        expectApplyMatchesRemap(fixed, frac, noiseImage(srcSize, type, rng), "hand-made");
    }
}

// CV_16SC2 without fractions samples the integer positions. (cv::remap of OpenCV 4.6 with
// INTER_LINEAR reads such a map as floats, so the reference here is INTER_NEAREST, which is
// what "nearest positions" means.)
// Maps whose every entry lies whole inside the source, at random positions and fractions: the
// rows go through the vector kernels in whole groups (the hand-made maps above put a border
// entry in most groups, which the scalar code takes), and the output is cv::remap's bit for bit.
TEST(Unwarper, MatchesRemapExactlyWhereEveryEntryIsInside)
{
    cv::RNG rng(36);
    const cv::Size srcSize(301, 203), size(259, 37);
    for (int type : kSourceTypes)
    {
        SCOPED_TRACE(typeName(type));
        cv::Mat x(size, CV_32FC1), y(size, CV_32FC1);
        rng.fill(x, cv::RNG::UNIFORM, 1.0, srcSize.width - 4.0);
        rng.fill(y, cv::RNG::UNIFORM, 1.0, srcSize.height - 3.0);
        const cv::Mat src = noiseImage(srcSize, type, rng);
        cv::Mat fixed, frac;
        cv::convertMaps(x, y, fixed, frac, CV_16SC2);
        for (int k = 0; k < 2; ++k)
        {
            const cv::Mat& m1 = k == 0 ? x : fixed;
            const cv::Mat& m2 = k == 0 ? y : frac;
            cv::Mat dst;
            op::Unwarper::create(m1, m2, srcSize, type)->apply(src, dst);
            EXPECT_EQ(maxAbsDiff(dst, remapReference(src, m1, m2)), 0) << typeName(m1.type());
        }
    }
}

// Smooth maps, as a view's are, whose entries all lie whole inside the source: where the CPU
// has AVX-512 VBMI a table takes its bands of tiles from windows of the source (WindowTile:
// 8x8 gray pixels from 8 rows of 16 bytes, 4x2 pixels of 3 or 4 channels from 4 rows of 32
// bytes) where every tile of the band has one, and the other bands from their entries. The
// maps' steps put tiles on both sides of each limit of a window (gray neighbourhoods 12, 14
// and 15 columns apart, 6 and 7 rows; colour ones 6 and 7 columns of 4 channels, 8 and 9 of 3,
// 2 and 3 rows); their origins put tiles against the source's right and bottom edges, where a
// window would reach past the image (which the sanitizers' run sees); the views' sides are no
// multiples of the tiles'. The output is cv::remap's bit for bit.
TEST(Unwarper, MatchesRemapExactlyOnSmoothMapsWhichTilesOfWindowsTake)
{
    cv::RNG rng(38);
    const cv::Size srcSize(211, 97);
    const cv::Size sizes[] = {{8, 8}, {15, 9}, {61, 23}, {263, 40}};
    // x = x0 + a u + b v, y = y0 + c v + d u: (a, b, c, d).
    const cv::Vec4d steps[] = {{12 / 7., 0, 6 / 7., 0}, {2, 0, 6 / 7., 0}, {15 / 7., 0, 6 / 7., 0},
                               {2, 0, 1, 0},          {7 / 3., 0, 2, 0},   {8 / 3., 0, 2, 0},
                               {3, 0, 2, 0},          {2, 0, 3, 0},        {0.6, 0.2, 0.5, 0.15},
                               {0.05, 0, 0.04, 0}};
    for (int type : kSourceTypes)
        for (const cv::Size& size : sizes)
            for (const cv::Vec4d& s : steps)
            {
                const double spanX = s[0] * (size.width - 1) + s[1] * (size.height - 1);
                const double spanY = s[2] * (size.height - 1) + s[3] * (size.width - 1);
                // The greatest whole neighbourhood starts at (width - 4, height - 2): 4 bytes
                // a row are read from x0 (SourceLayout::lastWholeX).
                const double roomX = srcSize.width - 3.5 - spanX - 0.3;
                const double roomY = srcSize.height - 1.5 - spanY - 0.6;
                if (roomX < 0 || roomY < 0)
                    continue;
                // At the top left, against the right and bottom edges, and in between.
                for (double place : {0., 1., rng.uniform(0., 1.)})
                {
                    const double x0 = 0.3 + place * roomX, y0 = 0.6 + place * roomY;
                    cv::Mat x(size, CV_32FC1), y(size, CV_32FC1);
                    for (int v = 0; v < size.height; ++v)
                        for (int u = 0; u < size.width; ++u)
                        {
                            x.at<float>(v, u) = float(x0 + s[0] * u + s[1] * v);
                            y.at<float>(v, u) = float(y0 + s[2] * v + s[3] * u);
                        }
                    // In a buffer of its bytes and no more, so that a read past it is seen.
                    std::vector<uchar> bytes(srcSize.area() * CV_MAT_CN(type));
                    const cv::Mat src(srcSize, type, bytes.data());
                    noiseImage(srcSize, type, rng).copyTo(src);
                    cv::Mat dst;
                    op::Unwarper::create(x, y, srcSize, type)->apply(src, dst);
                    EXPECT_EQ(maxAbsDiff(dst, remapReference(src, x, y)), 0)
                            << typeName(type) << " " << size << " steps " << s << " at " << place;
                }
            }
}

TEST(Unwarper, FromIntegerMapSamplesTheIntegerPositions)
{
    cv::RNG rng(34);
    const cv::Size srcSize(97, 83);
    for (int type : kSourceTypes)
    {
        SCOPED_TRACE(typeName(type));
        cv::Mat x, y, fixed, frac;
        handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
        cv::convertMaps(x, y, fixed, frac, CV_16SC2);
        const cv::Mat src = noiseImage(srcSize, type, rng);
        cv::Mat dst, ref;
        op::Unwarper::create(fixed, cv::noArray(), srcSize, type)->apply(src, dst);
        cv::remap(src, ref, fixed, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
        ASSERT_EQ(dst.type(), type);
        ASSERT_EQ(dst.size(), fixed.size());
        EXPECT_EQ(maxAbsDiff(dst, ref), 0);
    }
}

TEST(Unwarper, FromInitUnwarpMapsMatchesRemap)
{
    cv::RNG rng(35);
    const SourceCamera cam;
    for (int view : kViews)
        for (int type : kSourceTypes)
        {
            const cv::Size size(157, 45);
            cv::Mat x, y;
            op::initUnwarpMaps(cam.K, cam.D, cam.xi, op::viewRotation(0, 60, 0),
                               viewMatrixFor(view, size), size, CV_32FC1, x, y, view, cam.fov);
            const cv::Mat src = noiseImage(cam.srcSize, type, rng);
            expectApplyMatchesRemap(x, y, src, viewName(view));
            cv::Mat fixed, frac;
            cv::convertMaps(x, y, fixed, frac, CV_16SC2);
            expectApplyMatchesRemap(fixed, frac, src, viewName(view));
        }
}

// At exactly integer positions a bilinear sample is the source pixel itself (weight 1):
// exact, not within one level.
TEST(Unwarper, IsExactAtIntegerPositions)
{
    cv::RNG rng(36);
    const cv::Size srcSize(64, 48);
    for (int type : kSourceTypes)
    {
        cv::Mat x(33, 157, CV_32F), y(33, 157, CV_32F);
        rng.fill(x, cv::RNG::UNIFORM, 0, srcSize.width);
        rng.fill(y, cv::RNG::UNIFORM, 0, srcSize.height);
        x.convertTo(x, CV_32S);
        x.convertTo(x, CV_32F);
        y.convertTo(y, CV_32S);
        y.convertTo(y, CV_32F);
        cv::min(x, srcSize.width - 1, x);
        cv::min(y, srcSize.height - 1, y);
        const cv::Mat src = noiseImage(srcSize, type, rng);
        cv::Mat dst;
        op::Unwarper::create(x, y, srcSize, type)->apply(src, dst);
        EXPECT_EQ(maxAbsDiff(dst, remapReference(src, x, y)), 0) << typeName(type);
    }
}

// Output widths around every SIMD width and tail length, and tiny and tall outputs.
TEST(Unwarper, MatchesRemapForEveryOutputWidth)
{
    cv::RNG rng(37);
    const cv::Size srcSize(50, 40);
    const cv::Size sizes[] = {{1, 1}, {1, 7}, {2, 3}, {3, 2}, {5, 5}, {7, 3}, {8, 2}, {9, 2},
                              {15, 2}, {16, 2}, {17, 3}, {31, 2}, {32, 2}, {33, 2}, {63, 2},
                              {64, 1}, {65, 2}, {127, 1}, {129, 2}, {157, 3}, {1001, 1}};
    for (int type : kSourceTypes)
    {
        const cv::Mat src = noiseImage(srcSize, type, rng);
        for (const cv::Size& size : sizes)
        {
            cv::Mat x, y;
            handMadeMaps(size, srcSize, rng, x, y);
            std::ostringstream what;
            what << size;
            expectApplyMatchesRemap(x, y, src, what.str());
        }
    }
}

// Sources too small for any whole 2x2 neighbourhood, or with only a few: every sample is a
// partial neighbourhood or nearly.
TEST(Unwarper, MatchesRemapForTinySources)
{
    cv::RNG rng(43);
    const cv::Size sources[] = {{1, 1}, {2, 1}, {1, 2}, {2, 2}, {3, 2}, {3, 3}, {4, 1}, {5, 4}};
    for (int type : kSourceTypes)
        for (const cv::Size& srcSize : sources)
        {
            cv::Mat x, y;
            handMadeMaps(cv::Size(67, 5), srcSize, rng, x, y);
            std::ostringstream what;
            what << "source " << srcSize;
            expectApplyMatchesRemap(x, y, noiseImage(srcSize, type, rng), what.str());
        }
}

// A source that is a non-continuous view into a larger image (and not at its origin).
TEST(Unwarper, AcceptsRegionOfLargerImage)
{
    cv::RNG rng(38);
    const cv::Size srcSize(97, 83);
    for (int type : kSourceTypes)
    {
        SCOPED_TRACE(typeName(type));
        const cv::Mat big = noiseImage(cv::Size(160, 120), type, rng);
        const cv::Mat src = big(cv::Rect(cv::Point(13, 17), srcSize));
        ASSERT_FALSE(src.isContinuous());
        cv::Mat x, y;
        handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
        cv::Mat dst;
        op::Unwarper::create(x, y, srcSize, type)->apply(src, dst);
        const cv::Mat ref = remapReference(src.clone(), x, y);  // the pixels, not the big image
        EXPECT_LE(maxAbsDiff(dst, ref), 1);
    }
}

// apply() into a preallocated output, and into one of the wrong size or type (reallocated).
TEST(Unwarper, WritesIntoAnyOutputMat)
{
    cv::RNG rng(39);
    const cv::Size srcSize(97, 83);
    cv::Mat x, y;
    handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
    const cv::Mat src = noiseImage(srcSize, CV_8UC3, rng);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(x, y, srcSize, CV_8UC3);
    const cv::Mat ref = remapReference(src, x, y);
    cv::Mat same(x.size(), CV_8UC3, cv::Scalar::all(77)), wrong(5, 5, CV_8UC1, cv::Scalar(9));
    unwarper->apply(src, same);
    unwarper->apply(src, wrong);
    EXPECT_LE(maxAbsDiff(same, ref), 1);
    ASSERT_EQ(wrong.size(), x.size());
    ASSERT_EQ(wrong.type(), CV_8UC3);
    EXPECT_LE(maxAbsDiff(wrong, ref), 1);
}

// An output that is a region of a larger image: its rows are written, nothing around them.
TEST(Unwarper, WritesIntoRegionOfLargerOutput)
{
    cv::RNG rng(42);
    const cv::Size srcSize(97, 83);
    for (int type : kSourceTypes)
    {
        cv::Mat x, y;
        handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
        const cv::Mat src = noiseImage(srcSize, type, rng);
        cv::Mat big(80, 200, type, cv::Scalar::all(77));
        cv::Mat roi = big(cv::Rect(cv::Point(21, 9), x.size()));
        op::Unwarper::create(x, y, srcSize, type)->apply(src, roi);
        ASSERT_EQ(roi.data, big.ptr(9) + 21 * big.elemSize()) << "the region was reallocated";
        EXPECT_LE(maxAbsDiff(roi, remapReference(src, x, y)), 1) << typeName(type);
        roi.setTo(cv::Scalar::all(77));  // then the whole image must be 77 again
        EXPECT_EQ(cv::norm(big, cv::Mat(big.size(), type, cv::Scalar::all(77)), cv::NORM_INF), 0)
                << typeName(type) << ": pixels around the region were written";
    }
}

// cv::remap works in place (it copies a source that is also its output); apply() equals it.
TEST(Unwarper, AppliesInPlaceAsRemapDoes)
{
    cv::RNG rng(41);
    const cv::Size size(97, 83);
    for (int type : kSourceTypes)
    {
        cv::Mat x, y;
        handMadeMaps(size, size, rng, x, y);
        cv::Mat img = noiseImage(size, type, rng);
        const cv::Mat ref = remapReference(img, x, y);
        const uchar* before = img.data;
        op::Unwarper::create(x, y, size, type)->apply(img, img);
        ASSERT_EQ(img.size(), size);
        EXPECT_LE(maxAbsDiff(img, ref), 1)
                << typeName(type) << (img.data == before ? " (same buffer)" : "");
    }
}

TEST(Unwarper, ReportsItsSizesAndType)
{
    cv::Mat x(61, 157, CV_32F, cv::Scalar(1)), y(61, 157, CV_32F, cv::Scalar(2));
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(x, y, cv::Size(97, 83), CV_8UC4);
    EXPECT_EQ(unwarper->dstSize(), cv::Size(157, 61));
    EXPECT_EQ(unwarper->srcSize(), cv::Size(97, 83));
    EXPECT_EQ(unwarper->srcType(), CV_8UC4);
}

// The maps are copied into the Unwarper's table: changing them afterwards changes nothing.
TEST(Unwarper, DoesNotDependOnTheMapsAfterCreate)
{
    cv::RNG rng(40);
    const cv::Size srcSize(97, 83);
    cv::Mat x, y;
    handMadeMaps(cv::Size(157, 61), srcSize, rng, x, y);
    const cv::Mat src = noiseImage(srcSize, CV_8UC1, rng);
    const cv::Mat ref = remapReference(src, x, y);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(x, y, srcSize, CV_8UC1);
    x.setTo(0);
    y.setTo(0);
    cv::Mat dst;
    unwarper->apply(src, dst);
    EXPECT_LE(maxAbsDiff(dst, ref), 1);
}

// ---------------------------------------------------------------------------------------------
// Unwarper::createView and setRotation against remapping with initUnwarpMaps' maps

/// Remap of src with initUnwarpMaps' CV_32FC1 maps of a view (the createView reference).
cv::Mat viewReference(const SourceCamera& cam, int view, const cv::Matx33d& newK, cv::Size size,
                      const cv::Mat& R, const cv::Mat& src, double* validFraction = nullptr)
{
    cv::Mat x, y;
    op::initUnwarpMaps(cam.K, cam.D, cam.xi, R, newK, size, CV_32FC1, x, y, view, cam.fov);
    if (validFraction)
    {
        int valid = 0;
        for (int r = 0; r < size.height; ++r)
            for (int c = 0; c < size.width; ++c)
                valid += !isOutsideMarker(x.at<float>(r, c), y.at<float>(r, c));
        *validFraction = double(valid) / size.area();
    }
    return remapReference(src, x, y);
}

std::vector<cv::Matx33d> testRotations()
{
    return {op::viewRotation(0, 0, 0), op::viewRotation(30, 60, 0), op::viewRotation(-120, 95, 20),
            op::viewRotation(200, 40, -70), op::viewRotation(10, 150, 5)};
}

// Noise source: the coordinates computed on the fly may round to the other 1/32 step where the
// float map lies within float error of a step boundary, and on noise that costs up to 255/32
// levels, or a whole pixel's value at the field of view's edge. So: at most 0.1 % of the pixels
// off by more than one level. (A wrong rotation, a transposed R or a wrong view formula moves
// nearly every pixel.)
TEST(UnwarperView, MatchesRemapOfInitUnwarpMaps)
{
    cv::RNG rng(41);
    SourceCamera cams[4];
    cams[1].D = cv::Vec4d(0.03, -0.02, 0.01, -0.01);
    cams[1].xi = 1.1;
    cams[1].fov = 250;
    // The source crops the mirror's image (its horizon, at 2f = 180 px from the center, lies
    // beyond every side): rays in front of the mirror leave the source, and rows of a view
    // mix pixels inside and outside. Its field of view of 120 degrees ends inside the source,
    // so that rays beyond it would sample there.
    cams[2].K = op::composeCameraMatrix(90, cv::Point2d(161.3, 118.7), 1.1, 0.02);
    cams[2].fov = 120;
    // xi other than 1 without distortion: the views' own single-precision kernels, not the
    // general projection that distortion takes.
    cams[3].xi = 0.9;
    double worstFraction = 0, worstMax = 0, validSum = 0;
    int views = 0;
    for (const SourceCamera& cam : cams)
        for (int view : kViews)
            for (int type : kSourceTypes)
            {
                const cv::Size size = viewSizeFor(view);
                const cv::Matx33d newK = viewMatrixFor(view, size);
                const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
                        cam.K, cam.D, cam.xi, view, newK, size, cam.srcSize, type, cam.fov);
                ASSERT_FALSE(unwarper.empty());
                const cv::Mat src = noiseImage(cam.srcSize, type, rng);
                for (const cv::Matx33d& R : testRotations())
                {
                    SCOPED_TRACE(viewName(view) + " " + typeName(type) + " xi " +
                                 std::to_string(cam.xi));
                    unwarper->setRotation(R);
                    cv::Mat dst;
                    unwarper->apply(src, dst);
                    double valid = 0;
                    const cv::Mat ref =
                            viewReference(cam, view, newK, size, cv::Mat(R), src, &valid);
                    ASSERT_EQ(dst.size(), size);
                    ASSERT_EQ(dst.type(), type);
                    const DiffStats d = diffStats(dst, ref);
                    EXPECT_LE(d.over1Fraction(), 1e-3)
                            << d.over1 << " of " << d.pixels << " pixels off by more than 1, max "
                            << d.maxDiff << " at " << d.worst << "\nR = " << R;
                    worstFraction = std::max(worstFraction, d.over1Fraction());
                    worstMax = std::max(worstMax, d.maxDiff);
                    validSum += valid;
                    ++views;
                }
            }
    // Guards against a vacuous pass on views that see nothing.
    EXPECT_GT(validSum / views, 0.4) << "the test views see too little";
    measured("createView vs remap on noise: worst fraction of pixels off by > 1: "
             "%.5f %%, worst difference %g levels", 100 * worstFraction, worstMax);
}

// The same on a camera of video size, 2048 x 2048, and HD perspective views up to 178 degrees
// wide: the coordinates are large and a row's rays spread far, where single precision has the
// least to spare. The share of pixels off by more than one level grows with the coordinates'
// rounding error: 0.07 % over the views and 0.12 % at worst with AVX2, 0.09 % and 0.16 % in
// the baseline, which has no fused multiply-add (the test prints them); a projection that
// rounds a few units in the last place worse (a row's |ray|^2 taken as a quadratic in the
// column, in single precision) gives 0.22 % over them and 0.80 % at worst with AVX2.
TEST(UnwarperView, MatchesRemapInWideViewsOfAVideoSizedSource)
{
    SourceCamera cam;
    cam.srcSize = cv::Size(2048, 2048);
    cam.K = op::composeCameraMatrix(500, cv::Point2d(1023.5, 1023.5));
    cv::RNG rng(43);
    const cv::Mat src = noiseImage(cam.srcSize, CV_8UC1, rng);
    const cv::Size size(1920, 1080);
    double worst = 0, sum = 0;
    int views = 0;
    for (double fov : {90., 150., 170., 178.})
    {
        const cv::Matx33d newK = op::perspectiveViewMatrix(size, fov);
        const cv::Ptr<op::Unwarper> unwarper =
                op::Unwarper::createView(cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE, newK, size,
                                         cam.srcSize, CV_8UC1, cam.fov);
        for (double tilt : {0., 45., 80.})
        {
            SCOPED_TRACE(cv::format("%g degrees wide, tilted %g degrees", fov, tilt));
            const cv::Matx33d R = op::viewRotation(10, tilt, 0);
            unwarper->setRotation(R);
            cv::Mat dst;
            unwarper->apply(src, dst);
            const DiffStats d =
                    diffStats(dst, viewReference(cam, op::VIEW_PERSPECTIVE, newK, size,
                                                 cv::Mat(R), src));
            EXPECT_LE(d.over1Fraction(), 2.5e-3) << d.over1 << " of " << d.pixels << " pixels";
            worst = std::max(worst, d.over1Fraction());
            sum += d.over1Fraction();
            ++views;
        }
    }
    EXPECT_LE(sum / views, 1.2e-3);
    measured("createView vs remap, HD views up to 178 degrees: pixels off by > 1: %.4f %% over "
             "them all, %.4f %% at worst", 100 * sum / views, 100 * worst);
}

// Smooth source, 360-degree camera: where the reference samples well inside the source, a
// 1/32-pixel flip costs a fraction of a level, so every such pixel is within one level.
TEST(UnwarperView, MatchesRemapEverywhereOnSmoothImage)
{
    SourceCamera cam;
    cam.fov = 360;
    for (int view : kViews)
        for (int type : kSourceTypes)
        {
            const cv::Size size = viewSizeFor(view);
            const cv::Matx33d newK = viewMatrixFor(view, size);
            const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
                    cam.K, cam.D, cam.xi, view, newK, size, cam.srcSize, type, cam.fov);
            const cv::Mat src = smoothImage(cam.srcSize, type);
            int judged = 0;
            for (const cv::Matx33d& R : testRotations())
            {
                SCOPED_TRACE(viewName(view) + " " + typeName(type));
                unwarper->setRotation(R);
                cv::Mat dst, x, y;
                unwarper->apply(src, dst);
                op::initUnwarpMaps(cam.K, cam.D, cam.xi, R, newK, size, CV_32FC1, x, y, view,
                                   cam.fov);
                const cv::Mat ref = remapReference(src, x, y);
                int bad = 0;
                for (int r = 0; r < size.height; ++r)
                    for (int c = 0; c < size.width; ++c)
                    {
                        const float u = x.at<float>(r, c), v = y.at<float>(r, c);
                        if (!(u >= 1.5f && v >= 1.5f && u <= cam.srcSize.width - 2.5f &&
                              v <= cam.srcSize.height - 2.5f))
                            continue;
                        ++judged;
                        for (int k = 0; k < src.channels(); ++k)
                            if (std::abs(int(dst.ptr<uchar>(r)[c * src.channels() + k]) -
                                         int(ref.ptr<uchar>(r)[c * src.channels() + k])) > 1)
                            {
                                ++bad;
                                break;
                            }
                    }
                EXPECT_EQ(bad, 0) << bad << " pixels off by more than 1";
            }
            // Guards against a vacuous pass: enough of the views sample inside the source.
            EXPECT_GT(judged, size.area() / 2) << viewName(view);
        }
}

TEST(UnwarperView, StartsAimedWithTheIdentity)
{
    cv::RNG rng(42);
    const SourceCamera cam;
    for (int view : kViews)
    {
        const cv::Size size(157, 101);
        const cv::Matx33d newK = viewMatrixFor(view, size);
        const cv::Mat src = noiseImage(cam.srcSize, CV_8UC1, rng);
        cv::Mat dst;
        op::Unwarper::createView(cam.K, cam.D, cam.xi, view, newK, size, cam.srcSize, CV_8UC1,
                                 cam.fov)->apply(src, dst);
        const DiffStats d = diffStats(dst, viewReference(cam, view, newK, size, cv::Mat(), src));
        EXPECT_LE(d.over1Fraction(), 1e-3)
                << viewName(view) << ": " << d.over1 << " pixels, max " << d.maxDiff;
    }
}

// setRotation takes R as initUnwarpMaps does: 3x3 or a Rodrigues vector (3x1 or 1x3), CV_32F
// or CV_64F.
TEST(UnwarperView, SetRotationTakesEveryFormOfR)
{
    cv::RNG rng(43);
    const SourceCamera cam;
    const cv::Size size(157, 101);
    const cv::Matx33d newK = viewMatrixFor(op::VIEW_PERSPECTIVE, size);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
            cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE, newK, size, cam.srcSize, CV_8UC3, cam.fov);
    const cv::Mat src = noiseImage(cam.srcSize, CV_8UC3, rng);
    const cv::Matx33d R = op::viewRotation(50, 70, 10);
    cv::Vec3d rvec;
    cv::Rodrigues(R, rvec);
    cv::Mat rvecF, rowF, RF;
    cv::Mat(rvec).convertTo(rvecF, CV_32F);
    rowF = rvecF.reshape(1, 1);
    cv::Mat(R).convertTo(RF, CV_32F);
    const cv::Mat ref = viewReference(cam, op::VIEW_PERSPECTIVE, newK, size, cv::Mat(R), src);
    const std::vector<std::pair<std::string, cv::Mat>> forms = {
            {"3x3 CV_64F", cv::Mat(R)}, {"3x3 CV_32F", RF}, {"3x1 CV_64F", cv::Mat(rvec)},
            {"3x1 CV_32F", rvecF}, {"1x3 CV_32F", rowF}};
    for (const auto& form : forms)
    {
        unwarper->setRotation(form.second);
        cv::Mat dst;
        unwarper->apply(src, dst);
        const DiffStats d = diffStats(dst, ref);
        EXPECT_LE(d.over1Fraction(), 1e-3)
                << form.first << ": " << d.over1 << " pixels, max " << d.maxDiff;
    }
}

// Each rotation replaces the previous one (a re-aimed view must not compose them).
TEST(UnwarperView, SetRotationReplacesThePreviousRotation)
{
    cv::RNG rng(44);
    const SourceCamera cam;
    const cv::Size size(157, 101);
    const cv::Matx33d newK = viewMatrixFor(op::VIEW_STEREOGRAPHIC, size);
    const cv::Mat src = noiseImage(cam.srcSize, CV_8UC4, rng);
    auto make = [&] {
        return op::Unwarper::createView(cam.K, cam.D, cam.xi, op::VIEW_STEREOGRAPHIC, newK, size,
                                        cam.srcSize, CV_8UC4, cam.fov);
    };
    const cv::Ptr<op::Unwarper> reused = make(), fresh = make();
    reused->setRotation(op::viewRotation(80, 40, 0));
    cv::Mat first;
    reused->apply(src, first);
    reused->setRotation(op::viewRotation(-30, 70, 15));
    fresh->setRotation(op::viewRotation(-30, 70, 15));
    cv::Mat a, b;
    reused->apply(src, a);
    fresh->apply(src, b);
    EXPECT_EQ(maxAbsDiff(a, b), 0);
    EXPECT_GT(maxAbsDiff(first, a), 100);  // the two aims do differ
}

// The header allows views of up to 32767 x 32767; createView needs no table, so making one
// costs nothing (apply is not called: its output would be 4 GB).
TEST(UnwarperView, AcceptsEveryViewSizeUpTo32767)
{
    const SourceCamera cam;
    for (const cv::Size size : {cv::Size(32767, 1), cv::Size(1, 32767), cv::Size(32767, 32767)})
    {
        try
        {
            const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
                    cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE,
                    op::perspectiveViewMatrix(size, size.width == 1 ? 0.1 : 90), size,
                    cam.srcSize, CV_8UC1, cam.fov);
            EXPECT_EQ(unwarper->dstSize(), size);
        }
        catch (const cv::Exception& e)
        {
            ADD_FAILURE() << size << " refused: " << e.err;
        }
    }
}

TEST(UnwarperView, ReportsItsSizesAndType)
{
    const SourceCamera cam;
    const cv::Size size(157, 101);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
            cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE, viewMatrixFor(op::VIEW_PERSPECTIVE, size),
            size, cam.srcSize, CV_8UC3, cam.fov);
    EXPECT_EQ(unwarper->dstSize(), size);
    EXPECT_EQ(unwarper->srcSize(), cam.srcSize);
    EXPECT_EQ(unwarper->srcType(), CV_8UC3);
}

TEST(UnwarperView, AcceptsRegionOfLargerImage)
{
    cv::RNG rng(45);
    const SourceCamera cam;
    const cv::Size size(157, 101);
    const cv::Matx33d newK = viewMatrixFor(op::VIEW_PERSPECTIVE, size);
    const cv::Mat big = noiseImage(cv::Size(400, 300), CV_8UC3, rng);
    const cv::Mat src = big(cv::Rect(cv::Point(31, 27), cam.srcSize));
    ASSERT_FALSE(src.isContinuous());
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
            cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE, newK, size, cam.srcSize, CV_8UC3, cam.fov);
    unwarper->setRotation(op::viewRotation(20, 50, 0));
    cv::Mat dst;
    unwarper->apply(src, dst);
    const DiffStats d = diffStats(
            dst, viewReference(cam, op::VIEW_PERSPECTIVE, newK, size,
                               cv::Mat(op::viewRotation(20, 50, 0)), src.clone()));
    EXPECT_LE(d.over1Fraction(), 1e-3) << d.over1 << " pixels, max " << d.maxDiff;
}

// ---------------------------------------------------------------------------------------------
// Bad input

struct ValidArgs
{
    cv::Mat K = cv::Mat(op::composeCameraMatrix(100, cv::Point2d(160, 120)));
    cv::Mat D = cv::Mat::zeros(1, 4, CV_64F);
    double xi = 1;
    cv::Mat R = cv::Mat(op::viewRotation(10, 40, 0));
    cv::Mat newK = cv::Mat(op::perspectiveViewMatrix(cv::Size(64, 48), 90));
    cv::Size size{64, 48};
    int m1type = CV_32FC1;
    int view = op::VIEW_PERSPECTIVE;
    double fov = 220;

    void initMaps() const
    {
        cv::Mat m1, m2;
        op::initUnwarpMaps(K, D, xi, R, newK, size, m1type, m1, m2, view, fov);
    }
    void createView(int srcType = CV_8UC1, cv::Size srcSize = cv::Size(320, 240)) const
    {
        op::Unwarper::createView(K, D, xi, view, newK, size, srcSize, srcType, fov);
    }
};

TEST(InitUnwarpMaps, ValidArgumentsOfTheErrorTestsWork)
{
    // The baseline of the Rejects* tests: each of them changes one argument of these.
    EXPECT_NO_THROW(ValidArgs().initMaps());
    EXPECT_NO_THROW(ValidArgs().createView());
}

TEST(InitUnwarpMaps, RejectsBadViewSize)
{
    for (const cv::Size size : {cv::Size(32768, 1), cv::Size(1, 32768), cv::Size(0, 10),
                                cv::Size(10, 0), cv::Size(-5, 10)})
    {
        ValidArgs a;
        a.size = size;
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << size;
        EXPECT_TRUE(throwsCvException([&] { a.createView(); })) << size;
    }
    // 100000 x 100000 must be refused by the check, not by a failed 40 GB allocation.
    ValidArgs a;
    a.size = cv::Size(100000, 100000);
    EXPECT_TRUE(throwsCvException([&] { a.initMaps(); }, cv::Error::StsNoMem));
    EXPECT_TRUE(throwsCvException([&] { a.createView(); }, cv::Error::StsNoMem));
}

TEST(InitUnwarpMaps, RejectsBadCameraMatrix)
{
    for (const cv::Mat& K : {cv::Mat(cv::Mat::eye(2, 3, CV_64F)),
                             cv::Mat(cv::Mat::eye(3, 4, CV_64F)),
                             cv::Mat(cv::Mat::eye(4, 4, CV_64F)),
                             cv::Mat(cv::Mat::eye(3, 3, CV_32S)), cv::Mat()})
    {
        ValidArgs a;
        a.K = K;
        const std::string what = typeName(K.type()) + " " + std::to_string(K.rows) + "x" +
                                 std::to_string(K.cols);
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << what;
        EXPECT_TRUE(throwsCvException([&] { a.createView(); })) << what;
    }
}

TEST(InitUnwarpMaps, RejectsSingularOrMalformedNewK)
{
    ValidArgs a;
    a.newK = cv::Mat(cv::Matx33d(100, 0, 32, 200, 0, 64, 0, 0, 1));  // singular
    EXPECT_TRUE(throwsCvException([&] { a.initMaps(); }));
    EXPECT_TRUE(throwsCvException([&] { a.createView(); }));
    a.newK = cv::Mat::zeros(3, 3, CV_64F);
    EXPECT_TRUE(throwsCvException([&] { a.initMaps(); }));
    a.newK = cv::Mat::eye(2, 2, CV_64F);
    EXPECT_TRUE(throwsCvException([&] { a.initMaps(); }));
    EXPECT_TRUE(throwsCvException([&] { a.createView(); }));
    // The views other than the perspective one need a last row (0, 0, 1).
    ValidArgs b;
    b.view = op::VIEW_CYLINDRICAL;
    b.newK = cv::Mat(cv::Matx33d(10, 0, 32, 0, 10, 24, 0.01, 0, 1));
    EXPECT_TRUE(throwsCvException([&] { b.initMaps(); }));
    EXPECT_TRUE(throwsCvException([&] { b.createView(); }));
}

TEST(InitUnwarpMaps, RejectsDistortionOfOtherThanFourValues)
{
    for (int n : {1, 3, 5, 8})
    {
        ValidArgs a;
        a.D = cv::Mat::zeros(1, n, CV_64F);
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << n << " values";
        EXPECT_TRUE(throwsCvException([&] { a.createView(); })) << n << " values";
    }
    ValidArgs a;
    a.D = cv::Mat();  // empty is "none"
    EXPECT_NO_THROW(a.initMaps());
    EXPECT_NO_THROW(a.createView());
}

TEST(InitUnwarpMaps, RejectsBadXi)
{
    for (double xi : {-0.1, -1.0, std::nan("")})
    {
        ValidArgs a;
        a.xi = xi;
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << "xi " << xi;
        EXPECT_TRUE(throwsCvException([&] { a.createView(); })) << "xi " << xi;
    }
    ValidArgs a;
    a.xi = 0;  // >= 0 is allowed
    EXPECT_NO_THROW(a.initMaps());
}

TEST(InitUnwarpMaps, RejectsBadFieldOfView)
{
    for (double fov : {0.0, -10.0, 360.5, 400.0, std::nan("")})
    {
        ValidArgs a;
        a.fov = fov;
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << "fov " << fov;
        EXPECT_TRUE(throwsCvException([&] { a.createView(); })) << "fov " << fov;
    }
    ValidArgs a;
    a.fov = 360;  // the upper end is allowed
    EXPECT_NO_THROW(a.initMaps());
}

TEST(InitUnwarpMaps, RejectsUnknownView)
{
    for (int view : {0, 5, 7, -1})
    {
        ValidArgs a;
        a.view = view;
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << "view " << view;
        EXPECT_TRUE(throwsCvException([&] { a.createView(); })) << "view " << view;
    }
}

TEST(InitUnwarpMaps, RejectsUnsupportedMapType)
{
    for (int type : {CV_8U, CV_64FC1, CV_16SC1, CV_32FC3, CV_16UC1})
    {
        ValidArgs a;
        a.m1type = type;
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << typeName(type);
    }
}

TEST(InitUnwarpMaps, RejectsRotationOfWrongShape)
{
    for (const cv::Mat& R : {cv::Mat(cv::Mat::eye(2, 2, CV_64F)),
                             cv::Mat(cv::Mat::zeros(4, 1, CV_64F)),
                             cv::Mat(cv::Mat::eye(3, 4, CV_64F)),
                             cv::Mat(cv::Mat::zeros(2, 1, CV_64F))})
    {
        ValidArgs a;
        a.R = R;
        EXPECT_TRUE(throwsCvException([&] { a.initMaps(); })) << R.size();
    }
}

TEST(UnwarperView, RejectsUnsupportedSourceType)
{
    for (int type : {CV_16UC1, CV_32FC3, CV_8UC2, CV_8SC1, CV_16SC3})
        EXPECT_TRUE(throwsCvException([&] { ValidArgs().createView(type); })) << typeName(type);
}

TEST(UnwarperView, SetRotationRejectsWrongShapes)
{
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
            ValidArgs().K, ValidArgs().D, 1, op::VIEW_PERSPECTIVE, ValidArgs().newK,
            cv::Size(64, 48), cv::Size(320, 240), CV_8UC1, 220);
    for (const cv::Mat& R : {cv::Mat(cv::Mat::eye(2, 2, CV_64F)),
                             cv::Mat(cv::Mat::zeros(4, 1, CV_64F)),
                             cv::Mat(cv::Mat::eye(3, 4, CV_64F)),
                             cv::Mat(cv::Mat::eye(3, 3, CV_32S))})
        EXPECT_TRUE(throwsCvException([&] { unwarper->setRotation(R); })) << R.size();
}

// A matrix that is not a rotation (a reflection, a scaled rotation): setRotation takes "R as
// initUnwarpMaps takes it", so both refuse it, or both accept it and give the same view.
TEST(UnwarperView, SetRotationTreatsNonRotationsAsInitUnwarpMapsDoes)
{
    cv::RNG rng(46);
    const SourceCamera cam;
    const cv::Size size(157, 101);
    const cv::Matx33d newK = viewMatrixFor(op::VIEW_PERSPECTIVE, size);
    const cv::Mat src = noiseImage(cam.srcSize, CV_8UC1, rng);
    const cv::Matx33d base = op::viewRotation(20, 50, 0);
    const cv::Matx33d flip(-1, 0, 0, 0, 1, 0, 0, 0, 1);
    for (const cv::Matx33d& M : {cv::Matx33d(flip * base), cv::Matx33d(base * 1.5),
                                 cv::Matx33d(base + cv::Matx33d(0, 0.2, 0, 0, 0, 0, 0, 0, 0))})
    {
        const cv::Ptr<op::Unwarper> unwarper =
                op::Unwarper::createView(cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE, newK, size,
                                         cam.srcSize, CV_8UC1, cam.fov);
        bool mapsThrow = false, viewThrows = false;
        cv::Mat x, y, dst;
        try
        {
            op::initUnwarpMaps(cam.K, cam.D, cam.xi, M, newK, size, CV_32FC1, x, y,
                               op::VIEW_PERSPECTIVE, cam.fov);
        }
        catch (const cv::Exception&)
        {
            mapsThrow = true;
        }
        try
        {
            unwarper->setRotation(M);
        }
        catch (const cv::Exception&)
        {
            viewThrows = true;
        }
        EXPECT_EQ(mapsThrow, viewThrows) << "initUnwarpMaps " << (mapsThrow ? "throws" : "accepts")
                                         << ", setRotation " << (viewThrows ? "throws" : "accepts")
                                         << " R = " << M;
        if (!mapsThrow && !viewThrows)
        {
            unwarper->apply(src, dst);
            const DiffStats d = diffStats(dst, remapReference(src, x, y));
            EXPECT_LE(d.over1Fraction(), 1e-3)
                    << d.over1 << " pixels, max " << d.maxDiff << " R = " << M;
        }
    }
}

TEST(Unwarper, RejectsSourceOfWrongSizeOrType)
{
    cv::Mat x(61, 157, CV_32F, cv::Scalar(1)), y(61, 157, CV_32F, cv::Scalar(2));
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(x, y, cv::Size(97, 83), CV_8UC3);
    cv::Mat dst;
    EXPECT_TRUE(throwsCvException([&] { unwarper->apply(cv::Mat(83, 97, CV_8UC1), dst); }));
    EXPECT_TRUE(throwsCvException([&] { unwarper->apply(cv::Mat(83, 97, CV_8UC4), dst); }));
    EXPECT_TRUE(throwsCvException([&] { unwarper->apply(cv::Mat(83, 96, CV_8UC3), dst); }));
    EXPECT_TRUE(throwsCvException([&] { unwarper->apply(cv::Mat(97, 83, CV_8UC3), dst); }));
    EXPECT_TRUE(throwsCvException([&] { unwarper->apply(cv::Mat(), dst); }));
    EXPECT_TRUE(throwsCvException([&] { unwarper->apply(cv::Mat(83, 97, CV_16UC3), dst); }));
    const cv::Ptr<op::Unwarper> view = op::Unwarper::createView(
            ValidArgs().K, ValidArgs().D, 1, op::VIEW_PERSPECTIVE, ValidArgs().newK,
            cv::Size(64, 48), cv::Size(320, 240), CV_8UC1, 220);
    EXPECT_TRUE(throwsCvException([&] { view->apply(cv::Mat(240, 321, CV_8UC1), dst); }));
    EXPECT_TRUE(throwsCvException([&] { view->apply(cv::Mat(240, 320, CV_8UC3), dst); }));
}

TEST(Unwarper, RejectsUnsupportedSourceType)
{
    cv::Mat x(61, 157, CV_32F, cv::Scalar(1)), y(61, 157, CV_32F, cv::Scalar(2));
    for (int type : {CV_16UC1, CV_32FC3, CV_8UC2, CV_8SC1, CV_16SC3})
        EXPECT_TRUE(throwsCvException([&] { op::Unwarper::create(x, y, cv::Size(97, 83), type); }))
                << typeName(type);
}

TEST(Unwarper, RejectsMapsOfMismatchedSizesOrTypes)
{
    const cv::Size srcSize(97, 83);
    const cv::Mat x(61, 157, CV_32F, cv::Scalar(1)), y(61, 157, CV_32F, cv::Scalar(2));
    const cv::Mat shortY(60, 157, CV_32F, cv::Scalar(2)), narrowY(61, 156, CV_32F, cv::Scalar(2));
    cv::Mat fixed, frac;
    cv::convertMaps(x, y, fixed, frac, CV_16SC2);
    const std::vector<std::pair<std::string, std::pair<cv::Mat, cv::Mat>>> cases = {
            {"32FC1 pair, rows differ", {x, shortY}},
            {"32FC1 pair, columns differ", {x, narrowY}},
            {"32FC1 without map2", {x, cv::Mat()}},
            {"16SC2 with a smaller 16UC1", {fixed, frac(cv::Rect(0, 0, 150, 61))}},
            {"16SC2 with a 32FC1 map2", {fixed, y}},
            {"32FC2 with a map2", {cv::Mat(61, 157, CV_32FC2, cv::Scalar::all(1)), y}},
            {"64FC1 pair", {cv::Mat(61, 157, CV_64F, cv::Scalar(1)),
                            cv::Mat(61, 157, CV_64F, cv::Scalar(1))}},
            {"8UC1 pair", {cv::Mat(61, 157, CV_8U, cv::Scalar(1)),
                           cv::Mat(61, 157, CV_8U, cv::Scalar(1))}}};
    for (const auto& c : cases)
        EXPECT_TRUE(throwsCvException([&] {
            op::Unwarper::create(c.second.first, c.second.second, srcSize, CV_8UC1);
        })) << c.first;
}

TEST(Unwarper, RejectsEmptyOrOversizedMaps)
{
    const cv::Size srcSize(97, 83);
    EXPECT_TRUE(throwsCvException(
            [&] { op::Unwarper::create(cv::Mat(), cv::Mat(), srcSize, CV_8UC1); }));
    EXPECT_TRUE(throwsCvException([&] {
        op::Unwarper::create(cv::Mat(0, 5, CV_32F), cv::Mat(0, 5, CV_32F), srcSize, CV_8UC1);
    }));
    const cv::Mat wide(1, 32768, CV_32F, cv::Scalar(1)), tall(32768, 1, CV_32F, cv::Scalar(1));
    EXPECT_TRUE(throwsCvException([&] { op::Unwarper::create(wide, wide, srcSize, CV_8UC1); }));
    EXPECT_TRUE(throwsCvException([&] { op::Unwarper::create(tall, tall, srcSize, CV_8UC1); }));
}

TEST(Unwarper, SetRotationThrowsWhenMadeFromMaps)
{
    cv::Mat x(61, 157, CV_32F, cv::Scalar(1)), y(61, 157, CV_32F, cv::Scalar(2));
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(x, y, cv::Size(97, 83), CV_8UC1);
    EXPECT_TRUE(throwsCvException([&] { unwarper->setRotation(cv::Mat::eye(3, 3, CV_64F)); }));
}

// ---------------------------------------------------------------------------------------------
// Threads

void expectConcurrentApplyIsSequential(const op::Unwarper& unwarper, cv::RNG& rng)
{
    const int frames = 8;
    std::vector<cv::Mat> src(frames), sequential(frames), concurrent(frames);
    for (int i = 0; i < frames; ++i)
    {
        src[i] = noiseImage(unwarper.srcSize(), unwarper.srcType(), rng);
        unwarper.apply(src[i], sequential[i]);
    }
    auto work = [&](int first) {
        for (int i = first; i < frames; i += 2)
            unwarper.apply(src[i], concurrent[i]);
    };
    std::thread a(work, 0), b(work, 1);
    a.join();
    b.join();
    for (int i = 0; i < frames; ++i)
    {
        ASSERT_EQ(concurrent[i].size(), sequential[i].size()) << "frame " << i;
        EXPECT_EQ(maxAbsDiff(concurrent[i], sequential[i]), 0) << "frame " << i;
    }
}

TEST(Unwarper, ApplyFromTwoThreadsEqualsSequentialApply)
{
    cv::RNG rng(51);
    const cv::Size srcSize(320, 240);
    cv::Mat x, y;
    handMadeMaps(cv::Size(641, 480), srcSize, rng, x, y);
    expectConcurrentApplyIsSequential(*op::Unwarper::create(x, y, srcSize, CV_8UC3), rng);
}

TEST(UnwarperView, ApplyFromTwoThreadsEqualsSequentialApply)
{
    cv::RNG rng(52);
    const SourceCamera cam;
    const cv::Size size(641, 480);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
            cam.K, cam.D, cam.xi, op::VIEW_PERSPECTIVE, viewMatrixFor(op::VIEW_PERSPECTIVE, size),
            size, cam.srcSize, CV_8UC3, cam.fov);
    unwarper->setRotation(op::viewRotation(30, 60, 0));
    expectConcurrentApplyIsSequential(*unwarper, rng);
}

}  // namespace
