// The sample programs: their output files and their errors, as a user at a shell sees them.
#include <cstdio>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

#include "sample_run.hpp"

namespace {

namespace op = cv::omnipara;

using omnipara_test::expectOneLineError;
using omnipara_test::runSample;
using omnipara_test::SampleRun;
using omnipara_test::slurp;
using omnipara_test::tempPath;

TEST(OmniparaCalibrate, CalibratesASimulatedSceneIntoACameraFile)
{
    const std::string points = tempPath("scene.yml"), camera = tempPath("camera.yml");
    ASSERT_EQ(runSample("omnipara_simulate", "--output=" + points + " --noise=0 --seed=4").status, 0);
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + points + " --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("truth"), std::string::npos);

    cv::Mat K;
    cv::Size size;
    op::readCameraFile(camera, K, size);
    cv::FileStorage scene(points, cv::FileStorage::READ);
    cv::Mat truth;
    scene["true_camera_matrix"] >> truth;
    EXPECT_LT(cv::norm(K, truth, cv::NORM_INF), 1e-6);
}

TEST(OmniparaCalibrate, EstimatesTheAspectRatioOnRequest)
{
    const std::string points = tempPath("scene_aspect.json"), camera = tempPath("camera.json");
    ASSERT_EQ(runSample("omnipara_simulate",
                        "--output=" + points + " --noise=0 --aspect=1.1 --seed=5").status, 0);
    ASSERT_EQ(runSample("omnipara_calibrate", "--points=" + points + " --output=" + camera +
                        " --estimate-aspect --method=closed-form").status, 0);
    cv::FileStorage fs(camera, cv::FileStorage::READ);
    EXPECT_NEAR(static_cast<double>(fs["aspect_ratio"]), 1.1, 1e-6);
    EXPECT_EQ(static_cast<double>(fs["xi"]), 1.0);
}

TEST(OmniparaCalibrate, WritesDeviationsOnlyForTheRefinedMethod)
{
    const std::string points = tempPath("scene_methods.yml");
    ASSERT_EQ(runSample("omnipara_simulate", "--output=" + points + " --seed=6").status, 0);
    const std::string ml = tempPath("camera_ml.yml"), closed = tempPath("camera_closed.yml");
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + points + " --output=" + ml);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("std dev"), std::string::npos);
    ASSERT_EQ(runSample("omnipara_calibrate", "--points=" + points + " --output=" + closed +
                        " --method=closed-form").status, 0);
    cv::FileStorage a(ml, cv::FileStorage::READ), b(closed, cv::FileStorage::READ);
    cv::Mat sd;
    a["std_deviations"] >> sd;
    // (f, cx, cy, a, beta, xi, k1, k2, p1, p2): the fixed ones 0.
    ASSERT_EQ(sd.total(), 10u);
    EXPECT_GT(sd.at<double>(0), 0);  // f
    EXPECT_EQ(sd.at<double>(3), 0);  // aspect ratio, fixed
    for (int i = 5; i < 10; ++i)
        EXPECT_EQ(sd.at<double>(i), 0) << "xi and the distortion are fixed: entry " << i;
    EXPECT_TRUE(b["std_deviations"].empty());
    // Both fit the data; the refinement a little better.
    EXPECT_LE(static_cast<double>(a["rms"]), static_cast<double>(b["rms"]) + 1e-9);
}

TEST(OmniparaCalibrate, RobustMethodSaysHowManySetsItUsed)
{
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + std::string(OMNIPARA_DATA_DIR) +
                                    "/simulated_lines.yml --robust --output=" + tempPath("robust.yml"));
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("20 line images, 20 used"), std::string::npos) << run.out;
}

/// The intrinsics on the line of `out` that starts with `label` (printIntrinsics' format).
cv::Vec<double, 5> printedIntrinsics(const std::string& out, const std::string& label)
{
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);)
        if (line.compare(0, label.size(), label) == 0)
        {
            cv::Vec<double, 5> v;
            if (std::sscanf(line.c_str() + label.size(),
                            " f = %lf center = ( %lf, %lf) aspect = %lf skew = %lf", &v[0], &v[1],
                            &v[2], &v[3], &v[4]) == 5)
                return v;
        }
    ADD_FAILURE() << "no line '" << label << " f = ...' in:\n" << out;
    return cv::Vec<double, 5>::all(std::numeric_limits<double>::quiet_NaN());
}

cv::Vec<double, 5> intrinsicsOf(const cv::Mat& K)
{
    double f, aspect, skew;
    cv::Point2d c;
    op::decomposeCameraMatrix(K, f, c, aspect, skew);
    return cv::Vec<double, 5>(f, c.x, c.y, aspect, skew);
}

TEST(OmniparaCalibrate, CalibratesTheBundledData)
{
    // data/simulated_lines.yml: 20 line images of 20 points, 1 px noise, with the true camera.
    const std::string data = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = tempPath("bundled.yml");
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + data + " --output=" + camera);
    ASSERT_EQ(run.status, 0) << run.err;

    cv::FileStorage scene(data, cv::FileStorage::READ);
    std::vector<cv::Mat> lines;
    scene["lines"] >> lines;
    cv::Mat trueK;
    scene["true_camera_matrix"] >> trueK;
    ASSERT_EQ(lines.size(), 20u);
    cv::Mat K, sd;
    cv::Size size;
    op::readCameraFile(camera, K, size);
    cv::FileStorage written(camera, cv::FileStorage::READ);
    written["std_deviations"] >> sd;
    ASSERT_EQ(sd.total(), 10u);

    // What it prints is what it wrote, beside the data's truth.
    const cv::Vec<double, 5> estimate = intrinsicsOf(K), truth = intrinsicsOf(trueK);
    const cv::Vec<double, 5> printed = printedIntrinsics(run.out, "estimate");
    const cv::Vec<double, 5> printedTruth = printedIntrinsics(run.out, "truth");
    const cv::Vec<double, 5> printedSd = printedIntrinsics(run.out, "std dev");
    for (int k = 0; k < 5; ++k)
    {
        SCOPED_TRACE(k);
        EXPECT_NEAR(printed[k], estimate[k], 1e-4);  // printed with 4 or 6 decimals
        EXPECT_NEAR(printedTruth[k], truth[k], 1e-4);
        EXPECT_NEAR(printedSd[k], sd.at<double>(k), 1e-4);
    }

    // The maximum-likelihood estimate of a camera with the aspect ratio and skew fixed: f and
    // the center within 3 of their deviations of the truth (measured: 0.96, 0.61 and 1.83),
    // and those deviations the Cramer-Rao bound's (evaluated at the noisy points, which moves
    // it by a few percent; measured ratios 0.975 to 0.986). An f off by more than 3.0 px or a
    // cx by more than 5.7 px fails, and so do deviations that are 25 % off.
    const int flags = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;
    cv::Mat bound;
    op::computeCramerRaoBound(lines, trueK, static_cast<double>(scene["noise_sigma"]), flags, bound);
    for (int k = 0; k < 3; ++k)
    {
        SCOPED_TRACE(k);
        EXPECT_LT(std::abs(estimate[k] - truth[k]), 3 * sd.at<double>(k));
        EXPECT_NEAR(sd.at<double>(k) / bound.at<double>(k), 1.0, 0.25);
    }
    EXPECT_EQ(estimate[3], 1.0);
    EXPECT_EQ(estimate[4], 0.0);
    // The RMS distance of 400 points with 43 parameters fitted: sigma sqrt(1 - 43/400) = 0.945
    // on average, with a spread of 0.035 (measured: 0.9435).
    EXPECT_NEAR(static_cast<double>(written["rms"]), 0.945, 0.1);
}

TEST(OmniparaCalibrate, FailsWithOneLineOnBadInput)
{
    const std::string camera = tempPath("never.yml");
    expectOneLineError(runSample("omnipara_calibrate", "--output=" + camera), "--points");
    expectOneLineError(runSample("omnipara_calibrate", "--points=/nonexistent.yml --output=" + camera),
                       "/nonexistent.yml");

    const std::string points = tempPath("scene_for_errors.yml");
    ASSERT_EQ(runSample("omnipara_simulate", "--output=" + points).status, 0);
    expectOneLineError(runSample("omnipara_calibrate",
                                 "--points=" + points + " --output=" + camera + " --method=magic"),
                       "unknown --method 'magic' (known: ml, closed-form)");
    expectOneLineError(runSample("omnipara_calibrate", "--points=" + points + " --output=" + camera +
                                                               " --reference=" + points),
                       "--reference goes with --image");

    const std::string noLines = tempPath("no_lines.yml");
    {
        cv::FileStorage fs(noLines, cv::FileStorage::WRITE);
        fs << "something" << 1;
    }
    expectOneLineError(runSample("omnipara_calibrate", "--points=" + noLines + " --output=" + camera),
                       "lines");

    const std::string twoLines = tempPath("two_lines.yml");
    {
        cv::FileStorage fs(twoLines, cv::FileStorage::WRITE);
        fs << "lines" << "[" << cv::Mat::eye(3, 2, CV_64F) << cv::Mat::ones(3, 2, CV_64F) << "]";
    }
    expectOneLineError(runSample("omnipara_calibrate", "--points=" + twoLines + " --output=" + camera),
                       "at least 3 line images");
}

TEST(OmniparaCalibrate, RejectsMisspeltOptions)
{
    // A typo must not silently fall back to the default (here: a fixed aspect ratio).
    expectOneLineError(runSample("omnipara_calibrate", "--points=" + std::string(OMNIPARA_DATA_DIR) +
                                 "/simulated_lines.yml --output=" + tempPath("typo.yml") +
                                 " --estimate-aspct"),
                       "unknown option '--estimate-aspct'");
}

TEST(OmniparaSimulate, FailsWithOneLineOnBadParameters)
{
    expectOneLineError(runSample("omnipara_simulate", "--output=" + tempPath("x.yml") + " --fov=400"),
                       "fieldOfView");
    expectOneLineError(runSample("omnipara_simulate", ""), "--output");
}

}  // namespace
