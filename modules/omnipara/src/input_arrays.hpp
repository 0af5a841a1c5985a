// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_INPUT_ARRAYS_HPP
#define OPENCV_OMNIPARA_INPUT_ARRAYS_HPP

#include <string>
#include <vector>

#include "precomp.hpp"

namespace cv {
namespace omnipara {
namespace detail {

using Points2d = std::vector<Eigen::Vector2d, Eigen::aligned_allocator<Eigen::Vector2d>>;

/// Reads 2D points from Nx2 single-channel or Nx1 / 1xN 2-channel CV_32F / CV_64F data.
/// Throws, naming `what`, on another layout or a NaN / Inf coordinate.
Points2d readPoints2d(InputArray points, const std::string& what);

/// Reads 3D points from Nx3 single-channel or Nx1 / 1xN 3-channel CV_32F / CV_64F data.
std::vector<Eigen::Vector3d> readPoints3d(InputArray points, const std::string& what);

/// The intrinsics of eqs. 1 and 2, K = [[2 f alpha, 2 f beta, cx], [0, 2 f / alpha, cy],
/// [0, 0, 1]], and the mirror parameter xi and lens distortion (k1, k2, p1, p2) of the
/// unified model of cv::omnidir (see ParacatadioptricModel).
struct Intrinsics
{
    double f = 1;
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double aspect = 1;  ///< a = alpha^2
    double skew = 0;    ///< beta
    double xi = 1;
    Eigen::Vector4d distortion = Eigen::Vector4d::Zero();  ///< k1, k2, p1, p2

    /// Throws unless K has the form above with positive, finite f and aspect; `what` (the
    /// public function) opens the message. xi = 1, no distortion.
    static Intrinsics fromCameraMatrix(InputArray K, const std::string& what);
    /// fromCameraMatrix, with D empty (no distortion) or 4 finite values (k1, k2, p1, p2) in
    /// any layout, CV_32F or CV_64F, and xi finite and >= 0.
    static Intrinsics fromCamera(InputArray K, InputArray D, double xi, const std::string& what);
    Matx33d cameraMatrix() const;
    /// The distortion as a 1x4 CV_64F row, as cv::omnidir passes it.
    Mat distortionCoefficients() const;
    /// xi = 1 and no distortion.
    bool isIdeal() const { return xi == 1 && distortion.isZero(0); }

    /// (f, cx, cy, a, beta, xi, k1, k2, p1, p2), the order of ParacatadioptricModel.
    Eigen::Matrix<double, 10, 1> params() const;
    /// Sets every field from params() order.
    void setParams(const Eigen::Matrix<double, 10, 1>& p);

    /// The affine part of eq. 2, [[alpha, beta], [0, 1 / alpha]]: pixel = affine * u + center,
    /// where line images are circles in u.
    Eigen::Matrix2d affine() const;
};

/// The normalised radius up to which r (1 + k1 r^2 + k2 r^4) increases: the root r = sqrt(t)
/// of 1 + 3 k1 t + 5 k2 t^2 with the smallest t > 0, or infinity (distortionMonotonicRadius).
double monotonicRadius(double k1, double k2);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_INPUT_ARRAYS_HPP
