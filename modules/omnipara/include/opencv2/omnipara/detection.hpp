// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_DETECTION_HPP
#define OPENCV_OMNIPARA_DETECTION_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief Parameters of detectLineImages. Lengths and distances are in pixels of the input
image; the defaults suit 8-bit images of 256 to 1280 pixels a side. */
struct CV_EXPORTS_W_SIMPLE LineImageDetectorParams
{
    CV_WRAP LineImageDetectorParams()
        : blurSigma(0),
          lowThreshold(20),
          highThreshold(50),
          maskMargin(3),
          maxGap(8),
          minChainLength(20),
          cornerAngle(30),
          minArcLength(25),
          inlierThreshold(1.0),
          ransacIterations(100),
          maxArcRms(0.5),
          mergeThreshold(1.5),
          axisMergeAngle(10),
          minRadius(0),
          darkLevel(35),
          maxLineImages(100),
          seed(0),
          stripeCorrection(true),
          imageBlurSigma(-1)
    {
    }

    /** @brief Standard deviation in pixels of the Gaussian smoothing before the gradient;
    0 (the default) smooths nothing but the 3x3 Sobel kernel does. Smoothing moves the edges of
    thin bars and grout lines apart, which biases f, so raise it only for noisy pictures. */
    CV_PROP_RW double blurSigma;
    /** @brief Hysteresis thresholds of the edges (cv::Canny with the L2 norm of the 3x3
    Sobel gradient of the smoothed 8-bit grey image): pixels above highThreshold start an
    edge, pixels above lowThreshold continue it. 0 < lowThreshold <= highThreshold. */
    CV_PROP_RW double lowThreshold;
    CV_PROP_RW double highThreshold;  //!< See lowThreshold.
    /** @brief Edges closer than this to an unusable pixel of the mask (or to the border of the
    image) are dropped: the border of a mask around the mirror's disc is an edge itself. >= 0. */
    CV_PROP_RW int maskMargin;
    /** @brief Chains whose ends face each other across a gap of at most this many pixels
    (along the same direction, the same side dark) are joined: the edge of a bar continues
    across the bars that cross it, and across small occlusions. 0 joins none. >= 0. */
    CV_PROP_RW int maxGap;
    /** @brief Chains of linked edge pixels shorter than this (in pixels) are dropped as texture
    before any fit. >= 3. */
    CV_PROP_RW int minChainLength;
    /** @brief A chain is split where its direction turns by more than this angle in degrees
    over a few pixels (a corner, a junction of two curves). In (0, 180]. */
    CV_PROP_RW double cornerAngle;
    /** @brief Arcs (runs of a chain on one circle) shorter than this many points are not kept.
    >= 3. */
    CV_PROP_RW int minArcLength;
    /** @brief RANSAC's inlier distance in pixels: a point belongs to a circle through three
    sampled points of its chain when it lies this close to it. With K, the distance of points
    to a line image for growing it. > 0. */
    CV_PROP_RW double inlierThreshold;
    /** @brief RANSAC samples per piece of a chain at most (fewer once 99 % sure). >= 1. */
    CV_PROP_RW int ransacIterations;
    /** @brief Arcs whose RMS distance to their fitted circle (or, with K, to their fitted line
    image) exceeds this, in pixels, are dropped as wiggly texture or curves of another family.
    > 0. */
    CV_PROP_RW double maxArcRms;
    /** @brief An arc joins a line image when the RMS distance of its points to the line
    image's curve (a circle, or with K a line image, eq. 9) stays below this, in pixels, and the
    joint fit of all their points stays within maxArcRms. > 0. */
    CV_PROP_RW double mergeThreshold;
    /** @brief With K, two pieces on opposite sides of the mirror axis do not join one line
    image whose plane lies within this angle of the axis, in degrees (a line image passing
    within 2f tan(axisMergeAngle / 2) px of the mirror center). The images of lines that nearly
    meet the axis are nearly straight lines through the center, and those of two different
    lines, on either side of it, line up with one another through any point near it: the
    vertical lines of a room, seen by a camera tilted a few degrees, through the image of the
    vertical direction. Joined, they would hold the mirror center at the camera given as K.
    The images of a line that does pass close to the axis stay two line images. 0 joins them.
    In [0, 90]. */
    CV_PROP_RW double axisMergeAngle;
    /** @brief Circles of a smaller radius in pixels are dropped (small round objects, the
    camera's lens disc): every line image has radius at least 2f. 0 picks a tenth of the
    image's smaller side without K, and f with K. >= 0. */
    CV_PROP_RW double minRadius;
    /** @brief Arcs whose dark side is darker than this grey level, 3 and 6 px off the edge,
    at four points in five are dropped as the mirror's rim, the black mount beyond it or the
    camera's lens disc near the mirror center. Negative disables the test. */
    CV_PROP_RW double darkLevel;
    /** @brief At most this many line images are returned, the longest; 0 for all. >= 0. */
    CV_PROP_RW int maxLineImages;
    /** @brief Seed of RANSAC's random triples: the result is deterministic for a seed. */
    CV_PROP_RW int seed;
    /** @brief Corrects the edges of thin stripes (true, the default). Across a stripe a few
    pixels wide (a bar, a grout line, a wire) the gradients of its two edges overlap and push
    the peaks of the gradient magnitude apart: by 0.5 px per side for a dark bar 1 px wide, still
    0.1 px at 2 px, up to 4.5 px away. Each edge point then moves towards the edge of the other
    polarity straight across it by the mean shift that the detector's own simulation of such a
    stripe gives for the measured distance (with this blur of the picture and blurSigma). Stripes
    narrower than about 1.5 px, whose edges no detector can tell apart from a fainter stripe,
    are moved as much as one 1.5 px wide. No edge moves when the picture's blur and blurSigma
    together exceed 3 px, the range over which the blur is estimated and the shifts simulated. */
    CV_PROP_RW bool stripeCorrection;
    /** @brief The blur that the picture already has (optics, defocus, demosaicing, JPEG), as
    the standard deviation in pixels of a Gaussian, for stripeCorrection. Negative (the
    default) estimates it from the picture's isolated edges near a pixel axis; 0 takes the
    picture as sharp. At most 50. */
    CV_PROP_RW double imageBlurSigma;
};

/** @brief Extracts the images of straight 3D lines from a paracatadioptric picture: point sets
ready for calibrateParacatadioptric with CALIB_ROBUST.

The stages (section 4 of @cite Geyer2002, which thresholds a Laplacian filter and runs RANSAC
over triples of points):
1. Edges: cv::Canny on the smoothed grey image, each edge pixel moved to subpixel precision
   along its gradient (the peak of the gradient magnitude), pixels near the mask's border
   dropped.
2. Chains: the edge pixels linked into chains, split at junctions and where they turn by more
   than cornerAngle, joined across gaps of up to maxGap pixels; short chains dropped.
3. Arcs: without K, circles found on each chain by RANSAC over point triples, their runs of
   inliers refitted (fitCircle); with K, each chain's pieces fitted as line images
   (fitLineImage, eq. 9). Arcs that are too short, too wiggly, too small a circle, or bordered
   by a dark region (the rim, the lens disc) are dropped.
4. Merging: arcs that belong to one circle (one line image with K) are joined when their dark
   sides agree (the two sides of a thin bar stay apart; an arc whose dark side changes along
   it, a checkerboard's line, joins either); with K, every line image then collects the edge
   points of short arcs and of other chains that lie within
   inlierThreshold of it, so short pieces grow; nothing joins it across the mirror axis when
   its plane lies within axisMergeAngle of the axis.

A picture calibrates in two passes: detectLineImages without K, calibrateParacatadioptric
with CALIB_ROBUST for a rough K, then detectLineImages with that K and a second calibration.
Some sets that are not line images may remain (curved objects that happen to be circles); the
robust calibration rejects them.

@param image The picture, 8-bit: CV_8UC1, or CV_8UC3 (BGR, converted to grey). Not empty.
@param mask Empty (every pixel usable) or CV_8UC1 of the image's size: nonzero marks the
usable pixels, for example the mirror's disc.
@param lineImagePoints Output: one element per line image, each an Nx1 CV_64FC2 matrix of
subpixel edge points (pixels, OpenCV's convention), ordered along the curve; longest first.
Accepts `std::vector<cv::Mat>` and `std::vector<std::vector<cv::Point2d>>`.
@param K Optional rough camera matrix, 3x3 CV_32F or CV_64F (see composeCameraMatrix):
enables the constrained fits of stage 3 and 4. Empty (noArray()) for none. NaN or a matrix
that is not a camera matrix throws.
@param params See LineImageDetectorParams; out-of-range values throw.
 */
CV_EXPORTS_W void detectLineImages(InputArray image, InputArray mask,
                                   OutputArrayOfArrays lineImagePoints,
                                   InputArray K = noArray(),
                                   const LineImageDetectorParams& params = LineImageDetectorParams());

/** @overload

For a rough camera with lens distortion or \f$\xi \ne 1\f$ (see projectPoints): the
constrained fits of stages 3 and 4 follow its line images, which are then no circles.

@param image As above.
@param mask As above.
@param lineImagePoints As above.
@param K Rough camera matrix (not empty).
@param D Its distortion (k1, k2, p1, p2), or empty for none.
@param xi Its mirror parameter.
@param params As above.
 */
CV_EXPORTS_W void detectLineImages(InputArray image, InputArray mask,
                                   OutputArrayOfArrays lineImagePoints, InputArray K,
                                   InputArray D, double xi,
                                   const LineImageDetectorParams& params = LineImageDetectorParams());

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETECTION_HPP
