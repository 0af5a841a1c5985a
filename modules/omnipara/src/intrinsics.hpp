// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_INTRINSICS_HPP
#define OPENCV_OMNIPARA_INTRINSICS_HPP

#include <string>

#include "precomp.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// K, D and xi as the public functions take them, checked: K 3x3 single-channel CV_32F or
/// CV_64F, finite, with K(1,0) = 0, last row (0, 0, 1) and positive K(0,0) and K(1,1); D empty
/// (no distortion) or 4 finite values (k1, k2, p1, p2) in any layout, CV_32F or CV_64F; xi
/// finite and >= 0. `what` (the public function) opens the message of what it throws.
struct CameraArrays
{
    Matx33d K;
    Vec4d D;
    double xi = 1;

    static Matx33d readCameraMatrix(InputArray K, const std::string& what);
    static CameraArrays read(InputArray K, InputArray D, double xi, const std::string& what);
};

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

    /// The camera of K (CameraArrays::readCameraMatrix), xi = 1, no distortion.
    static Intrinsics fromCameraMatrix(InputArray K, const std::string& what);
    /// The camera of K, D and xi (CameraArrays::read).
    static Intrinsics fromCamera(InputArray K, InputArray D, double xi, const std::string& what);
    /// The camera of checked arrays.
    static Intrinsics fromArrays(const CameraArrays& camera);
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

#endif  // OPENCV_OMNIPARA_INTRINSICS_HPP
