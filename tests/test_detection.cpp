// Tests of line-image extraction (detection.hpp): renders with ground truth, real pictures,
// the output containers and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

#include "measured.hpp"

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;

const int kFixed = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;

std::string renderPath(const std::string& name)
{
    return std::string(OMNIPARA_DATA_DIR) + "/render/" + name;
}

/// A render and its ground truth: the camera and the plane normal of every straight 3D edge
/// of the scene that shows in the image.
struct Scene
{
    cv::Mat image;
    cv::Matx33d K;
    std::vector<cv::Vec3d> normals;
};

Scene loadScene(const std::string& image, const std::string& truth)
{
    Scene s;
    s.image = cv::imread(renderPath(image), cv::IMREAD_UNCHANGED);
    cv::FileStorage fs(renderPath(truth), cv::FileStorage::READ);
    cv::Mat K;
    fs["camera_matrix"] >> K;
    s.K = K;
    const cv::FileNode edges = fs["edges"];
    for (cv::FileNodeIterator it = edges.begin(); it != edges.end(); ++it)
    {
        cv::Mat n, points;
        (*it)["normal"] >> n;
        (*it)["points"] >> points;
        if (!points.empty())
            s.normals.emplace_back(n.at<double>(0), n.at<double>(1), n.at<double>(2));
    }
    return s;
}

/// RMS distance in pixels of a set to the line image that fits it best for the true camera:
/// what the calibration sees of the set's quality.
double rmsToOwnLineImage(const cv::Mat& set, const cv::Matx33d& K)
{
    return op::lineImageDistances(set, op::fitLineImage(set, K), K);
}

/// RMS distance of a set to the nearest line image of the scene's true edges.
double rmsToNearestTrueEdge(const cv::Mat& set, const Scene& scene)
{
    double best = std::numeric_limits<double>::infinity();
    for (const cv::Vec3d& n : scene.normals)
        best = std::min(best, op::lineImageDistances(set, n, scene.K));
    return best;
}

struct Calibration
{
    double f = 0;
    cv::Point2d center;
    int inliers = 0;
};

Calibration calibrateRobust(const std::vector<cv::Mat>& sets)
{
    cv::Matx33d K;
    cv::Mat inlierMask;
    op::calibrateParacatadioptric(sets, K, kFixed | op::CALIB_ROBUST,
                                  cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                                   100, 1e-10),
                                  cv::noArray(), cv::noArray(), inlierMask);
    Calibration c;
    double aspect, skew;
    op::decomposeCameraMatrix(K, c.f, c.center, aspect, skew);
    c.inliers = cv::countNonZero(inlierMask);
    return c;
}

cv::Matx33d cameraMatrix(const Calibration& c)
{
    return op::composeCameraMatrix(c.f, c.center);
}

/// What a scene must give: how many line images at least, the share of sets that may be off
/// the true camera's line images, and the calibration's tolerances.
struct Expectation
{
    const char* image;
    const char* truth;
    int minLineImages;
    double maxPointRms;   // RMS over the good sets' points to their own true line image, px
    double maxBadShare;   // sets farther than 0.5 px RMS from every true line image
    double maxEdgeRms;    // median over sets of the RMS to the nearest true 3D edge, px
    double focalTolerance;  // relative
    double centerTolerance;  // px
};

void PrintTo(const Expectation& e, std::ostream* os) { *os << e.image; }

class DetectOnRender : public ::testing::TestWithParam<Expectation>
{
};

/// Both passes of a calibration from one picture: detect, calibrate robustly, detect with
/// that camera, calibrate again. Each pass's sets must be line images of the true camera,
/// lie on the scene's true edges, and calibrate it.
TEST_P(DetectOnRender, FindsTrueLineImagesThatCalibrate)
{
    const Expectation e = GetParam();
    const Scene scene = loadScene(e.image, e.truth);
    ASSERT_FALSE(scene.image.empty()) << e.image;
    ASSERT_FALSE(scene.normals.empty()) << e.truth;
    double trueF, aspect, skew;
    cv::Point2d trueCenter;
    op::decomposeCameraMatrix(scene.K, trueF, trueCenter, aspect, skew);

    cv::Matx33d roughK;
    for (int pass = 0; pass < 2; ++pass)
    {
        SCOPED_TRACE(pass == 0 ? "without K" : "with K");
        std::vector<cv::Mat> sets;
        op::detectLineImages(scene.image, cv::noArray(), sets,
                             pass == 0 ? cv::_InputArray() : cv::_InputArray(roughK));
        ASSERT_GE(static_cast<int>(sets.size()), e.minLineImages);

        int bad = 0;
        double sumSquares = 0;
        int points = 0;
        std::vector<double> edgeRms;
        for (const cv::Mat& set : sets)
        {
            const double rms = rmsToOwnLineImage(set, scene.K);
            if (rms > 0.5)
            {
                ++bad;
                continue;
            }
            sumSquares += rms * rms * set.rows;
            points += set.rows;
            edgeRms.push_back(rmsToNearestTrueEdge(set, scene));
        }
        EXPECT_LE(bad, e.maxBadShare * sets.size()) << bad << " of " << sets.size();
        EXPECT_LE(std::sqrt(sumSquares / points), e.maxPointRms);
        std::nth_element(edgeRms.begin(), edgeRms.begin() + edgeRms.size() / 2, edgeRms.end());
        EXPECT_LE(edgeRms[edgeRms.size() / 2], e.maxEdgeRms);

        const Calibration c = calibrateRobust(sets);
        measured("%s %s: %zu sets, %d off the true camera, points %.4f px RMS, median %.4f px "
                 "to the true edges; %d kept, f %.3f (%.3f %%), center (%.3f, %.3f) (%.3f px)",
                 e.image, pass == 0 ? "without K" : "with K", sets.size(), bad,
                 std::sqrt(sumSquares / points), edgeRms[edgeRms.size() / 2], c.inliers, c.f,
                 100 * (c.f - trueF) / trueF, c.center.x, c.center.y,
                 cv::norm(c.center - trueCenter));
        EXPECT_NEAR(c.f, trueF, e.focalTolerance * trueF);
        EXPECT_LE(cv::norm(c.center - trueCenter), e.centerTolerance) << c.center;
        roughK = cameraMatrix(c);
    }
}

// Measured with the defaults (without K / with K): room 100 / 100 sets, 2 / 1 off the true
// camera, points 0.21 / 0.22 px RMS, median 0.22 / 0.23 px to the true edges (the sides of grout
// lines, half their width off the truth's center lines), f -0.003 / -0.004 %, center 0.06 /
// 0.02 px; corridor 100 / 98, 1 / 0, 0.25 / 0.28, 0.34 / 0.39, -0.03 / -0.07 %, 0.04 / 0.55;
// ceiling 100 / 100, 0 / 0, 0.20 / 0.26, 0.21 / 0.32, -0.006 / +0.001 %, 0.01 / 0.03; grid 77 /
// 62, 0 / 0, 0.21 / 0.22, 0.24 / 0.24, +0.03 / +0.02 %, 0.22 / 0.03. The bounds leave a margin
// of 1.5 to 3 times that.
INSTANTIATE_TEST_SUITE_P(
        Renders, DetectOnRender,
        ::testing::Values(
                Expectation{"detect_room.png", "detect_room.yml.gz", 80, 0.25, 0.05, 0.6, 0.001, 0.2},
                Expectation{"detect_corridor.png", "detect_corridor.yml.gz", 80, 0.3, 0.06, 0.8, 0.0015, 0.8},
                Expectation{"detect_ceiling.png", "detect_ceiling.yml.gz", 80, 0.3, 0.03, 0.5, 0.003, 0.3},
                Expectation{"detect_grid.png", "detect_grid.yml.gz", 45, 0.25, 0.05, 0.4, 0.0015, 0.5}),
        [](const ::testing::TestParamInfo<Expectation>& info) {
            std::string name = info.param.image;
            name = name.substr(7, name.find('.') - 7);
            return name;
        });

// ---------------------------------------------------------------------------------------
// Real pictures (../shared/real/, not part of the project: skipped when absent). They have no
// ground truth: the estimate must be plausible (the center near the middle of the mirror's
// disc, f such that the rim lies at 100 to 115 degrees from the axis) and stable under small
// changes of the detector's parameters.

std::string realPath(const std::string& name)
{
    return std::string(OMNIPARA_DATA_DIR) + "/../../shared/real/" + name;
}

/// Two passes, as a user runs them: detect, calibrate, detect with that camera, calibrate.
Calibration calibrateFromPicture(const cv::Mat& image, const cv::Mat& mask,
                                 const op::LineImageDetectorParams& params, int* found = nullptr)
{
    std::vector<cv::Mat> sets;
    op::detectLineImages(image, mask, sets, cv::noArray(), params);
    const Calibration rough = calibrateRobust(sets);
    op::detectLineImages(image, mask, sets, cameraMatrix(rough), params);
    if (found)
        *found = static_cast<int>(sets.size());
    return calibrateRobust(sets);
}

/// The mirror's disc: the largest bright blob (or the mask), as a circle.
void mirrorDisc(const cv::Mat& image, const cv::Mat& mask, cv::Point2f& center, float& radius)
{
    cv::Mat binary = mask.empty() ? cv::Mat(image > 55) : mask.clone();
    cv::morphologyEx(binary, binary, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    ASSERT_FALSE(contours.empty());
    const auto largest = std::max_element(
            contours.begin(), contours.end(),
            [](const std::vector<cv::Point>& a, const std::vector<cv::Point>& b) {
                return cv::contourArea(a) < cv::contourArea(b);
            });
    cv::minEnclosingCircle(*largest, center, radius);
}

struct RealPicture
{
    const char* image;
    const char* mask;  // a PBM whose black pixels are the mirror's disc, or ""
};

void PrintTo(const RealPicture& r, std::ostream* os) { *os << r.image; }

class DetectOnRealPicture : public ::testing::TestWithParam<RealPicture>
{
};

TEST_P(DetectOnRealPicture, CalibratesPlausiblyAndStably)
{
    const RealPicture r = GetParam();
    const cv::Mat image = cv::imread(realPath(r.image), cv::IMREAD_UNCHANGED);
    if (image.empty())
        GTEST_SKIP() << realPath(r.image) << " not found";
    cv::Mat mask;
    if (*r.mask)
    {
        const cv::Mat pbm = cv::imread(realPath(r.mask), cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(pbm.empty());
        mask = pbm == 0;  // PBM: 1 (black) is the disc; OpenCV reads it as 0
    }
    cv::Mat grey = image;
    if (image.channels() == 3)
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::Point2f discCenter;
    float discRadius;
    mirrorDisc(grey, mask, discCenter, discRadius);

    int found = 0;
    const Calibration c = calibrateFromPicture(image, mask, op::LineImageDetectorParams(), &found);
    measured("%s: %d sets, %d kept, f %.3f, center (%.3f, %.3f); disc (%.2f, %.2f) radius %.2f",
             r.image, found, c.inliers, c.f, c.center.x, c.center.y, discCenter.x, discCenter.y,
             discRadius);
    EXPECT_GE(found, 30);
    EXPECT_GE(c.inliers, 15);
    EXPECT_LE(cv::norm(c.center - cv::Point2d(discCenter)), 10) << c.center << " disc " << discCenter;
    // The rim at 2 f tan(theta / 2) for theta from 100 to 115 degrees.
    EXPECT_GT(c.f, discRadius / (2 * std::tan(57.5 * CV_PI / 180))) << "disc radius " << discRadius;
    EXPECT_LT(c.f, discRadius / (2 * std::tan(50.0 * CV_PI / 180))) << "disc radius " << discRadius;

    // Small changes of the detector's parameters and other seeds of its RANSAC move the
    // estimate by little in the median. The ideal model does not fit these lenses, and which
    // line images the robust calibration keeps changes with the seed, so a few move it far.
    // Measured over these 12: f within 1.8 %; the center's shifts have a median of 3.0 px on
    // img_para_002 (12.3 px at most, seed 2) and 1.1 px on paracat_1024x768_01 (6.5 px at most).
    std::vector<op::LineImageDetectorParams> variants(12);
    variants[0].lowThreshold = 16;
    variants[1].highThreshold = 60;
    variants[2].minArcLength = 30;
    variants[3].inlierThreshold = 0.8;
    variants[4].maxGap = 5;
    variants[5].seed = 7;
    for (int v = 6; v < 12; ++v)
        variants[v].seed = v - 5;
    std::vector<double> shifts;
    for (size_t v = 0; v < variants.size(); ++v)
    {
        const Calibration cv_ = calibrateFromPicture(image, mask, variants[v]);
        measured("variant %zu: f %.3f, center (%.3f, %.3f)", v, cv_.f, cv_.center.x, cv_.center.y);
        EXPECT_NEAR(cv_.f, c.f, 0.02 * c.f) << "variant " << v;
        shifts.push_back(cv::norm(cv_.center - c.center));
    }
    std::sort(shifts.begin(), shifts.end());
    EXPECT_LE(0.5 * (shifts[5] + shifts[6]), 3.5) << "the median shift of the center";
}

INSTANTIATE_TEST_SUITE_P(Real, DetectOnRealPicture,
                         ::testing::Values(RealPicture{"img_para_002.png", ""},
                                           RealPicture{"paracat_1024x768_01.jpg",
                                                       "paracat_1024x768_01.pbm"}),
                         [](const ::testing::TestParamInfo<RealPicture>& info) {
                             std::string name = info.param.image;
                             name = name.substr(0, name.find('.'));
                             return name;
                         });

// ---------------------------------------------------------------------------------------
// Output containers, order and determinism.

TEST(DetectLineImages, VectorOfMatAndVectorOfPointsAgree)
{
    const Scene scene = loadScene("detect_grid.png", "detect_grid.yml.gz");
    std::vector<cv::Mat> mats;
    std::vector<std::vector<cv::Point2d>> vectors;
    op::detectLineImages(scene.image, cv::noArray(), mats);
    op::detectLineImages(scene.image, cv::noArray(), vectors);
    ASSERT_FALSE(mats.empty());
    ASSERT_EQ(mats.size(), vectors.size());
    for (size_t i = 0; i < mats.size(); ++i)
    {
        EXPECT_EQ(mats[i].type(), CV_64FC2);
        EXPECT_EQ(mats[i].cols, 1);
        ASSERT_EQ(static_cast<size_t>(mats[i].rows), vectors[i].size());
        for (int j = 0; j < mats[i].rows; ++j)
            ASSERT_EQ(cv::Point2d(mats[i].at<cv::Vec2d>(j)), vectors[i][j]);
        if (i > 0)  // longest first
        {
            EXPECT_LE(mats[i].rows, mats[i - 1].rows);
        }
    }
}

TEST(DetectLineImages, DeterministicAndColourAsGrey)
{
    const Scene scene = loadScene("detect_grid.png", "detect_grid.yml.gz");
    cv::Mat colour;
    cv::cvtColor(scene.image, colour, cv::COLOR_GRAY2BGR);
    std::vector<cv::Mat> a, b;
    op::detectLineImages(scene.image, cv::noArray(), a);
    op::detectLineImages(colour, cv::noArray(), b);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(cv::norm(a[i], b[i], cv::NORM_INF), 0) << i;
}

/// With smoothing on, the image must stay as it was (a smoothing in place once blurred the
/// caller's image, so every call found less).
TEST(DetectLineImages, LeavesTheImageUntouched)
{
    const Scene scene = loadScene("detect_grid.png", "detect_grid.yml.gz");
    const cv::Mat original = scene.image.clone();
    op::LineImageDetectorParams p;
    p.blurSigma = 1;
    std::vector<cv::Mat> a, b;
    op::detectLineImages(scene.image, cv::noArray(), a, cv::noArray(), p);
    EXPECT_EQ(cv::norm(scene.image, original, cv::NORM_INF), 0);
    op::detectLineImages(scene.image, cv::noArray(), b, cv::noArray(), p);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(cv::norm(a[i], b[i], cv::NORM_INF), 0) << i;
}

TEST(DetectLineImages, PointsStayInsideTheMask)
{
    const Scene scene = loadScene("detect_room.png", "detect_room.yml.gz");
    // The right half only, and a margin of 3 px (maskMargin) inside it.
    cv::Mat mask(scene.image.size(), CV_8UC1, cv::Scalar(0));
    mask(cv::Rect(mask.cols / 2, 0, mask.cols - mask.cols / 2, mask.rows)).setTo(255);
    std::vector<cv::Mat> sets;
    op::detectLineImages(scene.image, mask, sets);
    ASSERT_GE(sets.size(), 10u);
    for (const cv::Mat& set : sets)
        for (int j = 0; j < set.rows; ++j)
            ASSERT_GE(set.at<cv::Vec2d>(j)[0], mask.cols / 2 + 2.5);
}

TEST(DetectLineImages, BlankImageGivesNothing)
{
    std::vector<cv::Mat> sets(3);
    op::detectLineImages(cv::Mat(200, 200, CV_8UC1, cv::Scalar(128)), cv::noArray(), sets);
    EXPECT_TRUE(sets.empty());
}

/// The rim of the mirror and the lens disc are circles of no line; a render shows both.
TEST(DetectLineImages, DropsTheRimAndTheLensDisc)
{
    const Scene scene = loadScene("detect_room.png", "detect_room.yml.gz");
    cv::FileStorage fs(renderPath("detect_room.yml.gz"), cv::FileStorage::READ);
    cv::Matx33d rim, lens;
    cv::Mat m;
    fs["rim"]["conic"] >> m;
    rim = m;
    fs["lens_disc"]["conic"] >> m;
    lens = m;
    // The distance of a pixel to a conic C of a circle, from its gradient.
    auto distance = [](const cv::Matx33d& C, const cv::Vec2d& p) {
        const cv::Vec3d q(p[0], p[1], 1);
        const cv::Vec3d g = C * q;
        return std::abs(q.dot(g)) / (2 * std::hypot(g[0], g[1]));
    };
    // How many sets lie on the rim and on the lens disc (four points in five within 2 px).
    auto onRimAndLens = [&](const std::vector<cv::Mat>& sets) {
        std::pair<int, int> count(0, 0);
        for (const cv::Mat& set : sets)
        {
            int nearRim = 0, nearLens = 0;
            for (int j = 0; j < set.rows; ++j)
            {
                nearRim += distance(rim, set.at<cv::Vec2d>(j)) < 2;
                nearLens += distance(lens, set.at<cv::Vec2d>(j)) < 2;
            }
            count.first += 5 * nearRim >= 4 * set.rows;
            count.second += 5 * nearLens >= 4 * set.rows;
        }
        return count;
    };
    // Every set, so that the cap on their number hides none.
    op::LineImageDetectorParams all;
    all.maxLineImages = 0;
    std::vector<cv::Mat> sets;
    op::detectLineImages(scene.image, cv::noArray(), sets, cv::noArray(), all);
    ASSERT_GE(sets.size(), 50u) << "the room's line images must be found for the test to mean anything";
    EXPECT_EQ(onRimAndLens(sets), std::make_pair(0, 0));

    // Without the dark-side test and the radius filter both show: the scene does test them.
    op::LineImageDetectorParams unfiltered = all;
    unfiltered.darkLevel = -1;
    unfiltered.minRadius = 1;
    op::detectLineImages(scene.image, cv::noArray(), sets, cv::noArray(), unfiltered);
    const std::pair<int, int> shown = onRimAndLens(sets);
    EXPECT_GE(shown.first, 1);
    EXPECT_GE(shown.second, 1);
}

/// The points of `sets` within 1 px of the vertical line x = `x`: for each such set, how many
/// lie above `y` and how many below.
std::vector<std::pair<int, int>> setsOnVertical(const std::vector<cv::Mat>& sets, double x, double y)
{
    std::vector<std::pair<int, int>> found;
    for (const cv::Mat& set : sets)
    {
        std::pair<int, int> count(0, 0);
        for (int j = 0; j < set.rows; ++j)
        {
            const cv::Vec2d p = set.at<cv::Vec2d>(j);
            if (std::abs(p[0] - x) > 1)
                break;
            (p[1] < y ? count.first : count.second) += 1;
        }
        if (count.first + count.second == set.rows)
            found.push_back(count);
    }
    return found;
}

/// A straight edge through the mirror center, broken by the lens disc and above it by an
/// occluder: two pieces above the center, one below. Two lines that nearly meet the axis
/// image like that, on either side of the center, so with K the pieces on one side join and
/// those across the axis do not (axisMergeAngle).
TEST(DetectLineImages, JoinsNoLineImageAcrossTheMirrorAxis)
{
    const cv::Point2d center(199.5, 200);
    cv::Mat image(400, 400, CV_8UC1, cv::Scalar(190));
    image.colRange(0, 200).setTo(80);  // the edge at x = 199.5, through the center
    cv::circle(image, cv::Point(200, 200), 25, cv::Scalar(135), cv::FILLED);
    cv::rectangle(image, cv::Rect(185, 90, 30, 20), cv::Scalar(135), cv::FILLED);
    const cv::Matx33d K = op::composeCameraMatrix(80, center);

    std::vector<cv::Mat> sets;
    op::detectLineImages(image, cv::noArray(), sets, K);
    std::vector<std::pair<int, int>> found = setsOnVertical(sets, center.x, center.y);
    ASSERT_EQ(found.size(), 2u);
    std::sort(found.begin(), found.end());  // the set below the center first
    EXPECT_EQ(found[0].first, 0);
    EXPECT_GT(found[0].second, 150);
    // The two pieces above the center (85 and 61 px) joined across the occluder.
    EXPECT_GT(found[1].first, 140);
    EXPECT_EQ(found[1].second, 0);

    // Without the rule the three pieces are one line image: the scene does test it.
    op::LineImageDetectorParams joined;
    joined.axisMergeAngle = 0;
    op::detectLineImages(image, cv::noArray(), sets, K, joined);
    found = setsOnVertical(sets, center.x, center.y);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_GT(found[0].first, 140);
    EXPECT_GT(found[0].second, 150);
}

/// The rule stops at axisMergeAngle: a line image whose plane lies 30 degrees from the axis
/// (a circle passing 60 px from the center), broken by an occluder where it comes closest to
/// the center, still joins its two pieces, which lie on either side of the axis in its plane.
TEST(DetectLineImages, JoinsTheLineImagesOfPlanesFurtherFromTheAxis)
{
    const double f = 80;
    const cv::Point2d center(200, 200);
    // n = (cos 30, 0, sin 30): the circle of center 2 f (n_x, n_y) / n_z and radius 2 f / n_z.
    const double radius = 2 * f / 0.5;
    const double offset = std::sqrt(radius * radius - 4 * f * f);
    cv::Mat image(400, 400, CV_8UC1, cv::Scalar(190));
    const int shift = 4;  // 1/16 px
    cv::circle(image, cv::Point(cvRound((center.x + offset) * 16), cvRound(center.y * 16)),
               cvRound(radius * 16), cv::Scalar(80), cv::FILLED, cv::LINE_AA, shift);
    const double nearest = center.x + offset - radius;  // x of the point nearest the center
    cv::rectangle(image, cv::Rect(cvRound(nearest) - 12, 190, 24, 20), cv::Scalar(135), cv::FILLED);
    const cv::Matx33d K = op::composeCameraMatrix(f, center);
    const cv::Vec3d normal(std::cos(CV_PI / 6), 0, std::sin(CV_PI / 6));

    // The sets on that line image: how many of their points lie above the center, and below.
    const auto onCircle = [&](const op::LineImageDetectorParams& params) {
        std::vector<cv::Mat> sets;
        op::detectLineImages(image, cv::noArray(), sets, K, params);
        std::vector<std::pair<int, int>> found;
        for (const cv::Mat& set : sets)
        {
            cv::Mat distances;
            op::lineImageDistances(set, normal, K, cv::noArray(), 1, distances);
            double worst = 0;
            cv::minMaxLoc(cv::abs(distances), nullptr, &worst);
            if (worst > 2)  // within the drawing's antialiasing of the circle
                continue;
            std::pair<int, int> count(0, 0);
            for (int j = 0; j < set.rows; ++j)
                (set.at<cv::Vec2d>(j)[1] < center.y ? count.first : count.second) += 1;
            found.push_back(count);
        }
        return found;
    };
    std::vector<std::pair<int, int>> found = onCircle(op::LineImageDetectorParams());
    ASSERT_EQ(found.size(), 1u);
    EXPECT_GT(found[0].first, 150);
    EXPECT_GT(found[0].second, 150);

    // An angle beyond the plane's splits it: the scene does test where the rule stops.
    op::LineImageDetectorParams wide;
    wide.axisMergeAngle = 40;
    found = onCircle(wide);
    ASSERT_EQ(found.size(), 2u);
}

// ---------------------------------------------------------------------------------------
// Bad input.

TEST(DetectLineImages, RejectsBadInput)
{
    std::vector<cv::Mat> sets;
    const cv::Mat grey(64, 64, CV_8UC1, cv::Scalar(0));
    EXPECT_THROW(op::detectLineImages(cv::Mat(), cv::noArray(), sets), cv::Exception);
    EXPECT_THROW(op::detectLineImages(cv::Mat(64, 64, CV_16UC1), cv::noArray(), sets),
                 cv::Exception);
    EXPECT_THROW(op::detectLineImages(cv::Mat(64, 64, CV_32FC1), cv::noArray(), sets),
                 cv::Exception);
    EXPECT_THROW(op::detectLineImages(cv::Mat(64, 64, CV_8UC4), cv::noArray(), sets),
                 cv::Exception);
    EXPECT_THROW(op::detectLineImages(cv::Mat(4, 4, CV_8UC1), cv::noArray(), sets),
                 cv::Exception);
    // The mask: another size, another type.
    EXPECT_THROW(op::detectLineImages(grey, cv::Mat(64, 63, CV_8UC1), sets), cv::Exception);
    EXPECT_THROW(op::detectLineImages(grey, cv::Mat(64, 64, CV_32FC1), sets), cv::Exception);
    // K: NaN, a matrix that is no camera matrix, a wrong shape.
    cv::Matx33d K = op::composeCameraMatrix(20, cv::Point2d(32, 32));
    cv::Matx33d nanK = K;
    nanK(0, 2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(op::detectLineImages(grey, cv::noArray(), sets, nanK), cv::Exception);
    cv::Matx33d negative = K;
    negative(0, 0) = -40;
    EXPECT_THROW(op::detectLineImages(grey, cv::noArray(), sets, negative), cv::Exception);
    EXPECT_THROW(op::detectLineImages(grey, cv::noArray(), sets, cv::Mat::eye(2, 3, CV_64F)),
                 cv::Exception);
    EXPECT_NO_THROW(op::detectLineImages(grey, cv::noArray(), sets, K));
}

TEST(DetectLineImages, ExceptionsSayWhatIsWrong)
{
    std::vector<cv::Mat> sets;
    const cv::Mat grey(64, 64, CV_8UC1, cv::Scalar(0));
    try
    {
        op::detectLineImages(grey, cv::Mat(32, 64, CV_8UC1), sets);
        FAIL() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("mask is 64x32, the image 64x64"), std::string::npos) << e.err;
    }
    try
    {
        op::detectLineImages(cv::Mat(8, 8, CV_16UC1), cv::noArray(), sets);
        FAIL() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("CV_8UC1 or CV_8UC3"), std::string::npos) << e.err;
    }
}

TEST(DetectLineImages, RejectsParametersOutOfRange)
{
    std::vector<cv::Mat> sets;
    const cv::Mat grey(64, 64, CV_8UC1, cv::Scalar(0));
    auto expectThrow = [&](void (*change)(op::LineImageDetectorParams&), const char* field) {
        op::LineImageDetectorParams p;
        change(p);
        try
        {
            op::detectLineImages(grey, cv::noArray(), sets, cv::noArray(), p);
            ADD_FAILURE() << field << ": no exception";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(e.err.find(field), std::string::npos) << e.err;
        }
    };
    expectThrow([](op::LineImageDetectorParams& p) { p.blurSigma = -1; }, "blurSigma");
    expectThrow([](op::LineImageDetectorParams& p) { p.lowThreshold = 0; }, "lowThreshold");
    expectThrow([](op::LineImageDetectorParams& p) { p.highThreshold = 10; }, "lowThreshold");
    expectThrow([](op::LineImageDetectorParams& p) { p.maskMargin = -1; }, "maskMargin");
    expectThrow([](op::LineImageDetectorParams& p) { p.maxGap = -1; }, "maxGap");
    expectThrow([](op::LineImageDetectorParams& p) { p.minChainLength = 2; }, "minChainLength");
    expectThrow([](op::LineImageDetectorParams& p) { p.cornerAngle = 0; }, "cornerAngle");
    expectThrow([](op::LineImageDetectorParams& p) { p.minArcLength = 2; }, "minArcLength");
    expectThrow([](op::LineImageDetectorParams& p) { p.inlierThreshold = 0; }, "inlierThreshold");
    expectThrow([](op::LineImageDetectorParams& p) { p.ransacIterations = 0; }, "ransacIterations");
    expectThrow([](op::LineImageDetectorParams& p) { p.maxArcRms = std::nan(""); }, "maxArcRms");
    expectThrow([](op::LineImageDetectorParams& p) { p.mergeThreshold = -1; }, "mergeThreshold");
    expectThrow([](op::LineImageDetectorParams& p) { p.axisMergeAngle = -1; }, "axisMergeAngle");
    expectThrow([](op::LineImageDetectorParams& p) { p.axisMergeAngle = 91; }, "axisMergeAngle");
    expectThrow([](op::LineImageDetectorParams& p) { p.axisMergeAngle = std::nan(""); }, "axisMergeAngle");
    expectThrow([](op::LineImageDetectorParams& p) { p.minRadius = -1; }, "minRadius");
    expectThrow([](op::LineImageDetectorParams& p) { p.darkLevel = std::nan(""); }, "darkLevel");
    expectThrow([](op::LineImageDetectorParams& p) { p.maxLineImages = -1; }, "maxLineImages");
    expectThrow([](op::LineImageDetectorParams& p) { p.imageBlurSigma = std::nan(""); }, "imageBlurSigma");
    expectThrow([](op::LineImageDetectorParams& p) { p.imageBlurSigma = 51; }, "imageBlurSigma");
}

// ---------------------------------------------------------------------------------------
// Thin stripes: the two edges of a bar 1 to 3 px wide push each other's gradient peak away.

/// The median over the detected sets of |mean signed distance| to the true edge nearest them
/// (sets within 1 px RMS of one): a systematic offset of whole edges, which is what biases the
/// calibration, while the noise of single points averages out along a set.
double medianEdgeOffset(const std::string& image, const std::string& truth,
                        const op::LineImageDetectorParams& params, size_t* matched)
{
    const Scene scene = loadScene(image, truth);
    std::vector<cv::Mat> sets;
    op::detectLineImages(scene.image, cv::noArray(), sets, cv::noArray(), params);
    std::vector<double> offsets;
    for (const cv::Mat& set : sets)
    {
        double best = std::numeric_limits<double>::infinity(), mean = 0;
        for (const cv::Vec3d& n : scene.normals)
        {
            cv::Mat d;
            const double rms = op::lineImageDistances(set, n, scene.K, cv::noArray(), 1, d);
            if (rms < best)
            {
                best = rms;
                mean = cv::mean(d)[0];
            }
        }
        if (best < 1.0)
            offsets.push_back(std::abs(mean));
    }
    *matched = offsets.size();
    if (offsets.empty())
        return std::numeric_limits<double>::infinity();
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
    return offsets[offsets.size() / 2];
}

struct StripeExpectation
{
    const char* image;
    const char* truth;
    double maxCorrected;  // px, median |mean offset| of a set with the correction
    double minGain;       // the least ratio of that median without the correction to with it
};

void PrintTo(const StripeExpectation& e, std::ostream* os) { *os << e.image; }

class StripeCorrection : public ::testing::TestWithParam<StripeExpectation>
{
};

/// The grid renders of Table 1 (bars 1 to 5 px wide): with stripeCorrection, whole sets sit
/// on their true edges; without it, they sit several times farther off.
TEST_P(StripeCorrection, PutsTheEdgesOfThinBarsOnTheirTrueEdges)
{
    const StripeExpectation e = GetParam();
    op::LineImageDetectorParams corrected, uncorrected;
    uncorrected.stripeCorrection = false;
    size_t nCorrected = 0, nUncorrected = 0;
    const double with = medianEdgeOffset(e.image, e.truth, corrected, &nCorrected);
    const double without = medianEdgeOffset(e.image, e.truth, uncorrected, &nUncorrected);
    measured("%s: median offset of a set %.4f px (%zu sets), without the correction %.4f px (%zu)",
             e.image, with, nCorrected, without, nUncorrected);
    EXPECT_GE(nCorrected, 20u);
    EXPECT_LE(with, e.maxCorrected);
    EXPECT_GE(without, e.minGain * with);
}

// Measured (with / without the correction): grid_clean_2 0.077 / 0.243 px, grid_noisy_2
// 0.111 / 0.405 px (pose 2 sees many bars under 1.5 px, whose edges stay out by up to 0.3 px),
// detect_grid 0.033 / 0.072 px (fewer thin bars). The bounds are 1.5 times that; the gains,
// 3.2, 3.6 and 2.2, must stay above 2.5, 2.5 and 1.8.
INSTANTIATE_TEST_SUITE_P(
        Renders, StripeCorrection,
        ::testing::Values(StripeExpectation{"table1/grid_clean_2.png", "table1/grid_clean_2.yml.gz", 0.115, 2.5},
                          StripeExpectation{"table1/grid_noisy_2.jpg", "table1/grid_noisy_2.yml.gz", 0.165, 2.5},
                          StripeExpectation{"detect_grid.png", "detect_grid.yml.gz", 0.05, 1.8}),
        [](const ::testing::TestParamInfo<StripeExpectation>& info) {
            std::string name = info.param.image;
            name = name.substr(name.find('/') + 1);
            return name.substr(0, name.find('.'));
        });

/// The correction needs the picture's blur; given, it is not estimated, and a wrong one moves
/// the edges.
TEST(StripeCorrection, UsesTheGivenBlurOfThePicture)
{
    op::LineImageDetectorParams estimated, sharp, blurred;
    sharp.imageBlurSigma = 0;
    blurred.imageBlurSigma = 1.5;
    size_t n = 0;
    const double e = medianEdgeOffset("table1/grid_noisy_2.jpg", "table1/grid_noisy_2.yml.gz", estimated, &n);
    const double s = medianEdgeOffset("table1/grid_noisy_2.jpg", "table1/grid_noisy_2.yml.gz", sharp, &n);
    const double b = medianEdgeOffset("table1/grid_noisy_2.jpg", "table1/grid_noisy_2.yml.gz", blurred, &n);
    measured("median offset of a set: blur estimated %.4f px, taken as 0 %.4f px, as 1.5 %.4f px",
             e, s, b);
    EXPECT_LT(e, s);
    EXPECT_LT(e, b);
}

/// The sets of the picture with these parameters, all their points in one matrix.
cv::Mat allPoints(const cv::Mat& image, const op::LineImageDetectorParams& params)
{
    std::vector<cv::Mat> sets;
    op::detectLineImages(image, cv::noArray(), sets, cv::noArray(), params);
    cv::Mat all;
    if (!sets.empty())
        cv::vconcat(sets, all);
    return all;
}

/// Beyond a total blur of 3 px (the picture's and blurSigma) the shifts are not simulated and
/// no edge moves; within it they do.
TEST(StripeCorrection, LeavesPicturesBlurredBeyondItsRangeAlone)
{
    const cv::Mat image = cv::imread(renderPath("table1/grid_clean_2.png"), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty());
    op::LineImageDetectorParams off, beyond, within;
    off.stripeCorrection = false;
    beyond.imageBlurSigma = 10;
    within.imageBlurSigma = 2.9;
    const cv::Mat uncorrected = allPoints(image, off);
    ASSERT_GT(uncorrected.rows, 1000);
    const cv::Mat a = allPoints(image, beyond);
    ASSERT_EQ(a.size(), uncorrected.size());
    EXPECT_EQ(cv::norm(a, uncorrected, cv::NORM_INF), 0);
    const cv::Mat b = allPoints(image, within);
    EXPECT_TRUE(b.size() != uncorrected.size() || cv::norm(b, uncorrected, cv::NORM_INF) > 0.1);
    // The smoothing counts towards the 3 px.
    off.blurSigma = 3.5;
    beyond.blurSigma = 3.5;
    beyond.imageBlurSigma = 0;
    const cv::Mat smoothed = allPoints(image, off);
    const cv::Mat c = allPoints(image, beyond);
    ASSERT_EQ(c.size(), smoothed.size());
    EXPECT_EQ(cv::norm(c, smoothed, cv::NORM_INF), 0);
}

}  // namespace
