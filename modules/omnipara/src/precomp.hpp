// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_PRECOMP_HPP
#define OPENCV_OMNIPARA_PRECOMP_HPP

#include <Eigen/Core>
#include <Eigen/Dense>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "opencv2/omnipara.hpp"

#endif  // OPENCV_OMNIPARA_PRECOMP_HPP
