// The samples when things go wrong around them: unreadable, truncated or foreign input files,
// outputs that cannot be written, a disk that fills up. Each failure gives one clear line on
// stderr and a non-zero exit, overwrites nothing that was there before the run, and keeps the
// frames of a video written before the failure in a closed, readable file.
//
// A full disk is simulated with the file size limit (RLIMIT_FSIZE, `ulimit -f`, SIGXFSZ
// ignored): writes beyond it fail with EFBIG as they fail with ENOSPC on a full disk, and no
// privilege is needed. Each test works in a directory of its own.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/videoio.hpp>

#include "sample_run.hpp"

namespace {

namespace op = cv::omnipara;
namespace fs = std::filesystem;
using omnipara_test::expectOneLineError;
using omnipara_test::SampleRun;
using omnipara_test::slurp;

void spit(const std::string& path, const std::string& bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

/// A directory of this test alone, emptied when the test ends.
class FailureTest : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = ::testing::TempDir() + "/omnipara_failures_" + info->name() + "_" +
               std::to_string(::getpid());
        fs::remove_all(dir_);
        fs::create_directories(dir_ + "/run");
    }
    void TearDown() override
    {
        if (!HasFailure())
            fs::remove_all(dir_);
    }

    /// A path in the directory where the samples write (and nothing else does).
    std::string path(const std::string& name) const { return dir_ + "/run/" + name; }

    /// The names in that directory.
    std::set<std::string> written() const
    {
        std::set<std::string> names;
        for (const fs::directory_entry& e : fs::directory_iterator(dir_ + "/run"))
            names.insert(e.path().filename().string());
        return names;
    }

    /// Runs a sample from the build's bin/, after `prefix` in the same shell (a ulimit).
    SampleRun run(const std::string& sample, const std::string& args,
                  const std::string& prefix = "") const
    {
        const std::string out = dir_ + "/stdout.txt", err = dir_ + "/stderr.txt";
        const std::string command = prefix + std::string(OMNIPARA_SAMPLES_DIR) + "/" + sample +
                                    " " + args + " >" + out + " 2>" + err + " </dev/null";
        const int status = std::system(command.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    }

    /// The shell prefix of a disk that holds `kib` KiB more per file: the file size limit, in
    /// the 512-byte blocks of sh's ulimit, with SIGXFSZ ignored so that writes fail instead.
    static std::string fullDisk(int kib)
    {
        return "trap '' XFSZ; ulimit -f " + std::to_string(2 * kib) + "; exec ";
    }

    std::string dir_;
};

const cv::Size kSrcSize(160, 120);

cv::Mat pattern(int seed, cv::Size size = kSrcSize)
{
    cv::Mat image(size, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    return image;
}

std::string writeCamera(const std::string& path)
{
    op::writeCameraFile(path, op::composeCameraMatrix(30, cv::Point2d(81.3, 58.7)), kSrcSize);
    return path;
}

void writeVideo(const std::string& path, int frames, cv::Size size = kSrcSize)
{
    cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           25, size);
    ASSERT_TRUE(writer.isOpened()) << path;
    for (int k = 0; k < frames; ++k)
        writer.write(pattern(100 + k, size));
}

int readableFrames(const std::string& path)
{
    cv::VideoCapture capture(path);
    int n = 0;
    cv::Mat frame;
    while (capture.read(frame))
        ++n;
    return n;
}

const char* const kView = " --view=perspective:pitch=50,size=64x48";

// ---------------------------------------------------------------------------------------------
// omnipara_unwarp: input

TEST_F(FailureTest, UnwarpRefusesATruncatedPngInOneLine)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml"), image = dir_ + "/cut.png";
    std::vector<uchar> png;
    cv::imencode(".png", pattern(1), png);
    spit(image, std::string(png.begin(), png.begin() + png.size() / 2));
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                               " --output=" + path("out.png") + kView);
    expectOneLineError(r, "cannot decode the image " + image);  // not libpng's own line
    EXPECT_TRUE(written().empty());
}

TEST_F(FailureTest, UnwarpRefusesATruncatedJpegThatStillDecodes)
{
    // libjpeg decodes the first half and fills the rest with gray: silent garbage unless its
    // warning is heard.
    const std::string camera = writeCamera(dir_ + "/camera.yml"), image = dir_ + "/cut.jpg";
    std::vector<uchar> jpeg;
    cv::imencode(".jpg", pattern(1), jpeg);
    spit(image, std::string(jpeg.begin(), jpeg.begin() + jpeg.size() / 2));
    ASSERT_FALSE(cv::imread(image).empty()) << "this libjpeg refuses the file by itself";
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                               " --output=" + path("out.png") + kView);
    expectOneLineError(r, "cannot decode the image " + image + ": Premature end of JPEG file");
    EXPECT_TRUE(written().empty());
}

TEST_F(FailureTest, UnwarpRefusesAVideoCutInsideItsHeader)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml"), whole = dir_ + "/whole.avi";
    writeVideo(whole, 5);
    const std::string cut = dir_ + "/cut.avi";
    spit(cut, slurp(whole).substr(0, 100));
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --input=" + cut +
                                                  " --output=" + path("out.avi") + kView),
                       "cannot read " + cut);
    spit(cut, "");
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --input=" + cut +
                                                  " --output=" + path("out.avi") + kView),
                       "cannot read " + cut);
    EXPECT_TRUE(written().empty());
}

TEST_F(FailureTest, UnwarpRefusesADirectoryAsInput)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml");
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --input=" + dir_ +
                                                  " --output=" + path("out.avi") + kView),
                       "cannot read " + dir_);
}

TEST_F(FailureTest, UnwarpTakesAnOmnidirCameraFile)
{
    // As cv::omnidir's calibration sample writes it: K, D and xi, no camera_model. Read as a
    // catadioptric camera (the reader's tests compare the values).
    const std::string camera = dir_ + "/omnidir.yml", image = dir_ + "/in.png";
    {
        cv::FileStorage fs(camera, cv::FileStorage::WRITE);
        fs << "calibration_time" << "today" << "image_width" << 160 << "image_height" << 120;
        fs << "camera_matrix" << cv::Mat(op::composeCameraMatrix(30, cv::Point2d(80, 60)));
        fs << "D" << cv::Mat::zeros(1, 4, CV_64F) << "xi" << 1.3;
    }
    ASSERT_TRUE(cv::imwrite(image, pattern(2)));
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                                   " --output=" + path("out.png") + kView);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_FALSE(cv::imread(path("out.png")).empty());
}

TEST_F(FailureTest, UnwarpRefusesAPinholeCameraFile)
{
    // As OpenCV's calibration sample writes a pinhole camera.
    const std::string camera = dir_ + "/pinhole.yml", image = dir_ + "/in.png";
    {
        cv::FileStorage fs(camera, cv::FileStorage::WRITE);
        fs << "image_width" << 160 << "image_height" << 120;
        fs << "camera_matrix" << cv::Mat(cv::Matx33d(200, 0, 80, 0, 200, 60, 0, 0, 1));
        fs << "distortion_coefficients" << cv::Mat::zeros(5, 1, CV_64F);
    }
    ASSERT_TRUE(cv::imwrite(image, pattern(2)));
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                                  " --output=" + path("out.png") + kView),
                       "`distortion_coefficients` must hold 4 values, cv::omnidir's");
}

TEST_F(FailureTest, UnwarpRefusesAParacatadioptricFileWithANegativeXi)
{
    // xi != 1 is a camera omnipara_unwarp handles (CameraFileWithDistortionAndXiUnwarpsThroughThem
    // in test_unwarp_sample.cpp); a negative xi is no camera.
    const std::string camera = writeCamera(dir_ + "/camera.yml"), image = dir_ + "/in.png";
    std::string text = slurp(camera);
    const size_t at = text.find("xi: 1.");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 6, "xi: -1.");
    spit(camera, text);
    ASSERT_TRUE(cv::imwrite(image, pattern(2)));
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                                  " --output=" + path("out.png") + kView),
                       "`xi` must be finite and >= 0");
}

// ---------------------------------------------------------------------------------------------
// omnipara_unwarp: output

TEST_F(FailureTest, UnwarpImageOnAFullDiskLeavesTheOldOutputAndNoTemporaryFile)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml"), image = dir_ + "/in.png";
    ASSERT_TRUE(cv::imwrite(image, pattern(3)));
    const std::string out = path("out.png");
    spit(out, "what was there before");
    // A 256x192 PNG of noise is far more than 2 KiB.
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                               " --output=" + out +
                                               " --view=perspective:size=256x192",
                            fullDisk(2));
    expectOneLineError(r, "cannot write " + out + ": File too large");
    EXPECT_TRUE(slurp(out) == "what was there before") << "overwritten";
    EXPECT_EQ(written(), std::set<std::string>{"out.png"});
}

TEST_F(FailureTest, UnwarpImageReplacesTheOldOutputOnSuccess)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml"), image = dir_ + "/in.png";
    ASSERT_TRUE(cv::imwrite(image, pattern(3)));
    const std::string out = path("out.png");
    spit(out, "what was there before");
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                               " --output=" + out + kView);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(cv::imread(out).size(), cv::Size(64, 48));
    EXPECT_EQ(written(), std::set<std::string>{"out.png"});
}

TEST_F(FailureTest, UnwarpVideoOnAFullDiskLeavesTheOldOutput)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml"), input = dir_ + "/in.avi";
    writeVideo(input, 30);
    const std::string out = path("out.avi");
    spit(out, "what was there before");
    // 30 frames of 256x192 noise in Motion JPEG do not fit in 64 KiB.
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + input +
                                               " --output=" + out +
                                               " --view=perspective:size=256x192",
                            fullDisk(64));
    expectOneLineError(r, "cannot write " + out +
                                  ": the video file is incomplete (disk full?) after 30 frames");
    EXPECT_TRUE(slurp(out) == "what was there before") << "overwritten";
    // At most the damaged frames that fitted, under a name of their own.
    for (const std::string& name : written())
        EXPECT_TRUE(name == "out.avi" || name == "out.partial.avi") << name;
}

TEST_F(FailureTest, UnwarpFinishesEveryVideoWhenOneDoesNotFit)
{
    // Two views: the small one fits under the limit and is kept, whole, at its output; the
    // large one does not, and its output keeps what was there.
    const std::string camera = writeCamera(dir_ + "/camera.yml"), input = dir_ + "/in.avi";
    writeVideo(input, 20);
    const std::string out = path("out.avi");
    spit(path("out_1_perspective.avi"), "what was there before");
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + input +
                                               " --output=" + out +
                                               " --view=perspective:size=32x24"
                                               " --view=perspective:size=256x192",
                            fullDisk(64));
    expectOneLineError(r, "cannot write " + path("out_1_perspective.avi") +
                                  ": the video file is incomplete");
    EXPECT_TRUE(slurp(path("out_1_perspective.avi")) == "what was there before") << "overwritten";
    cv::VideoCapture small(path("out_0_perspective.avi"));
    EXPECT_EQ(small.get(cv::CAP_PROP_FRAME_COUNT), 20);
    EXPECT_EQ(readableFrames(path("out_0_perspective.avi")), 20);
}

/// Whether this process may mount a tmpfs in a mount namespace of its own (root, unshare).
bool canMountTmpfs()
{
    return ::geteuid() == 0 &&
           std::system("unshare -m sh -c 'mount -t tmpfs tmpfs /mnt' >/dev/null 2>&1") == 0;
}

TEST_F(FailureTest, UnwarpVideoOnARealFullDiskKeepsWhatFittedAndTheOldOutput)
{
    if (!canMountTmpfs())
        GTEST_SKIP() << "needs root and unshare to mount a small tmpfs";
    const std::string camera = writeCamera(dir_ + "/camera.yml"), input = dir_ + "/in.avi";
    writeVideo(input, 40);
    fs::create_directories(dir_ + "/copy");
    // A 256 KiB disk holding an old output; the run, then a copy of what is left on it.
    const std::string disk = dir_ + "/run";
    const std::string script =
            "mount -t tmpfs -o size=256k tmpfs " + disk + " && echo old >" + disk + "/out.avi && " +
            std::string(OMNIPARA_SAMPLES_DIR) + "/omnipara_unwarp --camera=" + camera +
            " --input=" + input + " --output=" + disk + "/out.avi --view=perspective:size=256x192" +
            " >" + dir_ + "/stdout.txt 2>" + dir_ + "/stderr.txt </dev/null; echo \\$? >" + dir_ +
            "/status.txt; ls -A " + disk + " >" + dir_ + "/listing.txt; cp -a " + disk + "/. " +
            dir_ + "/copy/";
    ASSERT_EQ(std::system(("unshare -m sh -c \"" + script + "\"").c_str()), 0);
    const SampleRun r = {std::stoi(slurp(dir_ + "/status.txt")), "", slurp(dir_ + "/stderr.txt")};
    expectOneLineError(r, "cannot write " + disk + "/out.avi: the video file is incomplete");
    EXPECT_NE(r.err.find("what fitted in the file is in " + disk + "/out.partial.avi"),
              std::string::npos) << r.err;
    EXPECT_TRUE(slurp(dir_ + "/copy/out.avi") == "old\n") << "overwritten";
    EXPECT_EQ(slurp(dir_ + "/listing.txt"), "out.avi\nout.partial.avi\n");
    EXPECT_GE(readableFrames(dir_ + "/copy/out.partial.avi"), 1);
}

TEST_F(FailureTest, UnwarpImageSequenceOnARealFullDiskKeepsTheFramesWritten)
{
    if (!canMountTmpfs())
        GTEST_SKIP() << "needs root and unshare to mount a small tmpfs";
    const std::string camera = writeCamera(dir_ + "/camera.yml"), input = dir_ + "/in.avi";
    writeVideo(input, 40);
    fs::create_directories(dir_ + "/copy");
    const std::string disk = dir_ + "/run";
    // 128x96 PNGs of the smooth unwarped noise: a few fit in 256 KiB, not 40.
    const std::string script =
            "mount -t tmpfs -o size=256k tmpfs " + disk + " && " +
            std::string(OMNIPARA_SAMPLES_DIR) + "/omnipara_unwarp --camera=" + camera +
            " --input=" + input + " --output=" + disk + "/f_%03d.png" +
            " --view=perspective:size=128x96 >" + dir_ + "/stdout.txt 2>" + dir_ +
            "/stderr.txt </dev/null; echo \\$? >" + dir_ + "/status.txt; cp -a " + disk + "/. " +
            dir_ + "/copy/";
    ASSERT_EQ(std::system(("unshare -m sh -c \"" + script + "\"").c_str()), 0);
    const SampleRun r = {std::stoi(slurp(dir_ + "/status.txt")), "", slurp(dir_ + "/stderr.txt")};
    expectOneLineError(r, "No space left on device");
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir_ + "/copy"))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    ASSERT_GE(names.size(), 1u);
    ASSERT_LT(names.size(), 40u);
    // Frames 0 .. n-1, each whole, and no temporary file; the message counts them.
    for (size_t k = 0; k < names.size(); ++k)
    {
        EXPECT_EQ(names[k], cv::format("f_%03d.png", static_cast<int>(k)));
        EXPECT_EQ(cv::imread(dir_ + "/copy/" + names[k]).size(), cv::Size(128, 96)) << names[k];
    }
    EXPECT_NE(r.err.find(cv::format("; %d frames written to", static_cast<int>(names.size()))),
              std::string::npos) << r.err;
}

TEST_F(FailureTest, UnwarpVideoReplacesTheOldOutputOnSuccessAndLeavesNoTemporaryFile)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml"), input = dir_ + "/in.avi";
    writeVideo(input, 7);
    const std::string out = path("out.avi");
    spit(out, "what was there before");
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + input +
                                               " --output=" + out + kView);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(readableFrames(out), 7);
    EXPECT_EQ(written(), std::set<std::string>{"out.avi"});
}

TEST_F(FailureTest, UnwarpMapsOnAFullDiskLeaveTheOldFiles)
{
    const std::string camera = writeCamera(dir_ + "/camera.yml");
    const std::string maps = path("maps.yml"), prefix = path("ff");
    spit(maps, "old maps");
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --save-maps=" + maps + kView,
                           fullDisk(4)),
                       "cannot write " + maps + ": File too large");
    EXPECT_TRUE(slurp(maps) == "old maps") << "overwritten";
    spit(prefix + "_xmap.pgm", "old x map");
    expectOneLineError(run("omnipara_unwarp", "--camera=" + camera + " --save-ffmpeg-maps=" +
                                                  prefix + " --view=perspective:size=256x192",
                           fullDisk(4)),
                       "cannot write " + prefix + "_xmap.pgm: File too large");
    EXPECT_TRUE(slurp(prefix + "_xmap.pgm") == "old x map") << "overwritten";
    EXPECT_EQ(written(), (std::set<std::string>{"maps.yml", "ff_xmap.pgm"}));
}

TEST_F(FailureTest, UnwarpRefusesAReadOnlyDirectory)
{
    if (::geteuid() == 0)
        GTEST_SKIP() << "root writes into read-only directories";
    const std::string camera = writeCamera(dir_ + "/camera.yml"), image = dir_ + "/in.png";
    ASSERT_TRUE(cv::imwrite(image, pattern(2)));
    ::chmod((dir_ + "/run").c_str(), 0555);
    const SampleRun r = run("omnipara_unwarp", "--camera=" + camera + " --input=" + image +
                                               " --output=" + path("out.png") + kView);
    ::chmod((dir_ + "/run").c_str(), 0755);
    expectOneLineError(r, "cannot write " + path("out.png") + ": Permission denied");
}

// ---------------------------------------------------------------------------------------------
// omnipara_calibrate and omnipara_simulate

TEST_F(FailureTest, CalibrateOnAFullDiskLeavesTheOldCameraFile)
{
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = path("camera.yml");
    spit(camera, "the old camera");
    // The camera file is about 1 KiB: 512 bytes do not hold it.
    const SampleRun r = run("omnipara_calibrate", "--points=" + points + " --output=" + camera,
                            "trap '' XFSZ; ulimit -f 1; exec ");
    expectOneLineError(r, "writeCameraFile: cannot write " + camera + ": File too large");
    EXPECT_TRUE(slurp(camera) == "the old camera") << "overwritten";
    EXPECT_EQ(written(), std::set<std::string>{"camera.yml"});
}

TEST_F(FailureTest, CalibrateIntoAMissingDirectoryFailsInOneLine)
{
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = path("missing/camera.yml");
    expectOneLineError(run("omnipara_calibrate", "--points=" + points + " --output=" + camera),
                       "cannot write " + camera + ": No such file or directory");
}

TEST_F(FailureTest, CalibrateReplacesTheOldCameraFileOnSuccess)
{
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string camera = path("camera.json");
    spit(camera, "the old camera");
    const SampleRun r = run("omnipara_calibrate", "--points=" + points + " --output=" + camera);
    ASSERT_EQ(r.status, 0) << r.err;
    cv::Mat K;
    cv::Size size;
    EXPECT_NO_THROW(op::readCameraFile(camera, K, size));
    EXPECT_EQ(slurp(camera).substr(0, 1), "{");  // JSON by the extension, as before
    EXPECT_EQ(written(), std::set<std::string>{"camera.json"});
}

TEST_F(FailureTest, CalibrateWritesThroughASymbolicLinkAndKeepsIt)
{
    // The rename of a whole-file write would replace the link itself.
    const std::string points = std::string(OMNIPARA_DATA_DIR) + "/simulated_lines.yml";
    const std::string target = dir_ + "/target.yml", link = path("camera.yml");
    spit(target, "the old camera");
    fs::create_symlink(target, link);
    const SampleRun r = run("omnipara_calibrate", "--points=" + points + " --output=" + link);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(link));
    cv::Mat K;
    cv::Size size;
    EXPECT_NO_THROW(op::readCameraFile(target, K, size));
    EXPECT_EQ(written(), std::set<std::string>{"camera.yml"});
}

TEST_F(FailureTest, SimulateWritesToStandardOutput)
{
    // A device is written in place, not replaced.
    const SampleRun r = run("omnipara_simulate", "--lines=3 --points-per-line=4 --output=/dev/stdout");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("true_camera_matrix"), std::string::npos) << r.out;
}

TEST_F(FailureTest, SimulateOnAFullDiskLeavesTheOldFile)
{
    const std::string out = path("scene.yml");
    spit(out, "the old scene");
    expectOneLineError(run("omnipara_simulate", "--output=" + out, fullDisk(4)),
                       "cannot write " + out + ": File too large");
    EXPECT_TRUE(slurp(out) == "the old scene") << "overwritten";
    EXPECT_EQ(written(), std::set<std::string>{"scene.yml"});
}

TEST_F(FailureTest, SimulateIntoAMissingDirectoryFailsInOneLine)
{
    const std::string out = path("missing/scene.yml");
    expectOneLineError(run("omnipara_simulate", "--output=" + out),
                       "cannot write " + out + ": No such file or directory");
}

}  // namespace
