// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_LINE_IMAGE_FIT_HPP
#define OPENCV_OMNIPARA_LINE_IMAGE_FIT_HPP

#include "input_arrays.hpp"
#include "intrinsics.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// fitLineImage on parsed points: the unit normal with n_z >= 0. For a camera with distortion
/// or xi != 1, pixels that do not back-project are left out, and the ideal camera's fit is
/// returned when fewer than 2 do (the public fitLineImage throws then).
Eigen::Vector3d fitLineImage(const Points2d& pixels, const Intrinsics& intrinsics);

/// The signed pixel distance of each pixel to the line image of `normal` (see
/// cv::omnipara::lineImageDistances).
std::vector<double> lineImageDistances(const Points2d& pixels, const Eigen::Vector3d& normal,
                                       const Intrinsics& intrinsics);

/// The RMS distance of a set to its line image fitted with `intrinsics`.
double lineImageRms(const Points2d& set, const Intrinsics& intrinsics);
/// The same for each set.
std::vector<double> lineImageRms(const std::vector<Points2d>& sets, const Intrinsics& intrinsics);
/// The sum over the sets of their squared distances to their fitted line images: how well
/// intrinsics explain the sets.
double lineImageSumOfSquares(const std::vector<Points2d>& sets, const Intrinsics& intrinsics);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_LINE_IMAGE_FIT_HPP
