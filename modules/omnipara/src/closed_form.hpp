// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_CLOSED_FORM_HPP
#define OPENCV_OMNIPARA_CLOSED_FORM_HPP

#include <vector>

#include "affine_step.hpp"
#include "input_arrays.hpp"
#include "intrinsics.hpp"

namespace cv {
namespace omnipara {
namespace detail {

struct ClosedFormOptions
{
    bool estimateAspect = false;
    bool estimateSkew = false;
    AspectSkew fixed;   ///< values of the parameters not estimated
    bool paper = false; ///< the paper's algebraic weights unchanged (CALIB_PAPER_ALGEBRAIC)
};

/// The closed form of section 3.1 on validated point sets (at least 3, each with enough
/// distinct finite points). Throws on configurations that do not determine the camera.
Intrinsics closedFormCalibration(const std::vector<Points2d>& sets, const ClosedFormOptions& options);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_CLOSED_FORM_HPP
