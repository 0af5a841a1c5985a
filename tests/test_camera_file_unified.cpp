// Tests of the camera files of the unified model (camera.hpp): writeCameraFile and
// readCameraFile with the lens distortion D and xi, the old forms' behaviour on such files,
// the reader's error paths for the new keys, and a written file used as it is by cv::omnidir
// (projectPoints and initUndistortRectifyMap against ours).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/omnipara/camera.hpp>
#include <opencv2/omnipara/unwarp.hpp>

#include "temp_dir.hpp"

namespace {

namespace op = cv::omnipara;

const cv::Matx33d kK = op::composeCameraMatrix(287.123456789, {311.5, 244.25}, 1.0123, -0.0042);
const cv::Vec4d kD(-0.0612345678901, 0.00812345, 0.0011, -0.00073);
const double kXi = 0.9312345678901;

std::string pathOf(const std::string& name)
{
    return omnipara_test::tempPath(name);
}

/// Runs `fn`, which must throw a cv::Exception whose message holds every one of `parts`.
void expectErrorMentions(const std::function<void()>& fn, const std::vector<std::string>& parts)
{
    try
    {
        fn();
        ADD_FAILURE() << "no exception; expected one that mentions " << parts.front();
    }
    catch (const cv::Exception& e)
    {
        const std::string message = e.what();
        for (const std::string& part : parts)
            EXPECT_NE(message.find(part), std::string::npos)
                    << "message: " << message << "\nlacks: " << part;
    }
}

/// A camera file written by hand with FileStorage, of the ideal camera of kK, with `extra`
/// written after it (the keys under test).
void writeHandMade(const std::string& path, const std::function<void(cv::FileStorage&)>& extra)
{
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "camera_model" << "paracatadioptric";
    fs << "camera_matrix" << cv::Mat(kK);
    extra(fs);
}

}  // namespace

TEST(CameraFileUnified, RoundTripsDistortionAndXiExactly)
{
    for (const char* extension : {".yml", ".json", ".xml", ".yml.gz"})
    {
        SCOPED_TRACE(extension);
        const std::string path = pathOf(std::string("camera") + extension);
        op::writeCameraFile(path, kK, kD, kXi, cv::Size(640, 480), 0.37);
        cv::Mat K, D;
        double xi = 0;
        cv::Size size;
        op::readCameraFile(path, K, D, xi, size);
        ASSERT_EQ(K.type(), CV_64F);
        ASSERT_EQ(D.type(), CV_64F);
        ASSERT_EQ(D.size(), cv::Size(4, 1));
        // FileStorage prints doubles with 17 significant digits, which round-trips exactly.
        EXPECT_EQ(cv::norm(K - cv::Mat(kK), cv::NORM_INF), 0);
        EXPECT_EQ(cv::norm(D - cv::Mat(kD).t(), cv::NORM_INF), 0);
        EXPECT_EQ(xi, kXi);
        EXPECT_EQ(size, cv::Size(640, 480));
    }
}

TEST(CameraFileUnified, HoldsTheKeysOfOmnidirWithTheirValues)
{
    const std::string path = pathOf("camera.yml");
    cv::Mat deviations(10, 1, CV_64F);
    for (int i = 0; i < 10; ++i)
        deviations.at<double>(i) = 0.1 * (i + 1);
    op::writeCameraFile(path, kK, kD, kXi, cv::Size(640, 480), 0.37, deviations);
    cv::FileStorage fs(path, cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    cv::Mat matrix, distortion, sd;
    fs["camera_matrix"] >> matrix;
    fs["distortion_coefficients"] >> distortion;
    fs["std_deviations"] >> sd;
    EXPECT_EQ(cv::norm(matrix - cv::Mat(kK), cv::NORM_INF), 0);
    ASSERT_EQ(distortion.size(), cv::Size(4, 1));  // 1x4, as cv::omnidir::calibrate gives D
    EXPECT_EQ(cv::norm(distortion - cv::Mat(kD).t(), cv::NORM_INF), 0);
    EXPECT_EQ(static_cast<double>(fs["xi"]), kXi);
    EXPECT_EQ(static_cast<double>(fs["rms"]), 0.37);
    ASSERT_EQ(sd.total(), 10u);
    EXPECT_EQ(cv::norm(sd - deviations, cv::NORM_INF), 0);
    EXPECT_EQ(static_cast<std::string>(fs["camera_model"]), "paracatadioptric");
}

TEST(CameraFileUnified, EmptyDistortionWritesZerosAndTheOldFormReadsTheIdealCamera)
{
    const std::string path = pathOf("camera.yml");
    op::writeCameraFile(path, kK, cv::noArray(), 1.0, cv::Size(640, 480));
    cv::Mat K;
    cv::Size size;
    ASSERT_NO_THROW(op::readCameraFile(path, K, size));
    EXPECT_EQ(cv::norm(K - cv::Mat(kK), cv::NORM_INF), 0);
    cv::FileStorage fs(path, cv::FileStorage::READ);
    cv::Mat distortion;
    fs["distortion_coefficients"] >> distortion;
    ASSERT_EQ(distortion.total(), 4u);
    EXPECT_EQ(cv::countNonZero(distortion), 0);
}

TEST(CameraFileUnified, OldWriterGivesTheIdealCameraToTheNewReader)
{
    const std::string path = pathOf("camera.json");
    op::writeCameraFile(path, kK, cv::Size(640, 480), 0.2);
    cv::Mat K, D;
    double xi = -1;
    cv::Size size;
    op::readCameraFile(path, K, D, xi, size);
    EXPECT_EQ(xi, 1.0);
    ASSERT_EQ(D.size(), cv::Size(4, 1));
    EXPECT_EQ(cv::countNonZero(D), 0);
}

TEST(CameraFileUnified, FileWithoutTheKeysIsIdeal)
{
    const std::string path = pathOf("camera.yml");
    writeHandMade(path, [](cv::FileStorage&) {});
    cv::Mat K, D;
    double xi = -1;
    cv::Size size(3, 3);
    op::readCameraFile(path, K, D, xi, size);
    EXPECT_EQ(cv::norm(K - cv::Mat(kK), cv::NORM_INF), 0);
    EXPECT_EQ(xi, 1.0);
    ASSERT_EQ(D.size(), cv::Size(4, 1));
    EXPECT_EQ(cv::countNonZero(D), 0);
    EXPECT_EQ(size, cv::Size());
}

TEST(CameraFileUnified, OldReaderRefusesADistortedOrXiCamera)
{
    // Distortion alone, xi alone, and both: K alone would be another camera.
    struct Case
    {
        cv::Vec4d D;
        double xi;
        const char* expected;
    };
    const Case cases[] = {{cv::Vec4d(-0.06, 0, 0, 0), 1.0, "distortion"},
                          {cv::Vec4d(0, 0, 0, 1e-4), 1.0, "distortion"},
                          {cv::Vec4d(0, 0, 0, 0), 0.95, "xi"},
                          {kD, kXi, "xi"}};
    for (const Case& c : cases)
    {
        const std::string path = pathOf("camera.yml");
        op::writeCameraFile(path, kK, c.D, c.xi, cv::Size(640, 480));
        cv::Mat K;
        cv::Size size;
        expectErrorMentions([&] { op::readCameraFile(path, K, size); },
                            {path, c.expected, "readCameraFile(filename, K, D, xi, imageSize)"});
        // The control: the new form reads the same file.
        cv::Mat D;
        double xi = 0;
        EXPECT_NO_THROW(op::readCameraFile(path, K, D, xi, size));
        EXPECT_EQ(xi, c.xi);
    }
}

TEST(CameraFileUnified, ReadsDistortionWrittenAsASequence)
{
    const std::string path = pathOf("camera.yml");
    writeHandMade(path, [](cv::FileStorage& fs) {
        fs << "xi" << 1;  // an integer is a number too
        fs << "distortion_coefficients" << "[" << -0.05 << 0.01 << 0 << 0.002 << "]";
    });
    cv::Mat K, D;
    double xi = 0;
    cv::Size size;
    op::readCameraFile(path, K, D, xi, size);
    EXPECT_EQ(xi, 1.0);
    EXPECT_EQ(cv::norm(D - cv::Mat(cv::Vec4d(-0.05, 0.01, 0, 0.002)).t(), cv::NORM_INF), 0);
}

TEST(CameraFileUnified, MalformedKeysThrowNamingTheFileAndTheKey)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case
    {
        const char* name;
        std::function<void(cv::FileStorage&)> write;
        const char* key;
    };
    const std::vector<Case> cases = {
            {"three values", [](cv::FileStorage& fs) {
                 fs << "distortion_coefficients" << cv::Mat(cv::Mat(cv::Vec3d(0.1, 0, 0)).t()); },
             "distortion_coefficients"},
            {"five values", [](cv::FileStorage& fs) {
                 fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F); },
             "distortion_coefficients"},
            {"a NaN", [nan](cv::FileStorage& fs) {
                 fs << "distortion_coefficients" << cv::Mat(cv::Mat(cv::Vec4d(0.1, nan, 0, 0)).t()); },
             "distortion_coefficients"},
            {"an Inf in a sequence", [](cv::FileStorage& fs) {
                 fs << "distortion_coefficients" << "[" << 0.1 << HUGE_VAL << 0 << 0 << "]"; },
             "distortion_coefficients"},
            {"a string in a sequence", [](cv::FileStorage& fs) {
                 fs << "distortion_coefficients" << "[" << 0.1 << "k2" << 0 << 0 << "]"; },
             "distortion_coefficients"},
            {"a string", [](cv::FileStorage& fs) { fs << "distortion_coefficients" << "none"; },
             "distortion_coefficients"},
            {"a negative xi", [](cv::FileStorage& fs) { fs << "xi" << -0.5; }, "xi"},
            {"a NaN xi", [nan](cv::FileStorage& fs) { fs << "xi" << nan; }, "xi"},
            {"an infinite xi", [](cv::FileStorage& fs) { fs << "xi" << HUGE_VAL; }, "xi"},
            {"a string xi", [](cv::FileStorage& fs) { fs << "xi" << "one"; }, "xi"},
            {"a 1x2 matrix xi", [](cv::FileStorage& fs) { fs << "xi" << cv::Mat::ones(1, 2, CV_64F); },
             "xi"},
            {"a negative 1x1 matrix xi",
             [](cv::FileStorage& fs) { fs << "xi" << cv::Mat(1, 1, CV_64F, cv::Scalar(-1)); }, "xi"},
    };
    for (const char* extension : {".yml", ".json"})
        for (const Case& c : cases)
        {
            SCOPED_TRACE(std::string(c.name) + extension);
            const std::string path = pathOf(std::string("camera") + extension);
            writeHandMade(path, c.write);
            cv::Mat K, D;
            double xi = 0;
            cv::Size size;
            const std::string key = std::string("`") + c.key + "`";
            expectErrorMentions([&] { op::readCameraFile(path, K, D, xi, size); }, {path, key});
            // The old form refuses it with the same message (it must not read it as ideal).
            expectErrorMentions([&] { op::readCameraFile(path, K, size); }, {path, key});
        }
}

// What a user of cv::omnidir writes with cv::FileStorage from omnidir::calibrate's outputs: K,
// D and xi (a 1x1 matrix, as calibrate returns it) under their own names or under
// camera_matrix and distortion_coefficients, without camera_model: a catadioptric camera.
TEST(CameraFileUnified, ReadsTheFilesOfOmnidirUsers)
{
    const cv::Mat xiMatrix(1, 1, CV_64F, cv::Scalar(kXi));
    const std::vector<std::pair<std::string, std::function<void(cv::FileStorage&)>>> forms = {
            {"K, D, xi 1x1", [&](cv::FileStorage& fs) {
                 fs << "K" << cv::Mat(kK) << "D" << cv::Mat(kD).t() << "xi" << xiMatrix;
             }},
            {"camera_matrix, distortion_coefficients, xi", [&](cv::FileStorage& fs) {
                 fs << "camera_matrix" << cv::Mat(kK) << "distortion_coefficients"
                    << cv::Mat(kD) << "xi" << kXi;
             }},
            {"K, D, camera_model", [&](cv::FileStorage& fs) {
                 fs << "camera_model" << "paracatadioptric" << "K" << cv::Mat(kK) << "D"
                    << cv::Mat(kD) << "xi" << xiMatrix;
             }}};
    for (const auto& form : forms)
    {
        SCOPED_TRACE(form.first);
        const std::string path = pathOf("omnidir.yml");
        {
            cv::FileStorage fs(path, cv::FileStorage::WRITE);
            form.second(fs);
        }
        cv::Mat K, D;
        double xi = 0;
        cv::Size size;
        op::readCameraFile(path, K, D, xi, size);
        EXPECT_EQ(cv::norm(K, cv::Mat(kK), cv::NORM_INF), 0);
        EXPECT_EQ(cv::norm(D.reshape(1, 4), cv::Mat(kD), cv::NORM_INF), 0);
        EXPECT_EQ(xi, kXi);
        EXPECT_EQ(size, cv::Size());
        std::remove(path.c_str());
    }
}

// What the reader cannot take it says in one line, with what it expected.
TEST(CameraFileUnified, RefusesOtherModelsAndAmbiguousKeysSayingWhatItExpected)
{
    cv::Mat K, D;
    double xi = 0;
    cv::Size size;
    const std::string path = pathOf("other.yml");
    auto write = [&](const std::function<void(cv::FileStorage&)>& keys) {
        cv::FileStorage fs(path, cv::FileStorage::WRITE);
        keys(fs);
    };
    auto read = [&] { op::readCameraFile(path, K, D, xi, size); };
    write([](cv::FileStorage& fs) { fs << "camera_model" << "fisheye" << "K" << cv::Mat(kK); });
    expectErrorMentions(read, {path, "camera_model: fisheye", "expected paracatadioptric"});
    write([](cv::FileStorage& fs) {
        fs << "K" << cv::Mat(kK) << "camera_matrix" << cv::Mat(kK);
    });
    expectErrorMentions(read, {path, "both `camera_matrix` and `K`"});
    write([](cv::FileStorage& fs) { fs << "f" << 300.0 << "xi" << 1.0; });
    expectErrorMentions(read, {path, "no camera matrix", "`camera_matrix` or `K`"});
    // A pinhole camera's file, as OpenCV's calibration sample writes it: 5 coefficients.
    write([](cv::FileStorage& fs) {
        fs << "camera_matrix" << cv::Mat(kK) << "distortion_coefficients"
           << cv::Mat::zeros(5, 1, CV_64F);
    });
    expectErrorMentions(read, {path, "`distortion_coefficients` must hold 4 values", "got 5"});
    std::remove(path.c_str());
}

TEST(CameraFileUnified, WriterRejectsBadDistortionXiAndDeviations)
{
    const std::string path = pathOf("camera.yml");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expectErrorMentions([&] { op::writeCameraFile(path, kK, cv::Mat::zeros(1, 5, CV_64F), 1.0); },
                        {"D"});
    expectErrorMentions([&] { op::writeCameraFile(path, kK, cv::Vec4d(nan, 0, 0, 0), 1.0); },
                        {"NaN"});
    expectErrorMentions([&] { op::writeCameraFile(path, kK, kD, -1.0); }, {"xi"});
    expectErrorMentions([&] { op::writeCameraFile(path, kK, kD, nan); }, {"xi"});
    expectErrorMentions([&] { op::writeCameraFile(path, kK, kD, kXi, cv::Size(), -1,
                                                  cv::Mat::ones(6, 1, CV_64F)); },
                        {"stdDeviations", "got 6"});
    expectErrorMentions([&] { op::writeCameraFile(path, kK, cv::Size(), -1,
                                                  cv::Mat::ones(9, 1, CV_64F)); },
                        {"stdDeviations", "got 9"});
    // Nothing was written by the failed calls.
    EXPECT_FALSE(std::ifstream(path).good());
    // Float D in a column is taken as well.
    op::writeCameraFile(path, kK, cv::Mat(cv::Vec4f(-0.05f, 0.01f, 0, 0)), 1.0);
    cv::Mat K, D;
    double xi = 0;
    cv::Size size;
    op::readCameraFile(path, K, D, xi, size);
    EXPECT_EQ(D.at<double>(0), static_cast<double>(-0.05f));
}

TEST(CameraFileUnified, OmnidirUsesAWrittenFileAsItIs)
{
    // A camera like a real device, written by us and read by a cv::omnidir user with
    // cv::FileStorage alone, under the keys its calibration samples use.
    const cv::Matx33d K = op::composeCameraMatrix(151.7, {322.4, 241.9}, 1.013, 0.004);
    const cv::Vec4d D(-0.061, 0.0083, 0.0012, -0.0009);
    const double xi = 0.94;
    const std::string path = pathOf("camera.yml");
    op::writeCameraFile(path, K, D, xi, cv::Size(640, 480), 0.34);

    cv::FileStorage fs(path, cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened());
    cv::Mat omniK, omniD;
    fs["camera_matrix"] >> omniK;
    fs["distortion_coefficients"] >> omniD;
    const cv::Mat omniXi(1, 1, CV_64F, cv::Scalar(static_cast<double>(fs["xi"])));

    // projectPoints: directions up to 100 degrees off the axis, 1e-6 px.
    cv::RNG rng(5);
    cv::Mat X(500, 1, CV_64FC3);
    for (int i = 0; i < X.rows; ++i)
    {
        const double theta = rng.uniform(0.0, 100 * CV_PI / 180),
                     phi = rng.uniform(0.0, 2 * CV_PI);
        X.at<cv::Vec3d>(i) = cv::Vec3d(std::sin(theta) * std::cos(phi),
                                       std::sin(theta) * std::sin(phi), std::cos(theta)) *
                             rng.uniform(0.5, 5.0);
    }
    cv::Mat theirs, ours;
    cv::omnidir::projectPoints(X, theirs, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), omniK,
                               static_cast<double>(fs["xi"]), omniD);
    op::projectPoints(X, ours, K, D, xi);
    ASSERT_EQ(theirs.total(), ours.total());
    double worst = 0;
    for (int i = 0; i < X.rows; ++i)
        worst = std::max(worst, cv::norm(theirs.at<cv::Vec2d>(i) - ours.at<cv::Vec2d>(i)));
    EXPECT_LT(worst, 1e-6);
    // The control: the ideal camera of K is pixels off (4 px here), so the file's D and xi count.
    cv::Mat ideal;
    op::projectPoints(X, ideal, K);
    double idealWorst = 0;
    for (int i = 0; i < X.rows; ++i)
        idealWorst = std::max(idealWorst, cv::norm(theirs.at<cv::Vec2d>(i) - ideal.at<cv::Vec2d>(i)));
    EXPECT_GT(idealWorst, 2.0);

    // initUndistortRectifyMap: a perspective view 40 degrees off the axis, 1e-3 px.
    const cv::Matx33d R = cv::Matx33d(1, 0, 0, 0, std::cos(0.7), -std::sin(0.7),
                                      0, std::sin(0.7), std::cos(0.7));
    const cv::Matx33d newK(200, 0, 159.5, 0, 200, 119.5, 0, 0, 1);
    const cv::Size viewSize(320, 240);
    cv::Mat theirX, theirY, ourX, ourY;
    cv::omnidir::initUndistortRectifyMap(omniK, omniD, omniXi, R, newK, viewSize, CV_32FC1,
                                         theirX, theirY, cv::omnidir::RECTIFY_PERSPECTIVE);
    op::initUnwarpMaps(K, D, xi, R, newK, viewSize, CV_32FC1, ourX, ourY,
                       op::VIEW_PERSPECTIVE | op::VIEW_CAMERA_FRAME);
    double mapWorst = 0;
    for (int y = 0; y < viewSize.height; ++y)
        for (int x = 0; x < viewSize.width; ++x)
            mapWorst = std::max({mapWorst,
                                 std::abs(static_cast<double>(theirX.at<float>(y, x)) -
                                          ourX.at<float>(y, x)),
                                 std::abs(static_cast<double>(theirY.at<float>(y, x)) -
                                          ourY.at<float>(y, x))});
    EXPECT_LT(mapWorst, 1e-3);

    // And ours reads back the same camera.
    cv::Mat K2, D2;
    double xi2 = 0;
    cv::Size size;
    op::readCameraFile(path, K2, D2, xi2, size);
    EXPECT_EQ(cv::norm(K2 - omniK, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(D2 - omniD, cv::NORM_INF), 0);
    EXPECT_EQ(xi2, xi);
}
