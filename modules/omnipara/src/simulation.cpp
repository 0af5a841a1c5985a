// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <cmath>

#include "input_arrays.hpp"
#include "intrinsics.hpp"
#include "paracatadioptric_model.hpp"

namespace cv {
namespace omnipara {

namespace {

using Model = detail::ParacatadioptricModel<double>;

/// Draws beyond this many times without success mean that the parameters leave (almost) no
/// room for what is drawn.
const int kMaxDraws = 100000;

const double kMaxPoints = 67108864;  // 2^26

double degrees(double d)
{
    return d * CV_PI / 180;
}

void checkParams(const SimulationParams& p)
{
    CV_CheckGE(p.numLines, 1, "simulateLineImages: numLines");
    CV_CheckGE(p.pointsPerLine, 1, "simulateLineImages: pointsPerLine");
    // An absurd scene is refused before its points are allocated (2^26 points: 1 GiB with the
    // noise-free copy).
    if (static_cast<double>(p.numLines) * p.pointsPerLine > kMaxPoints)
        CV_Error(Error::StsBadSize, cv::format("simulateLineImages: numLines x pointsPerLine must "
                                               "be at most %.0f points, got %d x %d",
                                               kMaxPoints, p.numLines, p.pointsPerLine));
    if (!(p.focalLength > 0) || !(p.aspectRatio > 0) || !(p.centerRange >= 0) ||
        !(p.noiseSigma >= 0) || !std::isfinite(p.skew))
        CV_Error(Error::StsOutOfRange, "simulateLineImages: focalLength and aspectRatio must be "
                                       "positive, centerRange and noiseSigma not negative");
    if (!(p.fieldOfView > 0 && p.fieldOfView < 360))
        CV_Error(Error::StsOutOfRange, cv::format("simulateLineImages: fieldOfView must be in "
                                                  "(0, 360) degrees, got %g", p.fieldOfView));
    if (!(p.subtendedMin > 0 && p.subtendedMin <= p.subtendedMax && p.subtendedMax <= 180) ||
        !(p.subtendedStddev >= 0))
        CV_Error(Error::StsOutOfRange, "simulateLineImages: need 0 < subtendedMin <= "
                                       "subtendedMax <= 180 and subtendedStddev >= 0");
    // A great circle shows at most fieldOfView degrees of itself (through the axis).
    if (p.fieldOfView < p.subtendedMin)
        CV_Error(Error::StsOutOfRange, "simulateLineImages: no line image subtends subtendedMin "
                                       "within a field of view that small");
    if (!(p.xi >= 0) || !std::isfinite(p.xi))
        CV_Error(Error::StsOutOfRange, cv::format("simulateLineImages: xi must be finite and "
                                                  ">= 0, got %g", p.xi));
    for (int k = 0; k < 4; ++k)
        if (!std::isfinite(p.distortion[k]))
            CV_Error(Error::StsOutOfRange, "simulateLineImages: distortion contains NaN or Inf");
}

/// Throws unless the camera is one-to-one over the rays within the field of view. The
/// normalised radius r = sin(theta) / (cos(theta) + xi) of a ray theta off the axis is defined
/// for cos(theta) + xi > 0 and increases with theta while 1 + xi cos(theta) > 0; then the
/// field maps onto the disc |m| <= r(theta_max), on which the distortion must not fold: its
/// Jacobian's determinant positive, checked on a polar grid fine enough for polynomials of
/// degree 5.
void checkOneToOne(const SimulationParams& p, const Model::Params& params)
{
    const double halfFov = degrees(p.fieldOfView) / 2;
    const double c = std::cos(halfFov);
    if (!(c + p.xi > 0) || !(1 + p.xi * c > 0))
        CV_Error(Error::StsOutOfRange, cv::format("simulateLineImages: with xi = %g the rays "
                                                  "%g degrees off the axis do not project one "
                                                  "to one; narrow fieldOfView", p.xi,
                                                  p.fieldOfView / 2));
    if (!Model::isDistorted(params))
        return;
    const double rMax = std::sin(halfFov) / (c + p.xi);
    const int radii = 200, angles = 360;
    for (int i = 1; i <= radii; ++i)
        for (int j = 0; j < angles; ++j)
        {
            const double r = rMax * i / radii, t = 2 * CV_PI * j / angles;
            Eigen::Vector2d d;
            Eigen::Matrix2d J;
            Model::distort(params, Eigen::Vector2d(r * std::cos(t), r * std::sin(t)), d, &J);
            if (!(J.determinant() > 0))
                CV_Error(Error::StsOutOfRange, cv::format(
                        "simulateLineImages: the distortion (%g, %g, %g, %g) folds the image "
                        "over within the field of view (at %.3g of its radius); narrow "
                        "fieldOfView or reduce the distortion",
                        p.distortion[0], p.distortion[1], p.distortion[2], p.distortion[3],
                        static_cast<double>(i) / radii));
        }
}

/// The great circle of a plane through the viewpoint, parameterised by the angle phi from the
/// in-plane direction closest to the mirror axis, and the part of it within the field of view.
struct GreatCircle
{
    Eigen::Vector3d e1, e2;
    bool wholeVisible = false;
    double halfVisible = 0;  ///< |phi| <= halfVisible is visible, unless wholeVisible

    GreatCircle(const Eigen::Vector3d& n, double cosHalfFov)
    {
        Eigen::Vector3d toAxis = Eigen::Vector3d::UnitZ() - n.z() * n;
        const double h = toAxis.norm();  // the largest z on the circle
        e1 = h > 1e-12 ? Eigen::Vector3d(toAxis / h) : n.unitOrthogonal();
        e2 = n.cross(e1);
        // z(phi) = h cos(phi) must be at least cos(fov / 2).
        if (h <= std::abs(cosHalfFov) * 1e-12 || cosHalfFov <= -h)
        {
            wholeVisible = cosHalfFov <= -h;
            halfVisible = wholeVisible ? CV_PI : 0;
        }
        else if (cosHalfFov < h)
            halfVisible = std::acos(cosHalfFov / h);
    }

    double visibleArc() const
    {
        return 2 * halfVisible;
    }

    bool visible(double phi) const
    {
        return wholeVisible || std::abs(phi) <= halfVisible;
    }

    Eigen::Vector3d ray(double phi) const
    {
        return std::cos(phi) * e1 + std::sin(phi) * e2;
    }
};

double truncatedNormal(RNG& rng, double mean, double stddev, double lo, double hi)
{
    for (int draw = 0; draw < kMaxDraws; ++draw)
    {
        const double x = mean + rng.gaussian(stddev);
        if (x >= lo && x <= hi)
            return x;
    }
    CV_Error(Error::StsOutOfRange, "simulateLineImages: the subtended angle's distribution "
                                   "leaves almost nothing within its truncation");
}

/// The true camera: the parameters' intrinsics with the center drawn within centerRange.
detail::Intrinsics trueIntrinsics(const SimulationParams& params, RNG& rng)
{
    detail::Intrinsics truth;
    truth.f = params.focalLength;
    truth.center = Eigen::Vector2d(rng.uniform(-params.centerRange, params.centerRange),
                                   rng.uniform(-params.centerRange, params.centerRange));
    truth.aspect = params.aspectRatio;
    truth.skew = params.skew;
    truth.xi = params.xi;
    truth.distortion = Eigen::Vector4d(params.distortion[0], params.distortion[1],
                                       params.distortion[2], params.distortion[3]);
    return truth;
}

/// A plane with a uniform normal (z >= 0), redrawn while its line image shows less than
/// subtendedMin of its great circle.
Eigen::Vector3d drawPlaneNormal(RNG& rng, double cosHalfFov, double subtendedMin)
{
    Eigen::Vector3d normal;
    for (int draws = 0;; ++draws)
    {
        if (draws == kMaxDraws)
            CV_Error(Error::StsOutOfRange, "simulateLineImages: almost no line image fits "
                                           "in the field of view");
        normal = Eigen::Vector3d(rng.gaussian(1), rng.gaussian(1), rng.gaussian(1));
        if (normal.norm() < 1e-9)
            continue;
        normal.normalize();
        if (GreatCircle(normal, cosHalfFov).visibleArc() >= degrees(subtendedMin))
            break;
    }
    return normal.z() < 0 ? Eigen::Vector3d(-normal) : normal;
}

/// The m points of the line image of the plane through `circle`, over an arc of the subtended
/// angle's distribution within the visible part: noise-free in `clean`, with the pixel noise
/// in `noisy`.
void simulateLineImage(const SimulationParams& params, const Model::Params& modelParams,
                       const GreatCircle& circle, RNG& rng, Mat& clean, Mat& noisy)
{
    const double subtended =
            std::min(degrees(truncatedNormal(rng, params.subtendedMean, params.subtendedStddev,
                                             params.subtendedMin, params.subtendedMax)),
                     circle.visibleArc());
    const double central = rng.uniform(-circle.halfVisible, circle.halfVisible);
    const int m = params.pointsPerLine;
    clean.create(m, 2, CV_64F);
    noisy.create(m, 2, CV_64F);
    for (int j = 0; j < m; ++j)
    {
        double phi = 0;
        for (int draws = 0;; ++draws)
        {
            // The subtended angle is at least as large as the visible arc's overlap with it, so
            // a few draws land inside.
            CV_Assert(draws < kMaxDraws);
            phi = central + rng.uniform(-subtended / 2, subtended / 2);
            if (circle.visible(phi))
                break;
        }
        Eigen::Vector2d pixel;
        CV_Assert(Model::project(modelParams, circle.ray(phi), pixel));
        clean.at<double>(j, 0) = pixel.x();
        clean.at<double>(j, 1) = pixel.y();
        noisy.at<double>(j, 0) = pixel.x() + rng.gaussian(params.noiseSigma);
        noisy.at<double>(j, 1) = pixel.y() + rng.gaussian(params.noiseSigma);
    }
}

/// Writes the point sets into an OutputArrayOfArrays, one m x 2 matrix each.
void writeSets(const std::vector<Mat>& sets, OutputArrayOfArrays out)
{
    const int n = static_cast<int>(sets.size());
    out.create(n, 1, CV_64F, -1, true);
    for (int i = 0; i < n; ++i)
    {
        out.create(sets[i].rows, 2, CV_64F, i, true);
        sets[i].copyTo(out.getMat(i));
    }
}

}  // namespace

void simulateLineImages(const SimulationParams& params, OutputArrayOfArrays lineImagePoints,
                        OutputArray K, OutputArray normals, OutputArrayOfArrays noiseFreePoints)
{
    checkParams(params);
    RNG rng(static_cast<uint64>(params.seed) * 2654435761u + 1);
    const detail::Intrinsics truth = trueIntrinsics(params, rng);
    const Model::Params modelParams = truth.params();
    checkOneToOne(params, modelParams);
    const double cosHalfFov = std::cos(degrees(params.fieldOfView) / 2);

    const int n = params.numLines;
    Mat normalsOut(n, 3, CV_64F);
    std::vector<Mat> noisy(n), clean(n);
    for (int i = 0; i < n; ++i)
    {
        const Eigen::Vector3d normal = drawPlaneNormal(rng, cosHalfFov, params.subtendedMin);
        for (int c = 0; c < 3; ++c)
            normalsOut.at<double>(i, c) = normal[c];
        simulateLineImage(params, modelParams, GreatCircle(normal, cosHalfFov), rng, clean[i],
                          noisy[i]);
    }
    writeSets(noisy, lineImagePoints);
    if (noiseFreePoints.needed())
        writeSets(clean, noiseFreePoints);
    Mat(truth.cameraMatrix()).copyTo(K);
    normalsOut.copyTo(normals);
}

}  // namespace omnipara
}  // namespace cv
