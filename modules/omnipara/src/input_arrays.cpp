// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "input_arrays.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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

std::vector<Points2d> readLineImageSets(InputArrayOfArrays lineImagePoints, int minSets,
                                        size_t minPoints, bool repeatsAllowed,
                                        const char* function)
{
    const _InputArray::KindFlag kind = lineImagePoints.kind();
    if (kind != _InputArray::STD_VECTOR_MAT && kind != _InputArray::STD_VECTOR_VECTOR &&
        kind != _InputArray::STD_ARRAY_MAT && kind != _InputArray::STD_VECTOR_UMAT)
        CV_Error(Error::StsBadArg, cv::format("%s: lineImagePoints must be a vector of point "
                                              "arrays, one per line image", function));
    const int n = static_cast<int>(lineImagePoints.total());
    if (n < minSets)
        CV_Error(Error::StsBadArg, cv::format("%s: need at least %d line images, got %d",
                                              function, minSets, n));
    std::vector<Points2d> sets(n);
    for (int i = 0; i < n; ++i)
    {
        const std::string what = cv::format("%s: line image %d", function, i);
        sets[i] = readPoints2d(lineImagePoints.getMat(i), what);
        if (!repeatsAllowed && sets[i].size() < minPoints)
            CV_Error(Error::StsBadArg, cv::format("%s has %d points, needs at least %d",
                                                  what.c_str(), static_cast<int>(sets[i].size()),
                                                  static_cast<int>(minPoints)));
        std::vector<std::pair<double, double>> sorted;
        sorted.reserve(sets[i].size());
        for (const Eigen::Vector2d& p : sets[i])
            sorted.emplace_back(p.x(), p.y());
        std::sort(sorted.begin(), sorted.end());
        const size_t distinct = static_cast<size_t>(
                std::unique(sorted.begin(), sorted.end()) - sorted.begin());
        if (!repeatsAllowed && distinct < sorted.size())
            CV_Error(Error::StsBadArg, what + " has a repeated point");
        if (distinct < minPoints)
            CV_Error(Error::StsBadArg, cv::format("%s has %d distinct points, needs at least %d",
                                                  what.c_str(), static_cast<int>(distinct),
                                                  static_cast<int>(minPoints)));
    }
    return sets;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
