// Tests of the renderer (renderer/): the device's rays against the module's model, the
// rendered images against the analytic line images, rim and corners, the ground truth, the
// image and video files, the degradations, and the errors. Renders are small and each test
// writes its own files.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/videoio.hpp>
#include <omnipara/renderer.hpp>

#include "measured.hpp"
#include "temp_dir.hpp"

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;
namespace r = cv::omnipara::render;

/// A path no other test uses: in the running test's own directory (temp_dir.hpp).
std::string uniquePath(const std::string& name)
{
    return omnipara_test::tempPath(name);
}

r::Device smallDevice(int size, double f)
{
    r::Device device;
    device.imageSize = cv::Size(size, size);
    device.f = f;
    device.center = cv::Point2d((size - 1) / 2.0 + 0.3, (size - 1) / 2.0 - 0.2);
    return device;
}

/// A ceiling of wide bars (25 cm every meter) so that each edge has plateaus on both sides.
r::Scene wideBarCeiling()
{
    r::Scene scene;
    scene.name = "wide bars";
    r::Material white, dark;
    white.albedo = cv::Vec3f(0.9f, 0.9f, 0.9f);
    dark.albedo = cv::Vec3f(0.1f, 0.1f, 0.1f);
    scene.addQuad(cv::Vec3d(-10, -10, 2.5), cv::Vec3d(20, 0, 0), cv::Vec3d(0, 20, 0), white, "ceiling");
    for (double c = -8.4; c < 8; c += 1.0)
    {
        scene.addQuad(cv::Vec3d(-10, c, 2.49), cv::Vec3d(20, 0, 0), cv::Vec3d(0, 0.25, 0), dark, "bar");
        scene.addQuad(cv::Vec3d(c, -10, 2.48), cv::Vec3d(0.25, 0, 0), cv::Vec3d(0, 20, 0), dark, "bar");
    }
    return scene;
}

cv::Mat toGray(const cv::Mat& rgb)
{
    cv::Mat gray;
    cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
    return gray;
}

float bilinear(const cv::Mat& image, cv::Point2d p)
{
    cv::Mat patch;
    cv::getRectSubPix(image, cv::Size(1, 1), cv::Point2f(p), patch, CV_32F);
    return patch.at<float>(0);
}

/// The subpixel position along `normal` (unit) of a step edge near `p`: the normalised profile
/// over [-L, L] integrates to L - s0 for an edge at s0 whatever the (symmetric) blur. False
/// when the profile has no clean plateaus (another edge, the lens disc, low contrast).
bool locateEdge(const cv::Mat& image, cv::Point2d p, cv::Point2d normal, cv::Point2d& edge)
{
    const double L = 3, step = 0.05;
    std::vector<double> profile;
    for (double s = -L; s <= L + 1e-9; s += step)
        profile.push_back(bilinear(image, p + s * normal));
    const int n = static_cast<int>(profile.size()), plateau = static_cast<int>(1.0 / step);
    double lo = 0, hi = 0, loMin = 1e9, loMax = -1e9, hiMin = 1e9, hiMax = -1e9;
    for (int i = 0; i < plateau; ++i)
    {
        lo += profile[i] / plateau;
        hi += profile[n - 1 - i] / plateau;
        loMin = std::min(loMin, profile[i]);
        loMax = std::max(loMax, profile[i]);
        hiMin = std::min(hiMin, profile[n - 1 - i]);
        hiMax = std::max(hiMax, profile[n - 1 - i]);
    }
    const double contrast = hi - lo;
    if (std::abs(contrast) < 0.3 || loMax - loMin > 0.03 * std::abs(contrast) ||
        hiMax - hiMin > 0.03 * std::abs(contrast))
        return false;
    double area = 0;  // trapezoidal integral of the normalised profile
    for (int i = 0; i + 1 < n; ++i)
        area += step * ((profile[i] + profile[i + 1]) / 2 - lo) / contrast;
    edge = p + (L - area) * normal;
    return true;
}

/// Distance of p to the polyline through `curve` (Nx2 CV_64F).
double distanceToPolyline(cv::Point2d p, const std::vector<cv::Point2d>& curve)
{
    double best = 1e300;
    for (size_t i = 0; i + 1 < curve.size(); ++i)
    {
        const cv::Point2d d = curve[i + 1] - curve[i];
        const double t = std::max(0.0, std::min(1.0, (p - curve[i]).dot(d) / d.dot(d)));
        best = std::min(best, cv::norm(p - (curve[i] + t * d)));
    }
    return best;
}

/// The camera frame of projectPoints (and cv::omnidir) is the device frame with y reversed.
cv::Vec3d cameraFromDevice(const cv::Vec3d& X) { return {X[0], -X[1], X[2]}; }

/// The pixels of dense points along a device-frame segment, through cv::omnidir with xi = 1
/// and distortion D: the reference, independent of the renderer.
std::vector<cv::Point2d> omnidirCurve(const cv::Vec3d& a, const cv::Vec3d& b, const r::Device& device)
{
    const int count = 4000;
    cv::Mat X(1, count, CV_64FC3), pixels;
    for (int i = 0; i < count; ++i)
        X.at<cv::Vec3d>(i) = cameraFromDevice(a + (b - a) * (static_cast<double>(i) / (count - 1)));
    cv::omnidir::projectPoints(X, pixels, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                               cv::Mat(device.cameraMatrix()), 1.0, cv::Mat(device.distortion).t());
    std::vector<cv::Point2d> curve;
    for (int i = 0; i < count; ++i)
        curve.push_back(pixels.at<cv::Vec2d>(i));
    return curve;
}

struct EdgeFit
{
    int located = 0, probed = 0;
    double rms = 0, rmsIdeal = 0;  ///< against the device's model, and against the undistorted one
};

/// The pixels of `count` points along a device-frame segment through the device, by
/// r::projectThroughDevice (the ground truth's projection); NaN where it does not project.
std::vector<cv::Point2d> deviceCurve(const cv::Vec3d& a, const cv::Vec3d& b, const r::Device& device,
                                     int count)
{
    std::vector<cv::Point2d> curve;
    for (int i = 0; i < count; ++i)
    {
        cv::Point2d p(std::nan(""), std::nan(""));
        r::projectThroughDevice(device, a + (b - a) * (static_cast<double>(i) / (count - 1)), p);
        curve.push_back(p);
    }
    return curve;
}

/// Locates the bars' edges in a render and measures them against cv::omnidir's projection of
/// the same 3D edges (the pose applied here, not by the renderer), or, for a non-central
/// device, against the ground truth's projection (`curveSamples` points a bar).
EdgeFit fitBarEdges(const r::Scene& scene, const r::Device& device, const r::Pose& pose, int spp,
                    int curveSamples = 0)
{
    const r::Renderer renderer(scene);
    r::RenderOptions options;
    options.samplesPerPixel = spp;
    const cv::Mat image = toGray(renderer.render(device, pose, options));
    r::Device ideal = device;
    ideal.distortion = cv::Vec4d(0, 0, 0, 0);
    EdgeFit fit;
    double sum = 0, sumIdeal = 0;
    const double rim = 2 * device.f * std::tan(device.fov * CV_PI / 720);
    std::vector<std::vector<cv::Point2d>> curves, idealCurves;
    for (const r::Edge& e : scene.edges)
    {
        if (e.object != "bar" || cv::norm(e.b - e.a) < 1)
            continue;  // the long sides of the bars only
        const cv::Vec3d a = pose.R.t() * (e.a - pose.t), b = pose.R.t() * (e.b - pose.t);
        curves.push_back(curveSamples > 0 ? deviceCurve(a, b, device, curveSamples) : omnidirCurve(a, b, device));
        idealCurves.push_back(omnidirCurve(a, b, ideal));
    }
    // Probes come no nearer than 4 px to the image of another edge (bars cross): a band of
    // 9 px around each curve, and their count at each pixel.
    std::vector<cv::Mat> bands;
    cv::Mat count = cv::Mat::zeros(device.imageSize, CV_8U);
    for (const std::vector<cv::Point2d>& curve : curves)
    {
        std::vector<cv::Point> polyline;
        for (const cv::Point2d& q : curve)
            if (std::abs(q.x) < 1e5 && std::abs(q.y) < 1e5)  // false for NaN
                polyline.push_back(cv::Point(cvRound(q.x), cvRound(q.y)));
        bands.push_back(cv::Mat::zeros(device.imageSize, CV_8U));
        cv::polylines(bands.back(), polyline, false, cv::Scalar(1), 9);
        count += bands.back();
    }
    for (size_t k = 0; k < curves.size(); ++k)
    {
        const cv::Mat others = count - bands[k];
        const std::vector<cv::Point2d>& curve = curves[k];
        const size_t stride = curve.size() / 200;
        for (size_t i = 20; i + 20 < curve.size(); i += stride)
        {
            const cv::Point2d p = curve[i], t = curve[i + 1] - curve[i - 1];
            if (!(std::abs(p.x) < 1e5 && std::abs(p.y) < 1e5 && std::abs(t.x) + std::abs(t.y) < 1e5))
                continue;
            const double fromCenter = cv::norm(p - device.center);
            if (cv::norm(t) == 0 || fromCenter > 0.9 * rim || fromCenter < 0.35 * device.f ||
                p.x < 5 || p.y < 5 || p.x > device.imageSize.width - 6 || p.y > device.imageSize.height - 6 ||
                others.at<uchar>(cvRound(p.y), cvRound(p.x)))
                continue;
            ++fit.probed;
            cv::Point2d edge;
            if (!locateEdge(image, p, cv::Point2d(-t.y, t.x) / cv::norm(t), edge))
                continue;
            ++fit.located;
            // The curve near the probe (3 px covers fewer than 60 of its samples).
            const size_t window = std::max<size_t>(2, 20 * curve.size() / 4000);
            const size_t from = i - std::min(i, window), to = std::min(i + window + 1, curve.size());
            const double d = distanceToPolyline(edge, {curve.begin() + from, curve.begin() + to});
            const size_t wideFrom = i > 200 ? i - 200 : 0, wideTo = std::min(i + 201, curve.size());
            const double dIdeal = distanceToPolyline(edge, {idealCurves[k].begin() + wideFrom,
                                                            idealCurves[k].begin() + wideTo});
            sum += d * d;
            sumIdeal += dIdeal * dIdeal;
        }
    }
    fit.rms = std::sqrt(sum / std::max(fit.located, 1));
    fit.rmsIdeal = std::sqrt(sumIdeal / std::max(fit.located, 1));
    return fit;
}

// ---------------------------------------------------------------------------------------------
// The device

TEST(RenderDevice, CentralRaysAreTheModelsBackprojection)
{
    r::Device device = smallDevice(200, 60);
    device.aspect = 1.1;
    device.skew = 0.02;
    device.fov = 230;
    device.lensDiscAngle = 0;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 199);
    int mirror = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const cv::Point2d pixel(u(rng), u(rng));
        const r::DeviceRay ray = r::traceDevice(device, pixel);
        if (ray.kind != r::DeviceRay::MIRROR)
            continue;
        ++mirror;
        std::vector<cv::Vec3d> rays;
        op::backprojectPoints(std::vector<cv::Point2d>{pixel}, rays, device.cameraMatrix());
        EXPECT_LT(cv::norm(cameraFromDevice(ray.direction) - rays[0]), 1e-12);
        // The reflected ray passes through the focus, the single viewpoint.
        EXPECT_LT(cv::norm(ray.origin.cross(ray.direction)), 1e-15);
    }
    EXPECT_GT(mirror, 1000);
}

// The physics, by hand: a point X of the device frame (z towards the lens, the focus at the
// origin) is seen in the direction d = X / |X| at the mirror point P = d 2 f0 / (1 + d_z) of
// the paraboloid z = f0 - (x^2 + y^2) / (4 f0) (its polar form about the focus), which the
// telecentric lens images straight along -z. A right-handed lens looking along -z has its
// image's x along +x and its y (rows, growing downwards) along -y, since (+x) cross (-y) = -z:
// the pixel is c + (f / f0) (P_x, -P_y). The renderer, and projectPoints of the camera-frame
// ray diag(1, -1, 1) X, put a few points there; a renderer and a model flipped together would
// not.
TEST(RenderDevice, ImagesPointsWhereTheMirrorAndARightHandedLensPutThem)
{
    r::Device device = smallDevice(400, 80);
    device.fov = 240;
    device.lensDiscAngle = 0;
    const double f0 = device.mirrorFocal;
    const cv::Vec3d points[] = {{1, 0, 0}, {0, 1, 0}, {0.3, 0.5, 0.8}, {-2, 1, -0.5},
                                {0.1, -0.2, 3}, {-1, -1, 0.2}};
    for (const cv::Vec3d& X : points)
    {
        const cv::Vec3d d = cv::normalize(X);
        const cv::Vec3d P = d * (2 * f0 / (1 + d[2]));
        ASSERT_NEAR(P[2], f0 - (P[0] * P[0] + P[1] * P[1]) / (4 * f0), 1e-15);  // on the mirror
        const cv::Point2d expected = device.center + (device.f / f0) * cv::Point2d(P[0], -P[1]);
        cv::Point2d rendered;
        ASSERT_TRUE(r::projectThroughDevice(device, X, rendered)) << X;
        EXPECT_LT(cv::norm(rendered - expected), 1e-9) << X;
        const r::DeviceRay ray = r::traceDevice(device, expected);
        EXPECT_EQ(ray.kind, r::DeviceRay::MIRROR) << X;
        EXPECT_LT(cv::norm(ray.direction - d), 1e-12) << X;
        cv::Mat projected;
        op::projectPoints(std::vector<cv::Vec3d>{cameraFromDevice(X)}, projected,
                          device.cameraMatrix());
        EXPECT_LT(cv::norm(cv::Point2d(projected.at<cv::Vec2d>(0)) - expected), 1e-9) << X;
    }
}

TEST(RenderDevice, ClosedFormOfTheIdealDeviceIsTheGeneralIntersection)
{
    // A tilt too small to matter sends the ideal device down the general path (quadratic
    // intersection, reflection about the normal, disc plane).
    r::Device ideal = smallDevice(200, 60), general = ideal;
    ideal.fov = general.fov = 250;
    general.mirrorTilt = 1e-12;
    ASSERT_FALSE(general.isCentral());
    int compared = 0;
    for (double y = 0.25; y < 200; y += 3.7)
        for (double x = 0.5; x < 200; x += 3.3)
        {
            const r::DeviceRay a = r::traceDevice(ideal, cv::Point2d(x, y)),
                               b = r::traceDevice(general, cv::Point2d(x, y));
            ASSERT_EQ(a.kind, b.kind) << x << ", " << y;
            if (a.kind == r::DeviceRay::OUTSIDE_RIM)
                continue;
            EXPECT_LT(cv::norm(a.direction - b.direction), 1e-12);
            EXPECT_LT(cv::norm(a.origin - b.origin), 1e-14);
            ++compared;
        }
    EXPECT_GT(compared, 1500);
}

TEST(RenderDevice, RimAndLensDiscAreWhereTheModelPutsThem)
{
    r::Device device = smallDevice(300, 50);
    device.fov = 210;
    device.lensDiscAngle = 10;
    const double rim = 2 * device.f * std::tan(210 * CV_PI / 720);
    const double disc = 2 * device.f * std::tan(10 * CV_PI / 360);
    for (double phi = 0; phi < 2 * CV_PI; phi += 0.3)
    {
        const cv::Point2d dir(std::cos(phi), std::sin(phi));
        EXPECT_EQ(r::traceDevice(device, device.center + (rim - 1e-6) * dir).kind, r::DeviceRay::MIRROR);
        EXPECT_EQ(r::traceDevice(device, device.center + (rim + 1e-6) * dir).kind, r::DeviceRay::OUTSIDE_RIM);
        EXPECT_EQ(r::traceDevice(device, device.center + (disc - 1e-6) * dir).kind, r::DeviceRay::LENS_DISC);
        EXPECT_EQ(r::traceDevice(device, device.center + (disc + 1e-6) * dir).kind, r::DeviceRay::MIRROR);
    }
}

TEST(RenderDevice, ProjectionInvertsTheTraceForEveryDevice)
{
    std::vector<r::Device> devices(4, smallDevice(200, 60));
    devices[1].distortion = cv::Vec4d(0.05, -0.02, 0.003, -0.002);
    devices[2].mirrorTilt = 2;
    devices[2].mirrorShift = cv::Vec3d(0.001, -0.0005, 0.0003);
    devices[3].lensDistance = 0.2;
    devices[3].distortion = cv::Vec4d(-0.03, 0, 0, 0);
    for (size_t k = 0; k < devices.size(); ++k)
    {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(20, 180);
        for (int i = 0; i < 200; ++i)
        {
            const cv::Point2d pixel(u(rng), u(rng));
            const r::DeviceRay ray = r::traceDevice(devices[k], pixel);
            if (ray.kind != r::DeviceRay::MIRROR)
                continue;
            cv::Point2d back;
            ASSERT_TRUE(r::projectThroughDevice(devices[k], ray.origin + 3.0 * ray.direction, back)) << k;
            EXPECT_LT(cv::norm(back - pixel), 1e-6) << "device " << k;
        }
    }
}

TEST(RenderDevice, TiltedMirrorsAndPerspectiveLensesAreNotCentral)
{
    r::Device tilted = smallDevice(200, 60), perspective = smallDevice(200, 60);
    tilted.mirrorTilt = 3;
    perspective.lensDistance = 0.1;
    for (const r::Device& device : {tilted, perspective})
    {
        EXPECT_FALSE(device.isCentral());
        double farthest = 0;  // from the focus, of the reflected rays' lines
        for (double x = 20; x < 180; x += 10)
        {
            const r::DeviceRay ray = r::traceDevice(device, cv::Point2d(x, 100.3));
            if (ray.kind == r::DeviceRay::MIRROR)
                farthest = std::max(farthest, cv::norm(ray.origin.cross(ray.direction)));
        }
        EXPECT_GT(farthest, 1e-4);
    }
}

TEST(RenderDevice, RejectsBadParameters)
{
    auto expectThrowsNaming = [](r::Device device, const std::string& what) {
        try
        {
            device.validate();
            ADD_FAILURE() << "no exception for " << what;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(e.err.find(what), std::string::npos) << e.err;
        }
    };
    r::Device d;
    d.f = 0;
    expectThrowsNaming(d, "f must");
    d = r::Device();
    d.fov = 300;
    expectThrowsNaming(d, "fov");
    d = r::Device();
    d.lensDiscAngle = 95;
    expectThrowsNaming(d, "lensDiscAngle");
    d = r::Device();
    d.imageSize = cv::Size(0, 10);
    expectThrowsNaming(d, "imageSize");
    d = r::Device();
    d.lensDistance = 0.001;
    expectThrowsNaming(d, "lensDistance");
    d = r::Device();
    d.distortion[2] = std::nan("");
    expectThrowsNaming(d, "distortion");
}

// ---------------------------------------------------------------------------------------------
// Geometry of the rendered images

TEST(RenderGeometry, BarEdgesLieOnTheirLineImages)
{
    const r::Device device = smallDevice(320, 80);
    const EdgeFit fit = fitBarEdges(wideBarCeiling(), device,
                                    r::poseFromVector(cv::Vec3d(12, -7, 20), cv::Vec3d(0.13, 0.31, 1.0)), 64);
    ASSERT_GT(fit.located, 150);
    EXPECT_GT(fit.located, fit.probed / 3);
    EXPECT_LT(fit.rms, 0.1) << fit.located << " edge points";
    measured("bar edges: %d points, RMS %.4f px from their line images",
             fit.located, fit.rms);
}

TEST(RenderGeometry, DistortedBarEdgesFollowTheDistortedModel)
{
    r::Device device = smallDevice(320, 80);
    device.distortion = cv::Vec4d(0.06, -0.015, 0.002, -0.003);
    const EdgeFit fit = fitBarEdges(wideBarCeiling(), device,
                                    r::poseFromVector(cv::Vec3d(5, 3, 10), cv::Vec3d(-0.21, 0.17, 1.1)), 64);
    ASSERT_GT(fit.located, 150);
    EXPECT_LT(fit.rms, 0.1);
    EXPECT_GT(fit.rmsIdeal, 0.5);  // the distortion is there
    measured("distorted bar edges: %d points, RMS %.4f px from cv::omnidir's "
             "projection (%.2f px from the undistorted one)", fit.located, fit.rms, fit.rmsIdeal);
}

TEST(RenderGeometry, NonCentralDevicesImageEdgesWhereTheGroundTruthSays)
{
    // A tilted and shifted mirror seen through a perspective lens 30 cm away: the image is
    // where r::projectThroughDevice (which writes the ground truth) puts the edges.
    r::Device device = smallDevice(320, 80);
    device.mirrorTilt = 2;
    device.mirrorShift = cv::Vec3d(0.002, -0.001, 0.0005);
    device.lensDistance = 0.3;
    const EdgeFit fit = fitBarEdges(wideBarCeiling(), device,
                                    r::poseFromVector(cv::Vec3d(12, -7, 20), cv::Vec3d(0.13, 0.31, 1.0)),
                                    16, 1000);
    ASSERT_GT(fit.located, 100);
    EXPECT_LT(fit.rms, 0.1);
    EXPECT_GT(fit.rmsIdeal, 0.5);  // not the central device's image
    measured("non-central device: %d points, RMS %.4f px from the ground truth's "
             "projection (%.2f px from the central device's)", fit.located, fit.rms, fit.rmsIdeal);
}

TEST(RenderGeometry, RimIsThePredictedCircle)
{
    r::Device device = smallDevice(300, 50);
    device.fov = 210;
    const r::Renderer renderer(r::makeScene("ceiling"));
    r::RenderOptions options;
    options.samplesPerPixel = 16;
    const cv::Mat image = toGray(renderer.render(device, r::makeScene("ceiling").posePresets[0], options));
    const double predicted = 2 * device.f * std::tan(210 * CV_PI / 720);
    double sum = 0;
    int count = 0;
    for (double phi = 0; phi < 2 * CV_PI; phi += 0.05)
    {
        const cv::Point2d radial(std::cos(phi), std::sin(phi));
        cv::Point2d edge;
        if (!locateEdge(image, device.center + predicted * radial, radial, edge))
            continue;
        const double e = cv::norm(edge - device.center) - predicted;
        sum += e * e;
        ++count;
    }
    ASSERT_GT(count, 100);
    EXPECT_LT(std::sqrt(sum / count), 0.5);
    measured("rim: %d radial profiles, RMS %.4f px from the predicted circle",
             count, std::sqrt(sum / count));
}

TEST(RenderGeometry, CheckerboardCornersAreWhereTheGroundTruthSays)
{
    const r::Scene scene = r::makeScene("checkerboard");
    const r::Renderer renderer(scene);
    const r::Device device = smallDevice(320, 110);
    const r::Pose pose = scene.posePresets[1];
    const cv::Mat image = toGray(renderer.render(device, pose));
    const r::GroundTruth truth = renderer.groundTruth(device, pose);
    std::vector<cv::Point2f> corners;
    std::vector<cv::Point2f> expected;
    for (int i = 0; i < truth.cornerPixels.rows; ++i)
        if (truth.cornerVisible.at<uchar>(i))
        {
            const cv::Point2f p(truth.cornerPixels.at<cv::Vec2d>(i));
            expected.push_back(p);
            corners.push_back(p + cv::Point2f(0.6f, -0.5f));
        }
    ASSERT_GT(corners.size(), 30u);
    cv::cornerSubPix(image, corners, cv::Size(3, 3), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    double sum = 0;
    for (size_t i = 0; i < corners.size(); ++i)
        sum += std::pow(cv::norm(corners[i] - expected[i]), 2);
    EXPECT_LT(std::sqrt(sum / corners.size()), 0.15);
}

// ---------------------------------------------------------------------------------------------
// Ground truth

TEST(RenderGroundTruth, EdgePointsLieOnTheirConics)
{
    const r::Scene scene = r::makeScene("room");
    const r::Renderer renderer(scene);
    r::Device device = smallDevice(240, 60);
    device.aspect = 1.05;
    const r::GroundTruth truth = renderer.groundTruth(device, scene.posePresets[1]);
    ASSERT_GT(truth.edges.size(), 20u);
    for (const r::GroundTruth::EdgeImage& e : truth.edges)
    {
        ASSERT_EQ(e.points.cols, 2);
        EXPECT_LT(op::lineImageDistances(e.points, e.normal, device.cameraMatrix()), 1e-6) << e.edge.object;
        EXPECT_LT(std::abs(e.normal.dot(e.edge.a)) + std::abs(e.normal.dot(e.edge.b)), 1e-9);
    }
}

TEST(RenderGroundTruth, FileIsACameraFileWithTheGroundTruth)
{
    const r::Scene scene = r::makeScene("grid");
    const r::Renderer renderer(scene);
    r::Device device = smallDevice(160, 40);
    device.skew = 0.01;
    const r::Pose pose = scene.posePresets[0];
    const std::string path = uniquePath("truth.yml"), cameraPath = uniquePath("camera.yml");
    const r::GroundTruth truth = renderer.groundTruth(device, pose);
    r::writeGroundTruth(path, device, pose, truth, {{"scene", "grid"}});

    cv::Mat K;
    cv::Size size;
    op::readCameraFile(path, K, size);
    EXPECT_LT(cv::norm(K, cv::Mat(device.cameraMatrix()), cv::NORM_INF), 1e-12);
    EXPECT_EQ(size, device.imageSize);
    // Every key of the module's camera file, with the same value.
    op::writeCameraFile(cameraPath, device.cameraMatrix(), device.imageSize);
    cv::FileStorage ours(path, cv::FileStorage::READ), module(cameraPath, cv::FileStorage::READ);
    for (const cv::FileNode& node : module.root())
    {
        const cv::FileNode mine = ours[node.name()];
        ASSERT_FALSE(mine.empty()) << node.name();
        if (node.isString())
            EXPECT_EQ(mine.string(), node.string());
        else if (node.isMap())
        {
            cv::Mat a, b;
            node >> a;
            mine >> b;
            EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-12) << node.name();
        }
        else
            EXPECT_EQ(static_cast<double>(mine), static_cast<double>(node)) << node.name();
    }
    EXPECT_EQ(static_cast<int>(ours["edges"].size()), static_cast<int>(truth.edges.size()));
    EXPECT_EQ(static_cast<int>(ours["corner_pixels"].mat().rows), truth.cornerPixels.rows);
    EXPECT_EQ(ours["planes"][0]["name"].string(), "grid");
    std::remove(path.c_str());
    std::remove(cameraPath.c_str());
}

TEST(RenderGroundTruth, FileOfADistortedDeviceIsTheCameraFileOfItsDistortion)
{
    // The truth of a device with lens distortion is the camera file that writeCameraFile's
    // (K, D, xi) form writes: the same keys with the same values, read back by readCameraFile's
    // form with D and xi and refused by the form that returns K alone.
    const r::Scene scene = r::makeScene("grid");
    const r::Renderer renderer(scene);
    r::Device device = smallDevice(160, 40);
    device.distortion = cv::Vec4d(-0.0512345, 0.0041, 0.0012, -0.0007);
    const r::Pose pose = scene.posePresets[0];
    const std::string path = uniquePath("truth.yml.gz"), cameraPath = uniquePath("camera.yml");
    r::writeGroundTruth(path, device, pose, renderer.groundTruth(device, pose));

    cv::Mat K, D;
    double xi = 0;
    cv::Size size;
    op::readCameraFile(path, K, D, xi, size);
    EXPECT_EQ(cv::norm(K, cv::Mat(device.cameraMatrix()), cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(D, cv::Mat(device.distortion).t(), cv::NORM_INF), 0);
    EXPECT_EQ(xi, 1.0);
    EXPECT_EQ(size, device.imageSize);
    cv::Mat K2;
    EXPECT_THROW(op::readCameraFile(path, K2, size), cv::Exception);

    op::writeCameraFile(cameraPath, device.cameraMatrix(), device.distortion, 1.0,
                        device.imageSize);
    cv::FileStorage ours(path, cv::FileStorage::READ), module(cameraPath, cv::FileStorage::READ);
    int keys = 0;
    for (const cv::FileNode& node : module.root())
    {
        const cv::FileNode mine = ours[node.name()];
        ASSERT_FALSE(mine.empty()) << node.name();
        ++keys;
        if (node.isString())
            EXPECT_EQ(mine.string(), node.string());
        else if (node.isMap())
        {
            cv::Mat a, b;
            node >> a;
            mine >> b;
            ASSERT_EQ(a.size(), b.size()) << node.name();
            EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << node.name();
        }
        else
            EXPECT_EQ(static_cast<double>(mine), static_cast<double>(node)) << node.name();
    }
    // camera_model, image_width, image_height, camera_matrix, f, cx, cy, aspect_ratio, skew, xi
    // and distortion_coefficients.
    EXPECT_EQ(keys, 11);
    EXPECT_FALSE(ours["device"].empty());
    std::remove(path.c_str());
    std::remove(cameraPath.c_str());
}

TEST(RenderGroundTruth, OccludedEdgesAreLeftOut)
{
    // A wall at x = 3 whose top edge (z = 2, y in [-1, 1]) a box at x = 1.5 hides around y = 0
    // from a camera at (0, 0, 1): |y| < 0.4 on the edge, by similar triangles.
    r::Scene scene;
    scene.name = "occlusion";
    r::Material grey;
    scene.addQuad(cv::Vec3d(3, -1, 0), cv::Vec3d(0, 2, 0), cv::Vec3d(0, 0, 2), grey, "wall");
    scene.addBox(cv::Vec3d(1.5, -0.2, 1.4), cv::Vec3d(1.6, 0.2, 2.6), grey, "box");
    const r::Renderer renderer(scene);
    r::Device device = smallDevice(200, 50);
    device.lensDiscAngle = 0;
    const r::Pose pose = r::poseFromVector(cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 1));
    const r::GroundTruth truth = renderer.groundTruth(device, pose);
    int hidden = 0, left = 0, right = 0;
    for (const r::GroundTruth::EdgeImage& e : truth.edges)
    {
        if (e.edge.object != "wall" || std::abs(e.edge.a[2] - 1) > 1e-9 || std::abs(e.edge.b[2] - 1) > 1e-9)
            continue;  // the top edge only: z = 1 in the camera frame
        std::vector<cv::Vec3d> rays;
        op::backprojectPoints(e.points, rays, device.cameraMatrix());
        for (const cv::Vec3d& d : rays)
        {
            const double y = 3 * d[1] / d[0];
            hidden += std::abs(y) < 0.38;
            left += y < -0.42;
            right += y > 0.42;
        }
    }
    EXPECT_EQ(hidden, 0);
    EXPECT_GT(left, 10);
    EXPECT_GT(right, 10);
}

// ---------------------------------------------------------------------------------------------
// Files, degradations, errors

TEST(RenderFiles, ImagesRoundTripThroughOpenImageIO)
{
    cv::Mat image(24, 32, CV_32FC3);
    cv::randu(image, 0.0f, 1.0f);
    const std::string png8 = uniquePath("a.png"), png16 = uniquePath("b.png"),
                      exr = uniquePath("c.exr"), jpg = uniquePath("d.jpg");
    r::writeImage(png8, image, 8);
    r::writeImage(png16, image, 16);
    r::writeImage(exr, image);
    r::writeImage(jpg, image, 8, 90);
    EXPECT_LE(cv::norm(r::readImage(png8), image, cv::NORM_INF), 0.5 / 255 + 1e-6);
    EXPECT_LE(cv::norm(r::readImage(png16), image, cv::NORM_INF), 0.5 / 65535 + 1e-6);
    EXPECT_EQ(cv::norm(r::readImage(exr), image, cv::NORM_INF), 0);
    EXPECT_EQ(r::readImage(jpg).size(), image.size());
    for (const std::string& p : {png8, png16, exr, jpg})
        std::remove(p.c_str());
}

TEST(RenderFiles, WritingErrorsCarryOpenImageIOsMessage)
{
    const cv::Mat image(8, 8, CV_32FC3, cv::Scalar::all(0.5));
    EXPECT_THROW(r::writeImage(uniquePath("x.bmp"), image), cv::Exception);
    EXPECT_THROW(r::writeImage(uniquePath("x.png"), image, 12), cv::Exception);
    EXPECT_THROW(r::writeImage(uniquePath("x.jpg"), image, 8, 0), cv::Exception);
    try
    {
        r::writeImage("/nonexistent-dir/x.png", image);
        ADD_FAILURE() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("/nonexistent-dir/x.png"), std::string::npos) << e.err;
        EXPECT_NE(e.err.find("OpenImageIO"), std::string::npos) << e.err;
    }
    EXPECT_THROW(r::readImage(uniquePath("missing.png")), cv::Exception);
}

TEST(RenderFiles, VideoHasItsFramesAndPoses)
{
    const r::Scene scene = r::makeScene("corridor");
    const r::Renderer renderer(scene);
    const r::Device device = smallDevice(64, 16);
    const std::vector<r::Pose> poses = r::cameraPath(scene, 3);
    ASSERT_EQ(poses.size(), 3u);
    EXPECT_GT(cv::norm(poses[2].t - poses[0].t), 1.0);
    const std::string video = uniquePath("walk.avi"), truth = uniquePath("walk.yml");
    {
        r::VideoWriter writer(video, device.imageSize, 5);
        r::RenderOptions options;
        options.samplesPerPixel = 1;
        for (const r::Pose& pose : poses)
            writer.write(renderer.render(device, pose, options));
    }
    r::writeVideoGroundTruth(truth, device, poses, 5);
    cv::VideoCapture capture(video);
    ASSERT_TRUE(capture.isOpened());
    int frames = 0;
    for (cv::Mat frame; capture.read(frame); ++frames)
        EXPECT_EQ(frame.size(), device.imageSize);
    EXPECT_EQ(frames, 3);
    cv::FileStorage fs(truth, cv::FileStorage::READ);
    EXPECT_EQ(static_cast<int>(fs["poses_world_from_camera"].size()), 3);
    EXPECT_THROW(r::VideoWriter(uniquePath("walk.mp4"), device.imageSize, 5), cv::Exception);
    EXPECT_THROW(r::cameraPath(r::makeScene("grid"), 3), cv::Exception);
    std::remove(video.c_str());
    std::remove(truth.c_str());
}

TEST(RenderDegradations, OffByDefaultAndEachDoesWhatItSays)
{
    r::Device device = smallDevice(100, 30);
    const cv::Mat flat(device.imageSize, CV_32FC3, cv::Scalar::all(0.5));
    EXPECT_FALSE(r::Degradations().any());

    r::Degradations noise;
    noise.photons = 400;
    noise.readNoise = 3;
    const cv::Mat noisy = r::degrade(flat, device, noise);
    cv::Scalar mean, stddev;
    cv::meanStdDev(noisy.reshape(1), mean, stddev);
    const double expected = std::sqrt(0.5 * 400 + 9) / 400;  // Poisson plus read, in radiance
    EXPECT_NEAR(mean[0], 0.5, 0.003);
    EXPECT_NEAR(stddev[0], expected, 0.05 * expected);

    r::Degradations vignetting;
    vignetting.vignetting = 0.4;
    const cv::Mat dark = r::degrade(flat, device, vignetting);
    const double rim = 2 * device.f;  // fov 180
    EXPECT_NEAR(dark.at<cv::Vec3f>(cvRound(device.center.y), cvRound(device.center.x))[0], 0.5, 0.001);
    const int x = cvRound(device.center.x + 0.8 * rim), y = cvRound(device.center.y);
    EXPECT_NEAR(dark.at<cv::Vec3f>(y, x)[0], 0.5 * (1 - 0.4 * std::pow((x - device.center.x) / rim, 2)), 2e-3);

    r::Degradations blur;
    blur.defocusRadius = 2.5;
    cv::Mat step = flat.clone();
    step.colRange(50, 100).setTo(cv::Scalar::all(1.0));
    const cv::Mat blurred = r::degrade(step, device, blur);
    EXPECT_NEAR(blurred.at<cv::Vec3f>(50, 46)[0], 0.5, 1e-6);   // beyond the kernel: unchanged
    EXPECT_GT(blurred.at<cv::Vec3f>(50, 49)[0], 0.5f);           // within it: mixed
    EXPECT_NEAR(cv::sum(blurred.row(50))[0], cv::sum(step.row(50))[0], 1e-3);  // nothing lost

    r::Degradations bad;
    bad.readNoise = 2;
    EXPECT_THROW(r::degrade(flat, device, bad), cv::Exception);
    bad = r::Degradations();
    bad.vignetting = 1.5;
    EXPECT_THROW(r::degrade(flat, device, bad), cv::Exception);
}

TEST(RenderErrors, BadScenesAndSamplingThrow)
{
    EXPECT_THROW(r::makeScene("garden"), cv::Exception);
    const r::Renderer renderer(r::makeScene("ceiling"));
    r::RenderOptions options;
    options.samplesPerPixel = 5;
    EXPECT_THROW(renderer.render(smallDevice(16, 4), r::Pose(), options), cv::Exception);
    r::GroundTruthOptions truth;
    truth.pointSpacing = 0;
    EXPECT_THROW(renderer.groundTruth(smallDevice(16, 4), r::Pose(), truth), cv::Exception);
    EXPECT_THROW(r::Renderer{r::Scene()}, cv::Exception);  // {}: clang parses ()
    r::Scene scene;
    EXPECT_THROW(scene.addQuad(cv::Vec3d(0, 0, 0), cv::Vec3d(1, 0, 0), cv::Vec3d(1, 1, 0), r::Material(), "q"),
                 cv::Exception);
}

// ---------------------------------------------------------------------------------------------
// The program

int runRender(const std::string& args, std::string& err)
{
    const std::string errPath = uniquePath("stderr.txt");
    const std::string command = std::string(OMNIPARA_SAMPLES_DIR) + "/omnipara_render " + args +
                                " >/dev/null 2>" + errPath + " </dev/null";
    const int status = std::system(command.c_str());
    std::ifstream in(errPath);
    err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    std::remove(errPath.c_str());
    return status;
}

TEST(OmniparaRender, WritesAnImageAndItsGroundTruth)
{
    const std::string image = uniquePath("room.png"), truth = uniquePath("room.yml");
    std::string err;
    ASSERT_EQ(runRender("--scene=room --size=96x80 --f=22 --spp=4 --noise=500,2 --blur=1 --gray "
                        "--output=" + image + " --ground-truth=" + truth, err), 0) << err;
    const cv::Mat read = r::readImage(image);
    EXPECT_EQ(read.size(), cv::Size(96, 80));
    EXPECT_EQ(read.channels(), 1);
    cv::Mat K;
    cv::Size size;
    op::readCameraFile(truth, K, size);
    EXPECT_EQ(size, cv::Size(96, 80));
    EXPECT_NEAR(K.at<double>(0, 2), 47.5, 1e-12);
    std::remove(image.c_str());
    std::remove(truth.c_str());
}

TEST(OmniparaRender, WritesAVideoAndItsPoses)
{
    const std::string video = uniquePath("walk.avi"), truth = uniquePath("walk.yml");
    std::string err;
    ASSERT_EQ(runRender("--scene=room --size=48x48 --f=11 --spp=1 --video=2 --output=" + video +
                        " --ground-truth=" + truth, err), 0) << err;
    cv::FileStorage fs(truth, cv::FileStorage::READ);
    EXPECT_EQ(static_cast<int>(fs["frame_count"]), 2);
    EXPECT_EQ(static_cast<int>(fs["poses_world_from_camera"].size()), 2);
    cv::VideoCapture capture(video);
    EXPECT_TRUE(capture.isOpened());
    std::remove(video.c_str());
    std::remove(truth.c_str());
}

TEST(OmniparaRender, BadOptionsEndWithOneLine)
{
    const std::string out = " --output=" + uniquePath("x.png");
    for (const std::string& args : {std::string("--scen=room") + out, std::string("--spp=3") + out,
                                    std::string("--size=10") + out, std::string("--pose=9") + out,
                                    std::string("--jpeg=80") + out, std::string("--scene=garden") + out,
                                    std::string("--distortion=0.1,0") + out, std::string("--fov=300") + out,
                                    std::string("--video=2 --pose=1 --output=") + uniquePath("x.avi")})
    {
        std::string err;
        const std::string size = args.find("--size") == std::string::npos ? " --size=16x16" : "";
        EXPECT_NE(runRender(args + size, err), 0) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
    }
}

}  // namespace

namespace {

/// The device and pose of a bundled ground-truth file (data/render/).
void readBundledSetup(const cv::FileStorage& fs, r::Device& device, r::Pose& pose)
{
    device.imageSize = cv::Size(static_cast<int>(fs["image_width"]), static_cast<int>(fs["image_height"]));
    device.f = fs["f"];
    device.center = cv::Point2d(fs["cx"], fs["cy"]);
    device.aspect = fs["aspect_ratio"];
    device.skew = fs["skew"];
    device.fov = fs["device"]["fov_degrees"];
    device.lensDiscAngle = fs["device"]["lens_disc_angle_degrees"];
    cv::Mat R, t, k;
    fs["pose_world_from_camera"]["R"] >> R;
    fs["pose_world_from_camera"]["t"] >> t;
    fs["distortion_coefficients"] >> k;
    pose.R = cv::Matx33d(R);
    pose.t = cv::Vec3d(t.reshape(1, 3));
    device.distortion = cv::Vec4d(k.reshape(1, 4));
}

TEST(RenderBundledData, RendersAreWhatTheRendererMakes)
{
    // data/render/ is made by scripts/make_render_data.sh; a change of the renderer that moves
    // pixels shows here until the data is made again.
    for (const std::string name : {"ceiling", "grid"})
    {
        const std::string base = std::string(OMNIPARA_DATA_DIR) + "/render/" + name;
        cv::FileStorage fs(base + ".yml.gz", cv::FileStorage::READ);
        ASSERT_TRUE(fs.isOpened()) << base;
        r::Device device;
        r::Pose pose;
        readBundledSetup(fs, device, pose);
        r::RenderOptions options;
        options.samplesPerPixel = std::stoi(fs["notes"]["samples_per_pixel"].string());
        const r::Renderer renderer(r::makeScene(fs["notes"]["scene"].string()));
        const cv::Mat rendered = renderer.render(device, pose, options);
        const cv::Mat bundled = r::readImage(base + ".png");
        ASSERT_EQ(bundled.size(), rendered.size());
        cv::Mat clamped = cv::max(cv::min(rendered, 1.0), 0.0);
        EXPECT_LE(cv::norm(bundled, clamped, cv::NORM_INF), 0.5 / 255 + 1e-6) << name;
        // Its edge points are in the image, on their line images.
        const cv::FileNode edges = fs["edges"];
        ASSERT_GT(edges.size(), 10u);
        for (const cv::FileNode& e : edges)
        {
            cv::Mat points, normal;
            e["points"] >> points;
            e["normal"] >> normal;
            EXPECT_LT(op::lineImageDistances(points, cv::Vec3d(normal.reshape(1, 3)), device.cameraMatrix()), 1e-3);
        }
    }
}

}  // namespace
