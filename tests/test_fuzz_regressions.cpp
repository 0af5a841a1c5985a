// Inputs that the libFuzzer harnesses of fuzz/ found to crash or to fail without a useful
// message, each kept here as a plain test (the same bytes are in fuzz/corpus/, which the
// sanitizer build also replays).
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>

#include "../samples/points_file.hpp"

namespace {

namespace op = cv::omnipara;

/// A file of this process and test alone holding `bytes`, removed after.
struct BytesFile
{
    std::string path;

    explicit BytesFile(const std::string& bytes)
        : path(::testing::TempDir() + "omnipara_fuzz_" + std::to_string(getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yml")
    {
        std::ofstream(path, std::ios::binary) << bytes;
    }
    ~BytesFile() { std::remove(path.c_str()); }
};

// fuzz_points_file found it: OpenCV 4.6's YAML parser throws std::length_error
// (basic_string::_M_create) on these 26 bytes, which escaped both readers.
const std::string kLengthErrorYaml = "%YAML:1.\n      s:2\n      :";

// fuzz_points_file found it: a sequence at the top level, where fs["key"] asserts isMap().
const std::string kTopLevelSequence = "%YAML:1.\n-";

}  // namespace

TEST(FuzzRegressions, CameraFileThatOpenCVFailsWithLengthErrorThrowsCvException)
{
    const BytesFile file(kLengthErrorYaml);
    cv::Mat K;
    cv::Size size;
    try
    {
        op::readCameraFile(file.path, K, size);
        ADD_FAILURE() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("cannot parse camera file " + file.path), std::string::npos) << e.err;
    }
}

TEST(FuzzRegressions, PointsFileThatOpenCVFailsWithLengthErrorIsOneLine)
{
    const BytesFile file(kLengthErrorYaml);
    try
    {
        omnipara_samples::openStorage(file.path, "points file");
        ADD_FAILURE() << "no exception";
    }
    catch (const std::runtime_error& e)
    {
        EXPECT_EQ(std::string(e.what()).find(file.path + ": cannot parse as YAML, JSON or XML"),
                  0u)
                << e.what();
    }
}

TEST(FuzzRegressions, TopLevelSequenceIsNamedByBothReaders)
{
    const BytesFile file(kTopLevelSequence);
    try
    {
        omnipara_samples::openStorage(file.path, "points file");
        ADD_FAILURE() << "no exception";
    }
    catch (const std::runtime_error& e)
    {
        EXPECT_EQ(std::string(e.what()),
                  file.path + ": expected a map of keys at the top level of the points file, got "
                              "a sequence of 1 elements");
    }
    cv::Mat K;
    cv::Size size;
    try
    {
        op::readCameraFile(file.path, K, size);
        ADD_FAILURE() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find(file.path + ": expected a map of keys"), std::string::npos) << e.err;
    }
}
