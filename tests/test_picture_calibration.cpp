// calibrateFromPictures, the one call from pictures to a camera: its refusals (bad input, a
// blank picture, a flat photograph), the distorted render against its truth, the real pictures
// of ../shared/real against their chessboard reference (and the other camera's, none refused),
// and distortionMonotonicRadius, the one definition of where a distortion stops being
// one-to-one.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/filesystem.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

const std::string kData = OMNIPARA_DATA_DIR;
const std::string kReal = OMNIPARA_REAL_DIR;

/// Expects fn to throw a cv::Exception whose message holds `what`.
template <typename Fn>
void expectRefusal(Fn fn, const std::string& what)
{
    try
    {
        fn();
        ADD_FAILURE() << "no exception; expected one that says '" << what << "'";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find(what), std::string::npos) << e.err;
        EXPECT_EQ(e.err.find('\n'), std::string::npos) << "more than one line: " << e.err;
    }
}

op::PictureCalibrationParams fullModel()
{
    op::PictureCalibrationParams params;
    params.flags |= op::CALIB_RADIAL_DISTORTION | op::CALIB_TANGENTIAL_DISTORTION;
    return params;
}

}  // namespace

TEST(CalibrateFromPictures, RefusesBadInputWithOneLine)
{
    const cv::Mat grey(64, 64, CV_8UC1, cv::Scalar(0));
    expectRefusal([] { op::calibrateFromPictures(std::vector<cv::Mat>()); }, "no picture");
    expectRefusal([] { op::calibrateFromPictures(std::vector<cv::Mat>{cv::Mat()}); }, "empty");
    expectRefusal([] { op::calibrateFromPictures(std::vector<cv::Mat>{cv::Mat(64, 64, CV_16UC1)}); },
                  "not CV_8UC1 or CV_8UC3");
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey, cv::Mat(64, 32, CV_8UC1)}); },
                  "one size");
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::Mat(32, 32, CV_8UC1)); },
                  "mask");
    op::PictureCalibrationParams params;
    params.flags = op::CALIB_ROBUST;
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::noArray(), params); },
                  "flags may hold only");
    params.flags = op::CALIB_ESTIMATE_XI | op::CALIB_RADIAL_DISTORTION;
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::noArray(), params); },
                  "not both");
    params = op::PictureCalibrationParams();
    params.passes = 3;
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::noArray(), params); },
                  "passes");
    // A guess is checked before any work: no camera (K left zero), 3 coefficients, and a
    // mirror center outside the picture.
    params = op::PictureCalibrationParams();
    params.flags |= op::CALIB_USE_INTRINSIC_GUESS;
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::noArray(), params); },
                  "the guess: camera matrix K");
    params.K = cv::Matx33d(100, 0, 32, 0, 100, 32, 0, 0, 1);
    params.D = cv::Mat::zeros(1, 3, CV_64F);
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::noArray(), params); },
                  "the guess: distortion D must hold 4 values");
    params.D = cv::Mat();
    params.K = cv::Matx33d(100, 0, 500, 0, 100, 32, 0, 0, 1);
    expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{grey}, cv::noArray(), params); },
                  "mirror center (500.0, 32.0) is outside the 64x64 picture");
}

TEST(CalibrateFromPictures, RefusesABlankPicture)
{
    expectRefusal([] {
        op::calibrateFromPictures(std::vector<cv::Mat>{cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))});
    }, "line images found");
}

TEST(CalibrateFromPictures, RefusesAFlatPhotograph)
{
    // What a perspective camera takes of a tiled floor: two families of straight dark bars
    // converging to two vanishing points. Straight line images fit no paracatadioptric camera
    // with a believable center and horizon.
    cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(190));
    const cv::Point2d vanishing[2] = {cv::Point2d(-900, -250), cv::Point2d(1500, -300)};
    for (const cv::Point2d& v : vanishing)
        for (int k = -12; k <= 12; ++k)
        {
            const double angle = std::atan2(240 - v.y, 320 - v.x) + k * 0.035;
            const cv::Point2d far = v + 4000 * cv::Point2d(std::cos(angle), std::sin(angle));
            cv::line(flat, cv::Point(static_cast<int>(v.x * 16), static_cast<int>(v.y * 16)),
                     cv::Point(static_cast<int>(far.x * 16), static_cast<int>(far.y * 16)),
                     cv::Scalar(40), 3, cv::LINE_AA, 4);
        }
    cv::GaussianBlur(flat, flat, cv::Size(), 0.8);
    // Refused on the rough camera already, whatever the model.
    for (const op::PictureCalibrationParams& params : {op::PictureCalibrationParams(), fullModel()})
        expectRefusal([&] { op::calibrateFromPictures(std::vector<cv::Mat>{flat}, cv::noArray(), params); },
                      "a flat photograph?");
}

TEST(CalibrateFromPictures, ReportsEveryLineImageWithItsPicture)
{
    // The paper's Fig. 5 scene and its mirror image: two pictures of one camera (its center is
    // the picture's, which the flip keeps).
    std::vector<cv::Mat> images(2);
    images[0] = cv::imread(kData + "/render/ceiling.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(images[0].empty());
    cv::flip(images[0], images[1], 1);
    const op::PictureCalibration c = op::calibrateFromPictures(images);
    ASSERT_GE(c.lineImages.size(), 10u);
    ASSERT_EQ(c.pictureOf.size(), c.lineImages.size());
    ASSERT_EQ(c.inliers.size(), c.lineImages.size());
    EXPECT_EQ(c.imageSize, images[0].size());
    int kept[2] = {0, 0};
    for (size_t k = 0; k < c.pictureOf.size(); ++k)
    {
        ASSERT_TRUE(c.pictureOf[k] == 0 || c.pictureOf[k] == 1);
        kept[c.pictureOf[k]] += c.inliers[k];
        EXPECT_EQ(c.lineImages[k].type(), CV_64FC2);
    }
    EXPECT_GE(kept[0], 5);
    EXPECT_GE(kept[1], 5);
    ASSERT_EQ(c.stdDeviations.total(), 10u);
    EXPECT_GT(c.stdDeviations.at<double>(0), 0);
    EXPECT_EQ(c.stdDeviations.at<double>(6), 0);  // k1 is fixed in the ideal model
    EXPECT_GT(c.rayDeviation, 0);
    // Each picture alone against the pooled camera, in pixels and in its own deviations.
    ASSERT_EQ(c.pictureRayDistance.size(), 2u);
    ASSERT_EQ(c.pictureRayDeviation.size(), 2u);
    for (int i = 0; i < 2; ++i)
    {
        EXPECT_GE(c.pictureRayDistance[i], 0);
        EXPECT_LT(c.pictureRayDistance[i], 1.0);
        EXPECT_GT(c.pictureRayDeviation[i], c.rayDeviation);  // one picture knows less than two
    }
}

TEST(CalibrateFromPictures, DeviationsAreTheLinesSpreadNotBelowThePointNoise)
{
    // The deviations treat each line image as one measurement (a sandwich covariance). Where
    // the points err independently they are about those of the point noise; errors shared
    // along a detected edge widen them. Measured, against calibrateParacatadioptric's on the
    // same kept sets: 0.85 to 1.8 times on the ceiling render, 1.9 to 2.6 times on a noisy
    // JPEG grid. A sandwich that lost its factor or its scale leaves this range.
    for (const std::string name : {"ceiling.png", "table1/grid_noisy_0.jpg"})
    {
        SCOPED_TRACE(name);
        const cv::Mat image = cv::imread(kData + "/render/" + name, cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(image.empty());
        const op::PictureCalibration c = op::calibrateFromPictures(std::vector<cv::Mat>{image});
        std::vector<cv::Mat> kept;
        for (size_t i = 0; i < c.lineImages.size(); ++i)
            if (c.inliers[i])
                kept.push_back(c.lineImages[i]);
        cv::Matx33d K;
        cv::Mat points;
        op::calibrateParacatadioptric(kept, K, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW,
                                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                                       100, 1e-10), points);
        for (int k = 0; k < 3; ++k)  // f, cx, cy
        {
            const double ratio = c.stdDeviations.at<double>(k) / points.at<double>(k);
            EXPECT_GT(ratio, 0.6) << "parameter " << k;
            EXPECT_LT(ratio, 4.0) << "parameter " << k;
        }
    }
}

TEST(CalibrateFromPictures, TheDistortedRenderWithItsDistortion)
{
    // The room through a lens with k1 = -0.06 (data/render/detect_room_distorted): the camera
    // with the radial distortion, from one call, against the render's truth.
    const std::string name = kData + "/render/detect_room_distorted";
    const cv::Mat image = cv::imread(name + ".png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty());
    cv::Mat K, D;
    double xi;
    cv::Size size;
    op::readCameraFile(name + ".yml.gz", K, D, xi, size);
    op::PictureCalibrationParams params;
    params.flags |= op::CALIB_RADIAL_DISTORTION;
    const op::PictureCalibration c = op::calibrateFromPictures(std::vector<cv::Mat>{image},
                                                               cv::noArray(), params);
    // Where the model is right, the stated deviation covers the error (omnipara_calibrate's
    // tests hold f, the center and the straightness of the unwarped edges on this render).
    const double error = op::rayDistance(c.K, c.D, c.xi, K, D, xi);
    EXPECT_LT(error, 3 * c.rayDeviation) << "rays " << error << " px from the truth, stated "
                                         << c.rayDeviation;
    EXPECT_LT(c.rayDeviation, 0.01 * cv::Matx33d(K)(1, 1));  // 1 % of the horizon radius 2f
}

TEST(CalibrateFromPictures, StartsFromTheGuessAndKeepsWhatTheFlagsFix)
{
    // The distorted room with the ideal model's flags and its true distortion and xi as the
    // guess, with f 10 px and the center 8.5 px off the truth, an aspect ratio of 1.0005 and a
    // skew of 0.0003 (off the render's 1 and 0 by about a tenth of a pixel at the horizon): the
    // distortion, xi, the aspect ratio and the skew, which the flags fix, are the guess's, and
    // f and the center, refined from there, land near the truth. Measured: f 0.056 px and the
    // center 0.041 px off (after one pass 4.7 px and 4.6 px). Without the passes they would
    // stay where the guess put them; without the guess the distortion is zero, and the ideal
    // model lands f 7.6 px low.
    const std::string name = kData + "/render/detect_room_distorted";
    const cv::Mat image = cv::imread(name + ".png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty());
    cv::Mat K, D;
    cv::Size size;
    op::PictureCalibrationParams params;
    op::readCameraFile(name + ".yml.gz", K, D, params.xi, size);
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(K, f, center, aspect, skew);
    params.flags |= op::CALIB_USE_INTRINSIC_GUESS;
    params.K = op::composeCameraMatrix(f + 10, center + cv::Point2d(6, -6), 1.0005, 0.0003);
    params.D = D;
    const op::PictureCalibration c = op::calibrateFromPictures(std::vector<cv::Mat>{image},
                                                               cv::noArray(), params);
    EXPECT_EQ(cv::norm(c.D.reshape(1, 1), D.reshape(1, 1), cv::NORM_INF), 0.0);
    EXPECT_EQ(c.xi, params.xi);
    double fc, aspectc, skewc;
    cv::Point2d centerc;
    op::decomposeCameraMatrix(c.K, fc, centerc, aspectc, skewc);
    EXPECT_NEAR(aspectc, 1.0005, 1e-12);
    EXPECT_NEAR(skewc, 0.0003, 1e-12);
    EXPECT_LT(std::abs(fc - f), 0.5);
    EXPECT_LT(cv::norm(centerc - center), 0.5);
}

TEST(CalibrateFromPictures, TheDetectionsHoldWidensTheDeviationsOfADistortedModel)
{
    // The small room render (256x256, the ideal device, 2f = 88 px) with the radial model, light
    // enough for the sanitizers' run. The detection keeps 0.62, 0.05 and 0.16 of a move of the
    // camera along the three directions, and the stated ray deviation, 2.31 px, covers the
    // error, 2.94 px (1.27 deviations); from the line images alone it is 0.98 px (3.0
    // deviations), and a widening of the deviation, not of the variance, by 1 / (1 - s) gives
    // 1.47 px (2.0 deviations). A widening that always took the largest (10 times) would state
    // 9.6 px.
    const std::string name = kData + "/render/room";
    const cv::Mat image = cv::imread(name + ".png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty());
    cv::FileStorage fs(name + ".yml.gz", cv::FileStorage::READ);
    cv::Mat K;
    fs["camera_matrix"] >> K;
    op::PictureCalibrationParams params;
    params.flags |= op::CALIB_RADIAL_DISTORTION;
    const op::PictureCalibration c = op::calibrateFromPictures(std::vector<cv::Mat>{image},
                                                               cv::noArray(), params);
    const double error = op::rayDistance(c.K, c.D, c.xi, K, cv::Mat::zeros(1, 4, CV_64F), 1.0);
    EXPECT_LT(error, 1.6 * c.rayDeviation) << "rays " << error << " px from the truth, stated "
                                           << c.rayDeviation;
    EXPECT_LT(c.rayDeviation, 0.05 * cv::Matx33d(K)(1, 1));  // a twentieth of the horizon 2f
}

TEST(CalibrateFromPictures, TheRealPicturesAgainstTheirChessboard)
{
    const cv::Mat a = cv::imread(kReal + "/img_para_002.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat b = cv::imread(kReal + "/img_para_005.png", cv::IMREAD_GRAYSCALE);
    cv::FileStorage fs(kReal + "/img_para_chessboard_reference.yml", cv::FileStorage::READ);
    if (a.empty() || b.empty() || !fs.isOpened())
        GTEST_SKIP() << "the real pictures are not in " << kReal;
    cv::Mat Kr, Dr;
    fs["camera_matrix"] >> Kr;
    fs["distortion_coefficients"] >> Dr;
    const double xir = static_cast<double>(fs["xi"]);
    const auto error = [&](const op::PictureCalibration& c) {
        return op::rayDistance(c.K, c.D, c.xi, Kr, Dr, xir);
    };
    // Each picture alone and both pooled, with the radial model (which
    // docs/calibrating_real_devices.md recommends) and the full one. Measured: radial, the rays
    // 2.84 and 3.06 px from the chessboard's from one picture each and 1.02 px pooled, the
    // centers 1.61, 2.59 and 1.06 px off; full, 2.90 and 3.18 px, centers 3.09 and 1.72 px.
    // The bounds catch a collapse along the valley of f and k1 (rays 20 px off and more), a
    // center inherited from a wrong ideal camera (img_para_005 alone: 8.9 px off) and, pooled,
    // a center held by line images joined across the mirror axis (axisMergeAngle 0: the rays
    // 2.20 px off, the center 2.06 px). The stated ray deviation covers the error within 3
    // deviations. Measured with radial: 1.47, 2.18 and 1.37 px (pooled), the errors 1.93, 1.40
    // and 0.75 deviations; with full: 6.51 and 1.41 px, 0.44 and 2.25 deviations. From the
    // line covariance alone, without the detection's hold, full's errors are 3.08 and 3.26
    // deviations and radial's 2.97, 2.97 and 1.41.
    op::PictureCalibrationParams radial;
    radial.flags |= op::CALIB_RADIAL_DISTORTION;
    const cv::Point2d reference(Kr.at<double>(0, 2), Kr.at<double>(1, 2));
    const auto centerError = [&](const op::PictureCalibration& c) {
        return cv::norm(cv::Point2d(c.K(0, 2), c.K(1, 2)) - reference);
    };
    double errors[2];
    for (int i = 0; i < 2; ++i)
    {
        const cv::Mat& picture = i == 0 ? a : b;
        for (const op::PictureCalibrationParams& params : {radial, fullModel()})
        {
            const op::PictureCalibration c =
                    op::calibrateFromPictures(std::vector<cv::Mat>{picture}, cv::noArray(), params);
            EXPECT_LT(error(c), 5.0) << "picture " << i << ", flags " << params.flags;
            EXPECT_LT(centerError(c), 5.0) << "picture " << i << ", flags " << params.flags;
            EXPECT_LT(error(c), 3 * c.rayDeviation) << "picture " << i << ", flags "
                                                     << params.flags;
            if (params.flags == radial.flags)
                errors[i] = error(c);
        }
    }
    const op::PictureCalibration pooled =
            op::calibrateFromPictures(std::vector<cv::Mat>{a, b}, cv::noArray(), radial);
    EXPECT_LT(error(pooled), 2.0);
    EXPECT_LT(centerError(pooled), 2.0);
    EXPECT_LT(error(pooled), 3 * pooled.rayDeviation);
    // Pooling helps: the two pictures together land no further than they do alone on average.
    EXPECT_LT(error(pooled), 0.5 * (errors[0] + errors[1]));
}

TEST(CalibrateFromPictures, FromItsChessboardCalibrationARealPictureStaysNearIt)
{
    // Each real picture alone with the full model, started from the chessboard calibration
    // (CALIB_USE_INTRINSIC_GUESS): its camera stays within the targets of one picture against
    // that calibration, the center within 2.5 px and the rays within 3 px. Measured: centers
    // 1.89 and 1.58 px, rays 1.62 and 2.54 px. Started from the pictures' ideal camera instead
    // (the guess ignored), img_para_002's center is 3.09 px off.
    cv::Mat K, D;
    double xi = 1;
    cv::Size size;
    const std::string reference = kReal + "/img_para_chessboard_reference.yml";
    if (!cv::utils::fs::exists(reference))
        GTEST_SKIP() << "the real pictures are not in " << kReal;
    op::readCameraFile(reference, K, D, xi, size);
    op::PictureCalibrationParams params = fullModel();
    params.flags |= op::CALIB_USE_INTRINSIC_GUESS;
    params.K = cv::Matx33d(K);
    params.D = D;
    params.xi = xi;
    for (const std::string name : {"img_para_002", "img_para_005"})
    {
        SCOPED_TRACE(name);
        const cv::Mat picture = cv::imread(kReal + "/" + name + ".png", cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(picture.empty());
        const op::PictureCalibration c =
                op::calibrateFromPictures(std::vector<cv::Mat>{picture}, cv::noArray(), params);
        EXPECT_LT(cv::norm(cv::Point2d(c.K(0, 2) - K.at<double>(0, 2),
                                       c.K(1, 2) - K.at<double>(1, 2))), 2.5);
        EXPECT_LT(op::rayDistance(c.K, c.D, c.xi, K, D, xi), 3.0);
    }
}

TEST(CalibrateFromPictures, RefusesNoRealPictureOfTheOtherCamera)
{
    // The 1024x768 camera's pictures, each alone, with the radial and the full model: every
    // one is a believable camera and is returned, with its deviations. The plausibility check
    // judges whether the line images determine the camera on their line covariance, not on the
    // deviations that the detection's hold widens: paracat_1024x768_02 with full has the rays
    // within 2.44 px by its line images and within 21.3 px widened (10, 2.5 and 3.5 times along
    // the three directions), over the twentieth of the horizon's radius (16.1 px) that refuses.
    for (const std::string name : {"paracat_1024x768_01", "paracat_1024x768_02"})
    {
        const cv::Mat image = cv::imread(kReal + "/" + name + ".jpg", cv::IMREAD_GRAYSCALE);
        const cv::Mat pbm = cv::imread(kReal + "/" + name + ".pbm", cv::IMREAD_GRAYSCALE);
        if (image.empty() || pbm.empty())
            GTEST_SKIP() << "the real pictures are not in " << kReal;
        const cv::Mat disc = pbm == 0;  // the PBM's black pixels are the mirror's disc
        op::PictureCalibrationParams radial;
        radial.flags |= op::CALIB_RADIAL_DISTORTION;
        for (const op::PictureCalibrationParams& params : {radial, fullModel()})
        {
            SCOPED_TRACE(name + (params.flags == radial.flags ? ", radial" : ", full"));
            op::PictureCalibration c;
            ASSERT_NO_THROW(c = op::calibrateFromPictures(std::vector<cv::Mat>{image}, disc,
                                                          params));
            EXPECT_GT(c.rayDeviation, 0);
            EXPECT_LT(c.rayDeviation, 0.1 * c.K(1, 1));  // a tenth of the horizon's radius 2f
        }
    }
}

TEST(DistortionMonotonicRadius, IsWhereTheRadialMapStopsIncreasing)
{
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(op::distortionMonotonicRadius(cv::noArray()), inf);
    EXPECT_EQ(op::distortionMonotonicRadius(cv::Vec4d(0.1, 0.01, 0, 0)), inf);
    // k2 = 0: 1 + 3 k1 r^2 = 0.
    EXPECT_NEAR(op::distortionMonotonicRadius(cv::Vec4d(-0.1, 0, 0.01, 0.01)), std::sqrt(1 / 0.3), 1e-12);
    // A real device's (the chessboard reference): k1 < 0, k2 > 0, and the quadratic in r^2
    // 1 + 3 k1 t + 5 k2 t^2 has no positive root.
    EXPECT_EQ(op::distortionMonotonicRadius(cv::Vec4f(-0.0637f, 0.0042f, 0, 0)), inf);
    // The derivative of r (1 + k1 r^2 + k2 r^4) changes sign there, and not before.
    const double k1 = -0.3, k2 = 0.02;
    const double r = op::distortionMonotonicRadius(cv::Vec4d(k1, k2, 0, 0));
    const auto slope = [&](double x) { return 1 + 3 * k1 * x * x + 5 * k2 * x * x * x * x; };
    EXPECT_NEAR(slope(r), 0, 1e-12);
    for (double x = 0; x < r; x += r / 100)
        EXPECT_GT(slope(x), 0) << x;
    EXPECT_LT(slope(1.01 * r), 0);
    EXPECT_THROW(op::distortionMonotonicRadius(cv::Vec3d(0, 0, 0)), cv::Exception);
    EXPECT_THROW(op::distortionMonotonicRadius(cv::Vec4d(NAN, 0, 0, 0)), cv::Exception);
}
