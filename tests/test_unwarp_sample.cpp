// omnipara_unwarp as a user at a shell runs it: its images and videos against cv::remap with
// initUnwarpMaps' maps, the names of its outputs, its map files (cv::FileStorage and ffmpeg's
// PGM), its handling of broken or interrupted input, and its one-line errors.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/videoio.hpp>

#include "sample_run.hpp"

namespace {

namespace op = cv::omnipara;

bool exists(const std::string& path)
{
    return std::ifstream(path).good();
}

// Every test writes in a directory of its own (temp_dir.hpp).
using omnipara_test::expectOneLineError;
using omnipara_test::runCommand;
using omnipara_test::SampleRun;
using omnipara_test::slurp;
using omnipara_test::tempPath;

std::string unwarpCommand(const std::string& args)
{
    return std::string(OMNIPARA_SAMPLES_DIR) + "/omnipara_unwarp " + args;
}

/// Runs omnipara_unwarp from the build's bin/.
SampleRun runUnwarp(const std::string& args)
{
    return runCommand(unwarpCommand(args));
}

// A small camera whose image is not square and whose mirror center is off the image center,
// so that a swapped axis or a forgotten center shows.
const cv::Size kSrcSize(160, 120);
cv::Matx33d testK() { return op::composeCameraMatrix(30, cv::Point2d(81.3, 58.7)); }

std::string writeTestCamera()
{
    const std::string path = tempPath("camera.yml");
    op::writeCameraFile(path, testK(), kSrcSize);
    return path;
}

/// Smooth random colors: every misplaced pixel differs, and bilinear weights matter.
cv::Mat pattern(int seed, int type = CV_8UC3)
{
    cv::Mat image(kSrcSize, type);
    cv::RNG rng(seed);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(image, image, cv::Size(5, 5), 1.2);
    return image;
}

/// A Motion JPEG .avi of `frames` frames of pattern(seed + k) at 25 fps.
std::string writeTestVideo(const std::string& name, int frames, cv::Size size = kSrcSize)
{
    const std::string path = tempPath(name);
    cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           25, size);
    EXPECT_TRUE(writer.isOpened()) << path;
    for (int k = 0; k < frames; ++k)
    {
        cv::Mat frame = pattern(100 + k);
        if (frame.size() != size)
            cv::resize(frame, frame, size);
        writer.write(frame);
    }
    return path;
}

/// Every frame a cv::VideoCapture decodes from path, as the sample reads them.
std::vector<cv::Mat> readFrames(const std::string& path)
{
    std::vector<cv::Mat> frames;
    cv::VideoCapture capture(path);
    cv::Mat frame;
    while (capture.read(frame))
        frames.push_back(frame.clone());
    return frames;
}

/// The images of an image sequence pattern ("%03d") from 0 on.
std::vector<cv::Mat> readSequence(const std::string& pattern)
{
    std::vector<cv::Mat> frames;
    for (int k = 0;; ++k)
    {
        const std::string path = cv::format(pattern.c_str(), k);
        if (!exists(path))
            return frames;
        frames.push_back(cv::imread(path, cv::IMREAD_UNCHANGED));
    }
}

struct Maps
{
    cv::Mat x, y;
};

Maps unwarpMaps(const cv::Matx33d& R, const cv::Matx33d& newK, cv::Size size, int view,
                double fov = 360)
{
    Maps m;
    op::initUnwarpMaps(testK(), cv::noArray(), 1.0, R, newK, size, CV_32FC1, m.x, m.y, view, fov);
    return m;
}

Maps perspectiveMaps(double yaw, double pitch, double roll, double viewFov, cv::Size size,
                     double fov = 360)
{
    return unwarpMaps(op::viewRotation(yaw, pitch, roll), op::perspectiveViewMatrix(size, viewFov),
                      size, op::VIEW_PERSPECTIVE, fov);
}

cv::Mat remapped(const cv::Mat& src, const Maps& m)
{
    cv::Mat dst;
    cv::remap(src, dst, m.x, m.y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    return dst;
}

double maxDifference(const cv::Mat& a, const cv::Mat& b)
{
    if (a.size() != b.size() || a.type() != b.type())
        return 1e9;
    return cv::norm(a, b, cv::NORM_INF);
}

Maps readMapFile(const std::string& path)
{
    cv::FileStorage fs(path, cv::FileStorage::READ);
    EXPECT_TRUE(fs.isOpened()) << path;
    Maps m;
    fs["map_x"] >> m.x;
    fs["map_y"] >> m.y;
    return m;
}

TEST(OmniparaUnwarpSample, PerspectiveImageEqualsRemapWithInitUnwarpMaps)
{
    const std::string camera = writeTestCamera(), src = tempPath("src.png"), out = tempPath("out.png");
    const cv::Mat image = pattern(1);
    ASSERT_TRUE(cv::imwrite(src, image));
    const SampleRun run = runUnwarp("--camera=" + camera + " --input=" + src +
                                    " --view=perspective:yaw=30,pitch=70,roll=10,fov=80,size=120x90"
                                    " --fov=200 --output=" + out);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");

    const Maps maps = perspectiveMaps(30, 70, 10, 80, cv::Size(120, 90), 200);
    // The view reaches beyond the camera's 200 degrees: --fov must have made pixels black.
    ASSERT_GT(cv::countNonZero(maps.x != perspectiveMaps(30, 70, 10, 80, cv::Size(120, 90)).x), 0);
    const cv::Mat result = cv::imread(out, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(result.size(), cv::Size(120, 90));
    ASSERT_EQ(result.type(), CV_8UC3);
    EXPECT_LE(maxDifference(result, remapped(image, maps)), 1);
    cv::Mat viaUnwarper;
    op::Unwarper::create(maps.x, maps.y, kSrcSize, CV_8UC3)->apply(image, viaUnwarper);
    EXPECT_EQ(maxDifference(result, viaUnwarper), 0);
}

TEST(OmniparaUnwarpSample, CameraFileWithDistortionAndXiUnwarpsThroughThem)
{
    // A camera file with lens distortion and xi != 1: the image, the turning view (made by
    // Unwarper::createView) and the saved maps are those of initUnwarpMaps with that K, D and
    // xi, and not those of the ideal camera of the same K.
    const cv::Vec4d D(-0.06, 0.005, 0.0015, -0.001);
    const double xi = 0.93;
    const std::string camera = tempPath("distorted.yml"), ideal = writeTestCamera();
    op::writeCameraFile(camera, testK(), D, xi, kSrcSize);
    const std::string src = tempPath("src.png"), out = tempPath("out.png"),
                      idealOut = tempPath("ideal.png"), maps = tempPath("maps.yml");
    const cv::Mat image = pattern(1);
    ASSERT_TRUE(cv::imwrite(src, image));
    const std::string view = " --view=perspective:yaw=30,pitch=70,roll=10,fov=80,size=120x90";
    SampleRun run = runUnwarp("--camera=" + camera + " --input=" + src + view + " --output=" + out);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");
    ASSERT_EQ(runUnwarp("--camera=" + ideal + " --input=" + src + view + " --output=" + idealOut)
                      .status, 0);
    ASSERT_EQ(runUnwarp("--camera=" + camera + view + " --save-maps=" + maps).status, 0);

    const cv::Size size(120, 90);
    Maps expected;
    op::initUnwarpMaps(testK(), D, xi, op::viewRotation(30, 70, 10),
                       op::perspectiveViewMatrix(size, 80), size, CV_32FC1, expected.x, expected.y,
                       op::VIEW_PERSPECTIVE);
    const cv::Mat result = cv::imread(out, cv::IMREAD_UNCHANGED);
    EXPECT_LE(maxDifference(result, remapped(image, expected)), 1);
    EXPECT_GT(maxDifference(result, cv::imread(idealOut, cv::IMREAD_UNCHANGED)), 20);
    const Maps saved = readMapFile(maps);
    EXPECT_EQ(maxDifference(saved.x, expected.x), 0);
    EXPECT_EQ(maxDifference(saved.y, expected.y), 0);

    // The turning view, through Unwarper::createView.
    const std::string input = writeTestVideo("in.avi", 3), sequence = tempPath("frame_%03d.png");
    run = runUnwarp("--camera=" + camera + " --input=" + input +
                    " --view=perspective:yaw=10,pitch=70,fov=90,size=80x60,yaw_rate=50"
                    " --output=" + sequence);
    ASSERT_EQ(run.status, 0) << run.err;
    const std::vector<cv::Mat> in = readFrames(input), frames = readSequence(sequence);
    ASSERT_EQ(frames.size(), 3u);
    for (int k = 0; k < 3; ++k)
    {
        Maps m;
        op::initUnwarpMaps(testK(), D, xi, op::viewRotation(10 + 50.0 * k / 25, 70, 0),
                           op::perspectiveViewMatrix(cv::Size(80, 60), 90), cv::Size(80, 60),
                           CV_32FC1, m.x, m.y, op::VIEW_PERSPECTIVE);
        EXPECT_LE(maxDifference(frames[k], remapped(in[k], m)), 2) << "frame " << k;
    }
}

TEST(OmniparaUnwarpSample, VideoGivesEveryFrameToOneFilePerViewNamedByIndexAndKind)
{
    const std::string camera = writeTestCamera(), input = writeTestVideo("in.avi", 12);
    const std::string out = tempPath("out.avi");
    const SampleRun run = runUnwarp("--camera=" + camera + " --input=" + input +
                                    " --view=perspective:pitch=60,size=96x64"
                                    " --view=panorama:elev=-50..10,size=200x50"
                                    " --view=longlat:size=180x90 --output=" + out);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");
    EXPECT_NE(run.out.find("12 frames"), std::string::npos) << run.out;
    EXPECT_FALSE(exists(out));
    const std::string stem = tempPath("out");
    const std::vector<std::pair<std::string, cv::Size>> expected = {
            {stem + "_0_perspective.avi", cv::Size(96, 64)},
            {stem + "_1_panorama.avi", cv::Size(200, 50)},
            {stem + "_2_longlat.avi", cv::Size(180, 90)}};
    for (const auto& [path, size] : expected)
    {
        const std::vector<cv::Mat> frames = readFrames(path);
        ASSERT_EQ(frames.size(), 12u) << path;
        EXPECT_EQ(frames[0].size(), size) << path;
    }

    // One view: exactly PATH, here through the .mp4 writer.
    const std::string one = tempPath("one.mp4");
    ASSERT_EQ(runUnwarp("--camera=" + camera + " --input=" + input +
                        " --view=perspective:size=96x64 --output=" + one).status, 0);
    const std::vector<cv::Mat> frames = readFrames(one);
    ASSERT_EQ(frames.size(), 12u);
    EXPECT_EQ(frames[0].size(), cv::Size(96, 64));
    EXPECT_FALSE(exists(tempPath("one_0_perspective.mp4")));
}

TEST(OmniparaUnwarpSample, TurningViewIsReaimedEveryFrameByItsYawRate)
{
    const std::string camera = writeTestCamera(), input = writeTestVideo("in.avi", 6);
    const std::string sequence = tempPath("frame_%03d.png");  // lossless, frame by frame
    const SampleRun run = runUnwarp("--camera=" + camera + " --input=" + input +
                                    " --view=perspective:yaw=10,pitch=70,fov=90,size=80x60,yaw_rate=50"
                                    " --output=" + sequence);
    ASSERT_EQ(run.status, 0) << run.err;
    const std::vector<cv::Mat> in = readFrames(input), out = readSequence(sequence);
    ASSERT_EQ(in.size(), 6u);
    ASSERT_EQ(out.size(), 6u);
    for (int k = 0; k < 6; ++k)
    {
        const double yaw = 10 + 50.0 * k / 25;  // 25 fps
        EXPECT_LE(maxDifference(out[k], remapped(in[k], perspectiveMaps(yaw, 70, 0, 90, cv::Size(80, 60)))), 2)
                << "frame " << k;
    }
    // The last frame has turned by 10 degrees: the fixed view would be far from it.
    EXPECT_GT(maxDifference(out[5], remapped(in[5], perspectiveMaps(10, 70, 0, 90, cv::Size(80, 60)))), 20);
}

TEST(OmniparaUnwarpSample, LongLatRowsAreThePanoramaRowsOfTheSameElevation)
{
    const std::string camera = writeTestCamera(), maps = tempPath("maps.yml");
    ASSERT_EQ(runUnwarp("--camera=" + camera + " --view=panorama:elev=-50..50,size=360x101"
                        " --view=longlat:elev=-50..50,size=360x101 --save-maps=" + maps).status, 0);
    const Maps pano = readMapFile(tempPath("maps_0_panorama.yml"));
    const Maps longlat = readMapFile(tempPath("maps_1_longlat.yml"));
    ASSERT_EQ(pano.x.size(), cv::Size(360, 101));
    ASSERT_EQ(longlat.x.size(), cv::Size(360, 101));
    // Top (+50), horizon, bottom (-50): the same elevation and azimuth in both, not mirrored.
    for (int row : {0, 50, 100})
    {
        EXPECT_LT(cv::norm(longlat.x.row(row), pano.x.row(row), cv::NORM_INF), 1e-2) << row;
        EXPECT_LT(cv::norm(longlat.y.row(row), pano.y.row(row), cv::NORM_INF), 1e-2) << row;
    }
    // The middle row is the horizon, radius 2f, with the azimuth +90 (towards the scene frame's
    // +y, the image's top) at 3/4 width.
    const cv::Matx33d K = testK();
    EXPECT_NEAR(longlat.x.at<float>(50, 270), K(0, 2), 1e-3);
    EXPECT_NEAR(longlat.y.at<float>(50, 270), K(1, 2) - 60, 1e-3);
    EXPECT_NEAR(longlat.x.at<float>(50, 180), K(0, 2) + 60, 1e-3);  // azimuth 0: +x

    // The poles: the bottom row (elevation -90, +z) images at the mirror center; the top row
    // (+90, -z) does not project.
    ASSERT_EQ(runUnwarp("--camera=" + camera + " --view=longlat:size=360x181 --save-maps=" +
                        tempPath("full.yml")).status, 0);
    const Maps full = readMapFile(tempPath("full.yml"));
    ASSERT_EQ(full.x.size(), cv::Size(360, 181));
    for (int u = 0; u < 360; u += 7)
    {
        EXPECT_NEAR(full.x.at<float>(180, u), K(0, 2), 1e-3) << u;
        EXPECT_NEAR(full.y.at<float>(180, u), K(1, 2), 1e-3) << u;
        EXPECT_EQ(full.x.at<float>(0, u), -1) << u;
    }
}

TEST(OmniparaUnwarpSample, SaveMapsRoundTripsToInitUnwarpMaps)
{
    const std::string camera = writeTestCamera(), maps = tempPath("m.yml");
    const SampleRun run = runUnwarp("--camera=" + camera + " --fov=220 --save-maps=" + maps +
                                    " --view=perspective:yaw=20,pitch=40,roll=5,fov=70,size=64x48"
                                    " --view=panorama:elev=-40..10,size=128x32,yaw=15");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_FALSE(exists(maps));

    const Maps perspective = readMapFile(tempPath("m_0_perspective.yml"));
    ASSERT_EQ(perspective.x.type(), CV_32FC1);
    ASSERT_EQ(perspective.y.type(), CV_32FC1);
    const Maps expected = perspectiveMaps(20, 40, 5, 70, cv::Size(64, 48), 220);
    EXPECT_EQ(maxDifference(perspective.x, expected.x), 0);
    EXPECT_EQ(maxDifference(perspective.y, expected.y), 0);

    const Maps panorama = readMapFile(tempPath("m_1_panorama.yml"));
    const Maps expectedPanorama = unwarpMaps(op::viewRotation(15, 0, 0),
                                             op::panoramaViewMatrix(cv::Size(128, 32), -40, 10),
                                             cv::Size(128, 32), op::VIEW_CYLINDRICAL, 220);
    EXPECT_EQ(maxDifference(panorama.x, expectedPanorama.x), 0);
    EXPECT_EQ(maxDifference(panorama.y, expectedPanorama.y), 0);
}

// A .gz name gets a gzip file (its magic bytes), per view with both extensions kept, holding
// the same maps.
TEST(OmniparaUnwarpSample, SaveMapsCompressesAGzName)
{
    const std::string camera = writeTestCamera(), maps = tempPath("m.yml.gz");
    const SampleRun run = runUnwarp("--camera=" + camera + " --fov=220 --save-maps=" + maps +
                                    " --view=perspective:yaw=20,pitch=40,roll=5,fov=70,size=64x48"
                                    " --view=panorama:elev=-40..10,size=128x32,yaw=15");
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string path = tempPath("m_0_perspective.yml.gz");
    std::ifstream file(path, std::ios::binary);
    ASSERT_TRUE(file.good()) << path;
    unsigned char magic[2] = {0, 0};
    file.read(reinterpret_cast<char*>(magic), 2);
    EXPECT_EQ(magic[0], 0x1f);
    EXPECT_EQ(magic[1], 0x8b);
    const Maps perspective = readMapFile(path);
    const Maps expected = perspectiveMaps(20, 40, 5, 70, cv::Size(64, 48), 220);
    EXPECT_EQ(maxDifference(perspective.x, expected.x), 0);
    EXPECT_EQ(maxDifference(perspective.y, expected.y), 0);
    EXPECT_TRUE(exists(tempPath("m_1_panorama.yml.gz")));
}

/// The ffmpeg maps of the view perspective:pitch=80,fov=120,size=100x70 with --fov=200.
struct FfmpegMaps
{
    cv::Mat x, y;  // CV_16UC1 as read back
    Maps exact;
};

FfmpegMaps writeFfmpegMaps(const std::string& camera, const std::string& prefix)
{
    const SampleRun run = runUnwarp("--camera=" + camera + " --fov=200 --save-ffmpeg-maps=" + prefix +
                                    " --view=perspective:pitch=80,fov=120,size=100x70");
    EXPECT_EQ(run.status, 0) << run.err;
    return {cv::imread(prefix + "_xmap.pgm", cv::IMREAD_UNCHANGED),
            cv::imread(prefix + "_ymap.pgm", cv::IMREAD_UNCHANGED),
            perspectiveMaps(0, 80, 0, 120, cv::Size(100, 70), 200)};
}

TEST(OmniparaUnwarpSample, FfmpegMapsHoldTheNearestPixelOrAValueBeyondTheSource)
{
    const std::string prefix = tempPath("ff");
    const FfmpegMaps maps = writeFfmpegMaps(writeTestCamera(), prefix);
    // 16-bit binary PGM, the format of ffmpeg's remap filter.
    EXPECT_EQ(slurp(prefix + "_xmap.pgm").substr(0, 16), "P5\n100 70\n65535\n");
    ASSERT_EQ(maps.x.type(), CV_16UC1);
    ASSERT_EQ(maps.y.type(), CV_16UC1);
    ASSERT_EQ(maps.x.size(), cv::Size(100, 70));
    ASSERT_EQ(maps.y.size(), cv::Size(100, 70));
    int inside = 0, outside = 0;
    for (int v = 0; v < 70; ++v)
        for (int u = 0; u < 100; ++u)
        {
            const int x = cvRound(maps.exact.x.at<float>(v, u)), y = cvRound(maps.exact.y.at<float>(v, u));
            const int fx = maps.x.at<ushort>(v, u), fy = maps.y.at<ushort>(v, u);
            if (x >= 0 && y >= 0 && x < kSrcSize.width && y < kSrcSize.height)
            {
                ++inside;
                EXPECT_EQ(fx, x) << u << "," << v;
                EXPECT_EQ(fy, y) << u << "," << v;
            }
            else
            {
                ++outside;
                EXPECT_TRUE(fx >= kSrcSize.width || fy >= kSrcSize.height) << u << "," << v;
            }
        }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 100);  // the view goes past the image and the 200-degree rim
}

TEST(OmniparaUnwarpSample, FfmpegRemapFilterTakesTheMaps)
{
    if (std::system("ffmpeg -version >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "ffmpeg is not installed";
    const std::string prefix = tempPath("ff"), src = tempPath("gray.png"), out = tempPath("ffout.png");
    const FfmpegMaps maps = writeFfmpegMaps(writeTestCamera(), prefix);
    const cv::Mat gray = pattern(3, CV_8UC1);
    ASSERT_TRUE(cv::imwrite(src, gray));
    const std::string command = "ffmpeg -v error -nostdin -y -i " + src + " -i " + prefix +
                                "_xmap.pgm -i " + prefix + "_ymap.pgm -lavfi "
                                "'[0:v][1:v][2:v]remap=format=gray' -frames:v 1 " + out;
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const cv::Mat result = cv::imread(out, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(result.size(), cv::Size(100, 70));
    ASSERT_EQ(result.type(), CV_8UC1);
    // Inside the source: the pixel the maps name. Beyond it: ffmpeg's fill color, black, which
    // it writes as 16 in gray (the black of limited-range video).
    int inside = 0, outside = 0;
    for (int v = 0; v < 70; ++v)
        for (int u = 0; u < 100; ++u)
        {
            const int x = maps.x.at<ushort>(v, u), y = maps.y.at<ushort>(v, u);
            if (x < gray.cols && y < gray.rows)
            {
                ++inside;
                EXPECT_EQ(result.at<uchar>(v, u), gray.at<uchar>(y, x)) << u << "," << v;
            }
            else
            {
                ++outside;
                EXPECT_LE(result.at<uchar>(v, u), 16) << u << "," << v;
            }
        }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 100);
}

TEST(OmniparaUnwarpSample, FailsWithOneLineOnBadInput)
{
    const std::string camera = writeTestCamera(), src = tempPath("src.png");
    ASSERT_TRUE(cv::imwrite(src, pattern(2)));
    const std::string video = writeTestVideo("in.avi", 2);
    const std::string out = tempPath("never.png");
    const std::string base = "--camera=" + camera + " --input=" + src + " --output=" + out;

    expectOneLineError(runUnwarp(base + " --view=fisheye:size=64x64"), "unknown kind 'fisheye'");
    expectOneLineError(runUnwarp(base + " --view=perspective:size=64x"), "bad size '64x'");
    expectOneLineError(runUnwarp(base + " --view=perspective:size=0x48"), "bad size '0x48'");
    expectOneLineError(runUnwarp(base + " --view=perspective:zoom=2"), "unknown key 'zoom'");
    expectOneLineError(runUnwarp(base + " --view=panorama:pitch=10"), "unknown key 'pitch'");
    expectOneLineError(runUnwarp(base + " --view=perspective:yaw=abc"), "bad value 'abc' for yaw");
    expectOneLineError(runUnwarp(base + " --view=panorama:elev=10..-10"), "elev");
    expectOneLineError(runUnwarp(base), "--view");
    expectOneLineError(runUnwarp(base + " --view=perspective --fov=0"), "--fov");
    expectOneLineError(runUnwarp(base + " --view=perspective --yaw=3"), "unknown option '--yaw=3'");

    const std::string view = " --view=perspective:size=64x48";
    expectOneLineError(runUnwarp("--camera=/nonexistent/camera.yml --input=" + src + " --output=" +
                                 out + view), "/nonexistent/camera.yml");
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=/nonexistent/in.avi --output=" +
                                 out + view), "cannot read /nonexistent/in.avi");
    const std::string garbage = tempPath("garbage.avi");
    std::ofstream(garbage) << std::string(4000, 'x');
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=" + garbage + " --output=" +
                                 tempPath("out.avi") + view), "cannot read " + garbage);
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=" + src +
                                 " --output=/nonexistent/dir/out.png" + view),
                       "cannot write /nonexistent/dir/out.png");
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=" + video +
                                 " --output=/nonexistent/dir/out.avi" + view),
                       "cannot write /nonexistent/dir/out.avi");
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=" + video + " --output=" +
                                 tempPath("out.xyz") + view), "unsupported video extension");
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=" + video + " --output=" + out + view),
                       "a video input needs a video output");
    EXPECT_FALSE(exists(out));

    // The camera is for 160x120 images.
    const std::string wrongSize = tempPath("wrong_size.png");
    ASSERT_TRUE(cv::imwrite(wrongSize, cv::Mat(50, 60, CV_8UC3, cv::Scalar::all(9))));
    expectOneLineError(runUnwarp("--camera=" + camera + " --input=" + wrongSize + " --output=" +
                                 out + view), "160x120");
}

TEST(OmniparaUnwarpSample, TruncatedVideoKeepsTheFramesBeforeTheBreak)
{
    const std::string camera = writeTestCamera(), whole = writeTestVideo("whole.avi", 20);
    const std::string cut = tempPath("cut.avi");
    const std::string bytes = slurp(whole);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const std::vector<cv::Mat> in = readFrames(cut);
    ASSERT_GT(in.size(), 3u);
    ASSERT_LT(in.size(), 20u);

    const std::string sequence = tempPath("frame_%03d.png");
    const SampleRun run = runUnwarp("--camera=" + camera + " --input=" + cut +
                                    " --view=perspective:pitch=50,size=64x48 --output=" + sequence);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");
    const std::vector<cv::Mat> out = readSequence(sequence);
    ASSERT_EQ(out.size(), in.size());
    const Maps maps = perspectiveMaps(0, 50, 0, 90, cv::Size(64, 48));
    for (size_t k = 0; k < in.size(); ++k)
        EXPECT_LE(maxDifference(out[k], remapped(in[k], maps)), 1) << "frame " << k;
    EXPECT_NE(run.out.find("ended after " + std::to_string(in.size()) + " of the 20 frames"),
              std::string::npos) << run.out;
}

TEST(OmniparaUnwarpSample, FrameThatFailsToDecodeIsSkippedAndCounted)
{
    const std::string camera = writeTestCamera(), whole = writeTestVideo("whole.avi", 20);
    // Zero the JPEG of frame 10, leaving the AVI chunk headers around it.
    std::string bytes = slurp(whole);
    std::vector<size_t> starts;  // JPEG start-of-image markers
    for (size_t p = bytes.find("\xFF\xD8\xFF"); p != std::string::npos; p = bytes.find("\xFF\xD8\xFF", p + 1))
        starts.push_back(p);
    ASSERT_EQ(starts.size(), 20u);
    std::fill(bytes.begin() + starts[10], bytes.begin() + starts[11] - 16, '\0');
    const std::string broken = tempPath("broken.avi");
    std::ofstream(broken, std::ios::binary) << bytes;

    // What a reader gets from the broken file: reads that fail between frames that decode.
    int decoded = 0, failedBetween = 0, pending = 0;
    {
        cv::VideoCapture capture(broken);
        cv::Mat frame;
        for (int i = 0; i < 40; ++i)
            if (capture.read(frame))
            {
                ++decoded;
                failedBetween += pending;
                pending = 0;
            }
            else
                ++pending;
    }
    ASSERT_GE(failedBetween, 1) << "the damage did not make a frame fail to decode";

    const std::string sequence = tempPath("frame_%03d.png");
    const SampleRun run = runUnwarp("--camera=" + camera + " --input=" + broken +
                                    " --view=perspective:size=32x24 --output=" + sequence);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");  // FFmpeg's own complaints stay quiet
    EXPECT_EQ(readSequence(sequence).size(), static_cast<size_t>(decoded));
    EXPECT_NE(run.out.find("skipped " + std::to_string(failedBetween) + " frame"), std::string::npos)
            << run.out;
}

TEST(OmniparaUnwarpSample, InterruptClosesTheOutputCleanly)
{
    // Long enough that it cannot finish before the interrupt: 2000 frames to a large view.
    const std::string camera = tempPath("camera.yml");
    op::writeCameraFile(camera, op::composeCameraMatrix(12, cv::Point2d(31.5, 23.5)), cv::Size(64, 48));
    const std::string input = writeTestVideo("long.avi", 2000, cv::Size(64, 48));
    const std::string out = tempPath("out.avi"), err = tempPath("stderr.txt");
    const std::string command = "exec " + unwarpCommand("--camera=" + camera + " --input=" + input +
                                " --view=perspective:pitch=60,size=1280x960 --output=" + out) +
                                " >/dev/null 2>" + err + " </dev/null";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0)
    {
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // Interrupt once frames are being written, not after a fixed time: under ctest -j on a
    // loaded machine the maps can take more than a second. The video grows in a temporary file
    // beside the output (samples/sample_utils.hpp, temporaryPathFor) until it closes.
    const std::string partial = out.substr(0, out.rfind('/')) + "/.out.partial" +
                                std::to_string(pid) + ".avi";
    struct stat info;
    for (int waited = 0; waited < 600 && !(::stat(partial.c_str(), &info) == 0 &&
                                           info.st_size > 100000); ++waited)
        ::usleep(100000);
    ::kill(pid, SIGINT);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    // Killed by the signal, it would not have exited at all.
    ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
    const SampleRun run = {WEXITSTATUS(status), "", slurp(err)};
    EXPECT_EQ(run.status, 130);
    expectOneLineError(run, "interrupted after");
    const std::vector<cv::Mat> frames = readFrames(out);
    EXPECT_GE(frames.size(), 1u);
    EXPECT_LT(frames.size(), 2000u);
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.back().size(), cv::Size(1280, 960));
    std::remove(input.c_str());
    std::remove(out.c_str());
}

TEST(OmniparaUnwarpSample, ProgressOnlyOnATerminal)
{
    if (std::system("script --version >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "script (util-linux) is not installed";
    const std::string camera = writeTestCamera(), input = writeTestVideo("in.avi", 5);
    const std::string args = "--camera=" + camera + " --input=" + input +
                             " --view=perspective:size=32x24 --output=" + tempPath("out.avi");
    const SampleRun plain = runUnwarp(args);
    ASSERT_EQ(plain.status, 0) << plain.err;
    EXPECT_EQ(plain.err, "");
    EXPECT_EQ(plain.out.find("fps"), std::string::npos) << plain.out;
    // Under script(1) stderr is a terminal; the transcript comes out on script's stdout.
    const SampleRun tty = runCommand("script -qec '" + unwarpCommand(args) + "' /dev/null");
    ASSERT_EQ(tty.status, 0) << tty.out;
    EXPECT_NE(tty.out.find("frame 1/5"), std::string::npos) << tty.out;
    EXPECT_NE(tty.out.find("fps"), std::string::npos) << tty.out;
}

TEST(OmniparaUnwarpSample, BundledVideoGivesThePerspectiveAndPanoramaOfTheReadme)
{
    const std::string data = OMNIPARA_DATA_DIR;
    cv::Mat K;
    cv::Size size;
    op::readCameraFile(data + "/demo_video_camera.yml", K, size);
    EXPECT_EQ(size, cv::Size(512, 512));
    const std::string out = tempPath("demo.avi");
    const SampleRun run = runUnwarp("--camera=" + data + "/demo_video_camera.yml --input=" + data +
                                    "/demo_video.mp4 --view=perspective:pitch=60,fov=90,size=640x480"
                                    " --view=panorama:elev=-60..20,size=1024x256 --output=" + out);
    ASSERT_EQ(run.status, 0) << run.err;
    const std::vector<cv::Mat> perspective = readFrames(tempPath("demo_0_perspective.avi"));
    const std::vector<cv::Mat> panorama = readFrames(tempPath("demo_1_panorama.avi"));
    ASSERT_EQ(perspective.size(), 100u);
    ASSERT_EQ(panorama.size(), 100u);
    EXPECT_EQ(perspective[0].size(), cv::Size(640, 480));
    EXPECT_EQ(panorama[0].size(), cv::Size(1024, 256));
    // The video is a mirror image of its scene, as a real device's: the panorama shows the
    // scene's blocks on the horizon in the order of their azimuths (omnipara_synth_video), the
    // red one at -165 degrees (column 43), the cyan one at +15 (column 555). Mirrored, the red
    // one would be at +165.
    auto meanColumn = [&](bool (*is)(const cv::Vec3b&)) {
        double sum = 0;
        int count = 0;
        for (int u = 0; u < panorama[0].cols; ++u)
            if (is(panorama[0].at<cv::Vec3b>(38, u)))  // 3 degrees above the horizon
                sum += u, ++count;
        return count > 10 ? sum / count : -1.0;
    };
    const double red = meanColumn([](const cv::Vec3b& p) { return p[2] > 150 && p[1] < 90 && p[0] < 90; });
    const double cyan = meanColumn([](const cv::Vec3b& p) { return p[0] > 150 && p[1] > 150 && p[2] < 90; });
    EXPECT_NEAR(red, 43, 15);
    EXPECT_NEAR(cyan, 555, 15);
    std::remove(tempPath("demo_0_perspective.avi").c_str());
    std::remove(tempPath("demo_1_panorama.avi").c_str());
}

}  // namespace
