// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "intrinsics.hpp"

#include <cmath>

namespace cv {
namespace omnipara {
namespace detail {

Matx33d CameraArrays::readCameraMatrix(InputArray K, const std::string& what)
{
    const Mat k = K.getMat();
    if (k.dims != 2 || k.rows != 3 || k.cols != 3 || k.channels() != 1 ||
        (k.depth() != CV_32F && k.depth() != CV_64F))
        CV_Error(Error::StsBadArg, cv::format("%s: camera matrix K must be 3x3 single-channel "
                                              "CV_32F or CV_64F, got %dx%d %s", what.c_str(),
                                              k.rows, k.cols, typeToString(k.type()).c_str()));
    Matx33d m;
    k.convertTo(m, CV_64F);
    if (!cv::checkRange(m, true))
        CV_Error(Error::StsBadArg, what + ": camera matrix K contains NaN or Inf");
    if (m(1, 0) != 0 || m(2, 0) != 0 || m(2, 1) != 0 || m(2, 2) != 1)
        CV_Error(Error::StsBadArg, what + ": camera matrix K must have K(1,0) = 0 and last row "
                                          "(0, 0, 1)");
    if (!(m(0, 0) > 0) || !(m(1, 1) > 0))
        CV_Error(Error::StsBadArg, what + ": camera matrix K must have positive K(0,0) and "
                                          "K(1,1)");
    return m;
}

CameraArrays CameraArrays::read(InputArray K, InputArray D, double xi, const std::string& what)
{
    CameraArrays camera;
    camera.K = readCameraMatrix(K, what);
    if (!D.empty())
    {
        const Mat d = D.getMat();
        if (d.total() * d.channels() != 4 || (d.depth() != CV_32F && d.depth() != CV_64F))
            CV_Error(Error::StsBadArg, cv::format("%s: distortion D must hold 4 values (k1, k2, "
                                                  "p1, p2), CV_32F or CV_64F, or be empty; got "
                                                  "%d values of type %s", what.c_str(),
                                                  static_cast<int>(d.total() * d.channels()),
                                                  typeToString(d.type()).c_str()));
        Mat values;
        // reshape needs continuous data: a column of a wider multi-channel matrix is not.
        (d.isContinuous() ? d : d.clone()).reshape(1, 4).convertTo(values, CV_64F);
        for (int i = 0; i < 4; ++i)
            camera.D[i] = values.at<double>(i);
        if (!cv::checkRange(camera.D, true))
            CV_Error(Error::StsBadArg, what + ": distortion D contains NaN or Inf");
    }
    if (!(xi >= 0) || !std::isfinite(xi))
        CV_Error(Error::StsOutOfRange, cv::format("%s: xi must be finite and >= 0, got %g",
                                                  what.c_str(), xi));
    camera.xi = xi;
    return camera;
}

Intrinsics Intrinsics::fromArrays(const CameraArrays& camera)
{
    const Matx33d& m = camera.K;
    Intrinsics in;
    in.f = 0.5 * std::sqrt(m(0, 0) * m(1, 1));
    in.center = Eigen::Vector2d(m(0, 2), m(1, 2));
    in.aspect = m(0, 0) / m(1, 1);
    in.skew = m(0, 1) / (2 * in.f);
    in.xi = camera.xi;
    in.distortion = Eigen::Vector4d(camera.D[0], camera.D[1], camera.D[2], camera.D[3]);
    return in;
}

Intrinsics Intrinsics::fromCameraMatrix(InputArray K, const std::string& what)
{
    CameraArrays camera;
    camera.K = CameraArrays::readCameraMatrix(K, what);
    return fromArrays(camera);
}

Intrinsics Intrinsics::fromCamera(InputArray K, InputArray D, double xi, const std::string& what)
{
    return fromArrays(CameraArrays::read(K, D, xi, what));
}

Mat Intrinsics::distortionCoefficients() const
{
    return (Mat_<double>(1, 4) << distortion[0], distortion[1], distortion[2], distortion[3]);
}

Matx33d Intrinsics::cameraMatrix() const
{
    const double alpha = std::sqrt(aspect);
    return Matx33d(2 * f * alpha, 2 * f * skew, center.x(),
                   0, 2 * f / alpha, center.y(),
                   0, 0, 1);
}

Eigen::Matrix<double, 10, 1> Intrinsics::params() const
{
    Eigen::Matrix<double, 10, 1> p;
    p << f, center.x(), center.y(), aspect, skew, xi, distortion;
    return p;
}

void Intrinsics::setParams(const Eigen::Matrix<double, 10, 1>& p)
{
    f = p[0];
    center = p.segment<2>(1);
    aspect = p[3];
    skew = p[4];
    xi = p[5];
    distortion = p.tail<4>();
}

Eigen::Matrix2d Intrinsics::affine() const
{
    const double alpha = std::sqrt(aspect);
    Eigen::Matrix2d T;
    T << alpha, skew, 0, 1 / alpha;
    return T;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
