// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_DETECTION_STAGES_HPP
#define OPENCV_OMNIPARA_DETECTION_STAGES_HPP

// The stages of detectLineImages, one file each, data flowing one way: edges
// (detection_edges.cpp, thin stripes corrected in detection_stripes.cpp) -> chains
// (detection_chains.cpp) -> arcs and their merging (detection_arcs.cpp). They use the
// line-image fits, never the calibration.

#include <vector>

#include "circle_fit.hpp"
#include "input_arrays.hpp"
#include "intrinsics.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// Subpixel edge points of one image.
struct EdgeMap
{
    Points2d points;                 ///< subpixel positions (pixels)
    std::vector<Eigen::Vector2f> gradient;  ///< unit gradient direction at each point (dark to bright)
    std::vector<Point> pixels;       ///< the integer pixel each point was found at
    Mat_<int> index;                 ///< image-sized: the point at a pixel, or -1
    Mat_<uchar> grey;                ///< the (unsmoothed) grey image
};

/// Stage 1: Canny edges moved to the peak of the gradient magnitude along the gradient.
/// `usable` is the mask (empty: everything) before the margin is taken off.
EdgeMap detectEdges(const Mat& grey, const Mat& usable, const LineImageDetectorParams& params);

/// Pieces of chains shorter than this are dropped in stage 2. Longer ones that are shorter
/// than params.minChainLength are only used to grow line images when K is known.
const int kMinPieceLength = 5;

/// Stage 2: edge points linked into chains (indices into EdgeMap::points, ordered along the
/// curve), split at junctions and corners; pieces shorter than kMinPieceLength dropped.
std::vector<std::vector<int>> linkChains(const EdgeMap& edges, const LineImageDetectorParams& params);

/// Stage 3 and 4: line-image point sets, longest first. `intrinsics` null: circles by RANSAC
/// over triples; otherwise line images of those intrinsics by RANSAC over pairs, eq. 9.
std::vector<Points2d> findLineImages(const EdgeMap& edges,
                                     const std::vector<std::vector<int>>& chains,
                                     const Intrinsics* intrinsics,
                                     const LineImageDetectorParams& params);

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETECTION_STAGES_HPP
