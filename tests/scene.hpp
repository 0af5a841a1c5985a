// Scenes with chosen line images, for the tests that need more control than
// cv::omnipara::simulateLineImages gives.
#ifndef OMNIPARA_TESTS_SCENE_HPP
#define OMNIPARA_TESTS_SCENE_HPP

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

namespace omnipara_test {

/// Pixels of `count` rays spread over `arcDegrees` of the great circle of the plane with
/// normal n, starting `startDegrees` from the in-plane direction closest to the mirror axis.
inline cv::Mat lineImagePoints(const cv::Vec3d& n, const cv::Matx33d& K, double arcDegrees,
                               int count, double startDegrees = 0)
{
    const cv::Vec3d unit = cv::normalize(n);
    cv::Vec3d e1 = cv::Vec3d(0, 0, 1) - unit[2] * unit;
    if (cv::norm(e1) < 1e-9)
        e1 = cv::Vec3d(1, 0, 0);
    e1 = cv::normalize(e1);
    const cv::Vec3d e2 = unit.cross(e1);
    std::vector<cv::Vec3d> rays;
    for (int j = 0; j < count; ++j)
    {
        const double phi = (startDegrees + arcDegrees * j / (count - 1)) * CV_PI / 180;
        rays.push_back(std::cos(phi) * e1 + std::sin(phi) * e2);
    }
    cv::Mat pixels;
    cv::omnipara::projectPoints(rays, pixels, K);
    return pixels.reshape(1, count);
}

/// A random unit vector (uniform on the sphere).
inline cv::Vec3d randomUnit(cv::RNG& rng)
{
    cv::Vec3d v(rng.gaussian(1), rng.gaussian(1), rng.gaussian(1));
    return cv::normalize(v);
}

/// An arc of a random circle that is not a line image: center within 400 px of `near`, radius
/// 30 to 400 px, the arc drawn like the simulation's subtended angles, `count` points, Gaussian
/// noise `sigma`.
inline cv::Mat impostorArc(cv::RNG& rng, cv::Point2d near, int count, double sigma)
{
    const cv::Point2d center = near + cv::Point2d(rng.uniform(-400.0, 400.0), rng.uniform(-400.0, 400.0));
    const double radius = rng.uniform(30.0, 400.0), start = rng.uniform(0.0, 2 * CV_PI);
    const double arc = std::max(45.0, std::min(180.0, 90 + rng.gaussian(28))) * CV_PI / 180;
    cv::Mat points(count, 2, CV_64F);
    for (int j = 0; j < count; ++j)
    {
        const double a = start + arc * rng.uniform(0.0, 1.0);
        points.at<double>(j, 0) = center.x + radius * std::cos(a) + rng.gaussian(sigma);
        points.at<double>(j, 1) = center.y + radius * std::sin(a) + rng.gaussian(sigma);
    }
    return points;
}

}  // namespace omnipara_test

#endif  // OMNIPARA_TESTS_SCENE_HPP
