// Real devices on a render: the room seen through a lens with the distortion of a real device
// (data/render/detect_room_distorted.*, k1 = -0.06). Detection with the distorted camera,
// omnipara_calibrate --image with and without --distortion against the truth, and the
// straightness of the true edges in perspective views unwarped with each estimate; the real
// picture's --distortion=full camera in cv::omnidir; the CLI's refusals in one line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/omnipara.hpp>

#include "measured.hpp"
#include "sample_run.hpp"


namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;

using omnipara_test::runSample;
using omnipara_test::SampleRun;
using omnipara_test::tempPath;


const std::string kReal = std::string(OMNIPARA_REAL_DIR);
const std::string kRender = std::string(OMNIPARA_DATA_DIR) + "/render/detect_room_distorted";

/// The render and its ground truth: the camera and the true edges (their pixels and planes).
struct DistortedRender
{
    cv::Mat image;
    cv::Matx33d K;
    cv::Mat D;
    double xi = 1;
    std::vector<std::vector<cv::Vec2d>> edges;
    std::vector<cv::Vec3d> normals;
};

const DistortedRender& distortedRender()
{
    static const DistortedRender r = [] {
        DistortedRender out;
        out.image = cv::imread(kRender + ".png", cv::IMREAD_GRAYSCALE);
        cv::FileStorage fs(kRender + ".yml.gz", cv::FileStorage::READ);
        cv::Mat K;
        fs["camera_matrix"] >> K;
        out.K = cv::Matx33d(K);
        fs["distortion_coefficients"] >> out.D;
        out.xi = static_cast<double>(fs["xi"]);
        for (const cv::FileNode& e : fs["edges"])
        {
            cv::Mat points, normal;
            e["points"] >> points;
            e["normal"] >> normal;
            if (points.rows < 8)
                continue;
            cv::Mat p64;
            points.convertTo(p64, CV_64F);
            std::vector<cv::Vec2d> pixels;
            for (int i = 0; i < p64.rows; ++i)
                pixels.emplace_back(p64.at<double>(i, 0), p64.at<double>(i, 1));
            out.edges.push_back(pixels);
            out.normals.push_back(cv::Vec3d(normal.reshape(1, 3)));
        }
        return out;
    }();
    return r;
}

/// The RMS distance in pixels of the true edges, unwarped with the camera (K, D, xi), from
/// straight lines: each edge seen in a 1024 px wide perspective view of 90 degrees aimed at
/// its middle, its points within 40 degrees of the view's axis, a total-least-squares line
/// fitted to them.
double straightnessRms(const DistortedRender& r, const cv::Matx33d& K, const cv::Mat& D, double xi)
{
    const double F = 512;  // (1024 / 2) / tan(45 degrees)
    double sum2 = 0;
    int count = 0;
    for (const std::vector<cv::Vec2d>& edge : r.edges)
    {
        cv::Mat rays;
        op::backprojectPoints(edge, rays, K, D, xi);
        const cv::Vec3d middle = rays.at<cv::Vec3d>(rays.rows / 2);
        std::vector<cv::Vec2d> view;
        // The view's axis along the middle ray: any orthonormal frame around it.
        const cv::Vec3d seed = std::abs(middle[2]) < 0.9 ? cv::Vec3d(0, 0, 1) : cv::Vec3d(1, 0, 0);
        const cv::Vec3d ex = cv::normalize(seed.cross(middle)), ey = middle.cross(ex);
        for (int i = 0; i < rays.rows; ++i)
        {
            const cv::Vec3d X = rays.at<cv::Vec3d>(i);
            const double z = X.dot(middle);
            if (z > std::cos(40 * CV_PI / 180))
                view.emplace_back(F * X.dot(ex) / z, F * X.dot(ey) / z);
        }
        if (view.size() < 6)
            continue;
        cv::Vec2d mean(0, 0);
        for (const cv::Vec2d& p : view)
            mean += p;
        mean /= static_cast<double>(view.size());
        cv::Matx22d S = cv::Matx22d::zeros();
        for (const cv::Vec2d& p : view)
            S += (p - mean) * (p - mean).t();
        cv::Vec2d eigenvalues;
        cv::Matx22d eigenvectors;
        cv::eigen(S, eigenvalues, eigenvectors);
        // The smallest eigenvalue is the sum of the squared distances to the best line.
        sum2 += eigenvalues[1];
        count += static_cast<int>(view.size());
    }
    return std::sqrt(sum2 / count);
}

}  // namespace

TEST(DistortedRender, TheTrueCameraMakesTheTrueEdgesStraight)
{
    // The measure itself: with the true camera the unwarped edges are straight to the float
    // rounding of the ground truth's pixels; ignoring the distortion bends them by pixels.
    const DistortedRender& r = distortedRender();
    ASSERT_FALSE(r.image.empty());
    ASSERT_GT(r.edges.size(), 100u);
    EXPECT_LT(straightnessRms(r, r.K, r.D, r.xi), 0.01);
    EXPECT_GT(straightnessRms(r, r.K, cv::Mat(), 1.0), 1.0);
}

/// What a detection gave: its points, and how many sets lie more than 0.5 px RMS from every
/// true line image.
struct DetectionScore
{
    size_t sets = 0;
    int points = 0, off = 0;
};

DetectionScore scoreDetection(const DistortedRender& r, const std::vector<cv::Mat>& sets)
{
    DetectionScore s;
    s.sets = sets.size();
    for (const cv::Mat& set : sets)
    {
        double best = 1e9;
        for (const cv::Vec3d& n : r.normals)
            best = std::min(best, op::lineImageDistances(set, n, r.K, r.D, r.xi));
        s.off += best > 0.5;
        s.points += set.rows;
    }
    return s;
}

TEST(DistortedRender, DetectionWithTheDistortedCameraFollowsItsLineImages)
{
    // The second pass of a calibration detects with the rough camera: its constrained fits
    // must follow the distorted line images, or they cut them short. Measured: 25536 points
    // with the distortion, 20489 with K alone (22 and 29 sets off by more than 0.5 px, of 100;
    // the detector's edges lie about 0.4 px off the true ones here, 0.36 px on the same room
    // without distortion).
    const DistortedRender& r = distortedRender();
    std::vector<cv::Mat> withD, withoutD;
    op::detectLineImages(r.image, cv::noArray(), withD, r.K, r.D, r.xi);
    op::detectLineImages(r.image, cv::noArray(), withoutD, r.K);
    const DetectionScore a = scoreDetection(r, withD), b = scoreDetection(r, withoutD);
    EXPECT_GE(a.sets, 50u);
    EXPECT_GT(a.points, 1.15 * b.points) << "with D " << a.points << ", without " << b.points;
    EXPECT_LE(a.off, b.off);
    EXPECT_LE(a.off, 0.3 * a.sets);
}

TEST(DistortedRender, DetectionRefusesDistortionWithoutACameraMatrix)
{
    const DistortedRender& r = distortedRender();
    std::vector<cv::Mat> sets;
    EXPECT_THROW(op::detectLineImages(r.image, cv::noArray(), sets, cv::noArray(), r.D, 1.0),
                 cv::Exception);
    EXPECT_THROW(op::detectLineImages(r.image, cv::noArray(), sets, r.K, cv::Vec3d(0, 0, 0), 1.0),
                 cv::Exception);
}

TEST(DistortedRender, FromTheTrueEdgesTheDistortionModelRecoversTheCameraAndTheIdealIsBiased)
{
    // The calibration alone, without the detector: the renderer's exact edge pixels (float).
    const DistortedRender& r = distortedRender();
    double fTrue, aspect, skew;
    cv::Point2d cTrue;
    op::decomposeCameraMatrix(r.K, fTrue, cTrue, aspect, skew);
    std::vector<cv::Mat> sets;
    for (const std::vector<cv::Vec2d>& e : r.edges)
        sets.push_back(cv::Mat(e, true));

    cv::Matx33d K;
    cv::Mat D;
    double xi = 1;
    op::calibrateParacatadioptric(sets, K, D, xi, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW |
                                                          op::CALIB_RADIAL_DISTORTION |
                                                          op::CALIB_TANGENTIAL_DISTORTION);
    double f;
    cv::Point2d c;
    op::decomposeCameraMatrix(K, f, c, aspect, skew);
    EXPECT_LT(std::abs(f - fTrue), 1e-3 * fTrue) << f;
    EXPECT_LT(cv::norm(c - cTrue), 0.01) << c;
    EXPECT_LT(cv::norm(D - r.D.reshape(1, 1)), 2e-3) << D;
    EXPECT_LT(straightnessRms(r, K, D, xi), 0.02);

    // The ideal model takes the barrel distortion into f and bends the unwarped edges.
    cv::Matx33d Kideal;
    op::calibrateParacatadioptric(sets, Kideal);
    double fIdeal;
    op::decomposeCameraMatrix(Kideal, fIdeal, c, aspect, skew);
    EXPECT_GT(std::abs(fIdeal - fTrue), 0.02 * fTrue) << fIdeal;
    EXPECT_GT(straightnessRms(r, Kideal, cv::Mat(), 1.0), 10 * straightnessRms(r, K, D, xi));
    const cv::Vec4d d(D.reshape(1, 4));
    measured("true edges: distortion model f %.4f (true %.4f), D (%.5f, %.5f, %.6f, %.6f), "
             "straightness %.4f px; ideal model f %.4f, straightness %.4f px", f, fTrue,
             d[0], d[1], d[2], d[3], straightnessRms(r, K, D, xi), fIdeal,
             straightnessRms(r, Kideal, cv::Mat(), 1.0));
}

TEST(DistortedRender, ThePipelineEstimatesTheDistortionWithinItsDeviations)
{
    // omnipara_calibrate --image --distortion=radial on the render (truth f = 180, k1 = -0.06);
    // the ideal model gives f 172.5. f and k1 are strongly correlated from line images
    // (docs/calibrating_real_devices.md, "What line images determine").
    const DistortedRender& r = distortedRender();
    double fTrue, aspect, skew;
    cv::Point2d cTrue;
    op::decomposeCameraMatrix(r.K, fTrue, cTrue, aspect, skew);
    const std::string camera = tempPath("radial.yml");
    const SampleRun run = runSample("omnipara_calibrate", "--image=" + kRender +
                                                                  ".png --distortion=radial --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;
    cv::Mat K, D, sd;
    double xi = 0;
    cv::Size size;
    op::readCameraFile(camera, K, D, xi, size);
    cv::FileStorage fs(camera, cv::FileStorage::READ);
    fs["std_deviations"] >> sd;
    ASSERT_EQ(sd.total(), 10u);
    double f;
    cv::Point2d c;
    op::decomposeCameraMatrix(K, f, c, aspect, skew);
    EXPECT_EQ(xi, 1);
    EXPECT_EQ(D.at<double>(2), 0);  // radial only: p1 and p2 stay 0
    EXPECT_EQ(D.at<double>(3), 0);
    EXPECT_LT(std::abs(f - fTrue), 3 * sd.at<double>(0)) << f << " +- " << sd.at<double>(0);
    EXPECT_LT(std::abs(D.at<double>(0) - r.D.at<double>(0)), 3 * sd.at<double>(6))
            << D << " +- " << sd.at<double>(6);
    EXPECT_LT(cv::norm(c - cTrue), 1.0) << c;
    EXPECT_LT(sd.at<double>(0), 0.02 * fTrue);  // one picture of a room pins f to about 1 %
    // Against the ideal model on the same picture: closer in f, and a better fit.
    const std::string idealCamera = tempPath("ideal.yml");
    const SampleRun ideal = runSample("omnipara_calibrate", "--image=" + kRender + ".png --output=" +
                                                                    idealCamera);
    ASSERT_EQ(ideal.status, 0) << ideal.err;
    cv::Mat Ki;
    op::readCameraFile(idealCamera, Ki, size);
    double fi;
    cv::Point2d ci;
    op::decomposeCameraMatrix(Ki, fi, ci, aspect, skew);
    EXPECT_LT(std::abs(f - fTrue), 0.5 * std::abs(fi - fTrue)) << f << " against the ideal " << fi;
    // The radial camera fits its line images better than the best ideal camera fits the same
    // line images.
    op::PictureCalibrationParams params;
    params.flags |= op::CALIB_RADIAL_DISTORTION;
    const op::PictureCalibration radial = op::calibrateFromPictures(std::vector<cv::Mat>{r.image},
                                                                    cv::noArray(), params);
    std::vector<cv::Mat> kept;
    for (size_t i = 0; i < radial.lineImages.size(); ++i)
        if (radial.inliers[i])
            kept.push_back(radial.lineImages[i]);
    cv::Matx33d Kkept;
    const double idealRms = op::calibrateParacatadioptric(kept, Kkept);
    EXPECT_LT(radial.rms, 0.9 * idealRms) << "radial " << radial.rms << ", ideal " << idealRms;
    // What a user sees: straight edges in the unwarped views.
    const double straightness = straightnessRms(r, cv::Matx33d(K), D, xi);
    const double idealStraightness = straightnessRms(r, cv::Matx33d(Ki), cv::Mat(), 1.0);
    EXPECT_LT(straightness, 0.085);
    EXPECT_LT(straightness, 0.5 * idealStraightness);
    measured("radial from the detected edges: f %.2f +- %.2f (ideal model %.2f), k1 "
             "%.4f +- %.4f, center %.2f px off; unwarped true edges straight to %.4f px RMS "
             "(radial), %.4f px (ideal)", f, sd.at<double>(0), fi, D.at<double>(0),
             sd.at<double>(6), cv::norm(c - cTrue), straightness, idealStraightness);
}

TEST(RealPicture, TheFullDistortionCameraFileIsUsedByOmnidirAsIs)
{
    // What a user of cv::omnidir relies on: omnipara_calibrate --image=img_para_002.png
    // --distortion=full writes a camera that cv::omnidir reads with cv::FileStorage and uses
    // unchanged.
    const std::string picture = kReal + "/img_para_002.png";
    if (cv::imread(picture, cv::IMREAD_GRAYSCALE).empty())
        GTEST_SKIP() << picture << " is not there";
    const std::string camera = tempPath("real_full.yml");
    const SampleRun run = runSample("omnipara_calibrate", "--image=" + picture +
                                                                  " --distortion=full --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;
    cv::FileStorage fs(camera, cv::FileStorage::READ);
    cv::Mat K, D, xi;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    xi = cv::Mat(1, 1, CV_64F, cv::Scalar(static_cast<double>(fs["xi"])));
    ASSERT_EQ(D.total(), 4u);
    EXPECT_NE(cv::norm(D), 0);  // a real lens: the distortion was estimated
    const cv::Matx33d newK(300, 0, 320, 0, 300, 240, 0, 0, 1);
    cv::Mat ox, oy, ux, uy;
    cv::omnidir::initUndistortRectifyMap(K, D, xi, cv::Matx33d::eye(), newK, cv::Size(640, 480),
                                         CV_32FC1, ox, oy, cv::omnidir::RECTIFY_PERSPECTIVE);
    op::initUnwarpMaps(K, D, xi.at<double>(0), cv::noArray(), newK, cv::Size(640, 480), CV_32FC1,
                       ux, uy, op::VIEW_PERSPECTIVE | op::VIEW_CAMERA_FRAME);
    EXPECT_LT(cv::norm(ox, ux, cv::NORM_INF), 1e-3);
    EXPECT_LT(cv::norm(oy, uy, cv::NORM_INF), 1e-3);
}

TEST(OmniparaCalibrateDistortion, RefusesWhatItCannotEstimateInOneLine)
{
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = tempPath("refused.yml");
    omnipara_test::expectOneLineError(
            runSample("omnipara_calibrate", "--points=" + points + " --distortion=bogus --output=" + camera),
            "unknown --distortion 'bogus'");
    omnipara_test::expectOneLineError(
            runSample("omnipara_calibrate", "--points=" + points +
                                                    " --distortion=radial --estimate-xi --output=" + camera),
            "do not determine xi together with the radial distortion");
    omnipara_test::expectOneLineError(
            runSample("omnipara_calibrate", "--points=" + points +
                                                    " --method=closed-form --distortion=full --output=" + camera),
            "CALIB_CLOSED_FORM");
    omnipara_test::expectOneLineError(
            runSample("omnipara_calibrate", "--image=" + kRender +
                                                    ".png --method=mirror-boundary --fov=210 --distortion=radial --output=" +
                                                    camera),
            "mirror-boundary estimates f and the center only");
}

TEST(OmniparaCalibrateDistortion, WritesTheEstimatedDistortionFromPoints)
{
    // --points with --distortion=full: the file carries D, xi = 1 and ten deviations, the
    // distortion's nonzero, and it reads back as the camera that was printed.
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = tempPath("full.yml");
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + points +
                                                                  " --distortion=full --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("distortion (k1, k2, p1, p2)"), std::string::npos) << run.out;
    cv::Mat K, D, sd;
    double xi = 0;
    cv::Size size;
    op::readCameraFile(camera, K, D, xi, size);
    EXPECT_EQ(xi, 1);
    EXPECT_GT(cv::norm(D), 0);
    cv::FileStorage fs(camera, cv::FileStorage::READ);
    fs["std_deviations"] >> sd;
    ASSERT_EQ(sd.total(), 10u);
    for (int i = 6; i < 10; ++i)
        EXPECT_GT(sd.at<double>(i), 0) << "the distortion is estimated: entry " << i;
    EXPECT_EQ(sd.at<double>(5), 0);  // xi fixed
}

TEST(OmniparaCalibrateDistortion, EstimatesXiFromPoints)
{
    // --estimate-xi frees xi alone: the file carries the estimate and its deviation, and no
    // distortion.
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = tempPath("xi.yml");
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + points +
                                                                  " --estimate-xi --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;
    cv::Mat K, D, sd;
    double xi = 0;
    cv::Size size;
    op::readCameraFile(camera, K, D, xi, size);
    EXPECT_NE(xi, 1);
    EXPECT_EQ(cv::norm(D), 0);
    cv::FileStorage fs(camera, cv::FileStorage::READ);
    fs["std_deviations"] >> sd;
    ASSERT_EQ(sd.total(), 10u);
    EXPECT_GT(sd.at<double>(5), 0);
    // The truth is xi = 1: the estimate lies within a few of its deviations.
    EXPECT_LT(std::abs(xi - 1), 4 * sd.at<double>(5)) << xi << " +- " << sd.at<double>(5);
}
