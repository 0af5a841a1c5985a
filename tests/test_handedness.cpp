// Tests of handedness: a catadioptric picture is the mirror image of its scene, and every view
// made from it (perspective, panorama, longitude-latitude, a rectified plane) shows the scene
// as an eye at the viewpoint sees it. The scene is rendered through the physical device (a
// right-handed lens, test_renderer.cpp holds it to the mirror equation), so that nothing here
// shares a convention with the views it checks; a real picture's text confirms it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>
#ifdef OMNIPARA_HAVE_RENDERER
#include <omnipara/renderer.hpp>
#endif

#include "measured.hpp"

namespace {

using omnipara_test::measured;

namespace op = cv::omnipara;

/// viewRotation's yaw and pitch that aim a view's axis at the unit direction d.
cv::Matx33d aimedAt(const cv::Vec3d& d)
{
    const double pitch = std::acos(d[2]) * 180 / CV_PI;
    const double yaw = std::atan2(d[0], -d[1]) * 180 / CV_PI;
    return op::viewRotation(yaw, pitch, 0);
}

#ifdef OMNIPARA_HAVE_RENDERER
namespace r = cv::omnipara::render;

/// Three coloured squares on a wall at x = 2 m: red, green and blue at the corners of an L.
struct Mark
{
    cv::Vec3d red{1.99, 0.0, 0.3}, green{1.99, 0.45, 0.3}, blue{1.99, 0.0, 0.75};

    /// The orientation of the three as an eye at the origin sees them: the sign of
    /// det[red, green, blue], which is that of the 2D cross product (green - red) x
    /// (blue - red) in any pinhole view of them (x right, y down).
    int orientation() const
    {
        return cv::determinant(cv::Matx33d(red[0], green[0], blue[0], red[1], green[1], blue[1],
                                           red[2], green[2], blue[2])) > 0 ? 1 : -1;
    }
};

r::Scene markScene(const Mark& mark)
{
    r::Scene scene;
    scene.name = "mark";
    r::Material wall;
    wall.albedo = cv::Vec3f(0.2f, 0.2f, 0.2f);
    scene.addQuad(cv::Vec3d(2, -3, -2), cv::Vec3d(0, 6, 0), cv::Vec3d(0, 0, 4), wall, "wall");
    scene.planes.push_back({"wall", cv::Vec3d(-1, 0, 0), cv::Vec3d(2, 0, 0)});
    const cv::Vec3f colours[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const cv::Vec3d centers[3] = {mark.red, mark.green, mark.blue};
    for (int i = 0; i < 3; ++i)
    {
        r::Material light;
        light.type = r::Material::EMISSIVE;
        light.albedo = colours[i];
        const double half = 0.07;
        scene.addQuad(centers[i] - cv::Vec3d(0, half, half), cv::Vec3d(0, 2 * half, 0),
                      cv::Vec3d(0, 0, 2 * half), light, "dot", false);
    }
    return scene;
}

/// The orientation of the mark in an 8-bit RGB image: the centroids of the pixels of each
/// colour, the sign of (green - red) x (blue - red); 0 when a colour is missing.
int orientationIn(const cv::Mat& rgb)
{
    cv::Point2d c[3];
    for (int k = 0; k < 3; ++k)
    {
        cv::Mat planes[3], mask;
        cv::split(rgb, planes);
        mask = (planes[k] > 150) & (planes[(k + 1) % 3] < 60) & (planes[(k + 2) % 3] < 60);
        const cv::Moments m = cv::moments(mask, true);
        if (m.m00 < 4)
            return 0;
        c[k] = cv::Point2d(m.m10 / m.m00, m.m01 / m.m00);
    }
    const cv::Point2d a = c[1] - c[0], b = c[2] - c[0];
    return a.x * b.y - a.y * b.x > 0 ? 1 : -1;
}

class Handedness : public ::testing::Test
{
protected:
    void SetUp() override
    {
        device.imageSize = cv::Size(512, 512);
        device.f = 110;
        device.center = cv::Point2d(255.5, 255.5);
        device.fov = 210;
        const r::Renderer renderer(markScene(mark));
        r::RenderOptions options;
        options.samplesPerPixel = 4;
        const r::Pose pose;  // the device frame is the world's
        cv::Mat linear = renderer.render(device, pose, options);
        linear.convertTo(picture, CV_8UC3, 255);
        truth = renderer.groundTruth(device, pose);
        K = device.cameraMatrix();
        // The mark's direction in the scene frame (the device frame).
        toMark = cv::normalize(mark.red + mark.green + mark.blue);
    }

    cv::Mat view(const cv::Matx33d& R, const cv::Matx33d& newK, cv::Size size, int kind) const
    {
        cv::Mat mapX, mapY, out;
        op::initUnwarpMaps(K, cv::noArray(), 1.0, R, newK, size, CV_32FC1, mapX, mapY, kind);
        cv::remap(picture, out, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
        return out;
    }

    Mark mark;
    r::Device device;
    cv::Mat picture;
    r::GroundTruth truth;
    cv::Matx33d K;
    cv::Vec3d toMark;
};

// The picture itself is a mirror image, as a real device's is.
TEST_F(Handedness, ThePictureIsTheMirrorImageOfTheScene)
{
    EXPECT_EQ(orientationIn(picture), -mark.orientation());
}

TEST_F(Handedness, APerspectiveViewKeepsTheScenes)
{
    const cv::Size size(240, 240);
    const cv::Mat v = view(aimedAt(toMark), op::perspectiveViewMatrix(size, 60), size,
                           op::VIEW_PERSPECTIVE);
    EXPECT_EQ(orientationIn(v), mark.orientation());
    // cv::omnidir's convention, aimed at the mark's direction in the camera frame: mirrored.
    const cv::Vec3d inCamera(toMark[0], -toMark[1], toMark[2]);
    const cv::Mat mirrored = view(aimedAt(inCamera), op::perspectiveViewMatrix(size, 60), size,
                                  op::VIEW_PERSPECTIVE | op::VIEW_CAMERA_FRAME);
    EXPECT_EQ(orientationIn(mirrored), -mark.orientation());
}

TEST_F(Handedness, APanoramaKeepsTheScenes)
{
    const cv::Size size(1080, 240);
    const cv::Mat v = view(cv::Matx33d::eye(), op::panoramaViewMatrix(size, -60, 30), size,
                           op::VIEW_CYLINDRICAL);
    EXPECT_EQ(orientationIn(v), mark.orientation());
}

TEST_F(Handedness, ALongitudeLatitudeViewKeepsTheScenes)
{
    // The mark at longitude p = pi / 2, latitude q = 0 of the view, (0, -1, 0) in its frame:
    // the rows of R are the view's axes in the scene frame.
    const cv::Vec3d y = -toMark, x = cv::normalize(cv::Vec3d(0, 0, 1).cross(y)), z = x.cross(y);
    const cv::Matx33d R(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
    const cv::Size size(360, 360);
    const cv::Matx33d newK(size.width / CV_PI, 0, 0, 0, size.height / (2 * CV_PI),
                           size.height / 2.0, 0, 0, 1);
    const cv::Mat v = view(R, newK, size, op::VIEW_LONGLAT);
    EXPECT_EQ(orientationIn(v), mark.orientation());
}

TEST_F(Handedness, TheRectifiedWallKeepsTheScenes)
{
    ASSERT_EQ(truth.planes.size(), 1u);
    cv::Mat mapX, mapY, rectified;
    op::initRectifyMaps(K, truth.planes[0].normal, cv::Size(300, 300), 300, CV_32FC1, mapX, mapY,
                        0, cv::Point2d(0.11, 0.26));
    cv::remap(picture, rectified, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    EXPECT_EQ(orientationIn(rectified), mark.orientation());
}

#endif  // OMNIPARA_HAVE_RENDERER

/// The best normalised correlation in `view` of `patch` scaled by `scale` and turned by any
/// multiple of 6 degrees.
double bestMatchAtAnyAngle(const cv::Mat& view, const cv::Mat& patch, double scale)
{
    double best = -1;
    const int side = cvCeil(scale * std::hypot(patch.cols, patch.rows));
    for (int angle = 0; angle < 360; angle += 6)
    {
        cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(patch.cols / 2.f, patch.rows / 2.f),
                                            angle, scale);
        M.at<double>(0, 2) += (side - patch.cols) / 2.0;
        M.at<double>(1, 2) += (side - patch.rows) / 2.0;
        cv::Mat turned, mask, scores;
        cv::warpAffine(patch, turned, M, cv::Size(side, side), cv::INTER_LINEAR);
        cv::warpAffine(cv::Mat::ones(patch.size(), CV_32F), mask, M, cv::Size(side, side),
                       cv::INTER_NEAREST);
        cv::matchTemplate(view, turned, scores, cv::TM_CCOEFF_NORMED, mask);
        cv::patchNaNs(scores, -1);
        double m = 0;
        cv::minMaxLoc(scores, nullptr, &m);
        best = std::max(best, m);
    }
    return best;
}

// The strap of the camera in paracat_1024x768_02.jpg reads "SONY" mirrored in the picture, as
// in any mirror. A perspective view of it, from the camera that calibrateFromPictures finds,
// holds the picture's crop of the text flipped left to right (turned and scaled, at a
// correlation near 0.95), not the crop as it is: the text reads. With VIEW_CAMERA_FRAME it is
// the other way round. Which of the two a view holds is decided by its content, at any angle.
TEST(HandednessOnARealPicture, AViewOfTheStrapHoldsThePicturesTextFlipped)
{
    const std::string dir = OMNIPARA_REAL_DIR;
    const cv::Mat picture = cv::imread(dir + "/paracat_1024x768_02.jpg", cv::IMREAD_GRAYSCALE);
    const cv::Mat disc = cv::imread(dir + "/paracat_1024x768_02.pbm", cv::IMREAD_GRAYSCALE);
    if (picture.empty() || disc.empty())
        GTEST_SKIP() << dir << "/paracat_1024x768_02.{jpg,pbm} are not there";
    const cv::Mat usable = disc == 0;  // the mask's black pixels are the mirror's disc
    const op::PictureCalibration c = op::calibrateFromPictures(std::vector<cv::Mat>{picture}, usable);

    // The text, about 24 x 44 px around (524, 500), and the direction of its center.
    cv::Mat text;
    picture(cv::Rect(512, 478, 24, 44)).convertTo(text, CV_32F);
    cv::Mat ray;
    op::backprojectPoints(std::vector<cv::Point2d>{{524, 500}}, ray, c.K);
    const cv::Vec3d inCamera = ray.at<cv::Vec3d>(0), inScene(inCamera[0], -inCamera[1], inCamera[2]);

    const cv::Size size(300, 300);
    const cv::Matx33d newK = op::perspectiveViewMatrix(size, 25);
    for (bool cameraFrame : {false, true})
    {
        SCOPED_TRACE(cameraFrame ? "VIEW_CAMERA_FRAME" : "scene frame");
        cv::Mat mapX, mapY, view;
        op::initUnwarpMaps(c.K, cv::noArray(), 1.0, aimedAt(cameraFrame ? inCamera : inScene),
                           newK, size, CV_32FC1, mapX, mapY,
                           op::VIEW_PERSPECTIVE | (cameraFrame ? op::VIEW_CAMERA_FRAME : 0));
        cv::remap(picture, view, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
        view.convertTo(view, CV_32F);
        // The view's pixels per picture pixel at its center, from the maps' derivatives.
        const int u = size.width / 2, v = size.height / 2;
        const double dxdu = mapX.at<float>(v, u + 1) - mapX.at<float>(v, u);
        const double dxdv = mapX.at<float>(v + 1, u) - mapX.at<float>(v, u);
        const double dydu = mapY.at<float>(v, u + 1) - mapY.at<float>(v, u);
        const double dydv = mapY.at<float>(v + 1, u) - mapY.at<float>(v, u);
        const double scale = 1 / std::sqrt(std::abs(dxdu * dydv - dxdv * dydu));
        cv::Mat flipped;
        cv::flip(text, flipped, 1);
        const double asIs = bestMatchAtAnyAngle(view, text, scale);
        const double mirrored = bestMatchAtAnyAngle(view, flipped, scale);
        measured("%s: the text matches %.3f as it is, %.3f flipped",
                 cameraFrame ? "VIEW_CAMERA_FRAME" : "scene frame", asIs, mirrored);
        const double reads = cameraFrame ? asIs : mirrored, doesNot = cameraFrame ? mirrored : asIs;
        EXPECT_GT(reads, 0.8);
        EXPECT_LT(doesNot, reads - 0.2);
    }
}

}  // namespace
