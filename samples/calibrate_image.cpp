// The image side of omnipara_calibrate (--image); see calibrate_image.hpp.
#include "calibrate_image.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace omnipara_samples {

namespace op = cv::omnipara;

namespace {

std::string sizeText(cv::Size s)
{
    return std::to_string(s.width) + "x" + std::to_string(s.height);
}

cv::Mat readImage(const std::string& path, int mode)
{
    cv::Mat image;
    try
    {
        image = cv::imread(path, mode);
    }
    catch (const cv::Exception&)
    {
    }
    if (image.empty())
        throw std::runtime_error(path + ": cannot read the image");
    return image;
}

/// A curve given by rays, drawn as a polyline broken where the projection leaves the image's
/// neighbourhood or, when clipRadius > 0, the disc of that radius around the mirror center.
void drawRays(cv::Mat& canvas, const std::vector<cv::Vec3d>& rays, const cv::Matx33d& K,
              const cv::Mat& D, double xi, double scale, const cv::Scalar& colour, int thickness,
              double clipRadius = 0)
{
    std::vector<cv::Point2d> pixels;
    cv::Mat valid;
    op::projectPoints(rays, pixels, K, D, xi, cv::noArray(), valid);
    const int shift = 4;
    const double w = canvas.cols / scale, h = canvas.rows / scale;
    const auto inside = [&](const cv::Point2d& p) {
        if (clipRadius > 0)
            return std::hypot(p.x - K(0, 2), p.y - K(1, 2)) < clipRadius;
        return p.x > -w && p.x < 2 * w && p.y > -h && p.y < 2 * h;
    };
    for (size_t i = 1; i < pixels.size(); ++i)
    {
        const cv::Point2d &a = pixels[i - 1], &b = pixels[i];
        if (!valid.at<uchar>(static_cast<int>(i - 1)) || !valid.at<uchar>(static_cast<int>(i)) ||
            !inside(a) || !inside(b) || cv::norm(a - b) > 0.25 * std::max(w, h))
            continue;
        const auto fixed = [&](const cv::Point2d& p) {
            return cv::Point(static_cast<int>(std::lround((p.x + 0.5) * scale * (1 << shift) - 0.5 * (1 << shift))),
                             static_cast<int>(std::lround((p.y + 0.5) * scale * (1 << shift) - 0.5 * (1 << shift))));
        };
        cv::line(canvas, fixed(a), fixed(b), colour, thickness, cv::LINE_AA, shift);
    }
}

/// The rays of the great circle with unit normal n.
std::vector<cv::Vec3d> greatCircle(const cv::Vec3d& n, int samples = 1440)
{
    const cv::Vec3d seed = std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0);
    const cv::Vec3d u = cv::normalize(n.cross(seed)), v = n.cross(u);
    std::vector<cv::Vec3d> rays;
    for (int k = 0; k <= samples; ++k)
    {
        const double phi = 2 * CV_PI * k / samples;
        rays.push_back(std::cos(phi) * u + std::sin(phi) * v);
    }
    return rays;
}

void printIntrinsics(const char* label, const cv::Matx33d& K, const cv::Mat& sd)
{
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(K, f, center, aspect, skew);
    if (sd.empty())
        std::printf("%-10s f = %10.4f  center = (%10.4f, %10.4f)\n", label, f, center.x, center.y);
    else
        std::printf("%-10s f = %10.4f +- %.4f  center = (%10.4f +- %.4f, %10.4f +- %.4f)\n", label, f,
                    sd.at<double>(0), center.x, sd.at<double>(1), center.y, sd.at<double>(2));
}

void printModel(const cv::Mat& D, double xi, const cv::Mat& sd)
{
    const double* d = D.ptr<double>();
    if (sd.rows < 10)
        std::printf("%-10s xi = %.6f  k1 = %+.6f  k2 = %+.6f  p1 = %+.6f  p2 = %+.6f\n", "", xi,
                    d[0], d[1], d[2], d[3]);
    else
    {
        const double* s = sd.ptr<double>();
        std::printf("%-10s xi = %.6f +- %.6f  k1 = %+.6f +- %.6f  k2 = %+.6f +- %.6f  "
                    "p1 = %+.6f +- %.6f  p2 = %+.6f +- %.6f\n", "", xi, s[5], d[0], s[6], d[1],
                    s[7], d[2], s[8], d[3], s[9]);
    }
}

/// Whether a mask marks the picture's four corners usable and its middle not: the outside of
/// the mirror's disc, which is what a disc mask of the other polarity gives.
bool marksTheOutsideOfADisc(const cv::Mat& usable)
{
    const int w = usable.cols - 1, h = usable.rows - 1;
    return usable.at<uchar>(0, 0) && usable.at<uchar>(0, w) && usable.at<uchar>(h, 0) &&
           usable.at<uchar>(h, w) && !usable.at<uchar>(h / 2, w / 2);
}

/// Throws one line for options that --image cannot work with.
void checkImageOptions(const ImageCalibrationOptions& options)
{
    if (options.images.empty())
        throw std::runtime_error("no --image given");
    const bool boundary = options.method == "mirror-boundary";
    if (!boundary && options.method != "lines" && options.method != "ml")
        throw std::runtime_error("unknown --method '" + options.method +
                                 "' with --image (known: ml, mirror-boundary)");
    if (boundary && !(options.fov > 0 && options.fov < 360))
        throw std::runtime_error("--method=mirror-boundary needs --fov=DEG, the field of view in (0, 360)");
    if (options.passes < 1 || options.passes > 2)
        throw std::runtime_error("--passes must be 1 or 2");
    if (boundary && !options.guess.empty())
        throw std::runtime_error("--guess goes with --method=ml: the mirror boundary starts from "
                                 "no camera");
}

/// The camera of --guess, for pictures of `size` (a file without a size is taken as theirs).
struct Guess
{
    cv::Mat K, D;
    double xi = 1;
};

Guess readGuess(const std::string& path, cv::Size size)
{
    Guess guess;
    cv::Size guessSize;
    op::readCameraFile(path, guess.K, guess.D, guess.xi, guessSize);
    if (!guessSize.empty() && guessSize != size)
        throw std::runtime_error(path + " is the camera of " + sizeText(guessSize) +
                                 " pictures, these are " + sizeText(size));
    return guess;
}

/// The pictures in grey, all of one size, with an empty PictureResult for each.
std::vector<cv::Mat> readPictures(const std::vector<std::string>& paths,
                                  std::vector<PictureResult>& pictures)
{
    std::vector<cv::Mat> greys;
    for (const std::string& path : paths)
    {
        greys.push_back(readImage(path, cv::IMREAD_GRAYSCALE));
        if (greys.size() > 1 && greys.back().size() != greys.front().size())
            throw std::runtime_error(path + " is " + sizeText(greys.back().size()) + ", " +
                                     paths.front() + " is " + sizeText(greys.front().size()) +
                                     ": the pictures of one camera have one size");
        PictureResult p;
        p.path = path;
        pictures.push_back(p);
    }
    return greys;
}

/// The mirror-boundary baseline: one rim per picture and the camera it gives with the field of
/// view; with several pictures, their mean and the spread of the estimates (f, cx, cy).
void calibrateByMirrorBoundary(const std::vector<cv::Mat>& greys, const cv::Mat& mask,
                               const ImageCalibrationOptions& options, ImageCalibrationResult& result)
{
    std::vector<cv::Vec3d> params;  // f, cx, cy
    cv::Vec3d sum(0, 0, 0);
    for (size_t i = 0; i < greys.size(); ++i)
    {
        cv::Vec3d rim;
        try
        {
            rim = op::detectMirrorBoundary(greys[i], mask);
        }
        catch (const cv::Exception& e)
        {
            throw std::runtime_error(options.images[i] + ": " + e.err);
        }
        result.pictures[i].rim = rim;
        double f, aspect, skew;
        cv::Point2d c;
        op::decomposeCameraMatrix(op::calibrateFromMirrorBoundary(rim, options.fov), f, c, aspect, skew);
        params.emplace_back(f, c.x, c.y);
        sum += params.back();
    }
    const cv::Vec3d mean = sum / static_cast<double>(params.size());
    result.K = op::composeCameraMatrix(mean[0], cv::Point2d(mean[1], mean[2]));
    if (params.size() > 1)
    {
        result.stdDeviations = cv::Mat::zeros(5, 1, CV_64F);
        for (const cv::Vec3d& p : params)
            for (int j = 0; j < 3; ++j)
                result.stdDeviations.at<double>(j) += (p[j] - mean[j]) * (p[j] - mean[j]);
        for (int j = 0; j < 3; ++j)
            result.stdDeviations.at<double>(j) =
                    std::sqrt(result.stdDeviations.at<double>(j) / (params.size() - 1));
    }
}

/// calibrateFromPictures on the pictures; its failure in one line, with a hint when the mask
/// looks inverted.
op::PictureCalibration calibrateFromLineImages(const std::vector<cv::Mat>& greys, const cv::Mat& mask,
                                               const ImageCalibrationOptions& options)
{
    op::PictureCalibrationParams params;
    params.flags = options.flags;
    params.passes = options.passes;
    params.detector = options.detector;
    params.progress = options.progress;
    if (!options.guess.empty())
    {
        const Guess guess = readGuess(options.guess, greys.front().size());
        params.flags |= op::CALIB_USE_INTRINSIC_GUESS;
        params.K = guess.K;
        params.D = guess.D;
        params.xi = guess.xi;
    }
    try
    {
        return op::calibrateFromPictures(greys, mask, params);
    }
    catch (const cv::Exception& e)
    {
        std::string hint;
        if (!mask.empty() && marksTheOutsideOfADisc(mask))
            hint = std::string("; the mask marks the picture's corners usable and its middle not: ") +
                   (options.invertMask ? "drop --invert-mask?" : "is it inverted (--invert-mask)?");
        throw std::runtime_error(e.err + hint);
    }
}

/// Copies the camera and, picture by picture, its line images and what they gave.
void takeCalibration(const op::PictureCalibration& calibration, ImageCalibrationResult& result)
{
    result.K = calibration.K;
    result.D = calibration.D;
    result.xi = calibration.xi;
    result.stdDeviations = calibration.stdDeviations;
    result.rms = calibration.rms;
    result.rayDeviation = calibration.rayDeviation;
    for (size_t k = 0; k < calibration.lineImages.size(); ++k)
    {
        PictureResult& p = result.pictures[calibration.pictureOf[k]];
        p.lines.push_back(calibration.lineImages[k]);
        p.inlier.push_back(calibration.inliers[k]);
        ++p.found;
        p.kept += calibration.inliers[k];
    }
    for (size_t i = 0; i < calibration.pictureRayDistance.size(); ++i)
    {
        result.pictures[i].rayDistance = calibration.pictureRayDistance[i];
        result.pictures[i].rayDeviation = calibration.pictureRayDeviation[i];
    }
}

// The overlay's colours (BGR).
const cv::Scalar kKeptColour(0, 230, 0), kRejectedColour(0, 0, 255), kFitColour(0, 230, 255),
        kHorizonColour(255, 230, 0), kRimColour(255, 0, 255);

/// The picture in grey, scaled by `scale` and dimmed, in BGR: the drawing stands out on it.
cv::Mat dimmedCanvas(const cv::Mat& image, double scale)
{
    cv::Mat grey, canvas;
    if (image.channels() == 1)
        grey = image;
    else
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
    if (scale != 1.0)
        cv::resize(canvas, canvas, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    canvas.convertTo(canvas, -1, 0.6, 0);
    return canvas;
}

/// The radius around the mirror center that the detected points and the horizon (2f) span.
double lineImagesReach(const PictureResult& picture, const cv::Matx33d& K)
{
    double reach = 2 * std::sqrt(K(0, 0) * K(1, 1)) / 2;
    for (const cv::Mat& l : picture.lines)
    {
        cv::Mat p64;
        l.reshape(2, static_cast<int>(l.total())).convertTo(p64, CV_64FC2);
        for (int k = 0; k < p64.rows; ++k)
            reach = std::max(reach, cv::norm(p64.at<cv::Point2d>(k) - cv::Point2d(K(0, 2), K(1, 2))));
    }
    return reach;
}

/// The line images fitted to the kept sets, half transparent, within the disc that the points
/// and the horizon span (whole circles would cross the picture many times over).
void drawFits(cv::Mat& canvas, const PictureResult& picture, const cv::Matx33d& K,
              const cv::Mat& D, double xi, double scale)
{
    const double reach = lineImagesReach(picture, K);
    cv::Mat fits = canvas.clone();
    for (size_t i = 0; i < picture.lines.size(); ++i)
        if (picture.inlier.empty() || picture.inlier[i])
        {
            cv::Vec3d normal;
            try
            {
                normal = op::fitLineImage(picture.lines[i], K, D, xi);
            }
            catch (const cv::Exception&)
            {
                continue;  // a set that the camera does not back-project has no fit to draw
            }
            drawRays(fits, greatCircle(normal), K, D, xi, scale, kFitColour, 1, 1.03 * reach);
        }
    cv::addWeighted(canvas, 0.45, fits, 0.55, 0, canvas);
}

/// The detected points: kept green, rejected red.
void drawDetectedPoints(cv::Mat& canvas, const PictureResult& picture, double scale, int thick)
{
    for (size_t i = 0; i < picture.lines.size(); ++i)
    {
        const bool kept = picture.inlier.empty() || picture.inlier[i];
        const cv::Mat pts = picture.lines[i].reshape(2, static_cast<int>(picture.lines[i].total()));
        cv::Mat p64;
        pts.convertTo(p64, CV_64FC2);
        for (int k = 0; k < p64.rows; ++k)
        {
            const cv::Point2d p = p64.at<cv::Point2d>(k) * scale;
            cv::circle(canvas, cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))),
                       thick, kept ? kKeptColour : kRejectedColour, -1, cv::LINE_8);
        }
    }
}

/// The mirror's rim (cx, cy, r) that the mirror-boundary baseline found.
void drawRim(cv::Mat& canvas, const cv::Vec3d& rim, double scale, int thick)
{
    cv::circle(canvas, cv::Point(static_cast<int>(std::lround(rim[0] * scale * 16)),
                                 static_cast<int>(std::lround(rim[1] * scale * 16))),
               static_cast<int>(std::lround(rim[2] * scale * 16)), kRimColour, thick + 1, cv::LINE_AA, 4);
}

/// The horizon (the plane z = 0, radius 2f) and a cross at the mirror center.
void drawHorizonAndCenter(cv::Mat& canvas, const cv::Matx33d& K, const cv::Mat& D, double xi,
                          double scale, int thick)
{
    drawRays(canvas, greatCircle(cv::Vec3d(0, 0, 1)), K, D, xi, scale, kHorizonColour, thick + 1);
    const cv::Point2d c(K(0, 2) * scale, K(1, 2) * scale);
    const int arm = 6 * thick + 4;
    cv::line(canvas, cv::Point(static_cast<int>(c.x) - arm, static_cast<int>(c.y)),
             cv::Point(static_cast<int>(c.x) + arm, static_cast<int>(c.y)), kHorizonColour, thick + 1,
             cv::LINE_AA);
    cv::line(canvas, cv::Point(static_cast<int>(c.x), static_cast<int>(c.y) - arm),
             cv::Point(static_cast<int>(c.x), static_cast<int>(c.y) + arm), kHorizonColour, thick + 1,
             cv::LINE_AA);
}

/// The legend in the top-left corner: what each colour shows.
void drawLegend(cv::Mat& canvas, const PictureResult& picture, bool mirrorBoundary)
{
    const double fontScale = std::max(0.35, canvas.cols / 1600.0);
    const std::string legend = mirrorBoundary
            ? "rim (magenta), center and 2f horizon (cyan)"
            : "kept " + std::to_string(picture.kept) + " (green), rejected " +
                      std::to_string(picture.found - picture.kept) +
                      " (red), fits (yellow), center, 2f (cyan)";
    cv::putText(canvas, legend, cv::Point(8, static_cast<int>(20 * fontScale / 0.5)),
                cv::FONT_HERSHEY_SIMPLEX, fontScale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat readMask(const std::string& path, cv::Size size, bool invert)
{
    cv::Mat mask = readImage(path, cv::IMREAD_GRAYSCALE);
    if (mask.size() != size)
        throw std::runtime_error(path + ": the mask is " + sizeText(mask.size()) +
                                 ", the images are " + sizeText(size));
    cv::Mat usable = invert ? (mask == 0) : (mask != 0);
    if (cv::countNonZero(usable) == 0)
        throw std::runtime_error(path + ": the mask marks no pixel as usable" +
                                 std::string(invert ? "" : " (nonzero = usable; see --invert-mask)"));
    return usable;
}

ImageCalibrationResult calibrateImages(const ImageCalibrationOptions& options)
{
    checkImageOptions(options);
    ImageCalibrationResult result;
    const std::vector<cv::Mat> greys = readPictures(options.images, result.pictures);
    result.imageSize = greys.front().size();
    const cv::Mat mask = options.mask.empty() ? cv::Mat()
                                              : readMask(options.mask, result.imageSize, options.invertMask);
    if (options.method == "mirror-boundary")
        calibrateByMirrorBoundary(greys, mask, options, result);
    else
        takeCalibration(calibrateFromLineImages(greys, mask, options), result);
    return result;
}

cv::Mat drawOverlay(const cv::Mat& image, const PictureResult& picture, const cv::Matx33d& K,
                    const cv::Mat& D, double xi, bool mirrorBoundary, int width)
{
    const double scale = width > 0 ? static_cast<double>(width) / image.cols : 1.0;
    cv::Mat canvas = dimmedCanvas(image, scale);
    const int thick = std::max(1, static_cast<int>(std::lround(canvas.cols / 800.0)));
    drawFits(canvas, picture, K, D, xi, scale);
    drawDetectedPoints(canvas, picture, scale, thick);
    if (mirrorBoundary)
        drawRim(canvas, picture.rim, scale, thick);
    drawHorizonAndCenter(canvas, K, D, xi, scale, thick);
    drawLegend(canvas, picture, mirrorBoundary);
    return canvas;
}

std::string overlayPath(const std::string& path, size_t index, size_t count)
{
    if (count <= 1)
        return path;
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    const bool hasExtension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
    const std::string stem = hasExtension ? path.substr(0, dot) : path;
    const std::string ext = hasExtension ? path.substr(dot) : "";
    return stem + "_" + std::to_string(index) + ext;
}

int runImageCalibration(const ImageCalibrationOptions& options)
{
    if (options.output.empty())
        throw std::runtime_error("--output is required (see --help)");
    // The reference is read before any work: a wrong path costs no calibration.
    cv::Mat referenceK, referenceD;
    double referenceXi = 1;
    if (!options.reference.empty())
    {
        cv::Size size;
        op::readCameraFile(options.reference, referenceK, referenceD, referenceXi, size);
    }
    const ImageCalibrationResult result = calibrateImages(options);
    const bool boundary = options.method == "mirror-boundary";

    // The overlays first: nothing is written when one cannot be drawn.
    std::vector<std::pair<std::string, cv::Mat>> overlays;
    if (!options.overlay.empty())
        for (size_t i = 0; i < result.pictures.size(); ++i)
        {
            const cv::Mat image = readImage(result.pictures[i].path, cv::IMREAD_COLOR);
            overlays.emplace_back(overlayPath(options.overlay, i, result.pictures.size()),
                                  drawOverlay(image, result.pictures[i], result.K, result.D,
                                              result.xi, boundary, options.overlayWidth));
        }
    try
    {
        op::writeCameraFile(options.output, result.K, result.D, result.xi, result.imageSize,
                            result.rms, result.stdDeviations);
    }
    catch (const cv::Exception& e)
    {
        throw std::runtime_error(options.output + ": cannot write the camera file");
    }

    for (size_t i = 0; i < result.pictures.size(); ++i)
    {
        const PictureResult& p = result.pictures[i];
        if (boundary)
            std::printf("%s: rim center (%.3f, %.3f), radius %.3f\n", p.path.c_str(), p.rim[0],
                        p.rim[1], p.rim[2]);
        else if (result.pictures.size() > 1)
            std::printf("%s: %d line images found, %d kept; alone, its camera puts the rays "
                        "%.2f px from the pooled one (its deviation %.2f px)\n", p.path.c_str(),
                        p.found, p.kept, p.rayDistance, p.rayDeviation);
        else
            std::printf("%s: %d line images found, %d kept\n", p.path.c_str(), p.found, p.kept);
    }
    std::printf("method %s%s\n", options.method.c_str(),
                boundary ? (" (field of view " + std::to_string(options.fov) + " degrees)").c_str() : "");
    printIntrinsics("estimate", result.K, result.stdDeviations);
    // A guess's distortion and xi are the camera's, estimated or not.
    if ((options.flags & (op::CALIB_RADIAL_DISTORTION | op::CALIB_TANGENTIAL_DISTORTION |
                          op::CALIB_ESTIMATE_XI)) || !options.guess.empty())
        printModel(result.D, result.xi, result.stdDeviations);
    if (result.rayDeviation >= 0)
        std::printf("rays 30 to 95 degrees off the axis land within %.2f px (one standard "
                    "deviation, RMS over the directions)\n", result.rayDeviation);
    if (result.rms >= 0)
        std::printf("rms distance of the points to their line images: %.4f px\n", result.rms);
    if (!referenceK.empty())
        std::printf("against %s: center off by %.2f px, rays 30 to 95 degrees off the axis land "
                    "%.2f px RMS from where it puts them\n", options.reference.c_str(),
                    std::hypot(result.K(0, 2) - referenceK.at<double>(0, 2),
                               result.K(1, 2) - referenceK.at<double>(1, 2)),
                    op::rayDistance(result.K, result.D, result.xi, referenceK, referenceD,
                                    referenceXi));
    std::printf("camera written to %s\n", options.output.c_str());

    for (const auto& overlay : overlays)
    {
        bool written = false;
        try
        {
            written = cv::imwrite(overlay.first, overlay.second);
        }
        catch (const cv::Exception&)
        {
        }
        if (!written)
            throw std::runtime_error(overlay.first + ": cannot write the overlay");
        std::printf("overlay written to %s\n", overlay.first.c_str());
    }
    return 0;
}

}  // namespace omnipara_samples
