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
#include <opencv2/omnipara/detail/file_storage.hpp>
#include <opencv2/omnipara/detail/points_file.hpp>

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

// fuzz_points_file found the first (10 bytes): OpenCV 4.6's XML parser reads through a null
// pointer (SEGV) when an attribute's `=` is followed by nothing but spaces up to the end. The
// others end inside a tag too, in the ways detail::fileStorageHazard must not be fooled by:
// after a valid header, after a `>` inside a quoted value, after a comment holding `<` and `>`.
const char* const kXmlEndingInsideATag[] = {
        "<?xml ero=",
        "<?xml ero= \n",
        "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a b=",
        "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a c=\">\" b=",
        "<?xml version=\"1.0\"?>\n<!-- <a> -->\n<opencv_storage b=",
};

/// The message with which readCameraFile refuses `path` ("no exception" when it reads it).
std::string cameraFileRefusal(const std::string& path)
{
    cv::Mat K;
    cv::Size size;
    try
    {
        op::readCameraFile(path, K, size);
    }
    catch (const cv::Exception& e)
    {
        return e.err;
    }
    return "no exception";
}

/// The message with which the samples' openStorage refuses `path` as a points file.
std::string pointsFileRefusal(const std::string& path)
{
    try
    {
        op::detail::openStorage(path, "points file");
    }
    catch (const std::runtime_error& e)
    {
        return e.what();
    }
    return "no exception";
}

/// Both readers refuse `path` with `reason` before cv::FileStorage sees it.
void expectRefusedBeforeParsing(const std::string& path, const std::string& reason)
{
    EXPECT_EQ(op::detail::fileStorageHazard(path), reason);
    EXPECT_EQ(pointsFileRefusal(path), path + ": cannot parse as YAML, JSON or XML (" + reason + ")");
    const std::string message = cameraFileRefusal(path);
    EXPECT_NE(message.find("cannot parse camera file " + path + " as YAML, JSON or XML: " + reason),
              std::string::npos)
            << message;
}

}  // namespace

TEST(FuzzRegressions, CameraFileThatOpenCVFailsWithLengthErrorThrowsCvException)
{
    const BytesFile file(kLengthErrorYaml);
    const std::string message = cameraFileRefusal(file.path);
    EXPECT_NE(message.find("cannot parse camera file " + file.path), std::string::npos) << message;
}

TEST(FuzzRegressions, PointsFileThatOpenCVFailsWithLengthErrorIsOneLine)
{
    const BytesFile file(kLengthErrorYaml);
    const std::string message = pointsFileRefusal(file.path);
    EXPECT_EQ(message.find(file.path + ": cannot parse as YAML, JSON or XML"), 0u) << message;
}

TEST(FuzzRegressions, TopLevelSequenceIsNamedByBothReaders)
{
    const BytesFile file(kTopLevelSequence);
    EXPECT_EQ(pointsFileRefusal(file.path),
              file.path + ": expected a map of keys at the top level of the points file, got a "
                          "sequence of 1 elements");
    const std::string message = cameraFileRefusal(file.path);
    EXPECT_NE(message.find(file.path + ": expected a map of keys"), std::string::npos) << message;
}

TEST(FuzzRegressions, XmlEndingInsideATagIsRefusedByBothReadersInsteadOfCrashingOpenCV)
{
    for (const char* bytes : kXmlEndingInsideATag)
    {
        SCOPED_TRACE(bytes);
        const BytesFile file(bytes);
        expectRefusedBeforeParsing(file.path, "the XML ends inside a tag");
    }
}

TEST(FuzzRegressions, XmlThatClosesItsTagsIsNotTakenForOneEndingInsideATag)
{
    // Quoted `<` and `>`, a comment with a quote and a tag, YAML and JSON with `<` in them.
    const char* const complete[] = {
            "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a c=\"<\">1</a>\n</opencv_storage>\n",
            "<?xml version=\"1.0\"?>\n<!-- \" <b -->\n<opencv_storage>\n</opencv_storage>\n",
            "%YAML:1.0\n---\na: \"<b c=\"\n",
            "{ \"a\": \"<b c=\" }\n",
    };
    for (const char* bytes : complete)
    {
        SCOPED_TRACE(bytes);
        const BytesFile file(bytes);
        EXPECT_EQ(op::detail::fileStorageHazard(file.path), "");
    }
    const BytesFile valid(complete[0]);
    EXPECT_NO_THROW(op::detail::openStorage(valid.path, "points file"));
}

TEST(FuzzRegressions, NulBytesAreRefusedByBothReadersInsteadOfCrashingOpenCV)
{
    // Both file harnesses found it, seeded with `<?xml ero=`: a header cut by NUL bytes, the
    // tags closed after them. OpenCV 4.6 reads through a null pointer from 64 NULs on (16 it
    // refuses), where the tags alone look complete.
    std::string bytes = "<?xml version=";
    bytes += std::string(64, '\0');
    bytes += "\n<opencv_storage>\n<xi>1.</xi>\n</opencv_storage>\n";
    const BytesFile file(bytes);
    expectRefusedBeforeParsing(file.path, "the file holds a NUL byte");
}

// fuzz_calibrate found it: coordinates near 1e-305, whose squares underflow. The closed form's
// frame (the points at unit RMS spread) had a spread of 0, its points were NaN, and the rank 0
// of their QR decomposition made Eigen offset a null pointer (a report under the sanitizers).
// The closed form is invariant to the scale of the coordinates, down to those and up to those
// whose sum overflows.
TEST(FuzzRegressions, ClosedFormHoldsAtTheEndsOfTheDoubleRange)
{
    op::SimulationParams params;
    params.seed = 3;
    std::vector<cv::Mat> noisy, clean;
    cv::Mat K, normals;
    op::simulateLineImages(params, noisy, K, normals, clean);
    for (double scale : {1e-300, 1e305})
    {
        SCOPED_TRACE(scale);
        std::vector<cv::Mat> scaled;
        for (const cv::Mat& points : clean)
            scaled.push_back(points * scale);
        cv::Mat estimate;
        op::calibrateParacatadioptric(scaled, estimate, op::CALIB_CLOSED_FORM);
        const cv::Mat expected = K.rowRange(0, 2) * scale;
        EXPECT_LE(cv::norm(estimate.rowRange(0, 2), expected, cv::NORM_INF | cv::NORM_RELATIVE),
                  1e-9);
    }
}
