// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_DETECTION_EDGES_HPP
#define OPENCV_OMNIPARA_DETECTION_EDGES_HPP

// Stage 1 of detectLineImages in its parts: the edge points (detection_edges.cpp), and the
// correction of thin stripes (detection_stripes.cpp), which simulates the first part.

#include <vector>

#include "detection_stages.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// The gradient of `smoothed` (Sobel 3x3, 16-bit) and Canny's edge pixels on it.
void gradientAndEdges(const Mat& smoothed, const LineImageDetectorParams& params, Mat_<short>& dx,
                      Mat_<short>& dy, Mat_<uchar>& edges);

/// The edge pixels of `edges` inside `valid` and `border` px from the image's border, each
/// moved to the peak of the gradient magnitude along its gradient (the parabola's vertex),
/// into `out`; `spread` receives, per point, the magnitude one pixel before and after the peak
/// over the magnitude at it.
void peakPoints(const Mat_<short>& dx, const Mat_<short>& dy, const Mat_<uchar>& edges,
                const Mat_<uchar>& valid, int border, EdgeMap& out, std::vector<float>& spread);

/// Moves the edge points of thin stripes to where the stripes' edges are (see
/// LineImageDetectorParams::stripeCorrection); `spread` as peakPoints gives it.
void correctThinStripes(EdgeMap& edges, const std::vector<float>& spread,
                        const LineImageDetectorParams& params);
}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETECTION_EDGES_HPP
