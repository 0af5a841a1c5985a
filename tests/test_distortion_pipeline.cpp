// Real devices on a render: the room seen through a lens with the distortion of a real device
// (data/render/detect_room_distorted.*, k1 = -0.06). Detection with the distorted camera,
// omnipara_calibrate --image with and without --distortion against the truth, and the
// straightness of the true edges in perspective views unwarped with each estimate.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/omnipara.hpp>


namespace {

namespace op = cv::omnipara;


const std::string kRender = std::string(OMNIPARA_DATA_DIR) + "/render/detect_room_distorted";

/// The render and its ground truth: the camera and the true edges (their pixels and planes).
struct DistortedRender
{
    cv::Mat image;
    cv::Matx33d K;
    cv::Mat D;
    double xi = 1;
    std::vector<std::vector<cv::Vec2d>> edges;
    std::vector<cv::Vec3d> normals;
};

const DistortedRender& distortedRender()
{
    static const DistortedRender r = [] {
        DistortedRender out;
        out.image = cv::imread(kRender + ".png", cv::IMREAD_GRAYSCALE);
        cv::FileStorage fs(kRender + ".yml.gz", cv::FileStorage::READ);
        cv::Mat K;
        fs["camera_matrix"] >> K;
        out.K = cv::Matx33d(K);
        fs["distortion_coefficients"] >> out.D;
        out.xi = static_cast<double>(fs["xi"]);
        for (const cv::FileNode& e : fs["edges"])
        {
            cv::Mat points, normal;
            e["points"] >> points;
            e["normal"] >> normal;
            if (points.rows < 8)
                continue;
            cv::Mat p64;
            points.convertTo(p64, CV_64F);
            std::vector<cv::Vec2d> pixels;
            for (int i = 0; i < p64.rows; ++i)
                pixels.emplace_back(p64.at<double>(i, 0), p64.at<double>(i, 1));
            out.edges.push_back(pixels);
            out.normals.push_back(cv::Vec3d(normal.reshape(1, 3)));
        }
        return out;
    }();
    return r;
}

/// The RMS distance in pixels of the true edges, unwarped with the camera (K, D, xi), from
/// straight lines: each edge seen in a 1024 px wide perspective view of 90 degrees aimed at
/// its middle, its points within 40 degrees of the view's axis, a total-least-squares line
/// fitted to them.
double straightnessRms(const DistortedRender& r, const cv::Matx33d& K, const cv::Mat& D, double xi)
{
    const double F = 512;  // (1024 / 2) / tan(45 degrees)
    double sum2 = 0;
    int count = 0;
    for (const std::vector<cv::Vec2d>& edge : r.edges)
    {
        cv::Mat rays;
        op::backprojectPoints(edge, rays, K, D, xi);
        const cv::Vec3d middle = rays.at<cv::Vec3d>(rays.rows / 2);
        std::vector<cv::Vec2d> view;
        // The view's axis along the middle ray: any orthonormal frame around it.
        const cv::Vec3d seed = std::abs(middle[2]) < 0.9 ? cv::Vec3d(0, 0, 1) : cv::Vec3d(1, 0, 0);
        const cv::Vec3d ex = cv::normalize(seed.cross(middle)), ey = middle.cross(ex);
        for (int i = 0; i < rays.rows; ++i)
        {
            const cv::Vec3d X = rays.at<cv::Vec3d>(i);
            const double z = X.dot(middle);
            if (z > std::cos(40 * CV_PI / 180))
                view.emplace_back(F * X.dot(ex) / z, F * X.dot(ey) / z);
        }
        if (view.size() < 6)
            continue;
        cv::Vec2d mean(0, 0);
        for (const cv::Vec2d& p : view)
            mean += p;
        mean /= static_cast<double>(view.size());
        cv::Matx22d S = cv::Matx22d::zeros();
        for (const cv::Vec2d& p : view)
            S += (p - mean) * (p - mean).t();
        cv::Vec2d eigenvalues;
        cv::Matx22d eigenvectors;
        cv::eigen(S, eigenvalues, eigenvectors);
        // The smallest eigenvalue is the sum of the squared distances to the best line.
        sum2 += eigenvalues[1];
        count += static_cast<int>(view.size());
    }
    return std::sqrt(sum2 / count);
}

}  // namespace

TEST(DistortedRender, TheTrueCameraMakesTheTrueEdgesStraight)
{
    // The measure itself: with the true camera the unwarped edges are straight to the float
    // rounding of the ground truth's pixels; ignoring the distortion bends them by pixels.
    const DistortedRender& r = distortedRender();
    ASSERT_FALSE(r.image.empty());
    ASSERT_GT(r.edges.size(), 100u);
    EXPECT_LT(straightnessRms(r, r.K, r.D, r.xi), 0.01);
    EXPECT_GT(straightnessRms(r, r.K, cv::Mat(), 1.0), 1.0);
}

/// What a detection gave: its points, and how many sets lie more than 0.5 px RMS from every
/// true line image.
struct DetectionScore
{
    size_t sets = 0;
    int points = 0, off = 0;
};

DetectionScore scoreDetection(const DistortedRender& r, const std::vector<cv::Mat>& sets)
{
    DetectionScore s;
    s.sets = sets.size();
    for (const cv::Mat& set : sets)
    {
        double best = 1e9;
        for (const cv::Vec3d& n : r.normals)
            best = std::min(best, op::lineImageDistances(set, n, r.K, r.D, r.xi));
        s.off += best > 0.5;
        s.points += set.rows;
    }
    return s;
}

TEST(DistortedRender, DetectionWithTheDistortedCameraFollowsItsLineImages)
{
    // The second pass of a calibration detects with the rough camera: its constrained fits
    // must follow the distorted line images, or they cut them short. Measured: 25536 points
    // with the distortion, 20489 with K alone (22 and 29 sets off by more than 0.5 px, of 100;
    // the detector's edges lie about 0.4 px off the true ones here, 0.36 px on the same room
    // without distortion).
    const DistortedRender& r = distortedRender();
    std::vector<cv::Mat> withD, withoutD;
    op::detectLineImages(r.image, cv::noArray(), withD, r.K, r.D, r.xi);
    op::detectLineImages(r.image, cv::noArray(), withoutD, r.K);
    const DetectionScore a = scoreDetection(r, withD), b = scoreDetection(r, withoutD);
    EXPECT_GE(a.sets, 50u);
    EXPECT_GT(a.points, 1.15 * b.points) << "with D " << a.points << ", without " << b.points;
    EXPECT_LE(a.off, b.off);
    EXPECT_LE(a.off, 0.3 * a.sets);
}

TEST(DistortedRender, DetectionRefusesDistortionWithoutACameraMatrix)
{
    const DistortedRender& r = distortedRender();
    std::vector<cv::Mat> sets;
    EXPECT_THROW(op::detectLineImages(r.image, cv::noArray(), sets, cv::noArray(), r.D, 1.0),
                 cv::Exception);
    EXPECT_THROW(op::detectLineImages(r.image, cv::noArray(), sets, r.K, cv::Vec3d(0, 0, 0), 1.0),
                 cv::Exception);
}
