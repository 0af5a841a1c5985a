// omnipara_calibrate: calibrates a paracatadioptric camera from points on line images.
//
//   omnipara_calibrate --points=FILE [--estimate-aspect] [--estimate-skew]
//                      [--distortion=none|radial|full] [--estimate-xi]
//                      [--method=ml|closed-form] [--robust] [--paper-weights]
//                      --output=camera.yml
//   omnipara_calibrate --image=IMAGE [--image=IMAGE ...] [--mask=MASK] [--invert-mask]
//                      [--distortion=none|radial|full] [--estimate-xi]
//                      [--method=ml|mirror-boundary --fov=DEG] [--passes=2]
//                      [--edge-blur=SIGMA] --output=camera.yml [--overlay=OUT.png]
//                      [--overlay-width=PX] [--reference=CAMERA.yml] [--guess=CAMERA.yml]
//
// FILE is a cv::FileStorage file (YAML or JSON) whose key `lines` is a sequence of Nx2
// matrices, one per line image, of any depth (opencv2/omnipara/detail/points_file.hpp reads
// it). When it also holds `true_camera_matrix` (as the files of omnipara_simulate do), the
// estimate is printed beside the truth. With --image, cv::omnipara::calibrateFromPictures detects the line images in the
// pictures and calibrates (calibrate_image.cpp); it prints its progress on stderr when that is
// a terminal, and a camera it finds implausible is refused (exit 1, one line, nothing written).
#include <cstdio>
#include <unistd.h>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/omnipara/detail/points_file.hpp>

#include "calibrate_image.hpp"
#include "sample_utils.hpp"

namespace {

const char* const kKeys =
        "{help h usage ? |             | print this message }"
        "{points         |             | line-image points file (key `lines`: Nx2 matrices) }"
        "{output         |             | camera file to write (YAML, JSON or XML) }"
        "{estimate-aspect|             | estimate the aspect ratio (default: fixed at 1) }"
        "{estimate-skew  |             | estimate the skew (default: fixed at 0) }"
        "{distortion     | none        | lens distortion to estimate (cv::omnidir's): none, radial "
        "(k1, k2) or full (k1, k2, p1, p2); a real device needs it }"
        "{estimate-xi    |             | estimate the mirror parameter xi of the unified model "
        "(default: fixed at 1, the parabolic mirror) }"
        "{method         | ml          | ml (closed form refined to maximum likelihood) or "
        "closed-form (the paper's algorithm, section 3.1, alone); with --image: ml (line images) or "
        "mirror-boundary (the rim and --fov) }"
        "{robust         |             | reject point sets that are not line images (RANSAC) }"
        "{paper-weights  |             | use the paper's algebraic weights in the closed form }"
        "{image          |             | a picture, repeatable (one camera): detect line images and "
        "calibrate robustly; with --method=mirror-boundary, from the mirror's rim }"
        "{mask           |             | with --image: mask of the usable pixels (nonzero), the images' size }"
        "{invert-mask    |             | with --mask: the mask's zero pixels are the usable ones }"
        "{fov            | 0           | with --method=mirror-boundary: the field of view in degrees }"
        "{passes         | 2           | with --image: 2 detects again with the first estimate }"
        "{overlay        |             | with --image: the overlay image to write (PATH_i.EXT for several images) }"
        "{overlay-width  | 0           | with --overlay: its width in pixels (0: the image's) }"
        "{edge-blur      | -1          | with --image: LineImageDetectorParams::blurSigma, the smoothing "
        "before the edges in pixels (negative: the detector's default) }"
        "{reference      |             | with --image: a camera file to hold the estimate against "
        "(a chessboard calibration, a render's ground truth): prints how far the mirror center "
        "and the rays 30 to 95 degrees off the axis land from it }"
        "{guess          |             | with --image: a camera file to start from instead of the "
        "pictures' ideal camera (a chessboard calibration, an earlier one of the same camera) }";

int gArgc = 0;
char** gArgv = nullptr;

/// The --image arguments in their order (cv::CommandLineParser keeps only one of them).
std::vector<std::string> imageArguments()
{
    std::vector<std::string> images;
    for (int i = 1; i < gArgc; ++i)
    {
        std::string arg = gArgv[i];
        arg.erase(0, arg.find_first_not_of('-'));
        if (arg.compare(0, 6, "image=") == 0)
            images.push_back(arg.substr(6));
        else if (arg == "image")
            throw std::runtime_error("--image needs a path: --image=IMAGE");
    }
    return images;
}

/// The flags of the intrinsics that the options free: aspect, skew, distortion and xi.
int modelFlags(const cv::CommandLineParser& parser)
{
    int flags = 0;
    if (!parser.has("estimate-aspect"))
        flags |= cv::omnipara::CALIB_FIX_ASPECT_RATIO;
    if (!parser.has("estimate-skew"))
        flags |= cv::omnipara::CALIB_FIX_SKEW;
    const std::string distortion = parser.get<std::string>("distortion");
    if (distortion == "radial")
        flags |= cv::omnipara::CALIB_RADIAL_DISTORTION;
    else if (distortion == "full")
        flags |= cv::omnipara::CALIB_RADIAL_DISTORTION | cv::omnipara::CALIB_TANGENTIAL_DISTORTION;
    else if (distortion != "none")
        throw std::runtime_error("unknown --distortion '" + distortion + "' (known: none, radial, full)");
    if (parser.has("estimate-xi"))
        flags |= cv::omnipara::CALIB_ESTIMATE_XI;
    return flags;
}

int runImages(const cv::CommandLineParser& parser)
{
    omnipara_samples::ImageCalibrationOptions options;
    options.images = imageArguments();
    options.mask = parser.get<std::string>("mask");
    options.invertMask = parser.has("invert-mask");
    const std::string method = parser.get<std::string>("method");
    options.method = method;
    options.fov = parser.get<double>("fov");
    options.passes = parser.get<int>("passes");
    // Progress where a person watches: a picture takes seconds, ten half a minute.
    options.progress = isatty(fileno(stderr)) != 0;
    options.output = parser.get<std::string>("output");
    options.overlay = parser.get<std::string>("overlay");
    options.overlayWidth = parser.get<int>("overlay-width");
    options.reference = parser.get<std::string>("reference");
    options.guess = parser.get<std::string>("guess");
    const double edgeBlur = parser.get<double>("edge-blur");
    if (edgeBlur >= 0)
        options.detector.blurSigma = edgeBlur;
    if (!parser.check())
        throw std::runtime_error("a number option is malformed (see --help)");
    if (parser.has("points"))
        throw std::runtime_error("--points and --image exclude each other");
    if (parser.has("paper-weights") || parser.has("robust"))
        throw std::runtime_error("--image always calibrates robustly with the default weights");
    options.flags = modelFlags(parser);
    if (method == "mirror-boundary" && (options.flags & ~(cv::omnipara::CALIB_FIX_ASPECT_RATIO |
                                                          cv::omnipara::CALIB_FIX_SKEW)))
        throw std::runtime_error("--method=mirror-boundary estimates f and the center only "
                                 "(no --distortion or --estimate-xi)");
    return omnipara_samples::runImageCalibration(options);
}

void printIntrinsics(const char* label, const cv::Matx33d& K)
{
    double f, aspect, skew;
    cv::Point2d center;
    cv::omnipara::decomposeCameraMatrix(K, f, center, aspect, skew);
    std::printf("%-10s f = %10.4f  center = (%10.4f, %10.4f)  aspect = %.6f  skew = %+.6f\n",
                label, f, center.x, center.y, aspect, skew);
}

void printModel(const char* label, const cv::Mat& D, double xi)
{
    const double* d = D.ptr<double>();
    std::printf("%-10s xi = %.6f  distortion (k1, k2, p1, p2) = (%+.6f, %+.6f, %+.6f, %+.6f)\n",
                label, xi, d[0], d[1], d[2], d[3]);
}

int run(const cv::CommandLineParser& parser)
{
    if (parser.has("image"))
        return runImages(parser);
    const std::string pointsPath = parser.get<std::string>("points");
    const std::string outputPath = parser.get<std::string>("output");
    const std::string method = parser.get<std::string>("method");
    if (pointsPath.empty() || outputPath.empty())
        throw std::runtime_error("--points and --output are required (see --help)");
    if (method != "ml" && method != "closed-form")
        throw std::runtime_error("unknown --method '" + method + "' (known: ml, closed-form)");
    if (parser.has("reference"))
        throw std::runtime_error("--reference goes with --image (a points file's own truth is "
                                 "printed beside the estimate)");
    if (parser.has("guess"))
        throw std::runtime_error("--guess goes with --image");

    const cv::FileStorage fs = cv::omnipara::detail::openStorage(pointsPath, "points file");
    const std::vector<cv::Mat> lines = cv::omnipara::detail::readLines(fs, pointsPath);
    const cv::Mat truth = cv::omnipara::detail::readTrueCameraMatrix(fs, pointsPath);

    int flags = modelFlags(parser);
    if (parser.has("paper-weights"))
        flags |= cv::omnipara::CALIB_PAPER_ALGEBRAIC;
    if (parser.has("robust"))
        flags |= cv::omnipara::CALIB_ROBUST;
    const bool refine = method == "ml";
    if (!refine)
        flags |= cv::omnipara::CALIB_CLOSED_FORM;

    // The deviations come from the refinement; the closed form has none to give.
    cv::Matx33d K;
    cv::Mat D, deviations, inliers;
    double xi = 1;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);
    const double rms = refine
            ? cv::omnipara::calibrateParacatadioptric(lines, K, D, xi, flags, criteria, deviations,
                                                      cv::noArray(), inliers)
            : cv::omnipara::calibrateParacatadioptric(lines, K, D, xi, flags, criteria,
                                                      cv::noArray(), cv::noArray(), inliers);

    cv::Size imageSize;
    const cv::FileNode w = fs["image_width"], h = fs["image_height"];
    if (w.isInt() && h.isInt())
        imageSize = cv::Size(static_cast<int>(w), static_cast<int>(h));
    cv::omnipara::writeCameraFile(outputPath, K, D, xi, imageSize, rms, deviations);

    std::printf("%zu line images, %d used, method %s\n", lines.size(), cv::countNonZero(inliers),
                method.c_str());
    printIntrinsics("estimate", K);
    if (!deviations.empty())
    {
        const double* sd = deviations.ptr<double>();
        std::printf("%-10s f = %10.4f  center = (%10.4f, %10.4f)  aspect = %.6f  skew =  %.6f\n",
                    "std dev", sd[0], sd[1], sd[2], sd[3], sd[4]);
    }
    printModel("estimate", D, xi);
    if (!deviations.empty())
    {
        const double* sd = deviations.ptr<double>();
        std::printf("%-10s xi = %.6f  distortion (k1, k2, p1, p2) = ( %.6f,  %.6f,  %.6f,  %.6f)\n",
                    "std dev", sd[5], sd[6], sd[7], sd[8], sd[9]);
    }
    if (!truth.empty())
        printIntrinsics("truth", cv::Matx33d(truth));
    std::printf("rms distance of the points to their line images: %.4f px\n", rms);
    std::printf("camera written to %s\n", outputPath.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    gArgc = argc;
    gArgv = argv;
    return omnipara_samples::runMain(argc, argv, "omnipara_calibrate", kKeys, run);
}
