// The sample programs: their output files and their errors, as a user at a shell sees them.
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

struct SampleRun
{
    int status;
    std::string out, err;
};

std::string slurp(const std::string& path)
{
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A path in the temporary directory of this process alone: ctest -j runs the tests as
/// parallel processes, and other builds on the machine share the directory.
std::string tempPath(const std::string& name)
{
    return ::testing::TempDir() + "/omnipara_" + std::to_string(getpid()) + "_" + name;
}

/// Runs a sample from the build's bin/ with the given arguments.
SampleRun runSample(const std::string& name, const std::string& args)
{
    const std::string out = tempPath("stdout.txt"), err = tempPath("stderr.txt");
    const std::string command = std::string(OMNIPARA_SAMPLES_DIR) + "/" + name + " " + args +
                                " >" + out + " 2>" + err + " </dev/null";
    const int status = std::system(command.c_str());
    return {status, slurp(out), slurp(err)};
}

void expectOneLineError(const SampleRun& run, const std::string& what)
{
    EXPECT_NE(run.status, 0);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(what), std::string::npos) << run.err;
}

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
    ASSERT_EQ(sd.total(), 5u);
    EXPECT_GT(sd.at<double>(0), 0);  // f
    EXPECT_EQ(sd.at<double>(3), 0);  // aspect ratio, fixed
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

TEST(OmniparaCalibrate, CalibratesTheBundledData)
{
    const SampleRun run = runSample("omnipara_calibrate", "--points=" + std::string(OMNIPARA_DATA_DIR) +
                              "/simulated_lines.yml --output=" + tempPath("bundled.yml"));
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("estimate"), std::string::npos);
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
