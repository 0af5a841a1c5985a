// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <algorithm>
#include <cmath>

#include "closed_form.hpp"
#include "input_arrays.hpp"
#include "intrinsics.hpp"
#include "line_image_fit.hpp"
#include "refinement.hpp"
#include "robust.hpp"

namespace cv {
namespace omnipara {

namespace {

using detail::Points2d;

/// The flags that free a parameter beyond the ideal model's.
const int kExtendedFlags = CALIB_ESTIMATE_XI | CALIB_RADIAL_DISTORTION | CALIB_TANGENTIAL_DISTORTION;
const int kKnownFlags = CALIB_USE_INTRINSIC_GUESS | CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW |
                        CALIB_PAPER_ALGEBRAIC | CALIB_CLOSED_FORM | CALIB_ROBUST | kExtendedFlags;
/// The free parameters' Fisher information, scaled to unit diagonal, is singular to working
/// precision below this reciprocal condition number.
const double kUnresolvedTolerance = 1e-12;

/// Throws when the information does not determine the free parameters, naming them.
void checkResolved(const Eigen::MatrixXd& information, const detail::FreeIntrinsics& free,
                   const char* function, const char* data)
{
    const std::string unresolved = detail::unresolvedCombination(information, free,
                                                                 kUnresolvedTolerance);
    if (!unresolved.empty())
        CV_Error(Error::StsBadArg, cv::format("%s: %s do not determine the combination of %s "
                                              "(singular Fisher information): fix one of them",
                                              function, data, unresolved.c_str()));
}

/// The square roots of the first `count` diagonal entries (5: the ideal model, 10: all).
void writeStdDeviations(const detail::Covariance& covariance, int count, OutputArray out)
{
    Mat deviations(count, 1, CV_64F);
    for (int k = 0; k < count; ++k)
        deviations.at<double>(k) = std::sqrt(std::max(covariance(k, k), 0.0));
    deviations.copyTo(out);
}

/// The camera arguments of one overload of calibrateParacatadioptric: K, and for the overload
/// with them (`distorted`) D and xi, the guess's, which it estimates and returns.
struct CameraArguments
{
    /// The overload without D and xi: the ideal model.
    static CameraArguments ideal(InputOutputArray K) { return {K, noArray(), 1.0, false}; }
    /// The overload with D and xi.
    static CameraArguments distortedModel(InputOutputArray K, InputArray D, double xi)
    {
        return {K, D, xi, true};
    }

    InputOutputArray K;
    InputArray D;
    double xi;
    bool distorted;
};

/// The optional outputs of calibrateParacatadioptric.
struct OptionalOutputs
{
    OutputArray stdDeviations;
    OutputArray perLineErrors;
    OutputArray inlierMask;
};

/// Refuses unknown flags and the combinations of flags that cannot be estimated.
void checkFlags(int flags, bool distorted)
{
    if (flags & ~kKnownFlags)
        CV_Error(Error::StsBadFlag, cv::format("calibrateParacatadioptric: unknown flags 0x%x",
                                               flags & ~kKnownFlags));
    if (!distorted && (flags & kExtendedFlags))
        CV_Error(Error::StsBadFlag, "calibrateParacatadioptric: CALIB_ESTIMATE_XI, "
                                    "CALIB_RADIAL_DISTORTION and CALIB_TANGENTIAL_DISTORTION need "
                                    "the overload with the outputs D and xi");
    // At xi = 1 and D = 0 a change of xi is to first order exactly one of f and k1, and
    // nearly so elsewhere (computeCramerRaoBound shows it): the line images do not determine
    // them.
    if ((flags & CALIB_ESTIMATE_XI) && (flags & CALIB_RADIAL_DISTORTION))
        CV_Error(Error::StsBadFlag, "calibrateParacatadioptric: line images do not determine xi "
                                    "together with the radial distortion (a change of xi is one "
                                    "of f and k1): use CALIB_ESTIMATE_XI or "
                                    "CALIB_RADIAL_DISTORTION, not both");
    if ((flags & CALIB_CLOSED_FORM) && (flags & kExtendedFlags))
        CV_Error(Error::StsBadFlag, "calibrateParacatadioptric: CALIB_CLOSED_FORM is the ideal "
                                    "model's: it cannot estimate xi or the distortion");
}

/// The closed form's options from the flags and, in `guess`, the values of xi and the
/// distortion where they are fixed and their start where free (the ideal model's by default).
detail::ClosedFormOptions closedFormOptions(int flags, const CameraArguments& camera,
                                            detail::Intrinsics& guess)
{
    detail::ClosedFormOptions options;
    options.estimateAspect = !(flags & CALIB_FIX_ASPECT_RATIO);
    options.estimateSkew = !(flags & CALIB_FIX_SKEW);
    options.paper = (flags & CALIB_PAPER_ALGEBRAIC) != 0;
    if (flags & CALIB_USE_INTRINSIC_GUESS)
    {
        const char* const what = "calibrateParacatadioptric";
        guess = camera.distorted
                        ? detail::Intrinsics::fromCamera(camera.K, camera.D, camera.xi, what)
                        : detail::Intrinsics::fromCameraMatrix(camera.K, what);
        options.fixed.aspect = guess.aspect;
        options.fixed.skew = guess.skew;
        if ((flags & CALIB_CLOSED_FORM) && !guess.isIdeal())
            CV_Error(Error::StsBadArg, "calibrateParacatadioptric: CALIB_CLOSED_FORM is the ideal "
                                       "model's: it needs xi = 1 and D = 0 in the guess");
    }
    return options;
}

/// Which line images to use: all of them, or with CALIB_ROBUST those that RANSAC finds
/// consistent with the ideal model's closed form, `test` then holding the points' noise.
std::vector<bool> usedLineImages(const std::vector<Points2d>& sets, int flags,
                                 const detail::ClosedFormOptions& options,
                                 detail::InlierTest& test)
{
    if (!(flags & CALIB_ROBUST))
        return std::vector<bool>(sets.size(), true);
    // A floor keeps noise-free data from asking for agreement beyond rounding.
    test.sigma = std::max(detail::estimatePointNoise(sets), 1e-9);
    return detail::findConsistentLineImages(sets, options, test, 0x6d69727266ull);
}

/// The refinement of the free parameters from `start` over the used sets (robustly with
/// CALIB_ROBUST); throws when the line images do not determine them.
detail::MaskedRefinement refineCalibration(const std::vector<Points2d>& sets,
                                           const std::vector<bool>& inliers,
                                           const detail::Intrinsics& start, int flags,
                                           const TermCriteria& criteria,
                                           const detail::InlierTest& test)
{
    const detail::FreeIntrinsics free = detail::freeIntrinsicsOf(flags);
    const detail::MaskedRefinement refined =
            (flags & CALIB_ROBUST)
                    ? detail::refineRobustly(sets, inliers, start, free, criteria, test)
                    : detail::refineMasked(sets, inliers, start, free, criteria);
    if (free.extended())
        checkResolved(refined.result.information, free, "calibrateParacatadioptric",
                      "the line images");
    return refined;
}

/// Writes the camera matrix to K as CV_64F, or as the type of a fixed-type K (a Matx33f),
/// which cannot become CV_64F.
void writeCameraMatrix(const detail::Intrinsics& intrinsics, InputOutputArray K)
{
    const int kType = K.fixedType() && (K.depth() == CV_32F || K.depth() == CV_64F) ? K.type()
                                                                                    : CV_64F;
    Mat(intrinsics.cameraMatrix()).convertTo(K, kType);
}

/// Writes the per-line errors and the inlier mask where they are asked for.
void writeLineOutputs(const std::vector<double>& errors, const std::vector<bool>& inliers,
                      const OptionalOutputs& outputs)
{
    if (outputs.perLineErrors.needed())
        Mat(errors, true).copyTo(outputs.perLineErrors);
    if (outputs.inlierMask.needed())
    {
        const int n = static_cast<int>(inliers.size());
        Mat mask(n, 1, CV_8U);
        for (int i = 0; i < n; ++i)
            mask.at<uchar>(i) = inliers[i] ? 1 : 0;
        mask.copyTo(outputs.inlierMask);
    }
}

/// Both overloads of calibrateParacatadioptric: the closed form on the used line images,
/// refined unless CALIB_CLOSED_FORM. Returns the RMS and the camera.
double calibrate(InputArrayOfArrays lineImagePoints, const CameraArguments& camera, int flags,
                 TermCriteria criteria, const OptionalOutputs& outputs, detail::Intrinsics& result)
{
    checkFlags(flags, camera.distorted);
    const bool refine = !(flags & CALIB_CLOSED_FORM);
    // The deviations come from the refinement. Without it the output is left empty rather
    // than refused: OpenCV's Python bindings pass a Mat for every output, so needed() is true
    // there whether the caller asked or not.
    if (!refine && outputs.stdDeviations.needed())
        outputs.stdDeviations.release();
    if ((criteria.type & TermCriteria::COUNT) && criteria.maxCount < 0)
        CV_Error(Error::StsOutOfRange, "calibrateParacatadioptric: criteria.maxCount is negative");

    detail::Intrinsics guess;
    const detail::ClosedFormOptions options = closedFormOptions(flags, camera, guess);
    const bool affine = options.estimateAspect || options.estimateSkew;
    const std::vector<Points2d> sets = detail::readLineImageSets(
            lineImagePoints, 3, affine ? 5 : 3, false, "calibrateParacatadioptric");
    detail::InlierTest test;
    std::vector<bool> inliers = usedLineImages(sets, flags, options, test);
    detail::Intrinsics intrinsics = detail::closedFormCalibration(detail::selected(sets, inliers),
                                                                  options);
    intrinsics.xi = guess.xi;
    intrinsics.distortion = guess.distortion;

    // Distances to the refined line images of the inliers are the bundle's, exact; the others
    // are measured against the line images fitted with the final intrinsics.
    std::vector<double> exact;
    if (refine)
    {
        const detail::MaskedRefinement refined =
                refineCalibration(sets, inliers, intrinsics, flags, criteria, test);
        inliers = refined.inliers;
        intrinsics = refined.bundle.intrinsics;
        if (outputs.stdDeviations.needed())
            writeStdDeviations(refined.result.covariance, camera.distorted ? 10 : 5,
                               outputs.stdDeviations);
        exact = detail::lineResidualRms(refined.bundle, detail::selected(sets, inliers));
    }
    const int n = static_cast<int>(sets.size());
    std::vector<double> errors(n);
    for (int i = 0, k = 0; i < n; ++i)
        errors[i] = refine && inliers[i] ? exact[k++] : detail::lineImageRms(sets[i], intrinsics);
    writeCameraMatrix(intrinsics, camera.K);
    result = intrinsics;
    const double rms = detail::pooledRms(detail::selected(sets, inliers),
                                         detail::selected(errors, inliers));
    writeLineOutputs(errors, inliers, outputs);
    return rms;
}

/// Both overloads of computeCramerRaoBound.
void cramerRaoBound(InputArrayOfArrays noiseFreeLineImagePoints, const detail::Intrinsics& intrinsics,
                    double sigma, int flags, bool distorted, OutputArray stdDeviations,
                    OutputArray covariance)
{
    const detail::FreeIntrinsics free = detail::freeIntrinsicsOf(flags);
    const std::vector<Points2d> sets =
            detail::readLineImageSets(noiseFreeLineImagePoints, 3, 2, false,
                                      "computeCramerRaoBound");
    Eigen::MatrixXd information;
    const detail::Covariance bound = detail::cramerRaoBound(sets, intrinsics, sigma, free, &information);
    if (free.extended())
        checkResolved(information, free, "computeCramerRaoBound", "the noise-free line images");
    const int count = distorted ? 10 : 5;
    if (!bound.topLeftCorner(count, count).allFinite())
        CV_Error(Error::StsBadArg, "computeCramerRaoBound: the scene does not determine the "
                                   "intrinsics (singular Fisher information)");
    writeStdDeviations(bound, count, stdDeviations);
    if (covariance.needed())
    {
        Mat c;
        eigen2cv(Eigen::MatrixXd(bound.topLeftCorner(count, count)), c);
        c.copyTo(covariance);
    }
}

void checkSigma(double sigma)
{
    if (!(sigma > 0) || !std::isfinite(sigma))
        CV_Error(Error::StsOutOfRange, "computeCramerRaoBound: sigma must be positive and finite");
}

}  // namespace

double calibrateParacatadioptric(InputArrayOfArrays lineImagePoints, InputOutputArray K, int flags,
                                 TermCriteria criteria, OutputArray stdDeviations,
                                 OutputArray perLineErrors, OutputArray inlierMask)
{
    detail::Intrinsics camera;
    return calibrate(lineImagePoints, CameraArguments::ideal(K), flags, criteria,
                     {stdDeviations, perLineErrors, inlierMask}, camera);
}

double calibrateParacatadioptric(InputArrayOfArrays lineImagePoints, InputOutputArray K,
                                 InputOutputArray D, double& xi, int flags, TermCriteria criteria,
                                 OutputArray stdDeviations, OutputArray perLineErrors,
                                 OutputArray inlierMask)
{
    // An output that cannot hold 4 coefficients is refused before any work.
    if (D.fixedSize() && D.total() * D.channels() != 4)
        CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: distortion D must hold "
                                              "4 values (k1, k2, p1, p2), got a fixed %dx%dx%d "
                                              "output", D.rows(), D.cols(), D.channels()));
    if (D.fixedType() && D.depth() != CV_32F && D.depth() != CV_64F)
        CV_Error(Error::StsBadArg, "calibrateParacatadioptric: distortion D must be CV_32F or "
                                   "CV_64F");
    detail::Intrinsics camera;
    const double rms = calibrate(lineImagePoints, CameraArguments::distortedModel(K, D, xi), flags,
                                 criteria, {stdDeviations, perLineErrors, inlierMask}, camera);
    // CV_64F, or the type of a fixed-type D (a Vec4f).
    const int dType = D.fixedType() && (D.depth() == CV_32F || D.depth() == CV_64F) ? D.depth()
                                                                                    : CV_64F;
    if (D.fixedType() && D.fixedSize())
        Mat(camera.distortionCoefficients()).reshape(1, D.rows()).convertTo(D, dType);
    else
        camera.distortionCoefficients().convertTo(D, dType);
    xi = camera.xi;
    return rms;
}

void computeCramerRaoBound(InputArrayOfArrays noiseFreeLineImagePoints, InputArray K, double sigma,
                           int flags, OutputArray stdDeviations, OutputArray covariance)
{
    checkSigma(sigma);
    if (flags & ~(CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW))
        CV_Error(Error::StsBadFlag, "computeCramerRaoBound: only CALIB_FIX_ASPECT_RATIO and "
                                    "CALIB_FIX_SKEW apply");
    cramerRaoBound(noiseFreeLineImagePoints,
                   detail::Intrinsics::fromCameraMatrix(K, "computeCramerRaoBound"), sigma, flags,
                   false, stdDeviations, covariance);
}

void computeCramerRaoBound(InputArrayOfArrays noiseFreeLineImagePoints, InputArray K, InputArray D,
                           double xi, double sigma, int flags, OutputArray stdDeviations,
                           OutputArray covariance)
{
    checkSigma(sigma);
    if (flags & ~(CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW | kExtendedFlags))
        CV_Error(Error::StsBadFlag, "computeCramerRaoBound: only CALIB_FIX_ASPECT_RATIO, "
                                    "CALIB_FIX_SKEW, CALIB_ESTIMATE_XI, CALIB_RADIAL_DISTORTION "
                                    "and CALIB_TANGENTIAL_DISTORTION apply");
    cramerRaoBound(noiseFreeLineImagePoints,
                   detail::Intrinsics::fromCamera(K, D, xi, "computeCramerRaoBound"), sigma, flags,
                   true, stdDeviations, covariance);
}

}  // namespace omnipara
}  // namespace cv
