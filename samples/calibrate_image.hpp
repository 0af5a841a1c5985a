// The image side of omnipara_calibrate (--image): line images detected in pictures, a robust
// calibration from them, or the mirror-boundary baseline, and the overlay that shows the
// result (the paper's Fig. 4b and 5b). Kept apart from omnipara_calibrate.cpp, which parses
// the options and calls runImageCalibration.
#ifndef OMNIPARA_SAMPLES_CALIBRATE_IMAGE_HPP
#define OMNIPARA_SAMPLES_CALIBRATE_IMAGE_HPP

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

namespace omnipara_samples {

struct ImageCalibrationOptions
{
    std::vector<std::string> images;  ///< pictures of one camera
    std::string mask;                 ///< optional mask image: nonzero = usable
    bool invertMask = false;          ///< the mask's zero pixels are the usable ones
    std::string method = "ml";        ///< "ml" (line images) or "mirror-boundary"
    double fov = 0;                   ///< field of view in degrees, for mirror-boundary
    int passes = 2;                   ///< detection passes: 2 detects again with the rough K
    /// CalibrationFlags: what is fixed (aspect, skew) and what is estimated besides f and the
    /// center (CALIB_RADIAL_DISTORTION, CALIB_TANGENTIAL_DISTORTION, CALIB_ESTIMATE_XI).
    int flags = cv::omnipara::CALIB_FIX_ASPECT_RATIO | cv::omnipara::CALIB_FIX_SKEW;
    std::string output;               ///< camera file
    std::string overlay;              ///< overlay image, "" for none
    int overlayWidth = 0;             ///< width of the overlay in pixels, 0 for the image's
    std::string reference;            ///< camera file to compare the estimate with, "" for none
    /// camera file to start from (CALIB_USE_INTRINSIC_GUESS), "" for none: a chessboard
    /// calibration or an earlier one of the same camera
    std::string guess;
    cv::omnipara::LineImageDetectorParams detector;
    bool progress = false;            ///< one line on stderr per stage and picture
};

/// What a picture gave.
struct PictureResult
{
    std::string path;
    int found = 0, kept = 0;          ///< line images detected, and kept by CALIB_ROBUST
    cv::Vec3d rim = cv::Vec3d(0, 0, 0);  ///< mirror-boundary: the rim (cx, cy, r)
    std::vector<cv::Mat> lines;       ///< line-image points of the last pass
    std::vector<uchar> inlier;        ///< per line, 1 when kept
    /// With several pictures: the RMS distance in pixels between where this picture's camera
    /// alone and the pooled one put the rays, and this picture's own ray deviation
    /// (PictureCalibration::pictureRayDistance and pictureRayDeviation).
    double rayDistance = -1, rayDeviation = -1;
};

struct ImageCalibrationResult
{
    cv::Matx33d K;
    cv::Mat D = cv::Mat::zeros(1, 4, CV_64F);  ///< distortion (k1, k2, p1, p2)
    double xi = 1;
    /// (f, cx, cy, aspect, skew, xi, k1, k2, p1, p2); 5x1 for the mirror boundary (f, cx, cy
    /// and zeros); empty when none
    cv::Mat stdDeviations;
    double rms = -1;                  ///< RMS distance of the kept points to their line images
    double rayDeviation = -1;         ///< PictureCalibration::rayDeviation; -1 for the mirror boundary
    cv::Size imageSize;
    std::vector<PictureResult> pictures;
};

/// Reads a mask for images of `size` (nonzero = usable after the optional inversion);
/// throws one line when it cannot be read or has another size.
cv::Mat readMask(const std::string& path, cv::Size size, bool invert);

/// Calibrates from the pictures' line images (cv::omnipara::calibrateFromPictures), or by the
/// mirror-boundary baseline. Throws one line on failure and on a camera that is not believable.
ImageCalibrationResult calibrateImages(const ImageCalibrationOptions& options);

/// Draws the overlay of one picture: detected points (kept green, rejected red), the fitted
/// line images (yellow), the mirror center and the horizon (the image of the plane z = 0, the
/// circle of radius 2f without distortion; cyan); for the mirror boundary, the rim (magenta).
cv::Mat drawOverlay(const cv::Mat& image, const PictureResult& picture, const cv::Matx33d& K,
                    const cv::Mat& D, double xi, bool mirrorBoundary, int width = 0);

/// The path of picture i's overlay: PATH itself for one picture, PATH's stem + "_i" + its
/// extension for several.
std::string overlayPath(const std::string& path, size_t index, size_t count);

/// The whole of --image: calibrates, writes the camera file and the overlays, prints the
/// summary. Returns the exit status.
int runImageCalibration(const ImageCalibrationOptions& options);

}  // namespace omnipara_samples

#endif  // OMNIPARA_SAMPLES_CALIBRATE_IMAGE_HPP
