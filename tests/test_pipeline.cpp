// From a picture to intrinsics: the mirror-boundary baseline (mirror_boundary.hpp) and the
// image pipeline of omnipara_calibrate --image, on the bundled renders against their ground
// truth and on a real picture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

#include "sample_run.hpp"

namespace {

namespace op = cv::omnipara;

using omnipara_test::expectOneLineError;
using omnipara_test::runSample;
using omnipara_test::SampleRun;
using omnipara_test::slurp;
using omnipara_test::tempPath;

const std::string kData = OMNIPARA_DATA_DIR;
const std::string kReal = std::string(OMNIPARA_DATA_DIR) + "/../../shared/real";

/// A rendered image with the rim and the camera of its ground truth.
struct Render
{
    cv::Mat image;
    cv::Matx33d K;
    double f = 0, rimRadius = 0, fov = 0;
    cv::Point2d center;
};

Render loadRender(const std::string& name, const std::string& extension = ".png")
{
    Render r;
    r.image = cv::imread(kData + "/render/" + name + extension, cv::IMREAD_GRAYSCALE);
    cv::FileStorage fs(kData + "/render/" + name + ".yml.gz", cv::FileStorage::READ);
    cv::Mat K;
    fs["camera_matrix"] >> K;
    r.K = cv::Matx33d(K);
    r.f = static_cast<double>(fs["f"]);
    r.center = cv::Point2d(static_cast<double>(fs["cx"]), static_cast<double>(fs["cy"]));
    r.fov = static_cast<double>(fs["device"]["fov_degrees"]);
    r.rimRadius = 2 * r.f * static_cast<double>(fs["rim"]["radius_normalised"]);
    return r;
}

/// A drawn device: a textured bright disc of radius r, the dark lens disc at its center, the
/// black ring outside the rim and the grey housing beyond, 8-bit, 4x supersampled.
cv::Mat drawnDevice(cv::Size size, cv::Point2d c, double r)
{
    const int s = 4;
    cv::Mat big(size * s, CV_8U, cv::Scalar(40));
    const auto at = [&](double v) { return static_cast<int>(std::lround(v * s * 16)); };
    const cv::Point cc(at(c.x + 0.5 - 0.5 / s), at(c.y + 0.5 - 0.5 / s));
    cv::circle(big, cc, at(1.3 * r), cv::Scalar(8), -1, cv::LINE_8, 4);
    cv::circle(big, cc, at(r), cv::Scalar(200), -1, cv::LINE_8, 4);
    for (int k = 0; k < 12; ++k)  // texture: dark spokes that reach the rim
    {
        const double a = k * CV_PI / 6;
        cv::line(big, cc, cv::Point(at(c.x + r * std::cos(a)), at(c.y + r * std::sin(a))),
                 cv::Scalar(60), 3 * s, cv::LINE_8, 4);
    }
    cv::circle(big, cc, at(0.15 * r), cv::Scalar(5), -1, cv::LINE_8, 4);
    cv::Mat out;
    cv::resize(big, out, size, 0, 0, cv::INTER_AREA);
    return out;
}

// ---------------------------------------------------------------------------------------------
// calibrateFromMirrorBoundary

TEST(MirrorBoundary, TheRimIsTheImageOfTheRaysAtHalfTheFieldOfView)
{
    for (double fov : {120.0, 180.0, 210.0, 250.0})
    {
        const cv::Vec3d rim(310.2, 245.7, 230);
        const cv::Matx33d K = op::calibrateFromMirrorBoundary(rim, fov);
        double f, aspect, skew;
        cv::Point2d center;
        op::decomposeCameraMatrix(K, f, center, aspect, skew);
        EXPECT_DOUBLE_EQ(center.x, rim[0]);
        EXPECT_DOUBLE_EQ(center.y, rim[1]);
        EXPECT_EQ(aspect, 1);
        EXPECT_EQ(skew, 0);
        // Directions at fov/2 from +z, all around: projectPoints puts them on the rim.
        const double theta = fov * CV_PI / 360;
        std::vector<cv::Point3d> rays;
        for (int k = 0; k < 8; ++k)
            rays.emplace_back(std::sin(theta) * std::cos(k * 0.8), std::sin(theta) * std::sin(k * 0.8),
                              std::cos(theta));
        std::vector<cv::Point2d> pixels;
        op::projectPoints(rays, pixels, K);
        for (const cv::Point2d& p : pixels)
            EXPECT_NEAR(std::hypot(p.x - rim[0], p.y - rim[1]), rim[2], 1e-9) << fov;
    }
    // 180 degrees: the rim is the horizon, at 2f.
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(op::calibrateFromMirrorBoundary(cv::Vec3d(0, 0, 232), 180), f,
                              center, aspect, skew);
    EXPECT_NEAR(f, 116, 1e-12);
}

TEST(MirrorBoundary, RefusesImpossibleFieldsOfViewAndRims)
{
    for (double fov : {0.0, -10.0, 360.0, 400.0, std::nan("")})
        EXPECT_THROW(op::calibrateFromMirrorBoundary(cv::Vec3d(320, 240, 200), fov), cv::Exception)
                << fov;
    EXPECT_THROW(op::calibrateFromMirrorBoundary(cv::Vec3d(320, 240, 0), 180), cv::Exception);
    EXPECT_THROW(op::calibrateFromMirrorBoundary(cv::Vec3d(320, 240, -5), 180), cv::Exception);
    EXPECT_THROW(op::calibrateFromMirrorBoundary(cv::Vec3d(NAN, 240, 200), 180), cv::Exception);
    try
    {
        op::calibrateFromMirrorBoundary(cv::Vec3d(320, 240, 200), 360);
        FAIL();
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("field of view"), std::string::npos) << e.err;
    }
}

// ---------------------------------------------------------------------------------------------
// detectMirrorBoundary

TEST(MirrorBoundary, FindsTheRimOfADrawnDeviceToAFractionOfAPixel)
{
    const cv::Point2d c(203.37, 151.81);
    const double r = 131.6;
    const cv::Mat image = drawnDevice(cv::Size(400, 320), c, r);
    const cv::Vec3d rim = op::detectMirrorBoundary(image);
    EXPECT_NEAR(rim[0], c.x, 0.1);
    EXPECT_NEAR(rim[1], c.y, 0.1);
    EXPECT_NEAR(rim[2], r, 0.15);
}

TEST(MirrorBoundary, AcceptsEveryDepthAndColour)
{
    const cv::Point2d c(160.4, 121.2);
    const double r = 100.3;
    const cv::Mat grey = drawnDevice(cv::Size(320, 256), c, r);
    const cv::Vec3d reference = op::detectMirrorBoundary(grey);
    cv::Mat bgr, bgra, words, floats;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    cv::cvtColor(grey, bgra, cv::COLOR_GRAY2BGRA);
    grey.convertTo(words, CV_16U, 257);
    grey.convertTo(floats, CV_32F, 1 / 255.0);
    for (const cv::Mat& image : {bgr, bgra, words, floats})
    {
        const cv::Vec3d rim = op::detectMirrorBoundary(image);
        EXPECT_LT(cv::norm(rim - reference), 0.02) << image.type();
    }
}

TEST(MirrorBoundary, FindsTheRimOfTheBundledRendersAsTheirGroundTruthSays)
{
    // grid: 180 degrees; room: 210 degrees, whose rim is not the horizon.
    for (const char* name : {"grid", "room", "ceiling"})
    {
        const Render r = loadRender(name);
        ASSERT_FALSE(r.image.empty()) << name;
        const cv::Vec3d rim = op::detectMirrorBoundary(r.image);
        EXPECT_NEAR(rim[0], r.center.x, 0.1) << name;
        EXPECT_NEAR(rim[1], r.center.y, 0.1) << name;
        EXPECT_NEAR(rim[2], r.rimRadius, 0.2) << name;
        double f, aspect, skew;
        cv::Point2d center;
        op::decomposeCameraMatrix(op::calibrateFromMirrorBoundary(rim, r.fov), f, center, aspect, skew);
        EXPECT_NEAR(f, r.f, 0.003 * r.f) << name;
    }
}

TEST(MirrorBoundary, AMaskKeepsOutWhatIsNotTheDisc)
{
    // A bright object across the rim joins the disc; with the mask of the disc (nonzero inside)
    // the first circle comes from the disc alone. (A mask read the wrong way round leaves no
    // disc at all.)
    const cv::Point2d c(200.2, 160.6);
    const double r = 120.4;
    cv::Mat image = drawnDevice(cv::Size(400, 320), c, r);
    cv::rectangle(image, cv::Rect(290, 0, 110, 320), cv::Scalar(230), -1);
    cv::Mat mask(image.size(), CV_8U, cv::Scalar(0));
    cv::circle(mask, cv::Point(200, 161), 125, cv::Scalar(255), -1);
    const cv::Vec3d rim = op::detectMirrorBoundary(image, mask);
    EXPECT_NEAR(rim[0], c.x, 0.25);
    EXPECT_NEAR(rim[1], c.y, 0.25);
    EXPECT_NEAR(rim[2], r, 0.25);
}

TEST(MirrorBoundary, TheTwoPicturesOfOneRealCameraGiveOneRim)
{
    const cv::Mat a = cv::imread(kReal + "/img_para_002.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat b = cv::imread(kReal + "/img_para_005.png", cv::IMREAD_GRAYSCALE);
    if (a.empty() || b.empty())
        GTEST_SKIP() << "the real pictures are not in " << kReal;
    const cv::Vec3d ra = op::detectMirrorBoundary(a), rb = op::detectMirrorBoundary(b);
    EXPECT_LT(cv::norm(ra - rb), 2.0) << ra << " " << rb;
    // The mirror fills most of the 1024 rows.
    EXPECT_GT(ra[2], 300);
    EXPECT_LT(ra[2], 512);
}

TEST(MirrorBoundary, BadInputThrowsWithItsReason)
{
    const cv::Mat image = drawnDevice(cv::Size(200, 160), cv::Point2d(100, 80), 60);
    const auto expectError = [](const std::function<void()>& call, const std::string& what) {
        try
        {
            call();
            ADD_FAILURE() << "no exception, expected: " << what;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(e.err.find(what), std::string::npos) << e.err;
        }
    };
    expectError([] { op::detectMirrorBoundary(cv::Mat()); }, "empty");
    expectError([&] { op::detectMirrorBoundary(image, cv::Mat(10, 10, CV_8U, cv::Scalar(1))); },
                "mask is 10x10");
    expectError([&] { op::detectMirrorBoundary(image, cv::Mat(image.size(), CV_32F)); }, "8-bit");
    expectError([] { op::detectMirrorBoundary(cv::Mat(100, 100, CV_8U, cv::Scalar(7))); }, "uniform");
    expectError([] { op::detectMirrorBoundary(cv::Mat(100, 100, CV_64F, cv::Scalar(7))); },
                "8-bit, 16-bit or 32-bit float");
}

// ---------------------------------------------------------------------------------------------
// The pipeline: calibrateFromPictures (omnipara_calibrate --image)


SampleRun runCalibrate(const std::string& args)
{
    return runSample("omnipara_calibrate", args);
}

/// A camera file's K, D and xi.
struct CameraFile
{
    cv::Mat K, D;
    double xi = 1;
};

CameraFile readCamera(const std::string& path)
{
    CameraFile camera;
    cv::Size size;
    op::readCameraFile(path, camera.K, camera.D, camera.xi, size);
    return camera;
}

/// The distance in pixels between the mirror centers of two camera files.
double centerDistance(const CameraFile& a, const CameraFile& b)
{
    return std::hypot(a.K.at<double>(0, 2) - b.K.at<double>(0, 2),
                      a.K.at<double>(1, 2) - b.K.at<double>(1, 2));
}

/// The ideal camera from pictures (calibrateFromPictures): two detection passes, each with a
/// robust calibration.
struct PipelineResult
{
    cv::Matx33d K;
    cv::Mat sd, inliers;
    size_t found = 0;
};

PipelineResult calibratePictures(const std::vector<cv::Mat>& images, const cv::Mat& mask,
                                 const op::LineImageDetectorParams& detector = op::LineImageDetectorParams())
{
    op::PictureCalibrationParams params;
    params.detector = detector;
    const op::PictureCalibration c = op::calibrateFromPictures(images, mask, params);
    PipelineResult r;
    r.K = c.K;
    r.sd = c.stdDeviations.rowRange(0, 5).clone();
    r.inliers = cv::Mat(c.inliers, true);
    r.found = c.lineImages.size();
    return r;
}

void expectNearTruth(const cv::Matx33d& K, const Render& truth, double centerTolerance,
                     double relativeFTolerance, const std::string& what)
{
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(K, f, center, aspect, skew);
    EXPECT_LT(cv::norm(center - truth.center), centerTolerance) << what << ": " << center;
    EXPECT_LT(std::abs(f - truth.f), relativeFTolerance * truth.f) << what << ": f = " << f;
}

void expectTable1SetNearTruth(const std::string& set, const std::string& extension,
                              double centerTolerance, double relativeFTolerance)
{
    std::vector<cv::Mat> images;
    for (int i = 0; i < 6; ++i)
        images.push_back(loadRender("table1/" + set + "_" + std::to_string(i), extension).image);
    const Render truth = loadRender("table1/grid_clean_0");
    const PipelineResult r = calibratePictures(images, cv::Mat());
    EXPECT_GE(r.found, 30u);
    EXPECT_GE(cv::countNonZero(r.inliers), 20);
    expectNearTruth(r.K, truth, centerTolerance, relativeFTolerance, set);
}

// Table 1 (b) on renders: the camera within 0.5 px and 0.3 % of the truth from the clean
// renders, 1 px and 0.5 % from the noisy ones (noise, blur and JPEG). These are what six
// pictures of a scene can be asked for, not 1.5 times what they happen to give
// (scripts/table1.sh prints the measurement): without the correction of thin stripes, column
// (b0) of that table, both fail them.
TEST(Pipeline, CalibratesTheSixGridRendersOfTable1)
{
    expectTable1SetNearTruth("grid_clean", ".png", 0.5, 0.003);
}

TEST(Pipeline, CalibratesTheSixNoisyGridRendersOfTable1)
{
    expectTable1SetNearTruth("grid_noisy", ".jpg", 1.0, 0.005);
}

/// The cells of the row of omnipara_table1's first table whose label starts with `label`.
std::vector<std::string> tableRow(const std::string& out, const std::string& label)
{
    std::vector<std::string> cells;
    const size_t at = out.find("| " + label);
    if (at == std::string::npos)
        return cells;
    std::istringstream row(out.substr(at, out.find('\n', at) - at));
    std::string cell;
    std::getline(row, cell, '|');  // before the first bar
    while (std::getline(row, cell, '|'))
        cells.push_back(cell);
    return cells;
}

// Columns (c) and (d) of omnipara_table1 calibrate from the grid's corners: a catadioptric
// picture is a mirror image, so the corners must be paired with the board mirrored, as a
// chessboard detector pairs them. Paired as they lie, the two land 12 to 21 px off.
TEST(OmniparaTable1, TheCornerMethodsFindTheCleanSetsCamera)
{
    const SampleRun run = runSample("omnipara_table1", "--set=" + kData +
                                                           "/render/table1/grid_clean --count=2 --fov-error=0");
    ASSERT_EQ(run.status, 0) << run.err;
    const std::vector<std::string> header = tableRow(run.out, "| (a)");
    const std::vector<std::string> center = tableRow(run.out, "center error from the truth");
    const std::vector<std::string> f = tableRow(run.out, "f error from the truth");
    ASSERT_FALSE(center.empty()) << run.out;
    ASSERT_EQ(center.size(), f.size());
    for (const char* column : {"(c) evaluation algorithm", "(d) cv::omnidir"})
    {
        SCOPED_TRACE(column);
        size_t k = 0;
        while (k < header.size() && header[k].find(column) == std::string::npos)
            ++k;
        ASSERT_LT(k, center.size()) << run.out;
        EXPECT_LT(std::atof(center[k].c_str()), 0.5) << center[k];  // measured 0.15, 0.08 px
        EXPECT_LT(std::abs(std::atof(f[k].c_str())), 0.3) << f[k];   // and +0.07, +0.06 %
    }
}

TEST(Pipeline, CalibratesTheCeilingRenderFromOnePicture)
{
    // The paper's Fig. 5 scene, 256x256, f = 56: one picture, two families of bars.
    const Render truth = loadRender("ceiling");
    const PipelineResult r = calibratePictures({truth.image}, cv::Mat());
    EXPECT_GE(cv::countNonZero(r.inliers), 5);
    expectNearTruth(r.K, truth, 4.0, 0.01, "ceiling");
}

TEST(Pipeline, CalibratesARealPictureStablyUnderSmallChangesOfTheDetector)
{
    const cv::Mat image = cv::imread(kReal + "/paracat_1024x768_01.jpg", cv::IMREAD_GRAYSCALE);
    const cv::Mat pbm = cv::imread(kReal + "/paracat_1024x768_01.pbm", cv::IMREAD_GRAYSCALE);
    if (image.empty() || pbm.empty())
        GTEST_SKIP() << "the real pictures are not in " << kReal;
    const cv::Mat mask = pbm == 0;  // the PBM's black pixels are the mirror's disc
    const PipelineResult base = calibratePictures({image}, mask);
    EXPECT_GE(base.found, 10u);
    EXPECT_GE(cv::countNonZero(base.inliers), 8);
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(base.K, f, center, aspect, skew);
    // The mirror center is near the center of the mask's disc, (520, 393).
    EXPECT_LT(cv::norm(center - cv::Point2d(520, 393)), 30) << center;
    ASSERT_EQ(base.sd.total(), 5u);
    // Small changes of the detector move the estimate, by more than its deviations say (the
    // thresholds 18/55 move f by 1 %, 25 of its deviations): these
    // bounds say how stable it is today.
    std::vector<op::LineImageDetectorParams> variants(3);
    variants[0].blurSigma = 0.3;
    variants[1].lowThreshold = 18;
    variants[1].highThreshold = 55;
    variants[2].inlierThreshold = 1.2;
    for (size_t v = 0; v < variants.size(); ++v)
    {
        const PipelineResult r = calibratePictures({image}, mask, variants[v]);
        double fv, av, sv;
        cv::Point2d cv_;
        op::decomposeCameraMatrix(r.K, fv, cv_, av, sv);
        EXPECT_LT(std::abs(fv - f), 0.02 * f) << "variant " << v << ": f " << fv << " against " << f;
        EXPECT_LT(cv::norm(cv_ - center), 20) << "variant " << v << ": " << cv_ << " against " << center;
    }
}

// ---------------------------------------------------------------------------------------------
// omnipara_calibrate --image

TEST(OmniparaCalibrateImage, WritesTheCameraAndOneOverlayAPicture)
{
    const std::string camera = tempPath("grid_camera.yml"), overlay = tempPath("grid_overlay.png");
    std::string args;
    for (int i = 0; i < 6; ++i)
        args += " --image=" + kData + "/render/table1/grid_clean_" + std::to_string(i) + ".png";
    const SampleRun run = runCalibrate(args + " --output=" + camera + " --overlay=" + overlay);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("line images found"), std::string::npos) << run.out;
    cv::Mat K;
    cv::Size size;
    op::readCameraFile(camera, K, size);
    EXPECT_EQ(size, cv::Size(640, 480));
    expectNearTruth(cv::Matx33d(K), loadRender("table1/grid_clean_0"), 1.0, 0.003, "--image");
    cv::FileStorage fs(camera, cv::FileStorage::READ);
    cv::Mat sd;
    fs["std_deviations"] >> sd;
    ASSERT_EQ(sd.total(), 10u);  // (f, cx, cy, a, beta, xi, k1, k2, p1, p2)
    EXPECT_GT(sd.at<double>(0), 0);
    // Several pictures: one overlay each, PATH_i.
    for (int i = 0; i < 6; ++i)
    {
        const std::string path = tempPath("grid_overlay_" + std::to_string(i) + ".png");
        const cv::Mat o = cv::imread(path);
        EXPECT_EQ(o.size(), cv::Size(640, 480)) << path;
        std::remove(path.c_str());
    }
}

TEST(OmniparaCalibrateImage, MirrorBoundaryMethodNeedsTheFieldOfView)
{
    const std::string image = kData + "/render/grid.png", camera = tempPath("rim_camera.yml");
    expectOneLineError(runCalibrate("--image=" + image + " --method=mirror-boundary --output=" + camera),
                       "--fov");
    const SampleRun run = runCalibrate("--image=" + image + " --method=mirror-boundary --fov=180 --output=" +
                                       camera + " --overlay=" + tempPath("rim.png") + " --overlay-width=128");
    ASSERT_EQ(run.status, 0) << run.err;
    cv::Mat K;
    cv::Size size;
    op::readCameraFile(camera, K, size);
    const Render truth = loadRender("grid");
    expectNearTruth(cv::Matx33d(K), truth, 0.1, 0.003, "mirror-boundary");
    EXPECT_EQ(cv::imread(tempPath("rim.png")).size(), cv::Size(128, 128));
}

TEST(OmniparaCalibrateImage, EdgeBlurReachesTheDetector)
{
    // --edge-blur sets LineImageDetectorParams::blurSigma: other edges, other line images.
    const std::string image = kData + "/render/ceiling.png", camera = tempPath("blur_camera.yml");
    const SampleRun byDefault = runCalibrate("--image=" + image + " --output=" + camera);
    const SampleRun sharp = runCalibrate("--image=" + image + " --edge-blur=1 --output=" + camera);
    ASSERT_EQ(byDefault.status, 0) << byDefault.err;
    ASSERT_EQ(sharp.status, 0) << sharp.err;
    const auto found = [](const std::string& out) { return out.substr(0, out.find(" kept")); };
    EXPECT_NE(found(byDefault.out), found(sharp.out)) << byDefault.out << sharp.out;
    expectOneLineError(runCalibrate("--image=" + image + " --edge-blur=x --output=" + camera), "malformed");
}

TEST(OmniparaCalibrateImage, ReferenceSaysHowFarTheEstimateLandsFromIt)
{
    // The render's ground truth is a camera file: the line gives the center's distance and
    // rayDistance between the written camera and it, as printed to two decimals.
    const std::string image = kData + "/render/grid.png", truth = kData + "/render/grid.yml.gz";
    const std::string camera = tempPath("reference_camera.yml");
    const SampleRun run = runCalibrate("--image=" + image + " --output=" + camera +
                                       " --reference=" + truth);
    ASSERT_EQ(run.status, 0) << run.err;
    const CameraFile estimate = readCamera(camera), reference = readCamera(truth);
    const std::string expected = cv::format(
            "against %s: center off by %.2f px, rays 30 to 95 degrees off the axis land %.2f px "
            "RMS from where it puts them", truth.c_str(), centerDistance(estimate, reference),
            op::rayDistance(estimate.K, estimate.D, estimate.xi, reference.K, reference.D,
                            reference.xi));
    EXPECT_NE(run.out.find(expected), std::string::npos) << run.out << "\nexpected: " << expected;
    std::remove(camera.c_str());
    // A reference that cannot be read stops the program before any work: no camera written.
    expectOneLineError(runCalibrate("--image=" + image + " --output=" + camera + " --reference=" +
                                    tempPath("missing_reference.yml")),
                       "cannot open camera file");
    EXPECT_FALSE(std::ifstream(camera).good());
}

TEST(OmniparaCalibrateImage, GuessIsTheStartAndItsFixedDistortionIsKept)
{
    // The distorted room with the ideal model and its ground truth as --guess: the written
    // camera has the guess's distortion, which the model does not estimate (without --guess
    // it would be zero), and f and the center refined from there.
    const std::string image = kData + "/render/detect_room_distorted.png";
    const std::string truth = kData + "/render/detect_room_distorted.yml.gz";
    const std::string camera = tempPath("guess_camera.yml");
    const SampleRun run = runCalibrate("--image=" + image + " --guess=" + truth + " --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;
    const CameraFile estimate = readCamera(camera), guess = readCamera(truth);
    EXPECT_EQ(cv::norm(estimate.D.reshape(1, 1), guess.D.reshape(1, 1), cv::NORM_INF), 0.0);
    EXPECT_NE(run.out.find("k1 = -0.060000"), std::string::npos) << run.out;  // printed too
    EXPECT_LT(centerDistance(estimate, guess), 0.5);
    std::remove(camera.c_str());
}

TEST(OmniparaCalibrateImage, AMaskOfTheOtherPolarityIsNamedWhenTheCalibrationFails)
{
    // A disc mask of the render's mirror (radius 2f about the center) drawn with the disc
    // zero: as read, its usable pixels are the outside of the mirror, where no line image is.
    const std::string image = kData + "/render/grid.png", camera = tempPath("polarity_camera.yml");
    cv::FileStorage truth(kData + "/render/grid.yml.gz", cv::FileStorage::READ);
    ASSERT_TRUE(truth.isOpened());
    const double f = static_cast<double>(truth["f"]);
    const cv::Point center(cvRound(static_cast<double>(truth["cx"])),
                           cvRound(static_cast<double>(truth["cy"])));
    cv::Mat disc(256, 256, CV_8U, cv::Scalar(255));
    cv::circle(disc, center, cvRound(2 * f), cv::Scalar(0), cv::FILLED);
    const std::string mask = tempPath("inverted_disc.png");
    ASSERT_TRUE(cv::imwrite(mask, disc));
    expectOneLineError(runCalibrate("--image=" + image + " --mask=" + mask + " --output=" + camera),
                       "the mask marks the picture's corners usable and its middle not: is it "
                       "inverted (--invert-mask)?");
    // With --invert-mask the same mask is the disc, and the camera is found.
    const SampleRun inverted = runCalibrate("--image=" + image + " --mask=" + mask +
                                            " --invert-mask --output=" + camera);
    EXPECT_EQ(inverted.status, 0) << inverted.err;
    std::remove(mask.c_str());
    std::remove(camera.c_str());
}

TEST(OmniparaCalibrateImage, FailsWithOneLineOnBadInput)
{
    const std::string camera = tempPath("never.yml"), image = kData + "/render/grid.png";
    expectOneLineError(runCalibrate("--image=" + tempPath("missing.png") + " --output=" + camera),
                       "cannot read the image");
    // A mask of another size than the image.
    const std::string mask = tempPath("small_mask.png");
    ASSERT_TRUE(cv::imwrite(mask, cv::Mat(10, 20, CV_8U, cv::Scalar(255))));
    expectOneLineError(runCalibrate("--image=" + image + " --mask=" + mask + " --output=" + camera),
                       "the mask is 20x10, the images are 256x256");
    // Pictures of different sizes are not one camera.
    expectOneLineError(runCalibrate("--image=" + image + " --image=" + kData + "/render/corridor.png --output=" +
                                    camera), "one size");
    expectOneLineError(runCalibrate("--image=" + image), "--output");
    expectOneLineError(runCalibrate("--image=" + image + " --points=x.yml --output=" + camera), "exclude");
    expectOneLineError(runCalibrate("--image=" + image + " --method=closed-form --output=" + camera),
                       "unknown --method");
    // A guess that cannot be read, of pictures of another size, with the mirror boundary
    // (which starts from no camera) or with --points.
    expectOneLineError(runCalibrate("--image=" + image + " --guess=" + tempPath("missing_guess.yml") +
                                    " --output=" + camera), "cannot open camera file");
    const std::string other = kData + "/render/detect_room_distorted.yml.gz";
    expectOneLineError(runCalibrate("--image=" + image + " --guess=" + other + " --output=" + camera),
                       "is the camera of 1024x1024 pictures, these are 256x256");
    expectOneLineError(runCalibrate("--image=" + image + " --guess=" + other +
                                    " --method=mirror-boundary --fov=180 --output=" + camera),
                       "--guess goes with --method=ml");
    expectOneLineError(runCalibrate("--points=x.yml --guess=" + other + " --output=" + camera),
                       "--guess goes with --image");
    // A picture with no line images: a uniform grey image.
    const std::string grey = tempPath("grey.png");
    ASSERT_TRUE(cv::imwrite(grey, cv::Mat(64, 64, CV_8U, cv::Scalar(128))));
    expectOneLineError(runCalibrate("--image=" + grey + " --output=" + camera), "line images found");
    // An overlay that cannot be written.
    expectOneLineError(runCalibrate("--image=" + image + " --method=mirror-boundary --fov=180 --output=" +
                                    camera + " --overlay=/nonexistent/dir/o.png"), "cannot write the overlay");
    std::remove(mask.c_str());
    std::remove(grey.c_str());
}

}  // namespace
