// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <cmath>
#include <limits>

#include "input_arrays.hpp"
#include "intrinsics.hpp"
#include "paracatadioptric_model.hpp"
#include "ray_comparison.hpp"

namespace cv {
namespace omnipara {

using Model = detail::ParacatadioptricModel<double>;

Matx33d composeCameraMatrix(double f, Point2d center, double aspect, double skew)
{
    if (!(f > 0) || !std::isfinite(f))
        CV_Error(Error::StsOutOfRange, cv::format("focal length must be positive and finite, got %g", f));
    if (!(aspect > 0) || !std::isfinite(aspect))
        CV_Error(Error::StsOutOfRange, cv::format("aspect ratio must be positive and finite, got %g", aspect));
    if (!std::isfinite(center.x) || !std::isfinite(center.y) || !std::isfinite(skew))
        CV_Error(Error::StsOutOfRange, "mirror center and skew must be finite");
    detail::Intrinsics in;
    in.f = f;
    in.center = Eigen::Vector2d(center.x, center.y);
    in.aspect = aspect;
    in.skew = skew;
    return in.cameraMatrix();
}

void decomposeCameraMatrix(InputArray K, double& f, Point2d& center, double& aspect, double& skew)
{
    const detail::Intrinsics in = detail::Intrinsics::fromCameraMatrix(K, "decomposeCameraMatrix");
    f = in.f;
    center = Point2d(in.center.x(), in.center.y());
    aspect = in.aspect;
    skew = in.skew;
}

void projectPoints(InputArray objectPoints, OutputArray imagePoints, InputArray K, InputArray D,
                   double xi, OutputArray jacobian, OutputArray validMask)
{
    const Model::Params params = detail::Intrinsics::fromCamera(K, D, xi, "projectPoints").params();
    const std::vector<Eigen::Vector3d> X = detail::readPoints3d(objectPoints, "projectPoints");
    const int n = static_cast<int>(X.size());
    const int depth = objectPoints.depth();

    Mat pixels(n, 1, CV_64FC2);
    Mat J;
    if (jacobian.needed())
        J = Mat::zeros(2 * n, 3 + Model::kNumParams, CV_64F);
    Mat mask(n, 1, CV_8U);
    for (int i = 0; i < n; ++i)
    {
        Eigen::Vector2d pixel;
        Model::Mat23 dX;
        Model::Mat2P dParams;
        const bool wantJ = !J.empty();
        const bool ok = Model::project(params, X[i], pixel, wantJ ? &dX : nullptr,
                                       wantJ ? &dParams : nullptr);
        mask.at<uchar>(i) = ok ? 255 : 0;
        if (!ok)
            pixel.setConstant(std::numeric_limits<double>::quiet_NaN());
        pixels.at<Vec2d>(i) = Vec2d(pixel.x(), pixel.y());
        if (ok && wantJ)
        {
            for (int r = 0; r < 2; ++r)
            {
                double* row = J.ptr<double>(2 * i + r);
                for (int c = 0; c < 3; ++c)
                    row[c] = dX(r, c);
                for (int c = 0; c < Model::kNumParams; ++c)
                    row[3 + c] = dParams(r, c);
            }
        }
    }
    pixels.convertTo(imagePoints, depth == CV_32F ? CV_32F : CV_64F);
    if (jacobian.needed())
        J.copyTo(jacobian);
    if (validMask.needed())
        mask.copyTo(validMask);
}

void backprojectPoints(InputArray imagePoints, OutputArray rays, InputArray K, InputArray D,
                       double xi)
{
    const Model::Params params = detail::Intrinsics::fromCamera(K, D, xi, "backprojectPoints").params();
    const detail::Points2d pixels = detail::readPoints2d(imagePoints, "backprojectPoints");
    const int n = static_cast<int>(pixels.size());
    Mat out(n, 1, CV_64FC3);
    for (int i = 0; i < n; ++i)
    {
        const Eigen::Vector3d ray = Model::unproject(params, pixels[i]);
        out.at<Vec3d>(i) = Vec3d(ray.x(), ray.y(), ray.z());
    }
    out.convertTo(rays, imagePoints.depth() == CV_32F ? CV_32F : CV_64F);
}

namespace detail {

double monotonicRadius(double k1, double k2)
{
    // The roots in t of 5 k2 t^2 + 3 k1 t + 1, written as 1 / t so that k2 = 0 needs no case:
    // u = 1 / t solves u^2 + 3 k1 u + 5 k2 = 0.
    const double discriminant = 9 * k1 * k1 - 20 * k2;
    if (discriminant < 0)
        return std::numeric_limits<double>::infinity();
    const double root = std::sqrt(discriminant);
    // The largest positive u is the smallest positive t.
    const double u = std::max(0.5 * (-3 * k1 + root), 0.5 * (-3 * k1 - root));
    return u > 0 ? 1 / std::sqrt(u) : std::numeric_limits<double>::infinity();
}

}  // namespace detail

double distortionMonotonicRadius(InputArray D)
{
    const detail::Intrinsics camera =
            detail::Intrinsics::fromCamera(Matx33d::eye(), D, 1.0, "distortionMonotonicRadius");
    return detail::monotonicRadius(camera.distortion[0], camera.distortion[1]);
}

double rayDistance(InputArray K1, InputArray D1, double xi1, InputArray K2, InputArray D2,
                   double xi2, double minAngle, double maxAngle)
{
    const detail::Intrinsics a = detail::Intrinsics::fromCamera(K1, D1, xi1, "rayDistance");
    const detail::Intrinsics b = detail::Intrinsics::fromCamera(K2, D2, xi2, "rayDistance");
    if (!(minAngle >= 0 && minAngle <= maxAngle && maxAngle <= 180))
        CV_Error(Error::StsOutOfRange, cv::format("rayDistance: need 0 <= minAngle <= maxAngle <= "
                                                  "180 degrees, got %g and %g", minAngle, maxAngle));
    const double distance = detail::rayDistance(a, b, detail::comparisonRays(minAngle, maxAngle));
    if (std::isnan(distance))
        CV_Error(Error::StsBadArg, cv::format("rayDistance: no direction %g to %g degrees off the "
                                              "axis projects in both cameras", minAngle, maxAngle));
    return distance;
}

}  // namespace omnipara
}  // namespace cv
