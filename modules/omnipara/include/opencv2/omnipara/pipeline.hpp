// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_PIPELINE_HPP
#define OPENCV_OMNIPARA_PIPELINE_HPP

#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/omnipara/calibration.hpp"
#include "opencv2/omnipara/detection.hpp"

namespace cv {
namespace omnipara {

//! @addtogroup omnipara
//! @{

/** @brief Options of calibrateFromPictures. */
struct CV_EXPORTS_W_SIMPLE PictureCalibrationParams
{
    /** @brief The defaults, or the fields given. Every argument has a default, so Python takes
    any of them by keyword: `cv2.omnipara.PictureCalibrationParams(flags=..., progress=True)`
    (the detector's parameters are then set as a field). */
    CV_WRAP explicit PictureCalibrationParams(int flags = omnipara::CALIB_FIX_ASPECT_RATIO |
                                                          omnipara::CALIB_FIX_SKEW,
                                              int passes = 2, bool progress = false,
                                              bool checkPlausibility = true)
        : flags(flags), passes(passes), progress(progress), checkPlausibility(checkPlausibility),
          xi(1)
    {
    }

    /** @brief The model: CALIB_FIX_ASPECT_RATIO and CALIB_FIX_SKEW (the default fixes both at 1
    and 0), and any of CALIB_RADIAL_DISTORTION, CALIB_TANGENTIAL_DISTORTION and
    CALIB_ESTIMATE_XI (not xi with the radial distortion, which line images cannot tell apart;
    see calibrateParacatadioptric). CALIB_RADIAL_DISTORTION | CALIB_TANGENTIAL_DISTORTION, all
    four coefficients of cv::omnidir's model, or CALIB_RADIAL_DISTORTION alone suit real
    devices (docs/calibrating_real_devices.md, "When you need them"). With
    CALIB_USE_INTRINSIC_GUESS the calibration starts from the camera of K, D and xi instead of
    the ideal camera of the pictures' line images (see calibrateFromPictures). Other flags
    throw. */
    CV_PROP_RW int flags;
    /** @brief Detection passes of the ideal camera: 1 (without a camera only) or 2 (the
    default: again with the rough camera). A model with distortion or xi adds three with the
    distorted camera. Without effect with CALIB_USE_INTRINSIC_GUESS. */
    CV_PROP_RW int passes;
    /** @brief Print one line on stderr per stage and picture (the work takes seconds per
    picture). */
    CV_PROP_RW bool progress;
    /** @brief Refuse a camera that is not believable (see calibrateFromPictures). */
    CV_PROP_RW bool checkPlausibility;
    /** @brief The detector's parameters for every pass. */
    CV_PROP_RW LineImageDetectorParams detector;
    /** @brief With CALIB_USE_INTRINSIC_GUESS: the camera matrix to start from (see
    composeCameraMatrix), its aspect ratio and skew kept where the flags fix them. */
    CV_PROP_RW Matx33d K;
    /** @brief With CALIB_USE_INTRINSIC_GUESS: the distortion (k1, k2, p1, p2) to start from, 4
    values or empty for none; the coefficients that the flags do not free are kept. */
    CV_PROP_RW Mat D;
    /** @brief With CALIB_USE_INTRINSIC_GUESS: xi to start from, kept unless CALIB_ESTIMATE_XI
    (1 by default). */
    CV_PROP_RW double xi;
};

/** @brief What calibrateFromPictures estimated, and from what. */
struct CV_EXPORTS_W_SIMPLE PictureCalibration
{
    CV_WRAP PictureCalibration() : xi(1), rms(-1), rayDeviation(-1) {}

    CV_PROP Matx33d K;  //!< camera matrix (see composeCameraMatrix)
    CV_PROP Mat D;      //!< distortion (k1, k2, p1, p2), 1x4 CV_64F
    CV_PROP double xi;  //!< mirror parameter of the unified model
    /** @brief 10x1 CV_64F: standard deviations of (f, cx, cy, aspect, skew, xi, k1, k2, p1, p2),
    zero for fixed parameters. They treat the line images, not the points, as the independent
    measurements (a covariance from the spread of the lines' contributions), so that errors
    shared along a detected edge and a model that fits some lines worse than others count; with
    distortion or xi they are widened by the detection's hold on the camera (see
    calibrateFromPictures). */
    CV_PROP Mat stdDeviations;
    CV_PROP double rms;  //!< RMS distance in pixels of the kept points to their line images
    /** @brief The standard deviation in pixels of where the camera puts a ray, as the RMS over
    the directions 30 to 95 degrees off the mirror axis (every degree, every 2 degrees of
    azimuth), from the covariance of stdDeviations. */
    CV_PROP double rayDeviation;
    CV_PROP Size imageSize;  //!< the pictures' size
    /** @brief The line images of the last detection, every picture's in turn: Nx1 CV_64FC2
    each. */
    CV_PROP std::vector<Mat> lineImages;
    CV_PROP std::vector<int> pictureOf;  //!< per line image, the index of its picture
    /** @brief Per line image, 1 when the calibration kept it. With distortion or xi, every set
    of the last detection is kept (the detection with the camera returns only sets that fit it). */
    CV_PROP std::vector<uchar> inliers;
    /** @brief With two or more pictures, per picture: the rayDistance (camera.hpp, its default
    directions, those of rayDeviation) between the camera calibrated from that picture's kept
    line images alone (refined from the pooled camera) and the pooled camera; NaN
    for a picture whose kept line images do not refine a camera alone. Empty for one picture.
    The sets were detected with the pooled camera, so this shows disagreement that the
    detection has not already removed. */
    CV_PROP std::vector<double> pictureRayDistance;
    /** @brief Per picture, the rayDeviation of its own camera: pictureRayDistance in these
    units tells whether the pictures agree (about 1 or less) or not (3 and more). */
    CV_PROP std::vector<double> pictureRayDeviation;
};

/** @brief Calibrates a paracatadioptric camera from one or more of its pictures: line images
detected, rejected where they are no line images, and refined to the maximum-likelihood camera.

The stages:
1. detectLineImages without a camera in every picture, and calibrateParacatadioptric of the
   ideal model with CALIB_ROBUST on the pooled sets: a rough camera.
2. With passes = 2, detection again with the rough camera (arcs grow and join), and the robust
   ideal calibration again.
3. The free parameters are refined from the ideal camera over the sets that it kept (Huber's
   loss, as CALIB_ROBUST's refinement). With distortion or xi in the model, whose ideal camera
   comes from the 200 longest sets only, the center then starts from the mirror's rim
   (detectMirrorBoundary, averaged over the pictures where it is found, when it lies within a
   tenth of the horizon's radius of the line images' center), and three times the pictures
   are detected with the distorted camera and every set returned refines it (Huber's loss).
   Detection with a camera keeps only the sets that fit that camera's line images, so a
   camera's errors are self-consistent: the line images of one real picture move a center
   started a few pixels off by less than a pixel, and the ideal camera's center can be several
   pixels off where the rim's is not.
4. With distortion or xi, the detection's hold on the camera is measured: the camera is moved
   3 standard deviations to each side along the three directions that move the rays most, the
   pictures are detected with each moved camera and refined once more (six detections, run in
   parallel), and the fraction s of each move that the result keeps widens the deviation along
   that direction 1 / (1 - s) times (at most 10).

With CALIB_USE_INTRINSIC_GUESS in params.flags, stages 1 and 2, stage 3's refinement from the
ideal camera and the rim are skipped: the three detections of stage 3, each refined over every
set it returns, start from the camera of params.K, params.D and params.xi, for any model, as
when that camera comes from a chessboard or an earlier calibration.

The deviations are those of a covariance that treats each line image as one measurement (see
PictureCalibration::stdDeviations), widened in stage 4: an error of one refinement moves the
camera that the detection returns to, the fixed point of the passes, by 1 / (1 - s) times as
much, to first order. They do not include where the start puts that fixed point: on real
pictures the rays' error against a chessboard calibration is about 1.5 times rayDeviation in
RMS, the center's about 2 times its deviation, and on renders of a real camera's geometry
some calibrations miss by several deviations (docs/calibrating_real_devices.md, "Real
pictures").

With checkPlausibility, a camera that is not believable throws cv::Exception
(Error::StsNoConv) with one line that says why, rather than being returned: a mirror center
outside the image, a horizon (the rays 90 degrees off the axis) larger than the picture's
diagonal or smaller than a twentieth of its smaller side, a distortion that is not one-to-one
over the rays of the kept points (see distortionMonotonicRadius), or a ray deviation of the
line images' covariance (before stage 4 widens it) above a twentieth of the horizon's radius
(the line images do not determine the camera). A flat photograph and a blank picture fail so.

@param images The pictures of one camera: a vector of 8-bit CV_8UC1 or CV_8UC3 (BGR) images of
one size, at least one.
@param mask Empty, or CV_8UC1 of the pictures' size: nonzero marks the usable pixels.
@param params See PictureCalibrationParams.
@return The camera and what it was estimated from.

Throws cv::Exception with one line on bad input (no picture, different sizes, another type,
bad flags, with CALIB_USE_INTRINSIC_GUESS a guess that is no camera or, with
checkPlausibility, one whose mirror center or horizon fails the checks above), when fewer
than three line images are found, and when the calibration fails.
 */
CV_EXPORTS_W PictureCalibration calibrateFromPictures(
        InputArrayOfArrays images, InputArray mask = noArray(),
        const PictureCalibrationParams& params = PictureCalibrationParams());

//! @}

}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_PIPELINE_HPP
