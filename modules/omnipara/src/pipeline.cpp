// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// calibrateFromPictures: detection, the robust ideal calibration, detection again, and the
// staged refinement of a distorted camera (or detections from a guess); the deviations, the
// pictures' agreement and the plausibility of the result.
#include "precomp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "input_arrays.hpp"
#include "intrinsics.hpp"
#include "paracatadioptric_model.hpp"
#include "ray_comparison.hpp"
#include "refinement.hpp"
#include "robust.hpp"

namespace cv {
namespace omnipara {

namespace {

using detail::Points2d;
using Model = detail::ParacatadioptricModel<double>;

const int kModelFlags = CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW | CALIB_ESTIMATE_XI |
                        CALIB_RADIAL_DISTORTION | CALIB_TANGENTIAL_DISTORTION |
                        CALIB_USE_INTRINSIC_GUESS;
const char* const kFunction = "calibrateFromPictures";
const TermCriteria kCriteria(TermCriteria::COUNT + TermCriteria::EPS, 100, 1e-10);
/// Detections with the camera (the distorted one, or the guess), each followed by its
/// refinement over every set.
const int kDetectionPasses = 3;
/// The sets, the longest, from which the ideal camera that starts a distorted one is found.
const size_t kMaxStartSets = 200;
/// The detection's hold on a distorted camera (heldCovariance): along how many directions it
/// is measured, by how many standard deviations the camera is moved to measure it, and the
/// largest fraction of a move that it is taken to keep (a widening of 10).
const int kHoldDirections = 3;
const double kHoldProbe = 3;
const double kMaxHold = 0.9;

/// The directions of PictureCalibration::rayDeviation and pictureRayDistance, those of
/// rayDistance's defaults: 30 to 95 degrees off the axis.
const std::vector<Eigen::Vector3d>& deviationRays()
{
    static const std::vector<Eigen::Vector3d> rays = detail::comparisonRays(30, 95);
    return rays;
}

/// The mean over deviationRays of dP^T dP, dP the derivative of a ray's pixel with respect to
/// the camera's parameters: the quadratic form whose value at a move of the parameters is the
/// mean squared move of the rays' pixels; NaN when no ray projects.
Eigen::Matrix<double, 10, 10> raysQuadraticForm(const detail::Intrinsics& camera)
{
    const Model::Params params = camera.params();
    Eigen::Matrix<double, 10, 10> sum = Eigen::Matrix<double, 10, 10>::Zero();
    int count = 0;
    for (const Eigen::Vector3d& X : deviationRays())
    {
        Eigen::Vector2d pixel;
        Model::Mat23 dX;
        Model::Mat2P dP;
        if (!Model::project(params, X, pixel, &dX, &dP))
            continue;
        sum += dP.transpose() * dP;
        ++count;
    }
    return count ? Eigen::Matrix<double, 10, 10>(sum / count)
                 : Eigen::Matrix<double, 10, 10>::Constant(std::numeric_limits<double>::quiet_NaN());
}

/// The RMS over deviationRays of the standard deviation of their pixels: sqrt(trace(C M)), M
/// the rays' quadratic form.
double rayDeviationOf(const detail::Intrinsics& camera, const detail::Covariance& covariance)
{
    return std::sqrt((covariance * raysQuadraticForm(camera)).trace());
}

void progress(const PictureCalibrationParams& params, const std::string& line)
{
    if (params.progress)
        std::fprintf(stderr, "%s: %s\n", kFunction, line.c_str());
}

/// The pictures, grey, one size, checked.
std::vector<Mat> readPictures(InputArrayOfArrays images)
{
    const _InputArray::KindFlag kind = images.kind();
    if (kind != _InputArray::STD_VECTOR_MAT && kind != _InputArray::STD_ARRAY_MAT &&
        kind != _InputArray::STD_VECTOR_UMAT)
        CV_Error(Error::StsBadArg, cv::format("%s: images must be a vector of pictures", kFunction));
    const int n = static_cast<int>(images.total());
    if (n < 1)
        CV_Error(Error::StsBadArg, cv::format("%s: no picture given", kFunction));
    std::vector<Mat> greys(n);
    for (int i = 0; i < n; ++i)
    {
        const Mat image = images.getMat(i);
        if (image.empty())
            CV_Error(Error::StsBadArg, cv::format("%s: picture %d is empty", kFunction, i));
        if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
            CV_Error(Error::StsBadArg, cv::format("%s: picture %d is %s, not CV_8UC1 or CV_8UC3",
                                                  kFunction, i, typeToString(image.type()).c_str()));
        if (image.size() != images.getMat(0).size())
            CV_Error(Error::StsBadArg, cv::format("%s: picture %d is %dx%d, picture 0 is %dx%d: "
                                                  "the pictures of one camera have one size",
                                                  kFunction, i, image.cols, image.rows,
                                                  images.getMat(0).cols, images.getMat(0).rows));
        if (image.channels() == 3)
            cvtColor(image, greys[i], COLOR_BGR2GRAY);
        else
            greys[i] = image;
    }
    return greys;
}

/// The line images of all the pictures, and for each the index of its picture.
struct Detections
{
    std::vector<Points2d> sets;
    std::vector<int> owner;
};

/// Line images of every picture, with the camera when given.
Detections detectAll(const std::vector<Mat>& greys, const Mat& mask,
                     const detail::Intrinsics* camera, const PictureCalibrationParams& params,
                     const std::string& stage)
{
    Detections found;
    for (size_t i = 0; i < greys.size(); ++i)
    {
        std::vector<Mat> lines;
        if (camera)
            detectLineImages(greys[i], mask, lines, camera->cameraMatrix(),
                             camera->distortionCoefficients(), camera->xi, params.detector);
        else
            detectLineImages(greys[i], mask, lines, noArray(), params.detector);
        for (const Mat& l : lines)
        {
            found.sets.push_back(detail::readPoints2d(l, kFunction));
            found.owner.push_back(static_cast<int>(i));
        }
        progress(params, cv::format("%s: picture %d of %d, %d line images", stage.c_str(),
                                    static_cast<int>(i + 1), static_cast<int>(greys.size()),
                                    static_cast<int>(lines.size())));
    }
    if (found.sets.size() < 3)
        CV_Error(Error::StsNoConv, cv::format("%s: only %d line images found in the pictures: the "
                                              "calibration needs at least 3", kFunction,
                                              static_cast<int>(found.sets.size())));
    return found;
}

std::vector<Mat> asMats(const std::vector<Points2d>& sets)
{
    std::vector<Mat> out;
    for (const Points2d& s : sets)
    {
        Mat m(static_cast<int>(s.size()), 1, CV_64FC2);
        for (int j = 0; j < m.rows; ++j)
            m.at<Vec2d>(j) = Vec2d(s[j].x(), s[j].y());
        out.push_back(m);
    }
    return out;
}

/// The robust calibration of the ideal model (calibrateParacatadioptric with CALIB_ROBUST):
/// the camera, and which sets it kept. With maxSets > 0 only the longest maxSets sets take
/// part (the others are not kept): the cost of the robust calibration grows with the square
/// of the sets, and a start for a distorted camera needs no more.
detail::Intrinsics idealCalibration(const std::vector<Points2d>& sets, int flags, size_t maxSets,
                                    std::vector<bool>& inliers)
{
    std::vector<size_t> order(sets.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    if (maxSets > 0 && sets.size() > maxSets)
    {
        std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
            return sets[a].size() > sets[b].size();
        });
        order.resize(maxSets);
        std::sort(order.begin(), order.end());
    }
    std::vector<Points2d> used;
    for (size_t i : order)
        used.push_back(sets[i]);
    Matx33d K;
    Mat mask;
    const int idealFlags = (flags & (CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW)) | CALIB_ROBUST;
    try
    {
        calibrateParacatadioptric(asMats(used), K, idealFlags, kCriteria, noArray(), noArray(),
                                  mask);
    }
    catch (const cv::Exception& e)
    {
        CV_Error(Error::StsNoConv, cv::format("%s: the calibration of the ideal camera from %d "
                                              "line images failed: %s", kFunction,
                                              static_cast<int>(used.size()), e.err.c_str()));
    }
    inliers.assign(sets.size(), false);
    for (size_t k = 0; k < order.size(); ++k)
        inliers[order[k]] = mask.at<uchar>(static_cast<int>(k)) != 0;
    return detail::Intrinsics::fromCameraMatrix(K, kFunction);
}

/// CALIB_ROBUST's Huber threshold for the noise of the sets' points.
double huberThreshold(const std::vector<Points2d>& sets)
{
    detail::InlierTest test;
    test.sigma = std::max(detail::estimatePointNoise(sets), 1e-9);
    return test.huberThreshold();
}

/// The mean center of the mirror's rim over the pictures where detectMirrorBoundary finds
/// it, or NaN when it finds none or the rim's center lies further than a tenth of the horizon's
/// radius from the camera's (another circle than the rim).
Eigen::Vector2d rimCenter(const std::vector<Mat>& greys, const Mat& mask,
                          const detail::Intrinsics& camera)
{
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int found = 0;
    for (const Mat& grey : greys)
    {
        try
        {
            const Vec3d rim = detectMirrorBoundary(grey, mask);
            sum += Eigen::Vector2d(rim[0], rim[1]);
            ++found;
        }
        catch (const cv::Exception&)
        {
            // No rim in this picture (cropped, or a mask without one): the others decide.
        }
    }
    const Eigen::Vector2d nan = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    if (found == 0)
        return nan;
    const Eigen::Vector2d center = sum / found;
    return (center - camera.center).norm() <= 0.1 * 2 * camera.f ? center : nan;
}

/// Throws one line saying why the camera is not believable.
[[noreturn]] void refuse(const std::string& why)
{
    CV_Error(Error::StsNoConv, cv::format("%s: not a believable paracatadioptric camera: %s",
                                          kFunction, why.c_str()));
}

/// Refuses a camera whose mirror center or horizon no paracatadioptric picture has: checked on
/// the rough camera too, where a flat photograph already shows.
void checkCenterAndHorizon(const detail::Intrinsics& c, Size imageSize)
{
    if (!(c.center.x() >= 0 && c.center.x() <= imageSize.width && c.center.y() >= 0 &&
          c.center.y() <= imageSize.height))
        refuse(cv::format("its mirror center (%.1f, %.1f) is outside the %dx%d picture",
                          c.center.x(), c.center.y(), imageSize.width, imageSize.height));
    const double horizon = 2 * c.f;
    const double diagonal = std::hypot(imageSize.width, imageSize.height);
    if (!(horizon <= diagonal))
        refuse(cv::format("its horizon (radius 2f = %.0f px) is larger than the picture's "
                          "diagonal (%.0f px): a flat photograph?", horizon, diagonal));
    if (!(horizon >= std::min(imageSize.width, imageSize.height) / 20.0))
        refuse(cv::format("its horizon (radius 2f = %.1f px) is under a twentieth of the "
                          "picture's side", horizon));
}

/// Refuses a camera that is not believable, with one line. Whether its line images determine
/// it is judged on the ray deviation of their line covariance, before the detection's hold
/// widens it (heldCovariance): the hold says how far the detection lets the camera wander,
/// which the caller is told, not whether the line images pin it down.
void checkPlausible(const detail::MaskedRefinement& refined, Size imageSize)
{
    const detail::Intrinsics& c = refined.bundle.intrinsics;
    const double rayDeviation = rayDeviationOf(c, refined.result.lineCovariance);
    checkCenterAndHorizon(c, imageSize);
    const double horizon = 2 * c.f;
    const double limit = detail::monotonicRadius(c.distortion[0], c.distortion[1]);
    double reach = 0;
    for (size_t i = 0; i < refined.bundle.rotations.size(); ++i)
        for (double phi : refined.bundle.phi[i])
        {
            const Eigen::Matrix3d& R = refined.bundle.rotations[i];
            const Eigen::Vector3d X = std::cos(phi) * R.col(0) + std::sin(phi) * R.col(1);
            const double w = X.z() + c.xi * X.norm();
            reach = std::max(reach, w > 0 ? std::hypot(X.x(), X.y()) / w
                                          : std::numeric_limits<double>::infinity());
        }
    if (!(reach < limit))
        refuse(cv::format("its distortion (k1 = %.4f, k2 = %.4f) folds back at the normalised "
                          "radius %.3f, inside the %.3f that its line images reach (a pixel would "
                          "see two rays)", c.distortion[0], c.distortion[1], limit, reach));
    if (!(rayDeviation <= 0.05 * horizon))
        refuse(cv::format("the line images do not determine it: rays land within %.1f px (one "
                          "standard deviation), over a twentieth of the horizon's radius %.0f px",
                          rayDeviation, horizon));
}

/// Refuses flags outside the model's and a number of passes other than 1 or 2.
void checkParams(const PictureCalibrationParams& params)
{
    if (params.flags & ~kModelFlags)
        CV_Error(Error::StsBadFlag, cv::format("%s: flags may hold only CALIB_FIX_ASPECT_RATIO, "
                                               "CALIB_FIX_SKEW, CALIB_ESTIMATE_XI, "
                                               "CALIB_RADIAL_DISTORTION, "
                                               "CALIB_TANGENTIAL_DISTORTION and "
                                               "CALIB_USE_INTRINSIC_GUESS; got 0x%x", kFunction,
                                               params.flags & ~kModelFlags));
    if ((params.flags & CALIB_ESTIMATE_XI) && (params.flags & CALIB_RADIAL_DISTORTION))
        CV_Error(Error::StsBadFlag, cv::format("%s: line images do not determine xi together with "
                                               "the radial distortion: CALIB_ESTIMATE_XI or "
                                               "CALIB_RADIAL_DISTORTION, not both", kFunction));
    if (params.passes < 1 || params.passes > 2)
        CV_Error(Error::StsOutOfRange, cv::format("%s: passes must be 1 or 2, got %d", kFunction,
                                                  params.passes));
}

/// The mask of the usable pixels, CV_8UC1 of the pictures' size, or empty for all of them.
Mat readMask(InputArray mask, Size size)
{
    Mat usable;
    if (!mask.empty())
    {
        usable = mask.getMat();
        if (usable.type() != CV_8UC1 || usable.size() != size)
            CV_Error(Error::StsBadArg, cv::format("%s: the mask must be CV_8UC1 of the pictures' "
                                                  "size %dx%d", kFunction, size.width, size.height));
    }
    return usable;
}

/// The camera that params.K, params.D and params.xi give, checked like any camera argument
/// and, with checkPlausibility, for its mirror center and horizon.
detail::Intrinsics guessOf(const PictureCalibrationParams& params, Size size)
{
    const detail::Intrinsics guess =
            detail::Intrinsics::fromCamera(params.K, params.D, params.xi,
                                           std::string(kFunction) + ": the guess");
    if (params.checkPlausibility)
        checkCenterAndHorizon(guess, size);
    return guess;
}

/// One line of progress: the ideal camera and how many of the sets it kept.
void reportIdealCamera(const PictureCalibrationParams& params, const detail::Intrinsics& camera,
                       const std::vector<bool>& inliers)
{
    progress(params, cv::format("ideal camera: f = %.2f, center (%.2f, %.2f), %d of %d line "
                                "images kept", camera.f, camera.center.x(), camera.center.y(),
                                static_cast<int>(std::count(inliers.begin(), inliers.end(), true)),
                                static_cast<int>(inliers.size())));
}

/// Stages 1 and 2: the robust ideal calibration from the line images detected without a
/// camera, then params.passes - 1 times from those detected with it. `found` and `inliers`
/// are the last pass's.
detail::Intrinsics idealCamera(const std::vector<Mat>& greys, const Mat& usable,
                               const PictureCalibrationParams& params,
                               const detail::FreeIntrinsics& free, Detections& found,
                               std::vector<bool>& inliers)
{
    // The ideal camera of a distorted model is a start: from the longest sets only.
    const size_t idealSets = free.extended() ? kMaxStartSets : 0;
    found = detectAll(greys, usable, nullptr, params, "detection");
    detail::Intrinsics camera = idealCalibration(found.sets, params.flags, idealSets, inliers);
    if (params.checkPlausibility)
        checkCenterAndHorizon(camera, greys.front().size());
    reportIdealCamera(params, camera, inliers);
    for (int pass = 1; pass < params.passes; ++pass)
    {
        found = detectAll(greys, usable, &camera, params, "detection with the ideal camera");
        camera = idealCalibration(found.sets, params.flags, idealSets, inliers);
        reportIdealCamera(params, camera, inliers);
    }
    return camera;
}

/// One pass with a distorted camera: the pictures detected with it, and every set returned
/// refining it (Huber's loss). `found` receives the detection.
detail::MaskedRefinement distortedPass(const std::vector<Mat>& greys, const Mat& usable,
                                       const detail::Intrinsics& camera,
                                       const PictureCalibrationParams& params,
                                       const detail::FreeIntrinsics& free, const std::string& stage,
                                       Detections& found)
{
    found = detectAll(greys, usable, &camera, params, stage);
    return detail::refineMasked(found.sets, std::vector<bool>(found.sets.size(), true), camera,
                                free, kCriteria, huberThreshold(found.sets));
}

/// kDetectionPasses detections with the camera, each refined over all its sets. `found` is
/// the last detection's.
detail::MaskedRefinement detectionPasses(const std::vector<Mat>& greys, const Mat& usable,
                                         const PictureCalibrationParams& params,
                                         const detail::FreeIntrinsics& free,
                                         detail::Intrinsics camera, Detections& found)
{
    detail::MaskedRefinement refined;
    for (int pass = 0; pass < kDetectionPasses; ++pass)
    {
        refined = distortedPass(greys, usable, camera, params, free, "detection with the camera",
                                found);
        camera = refined.bundle.intrinsics;
        progress(params, cv::format("refined camera: f = %.2f, center (%.2f, %.2f), k1 = %.4f",
                                    camera.f, camera.center.x(), camera.center.y(),
                                    camera.distortion[0]));
    }
    return refined;
}

/// The start of the distorted camera: its first refinement, from the ideal camera, with the
/// center moved to the mirror's rim where the pictures show it.
detail::Intrinsics distortedStart(const std::vector<Mat>& greys, const Mat& usable,
                                  const PictureCalibrationParams& params,
                                  const detail::MaskedRefinement& refined)
{
    detail::Intrinsics camera = refined.bundle.intrinsics;
    progress(params, cv::format("distorted camera from the ideal one: f = %.2f, k1 = %.4f",
                                camera.f, camera.distortion[0]));
    const Eigen::Vector2d rim = rimCenter(greys, usable, camera);
    if (rim.allFinite())
    {
        progress(params, cv::format("the mirror's rim centered at (%.2f, %.2f): the start "
                                    "of the center", rim.x(), rim.y()));
        camera.center = rim;
    }
    return camera;
}

/// Stage 3 from `start`: with CALIB_USE_INTRINSIC_GUESS (start is the guess), the detection
/// passes from it; otherwise (start is the ideal camera) the free parameters refined over the
/// sets that it kept and, for a distorted model, the detection passes from there. A failure
/// other than StsNoConv is reported as the refinement's.
detail::MaskedRefinement refineCamera(const std::vector<Mat>& greys, const Mat& usable,
                                      const PictureCalibrationParams& params,
                                      const detail::FreeIntrinsics& free,
                                      const detail::Intrinsics& start,
                                      const std::vector<bool>& inliers, Detections& found)
{
    try
    {
        if (params.flags & CALIB_USE_INTRINSIC_GUESS)
            return detectionPasses(greys, usable, params, free, start, found);
        const detail::MaskedRefinement refined = detail::refineMasked(
                found.sets, inliers, start, free, kCriteria, huberThreshold(found.sets));
        if (!free.extended())
            return refined;
        return detectionPasses(greys, usable, params, free,
                               distortedStart(greys, usable, params, refined), found);
    }
    catch (const cv::Exception& e)
    {
        if (e.code == Error::StsNoConv)
            throw;
        CV_Error(Error::StsNoConv, cv::format("%s: the refinement failed: %s", kFunction, e.err.c_str()));
    }
}

/// The line covariance of a distorted camera, widened by the detection's hold on it.
///
/// The detection with a camera keeps the sets that fit that camera, so the distorted passes
/// are a map g from the camera that detects to the camera refined, and the result is near its
/// fixed point K = g(K). A refinement's error e moves the fixed point by (I - G)^-1 e, G the
/// derivative of g: along a direction of which g keeps a fraction s, 1 / (1 - s) times what the
/// line covariance says. The directions are the kHoldDirections that move the deviation rays
/// most per standard deviation: with L the Cholesky factor of the free parameters' line
/// covariance, the eigenvectors w of L^T M L (M the rays' quadratic form, raysQuadraticForm)
/// with the largest eigenvalues, each a move v = L w of one deviation. s is measured along each
/// by one more distortedPass from the camera moved kHoldProbe deviations to each side (in
/// parallel: the probes are independent), and the component of v in the covariance is scaled by
/// 1 / (1 - s), s clamped to [0, kMaxHold]. A direction whose probe finds too little to refine
/// keeps the line covariance.
detail::Covariance heldCovariance(const std::vector<Mat>& greys, const Mat& usable,
                                  const PictureCalibrationParams& params,
                                  const detail::FreeIntrinsics& free,
                                  const detail::MaskedRefinement& refined)
{
    const detail::Covariance& covariance = refined.result.lineCovariance;
    const detail::Intrinsics& camera = refined.bundle.intrinsics;
    const std::vector<int> index = free.indices();
    const int k = static_cast<int>(index.size());
    const Eigen::MatrixXd C = covariance(index, index);
    const Eigen::LLT<Eigen::MatrixXd> root(C);
    if (!C.allFinite() || root.info() != Eigen::Success)
        return covariance;
    const Eigen::MatrixXd L = root.matrixL();

    const Eigen::MatrixXd rays = raysQuadraticForm(camera)(index, index);
    if (!rays.allFinite())
        return covariance;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(L.transpose() * rays * L);
    const int m = std::min(k, kHoldDirections);
    std::vector<Eigen::VectorXd> w(m);  // whitened directions, strongest first, unit
    for (int d = 0; d < m; ++d)
        w[d] = eigen.eigenvectors().col(k - 1 - d);

    // rayDeviationOf's sqrt(trace(C M)) over the free parameters, M already at hand.
    progress(params, cv::format("the line images alone put the rays within %.2f px; the "
                                "detection's hold: %d detections from the camera moved off the "
                                "estimate", std::sqrt((C * rays).trace()), 2 * m));
    PictureCalibrationParams quiet = params;
    quiet.progress = false;
    std::vector<Eigen::VectorXd> found(2 * m);  // probe 2d + side; empty where it failed
    parallel_for_(Range(0, 2 * m), [&](const Range& probes) {
        for (int probe = probes.start; probe < probes.end; ++probe)
        {
            const double side = probe % 2 == 0 ? kHoldProbe : -kHoldProbe;
            Eigen::Matrix<double, 10, 1> p = camera.params();
            p(index) += side * (L * w[probe / 2]);
            detail::Intrinsics start = camera;
            start.setParams(p);
            try
            {
                Detections sets;
                const detail::MaskedRefinement again =
                        distortedPass(greys, usable, start, quiet, free, "", sets);
                found[probe] = again.bundle.intrinsics.params()(index);
            }
            catch (const cv::Exception&)
            {
                // A camera so far off finds too little: no measure along this direction.
            }
        }
    });

    detail::Covariance held = covariance;
    for (int d = 0; d < m; ++d)
    {
        if (found[2 * d].size() == 0 || found[2 * d + 1].size() == 0)
            continue;
        const Eigen::VectorXd apart =
                L.triangularView<Eigen::Lower>().solve(found[2 * d] - found[2 * d + 1]);
        const double s = w[d].dot(apart) / (2 * kHoldProbe);
        const double widening = 1 / (1 - std::clamp(s, 0.0, kMaxHold));
        progress(params, cv::format("the detection keeps %.2f of a move along direction %d: "
                                    "its deviation widened %.2f times", s, d + 1, widening));
        Eigen::Matrix<double, 10, 1> v = Eigen::Matrix<double, 10, 1>::Zero();
        v(index) = L * w[d];
        held += (widening * widening - 1) * v * v.transpose();
    }
    return held;
}

/// Throws when the line images do not determine a combination of the free parameters.
void checkResolved(const detail::MaskedRefinement& refined, const detail::FreeIntrinsics& free)
{
    const std::string unresolved = detail::unresolvedCombination(refined.result.information,
                                                                 free, 1e-12);
    if (!unresolved.empty())
        CV_Error(Error::StsNoConv, cv::format("%s: the line images do not determine the "
                                              "combination of %s", kFunction,
                                              unresolved.c_str()));
}

/// The refined camera with its deviations, its RMS and the line images it was refined from.
PictureCalibration resultOf(const detail::MaskedRefinement& refined,
                            const detail::Covariance& covariance, const Detections& found,
                            Size size)
{
    const detail::Intrinsics& camera = refined.bundle.intrinsics;
    PictureCalibration result;
    result.K = camera.cameraMatrix();
    result.D = camera.distortionCoefficients();
    result.xi = camera.xi;
    result.imageSize = size;
    Mat sd(10, 1, CV_64F);
    for (int k = 0; k < 10; ++k)
        sd.at<double>(k) = std::sqrt(std::max(covariance(k, k), 0.0));
    result.stdDeviations = sd;
    result.rayDeviation = rayDeviationOf(camera, covariance);
    const std::vector<Points2d> used = detail::selected(found.sets, refined.inliers);
    result.rms = detail::pooledRms(used, detail::lineResidualRms(refined.bundle, used));
    result.lineImages = asMats(found.sets);
    result.pictureOf = found.owner;
    for (bool in : refined.inliers)
        result.inliers.push_back(in ? 1 : 0);
    return result;
}

/// Each picture alone, refined from the pooled camera over its own kept sets: how far its
/// camera puts the rays from the pooled one's and its own deviation, NaN where its sets do
/// not refine a camera.
void comparePictures(size_t pictures, const Detections& found,
                     const detail::MaskedRefinement& refined, const detail::FreeIntrinsics& free,
                     PictureCalibration& result)
{
    const detail::Intrinsics& camera = refined.bundle.intrinsics;
    const std::vector<Points2d>& sets = found.sets;
    const double huber = huberThreshold(sets);
    for (size_t p = 0; p < pictures; ++p)
    {
        std::vector<bool> own(sets.size());
        for (size_t i = 0; i < sets.size(); ++i)
            own[i] = refined.inliers[i] && found.owner[i] == static_cast<int>(p);
        double distance = std::numeric_limits<double>::quiet_NaN();
        double deviation = std::numeric_limits<double>::quiet_NaN();
        if (std::count(own.begin(), own.end(), true) > static_cast<long>(free.indices().size()))
        {
            try
            {
                const detail::MaskedRefinement alone =
                        detail::refineMasked(sets, own, camera, free, kCriteria, huber);
                distance = detail::rayDistance(alone.bundle.intrinsics, camera, deviationRays());
                deviation = rayDeviationOf(alone.bundle.intrinsics, alone.result.lineCovariance);
            }
            catch (const cv::Exception&)
            {
                // Its line images alone do not refine a camera: NaN says so.
            }
        }
        result.pictureRayDistance.push_back(distance);
        result.pictureRayDeviation.push_back(deviation);
    }
}

}  // namespace

PictureCalibration calibrateFromPictures(InputArrayOfArrays images, InputArray mask,
                                         const PictureCalibrationParams& params)
{
    checkParams(params);
    const std::vector<Mat> greys = readPictures(images);
    const Size size = greys.front().size();
    const Mat usable = readMask(mask, size);
    const detail::FreeIntrinsics free = detail::freeIntrinsicsOf(params.flags);

    Detections found;
    std::vector<bool> inliers;
    const detail::Intrinsics start = (params.flags & CALIB_USE_INTRINSIC_GUESS)
                                             ? guessOf(params, size)
                                             : idealCamera(greys, usable, params, free, found,
                                                           inliers);
    const detail::MaskedRefinement refined =
            refineCamera(greys, usable, params, free, start, inliers, found);
    if (free.extended())
        checkResolved(refined, free);

    if (params.checkPlausibility)
        checkPlausible(refined, size);

    const detail::Covariance covariance =
            free.extended() ? heldCovariance(greys, usable, params, free, refined)
                            : refined.result.lineCovariance;
    PictureCalibration result = resultOf(refined, covariance, found, size);
    if (greys.size() > 1)
        comparePictures(greys.size(), found, refined, free, result);
    const detail::Intrinsics& camera = refined.bundle.intrinsics;
    progress(params, cv::format("camera: f = %.2f, center (%.2f, %.2f), rays within %.2f px",
                                camera.f, camera.center.x(), camera.center.y(), result.rayDeviation));
    return result;
}

}  // namespace omnipara
}  // namespace cv
