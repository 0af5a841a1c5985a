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

/// Reads the line images that a public function takes (lineImagePoints: a vector of point
/// arrays, each as readPoints2d reads it). Throws, naming `function`, with fewer than minSets
/// sets, and for a set with fewer than minPoints points or, when repeatsAllowed, fewer than
/// minPoints distinct ones; without repeatsAllowed a repeated point is refused.
std::vector<Points2d> readLineImageSets(InputArrayOfArrays lineImagePoints, int minSets,
                                        size_t minPoints, bool repeatsAllowed,
                                        const char* function);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_INPUT_ARRAYS_HPP
