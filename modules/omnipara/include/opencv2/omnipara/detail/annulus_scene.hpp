// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
//
// A scene of a real device for the calibration with distortion and xi: long line images in the
// annulus that a real paracatadioptric picture shows (its own lens hides the rays near the
// mirror axis, the mirror's rim those beyond some angle past the horizon). Used by
// omnipara_accuracy's --distortion mode (samples/paper/accuracy_distortion.hpp) and by
// tests/test_distortion_calibration.cpp. Header-only, a detail of the module, not its API:
// opencv2/omnipara.hpp does not include it.
#ifndef OPENCV_OMNIPARA_DETAIL_ANNULUS_SCENE_HPP
#define OPENCV_OMNIPARA_DETAIL_ANNULUS_SCENE_HPP

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

namespace cv {
namespace omnipara {
namespace detail {

struct AnnulusParams
{
    int lines = 20;
    int pointsPerLine = 40;
    double minAngle = 25, maxAngle = 98;  ///< degrees off the mirror axis (0, 0, 1)
    double minArc = 40, maxArc = 90;      ///< degrees of the great circle each line spans
    double f = 200;
    cv::Point2d center = cv::Point2d(640, 512);
    double xi = 1;
    cv::Vec4d distortion = cv::Vec4d(-0.06, 0, 0, 0);
    double sigma = 0.3;
    int seed = 0;
};

/// The ten parameters of a camera in the order of calibrateParacatadioptric's deviations:
/// (f, cx, cy, a, beta, xi, k1, k2, p1, p2); an empty D is no distortion.
inline cv::Vec<double, 10> parametersOf(const cv::Matx33d& K, const cv::Mat& D, double xi)
{
    double f, aspect, skew;
    cv::Point2d c;
    cv::omnipara::decomposeCameraMatrix(K, f, c, aspect, skew);
    cv::Vec4d d(0, 0, 0, 0);
    if (!D.empty())
        D.reshape(1, 4).convertTo(d, CV_64F);
    return cv::Vec<double, 10>(f, c.x, c.y, aspect, skew, xi, d[0], d[1], d[2], d[3]);
}

struct AnnulusScene
{
    std::vector<cv::Mat> noisy, clean;  ///< pointsPerLine x 2 CV_64F each
    cv::Matx33d K;
    cv::Vec4d distortion;
    double xi = 1;
};

/// For each line: a plane with a uniform normal and an arc of its great circle (a central ray
/// in the annulus, a span uniform in [minArc, maxArc]) of which at least half lies in the
/// annulus; the points at angles uniform on the arc, redrawn outside the annulus; projected
/// with (K, D, xi) and Gaussian noise sigma on each coordinate.
inline AnnulusScene annulusScene(const AnnulusParams& p)
{
    cv::RNG rng(0x616e6e756c7573ull + static_cast<uint64>(p.seed) * 7919);
    AnnulusScene s;
    s.K = cv::omnipara::composeCameraMatrix(p.f, p.center, 1.0, 0.0);
    s.distortion = p.distortion;
    s.xi = p.xi;
    const double cosMin = std::cos(p.minAngle * CV_PI / 180), cosMax = std::cos(p.maxAngle * CV_PI / 180);
    auto inAnnulus = [&](const cv::Vec3d& ray) { return ray[2] <= cosMin && ray[2] >= cosMax; };
    for (int i = 0; i < p.lines; ++i)
    {
        cv::Vec3d e1, e2;
        double central = 0, half = 0;
        for (;;)
        {
            cv::Vec3d n(rng.gaussian(1), rng.gaussian(1), rng.gaussian(1));
            if (cv::norm(n) < 1e-9)
                continue;
            n = cv::normalize(n);
            e1 = cv::Vec3d(0, 0, 1) - n[2] * n;
            e1 = cv::norm(e1) > 1e-9 ? cv::normalize(e1) : cv::Vec3d(1, 0, 0);
            e2 = n.cross(e1);
            central = rng.uniform(0.0, 2 * CV_PI);
            half = rng.uniform(p.minArc, p.maxArc) * CV_PI / 360;
            if (!inAnnulus(std::cos(central) * e1 + std::sin(central) * e2))
                continue;
            int visible = 0;
            for (int k = 0; k <= 50; ++k)
            {
                const double phi = central - half + 2 * half * k / 50;
                visible += inAnnulus(std::cos(phi) * e1 + std::sin(phi) * e2);
            }
            if (visible >= 26)
                break;
        }
        std::vector<cv::Vec3d> rays;
        while (static_cast<int>(rays.size()) < p.pointsPerLine)
        {
            const double phi = central + rng.uniform(-half, half);
            const cv::Vec3d ray = std::cos(phi) * e1 + std::sin(phi) * e2;
            if (inAnnulus(ray))
                rays.push_back(ray);
        }
        cv::Mat pixels;
        cv::omnipara::projectPoints(rays, pixels, s.K, p.distortion, p.xi);
        cv::Mat clean = pixels.reshape(1, p.pointsPerLine).clone(), noisy = clean.clone();
        for (int j = 0; j < p.pointsPerLine; ++j)
            for (int c = 0; c < 2; ++c)
                noisy.at<double>(j, c) += rng.gaussian(p.sigma);
        s.clean.push_back(clean);
        s.noisy.push_back(noisy);
    }
    return s;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETAIL_ANNULUS_SCENE_HPP
