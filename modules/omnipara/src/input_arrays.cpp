// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "input_arrays.hpp"

#include <cmath>

namespace cv {
namespace omnipara {
namespace detail {

namespace {

/// Views `points` as an N x dims CV_64F matrix, whichever of the accepted layouts it has.
Mat pointsAsRows(InputArray points, int dims, const std::string& what)
{
    const Mat m = points.getMat();
    if (m.empty())
        return Mat(0, dims, CV_64F);
    const int depth = m.depth();
    if (depth != CV_32F && depth != CV_64F)
        CV_Error(Error::StsUnsupportedFormat, what + ": points must be CV_32F or CV_64F");
    Mat rows;
    if (m.channels() == 1 && m.cols == dims && m.dims == 2)
        rows = m;
    else if (m.channels() == dims && (m.cols == 1 || m.rows == 1) && m.dims == 2)
        // reshape needs continuous data: a column of a wider multi-channel matrix is not.
        rows = (m.isContinuous() ? m : m.clone()).reshape(1, static_cast<int>(m.total()));
    else
        CV_Error(Error::StsBadSize, cv::format("%s: points must be Nx%d single-channel or Nx1 "
                                               "%d-channel, got %dx%d with %d channels",
                                               what.c_str(), dims, dims, m.rows, m.cols,
                                               m.channels()));
    Mat out;
    rows.convertTo(out, CV_64F);
    if (!cv::checkRange(out, true))
        CV_Error(Error::StsBadArg, what + ": points contain NaN or Inf");
    return out;
}

}  // namespace

Points2d readPoints2d(InputArray points, const std::string& what)
{
    const Mat rows = pointsAsRows(points, 2, what);
    Points2d out(rows.rows);
    for (int i = 0; i < rows.rows; ++i)
        out[i] = Eigen::Vector2d(rows.at<double>(i, 0), rows.at<double>(i, 1));
    return out;
}

std::vector<Eigen::Vector3d> readPoints3d(InputArray points, const std::string& what)
{
    const Mat rows = pointsAsRows(points, 3, what);
    std::vector<Eigen::Vector3d> out(rows.rows);
    for (int i = 0; i < rows.rows; ++i)
        out[i] = Eigen::Vector3d(rows.at<double>(i, 0), rows.at<double>(i, 1), rows.at<double>(i, 2));
    return out;
}

Intrinsics Intrinsics::fromCameraMatrix(InputArray K, const std::string& what)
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
    Intrinsics in;
    in.f = 0.5 * std::sqrt(m(0, 0) * m(1, 1));
    in.center = Eigen::Vector2d(m(0, 2), m(1, 2));
    in.aspect = m(0, 0) / m(1, 1);
    in.skew = m(0, 1) / (2 * in.f);
    return in;
}

Intrinsics Intrinsics::fromCamera(InputArray K, InputArray D, double xi, const std::string& what)
{
    Intrinsics in = fromCameraMatrix(K, what);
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
            in.distortion[i] = values.at<double>(i);
        if (!in.distortion.allFinite())
            CV_Error(Error::StsBadArg, what + ": distortion D contains NaN or Inf");
    }
    if (!(xi >= 0) || !std::isfinite(xi))
        CV_Error(Error::StsOutOfRange, cv::format("%s: xi must be finite and >= 0, got %g",
                                                  what.c_str(), xi));
    in.xi = xi;
    return in;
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
