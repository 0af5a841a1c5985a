// The file readers' messages: readCameraFile and the points file of omnipara_calibrate
// (opencv2/omnipara/detail/points_file.hpp) name the file, the entry and what was expected, and
// refuse absurd sizes before allocating them.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>
#include <opencv2/omnipara/detail/points_file.hpp>

namespace {

namespace op = cv::omnipara;

/// A path of this process and test alone (ctest -j runs tests in parallel), removed after.
struct ScratchPath
{
    std::string path;

    explicit ScratchPath(const std::string& extension)
        : path(::testing::TempDir() + "omnipara_readers_" + std::to_string(getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + extension)
    {
        std::remove(path.c_str());
    }
    ~ScratchPath()
    {
        std::remove(path.c_str());  // a file, or an empty directory
    }
};

void writeText(const std::string& path, const std::string& text)
{
    std::ofstream out(path, std::ios::binary);
    out << text;
}

/// The message of the cv::Exception that readCameraFile throws ("" if it does not throw).
std::string cameraFileError(const std::string& path)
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
    return "";
}

/// The message of the std::runtime_error that the points reader throws ("" if none).
std::string pointsFileError(const std::string& path)
{
    try
    {
        const cv::FileStorage fs = op::detail::openStorage(path, "points file");
        op::detail::readLines(fs, path);
        op::detail::readTrueCameraMatrix(fs, path);
    }
    catch (const std::runtime_error& e)
    {
        return e.what();
    }
    return "";
}

const char* const kCameraHead = "%YAML:1.0\n---\ncamera_model: paracatadioptric\n";

/// An OpenCV matrix in YAML, its keys indented by `indent` spaces.
std::string matrixBody(int rows, int cols, const std::string& dt, const std::string& data,
                       int indent)
{
    const std::string pad(indent, ' ');
    return "!!opencv-matrix\n" + pad + "rows: " + std::to_string(rows) + "\n" + pad +
           "cols: " + std::to_string(cols) + "\n" + pad + "dt: " + dt + "\n" + pad + "data: [ " +
           data + " ]\n";
}

/// A top-level key holding a matrix.
std::string matrixYaml(const std::string& key, int rows, int cols, const std::string& dt,
                       const std::string& data)
{
    return key + ": " + matrixBody(rows, cols, dt, data, 3);
}

/// An element of the `lines` sequence holding a matrix.
std::string lineYaml(int rows, int cols, const std::string& dt, const std::string& data)
{
    return "   - " + matrixBody(rows, cols, dt, data, 6);
}

const char* const kK = "300, 0, 320, 0, 300, 240, 0, 0, 1";

}  // namespace

// ---------------------------------------------------------------------------------------------
// readCameraFile

TEST(CameraFileMessages, EmptyFileSaysSoAndNamesIt)
{
    const ScratchPath file(".yml");
    writeText(file.path, "");
    const std::string message = cameraFileError(file.path);
    EXPECT_NE(message.find(file.path), std::string::npos) << message;
    EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

TEST(CameraFileMessages, DirectorySaysSoAndNamesIt)
{
    const ScratchPath dir(".yml");
    ASSERT_EQ(mkdir(dir.path.c_str(), 0700), 0);
    const std::string message = cameraFileError(dir.path);
    rmdir(dir.path.c_str());
    EXPECT_NE(message.find(dir.path), std::string::npos) << message;
    EXPECT_NE(message.find("directory"), std::string::npos) << message;
}

TEST(CameraFileMessages, CameraMatrixOfAnotherTypeNamesTheKey)
{
    const ScratchPath file(".yml");
    writeText(file.path, std::string(kCameraHead) + "camera_matrix: \"300 0 320\"\n");
    const std::string message = cameraFileError(file.path);
    EXPECT_NE(message.find(file.path), std::string::npos) << message;
    EXPECT_NE(message.find("`camera_matrix` to be a matrix"), std::string::npos) << message;
    EXPECT_NE(message.find("got a string"), std::string::npos) << message;
}

TEST(CameraFileMessages, AbsurdMatrixSizeIsRefusedBeforeAllocation)
{
    // 100000 x 100000 doubles would be 80 GB; cv::read allocates before it counts the data.
    const ScratchPath file(".yml");
    writeText(file.path, kCameraHead + matrixYaml("camera_matrix", 100000, 100000, "d", "1, 2, 3"));
    const std::string message = cameraFileError(file.path);
    EXPECT_NE(message.find("`camera_matrix` is 100000x100000 but `data` holds 3 values"),
              std::string::npos)
            << message;
}

TEST(CameraFileMessages, CameraMatrixOfOtherSizeSaysWhatWasExpected)
{
    const ScratchPath file(".json");
    writeText(file.path, "{ \"camera_model\": \"paracatadioptric\", \"camera_matrix\": { "
                         "\"type_id\": \"opencv-matrix\", \"rows\": 2, \"cols\": 2, \"dt\": \"d\", "
                         "\"data\": [ 1, 0, 0, 1 ] } }");
    const std::string message = cameraFileError(file.path);
    EXPECT_NE(message.find(file.path), std::string::npos) << message;
    EXPECT_NE(message.find("expected a 3x3 camera_matrix, got 2x2"), std::string::npos) << message;
}

TEST(CameraFileMessages, IntegerCameraMatrixIsAcceptedAsDouble)
{
    const ScratchPath file(".yml");
    writeText(file.path, kCameraHead + matrixYaml("camera_matrix", 3, 3, "i", kK) +
                                 "image_width: 640\nimage_height: 480\n");
    cv::Mat K;
    cv::Size size;
    ASSERT_NO_THROW(op::readCameraFile(file.path, K, size));
    EXPECT_EQ(K.type(), CV_64F);
    EXPECT_EQ(cv::norm(K, cv::Mat(op::composeCameraMatrix(150, {320, 240})), cv::NORM_INF), 0);
    EXPECT_EQ(size, cv::Size(640, 480));
}

TEST(CameraFileMessages, MultiChannelCameraMatrixIsRefused)
{
    const ScratchPath file(".yml");
    writeText(file.path, kCameraHead + matrixYaml("camera_matrix", 3, 3, "\"3d\"", kK));
    const std::string message = cameraFileError(file.path);
    EXPECT_NE(message.find("`camera_matrix` has dt '3d'"), std::string::npos) << message;
}

TEST(CameraFileMessages, ImageSizeMustBeTwoPositiveIntegers)
{
    const std::string matrix = matrixYaml("camera_matrix", 3, 3, "d", kK);
    for (const char* size : {"image_width: -640\nimage_height: 480\n",
                             "image_width: 640\n", "image_width: 640\nimage_height: abc\n"})
    {
        SCOPED_TRACE(size);
        const ScratchPath file(".yml");
        writeText(file.path, kCameraHead + matrix + size);
        const std::string message = cameraFileError(file.path);
        EXPECT_NE(message.find(file.path), std::string::npos) << message;
        EXPECT_NE(message.find("image_width and image_height"), std::string::npos) << message;
    }
}

TEST(CameraFileMessages, InvalidCameraMatrixNamesTheFile)
{
    const ScratchPath file(".yml");
    writeText(file.path, kCameraHead + matrixYaml("camera_matrix", 3, 3, "d",
                                                  "300, 0, 320, 0, 300, 240, 0, 0, 2"));
    const std::string message = cameraFileError(file.path);
    EXPECT_NE(message.find(file.path), std::string::npos) << message;
    EXPECT_NE(message.find("last row (0, 0, 1)"), std::string::npos) << message;
}

// ---------------------------------------------------------------------------------------------
// The points file of omnipara_calibrate

TEST(PointsFileMessages, StringEntryNamesTheFileAndEntry)
{
    const ScratchPath file(".yml");
    writeText(file.path, "%YAML:1.0\n---\nlines:\n" + lineYaml(3, 2, "d", "1, 2, 3, 4, 5, 6") +
                                 "   - \"abc\"\n");
    const std::string message = pointsFileError(file.path);
    EXPECT_EQ(message.find(file.path + ": `lines` entry 1: expected a matrix"), 0u) << message;
    EXPECT_NE(message.find("got a string"), std::string::npos) << message;
}

TEST(PointsFileMessages, NestedListEntryNamesTheFileAndEntry)
{
    const ScratchPath file(".json");
    writeText(file.path, "{ \"lines\": [ [ 1, 2, [ 3 ] ] ] }");
    const std::string message = pointsFileError(file.path);
    EXPECT_EQ(message.find(file.path + ": `lines` entry 0: expected a matrix"), 0u) << message;
    EXPECT_NE(message.find("got a sequence of 3 elements"), std::string::npos) << message;
}

TEST(PointsFileMessages, EmptyFileAndDirectorySaySo)
{
    const ScratchPath file(".yml");
    writeText(file.path, "");
    std::string message = pointsFileError(file.path);
    EXPECT_EQ(message.find(file.path + ": the file is empty"), 0u) << message;

    const ScratchPath dir(".d");
    ASSERT_EQ(mkdir(dir.path.c_str(), 0700), 0);
    message = pointsFileError(dir.path);
    rmdir(dir.path.c_str());
    EXPECT_EQ(message.find(dir.path + ": is a directory"), 0u) << message;
}

TEST(PointsFileMessages, MissingLinesSaysWhatWasFound)
{
    const ScratchPath file(".yml");
    writeText(file.path, "%YAML:1.0\n---\nlines: 5\n");
    const std::string message = pointsFileError(file.path);
    EXPECT_EQ(message.find(file.path + ": expected a sequence `lines`"), 0u) << message;
    EXPECT_NE(message.find("got an integer"), std::string::npos) << message;
}

TEST(PointsFileMessages, AbsurdSizeIsRefusedBeforeAllocation)
{
    const ScratchPath file(".yml");
    writeText(file.path, "%YAML:1.0\n---\nlines:\n" +
                                 lineYaml(100000, 100000, "d", "1, 2"));
    const std::string message = pointsFileError(file.path);
    EXPECT_NE(message.find("`lines` entry 0: 100000x100000 with 1 channel(s) needs 10000000000 "
                           "values, `data` holds 2"),
              std::string::npos)
            << message;
}

TEST(PointsFileMessages, WrongShapeSaysNx2)
{
    const ScratchPath file(".yml");
    writeText(file.path, "%YAML:1.0\n---\nlines:\n" +
                                 lineYaml(2, 3, "d", "1, 2, 3, 4, 5, 6"));
    const std::string message = pointsFileError(file.path);
    EXPECT_NE(message.find("`lines` entry 0: expected an Nx2 matrix of points (x, y), got 2x3"),
              std::string::npos)
            << message;
}

TEST(PointsFileMessages, TrueCameraMatrixOfOtherSizeIsNamed)
{
    const ScratchPath file(".yml");
    writeText(file.path, "%YAML:1.0\n---\nlines:\n" +
                                 lineYaml(3, 2, "d", "1, 2, 3, 4, 5, 6") +
                                 matrixYaml("true_camera_matrix", 2, 2, "d", "1, 0, 0, 1"));
    const std::string message = pointsFileError(file.path);
    EXPECT_NE(message.find("`true_camera_matrix`: expected a 3x3 matrix, got 2x2"),
              std::string::npos)
            << message;
}

TEST(PointsFileMessages, IntegerAndTwoChannelMatricesAreReadAsDouble)
{
    const ScratchPath file(".yml");
    writeText(file.path, "%YAML:1.0\n---\nlines:\n" +
                                 lineYaml(3, 2, "i", "1, 2, 3, 4, 5, 6") +
                                 lineYaml(3, 1, "\"2f\"", "1, 2, 3, 4, 5, 6"));
    const cv::FileStorage fs = op::detail::openStorage(file.path, "points file");
    const std::vector<cv::Mat> lines = op::detail::readLines(fs, file.path);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].type(), CV_64FC1);
    EXPECT_EQ(lines[1].type(), CV_64FC2);
    EXPECT_EQ(lines[0].at<double>(2, 1), 6.0);
    EXPECT_EQ(lines[1].at<cv::Vec2d>(2)[1], 6.0);
}

TEST(PointsFileMessages, OmniparaCalibratePrintsTheEntryInOneLine)
{
    const ScratchPath file(".yml"), camera(".camera.yml");
    writeText(file.path, "%YAML:1.0\n---\nlines:\n   - [ 1, 2 ]\n");
    const ScratchPath err(".stderr");
    const std::string command = std::string(OMNIPARA_SAMPLES_DIR) +
                                "/omnipara_calibrate --points=" + file.path + " --output=" + camera.path + " 2>" + err.path +
                                " >/dev/null </dev/null";
    EXPECT_NE(std::system(command.c_str()), 0);
    std::ifstream in(err.path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), "omnipara_calibrate: " + file.path +
                                  ": `lines` entry 0: expected a matrix (!!opencv-matrix: rows, "
                                  "cols, dt, data), got a sequence of 2 elements\n");
    std::ifstream written(camera.path);
    EXPECT_FALSE(written.good());
}
