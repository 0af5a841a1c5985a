// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <algorithm>
#include <cmath>

#include "closed_form.hpp"
#include "input_arrays.hpp"
#include "line_image.hpp"
#include "refinement.hpp"
#include "robust.hpp"

namespace cv {
namespace omnipara {

namespace {

using detail::Points2d;

const int kKnownFlags = CALIB_USE_INTRINSIC_GUESS | CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW |
                        CALIB_PAPER_ALGEBRAIC | CALIB_CLOSED_FORM | CALIB_ROBUST;

std::vector<Points2d> readLineImages(InputArrayOfArrays lineImagePoints, size_t minPoints,
                                     const char* function)
{
    const _InputArray::KindFlag kind = lineImagePoints.kind();
    if (kind != _InputArray::STD_VECTOR_MAT && kind != _InputArray::STD_VECTOR_VECTOR &&
        kind != _InputArray::STD_ARRAY_MAT && kind != _InputArray::STD_VECTOR_UMAT)
        CV_Error(Error::StsBadArg, cv::format("%s: lineImagePoints must be a vector of point "
                                              "arrays, one per line image", function));
    const int n = static_cast<int>(lineImagePoints.total());
    if (n < 3)
        CV_Error(Error::StsBadArg, cv::format("%s: need at least 3 line images, got %d",
                                              function, n));
    std::vector<Points2d> sets(n);
    for (int i = 0; i < n; ++i)
    {
        const std::string what = cv::format("%s: line image %d", function, i);
        sets[i] = detail::readPoints2d(lineImagePoints.getMat(i), what);
        if (sets[i].size() < minPoints)
            CV_Error(Error::StsBadArg, cv::format("%s has %d points, needs at least %d",
                                                  what.c_str(), static_cast<int>(sets[i].size()),
                                                  static_cast<int>(minPoints)));
        std::vector<std::pair<double, double>> sorted;
        sorted.reserve(sets[i].size());
        for (const Eigen::Vector2d& p : sets[i])
            sorted.emplace_back(p.x(), p.y());
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
            CV_Error(Error::StsBadArg, what + " has a repeated point");
    }
    return sets;
}

void writeStdDeviations(const Eigen::Matrix<double, 5, 5>& covariance, OutputArray out)
{
    Mat deviations(5, 1, CV_64F);
    for (int k = 0; k < 5; ++k)
        deviations.at<double>(k) = std::sqrt(std::max(covariance(k, k), 0.0));
    deviations.copyTo(out);
}

}  // namespace

double calibrateParacatadioptric(InputArrayOfArrays lineImagePoints, InputOutputArray K, int flags,
                                 TermCriteria criteria, OutputArray stdDeviations,
                                 OutputArray perLineErrors, OutputArray inlierMask)
{
    if (flags & ~kKnownFlags)
        CV_Error(Error::StsBadFlag, cv::format("calibrateParacatadioptric: unknown flags 0x%x",
                                               flags & ~kKnownFlags));
    const bool refine = !(flags & CALIB_CLOSED_FORM);
    // The deviations come from the refinement. Without it the output is left empty rather
    // than refused: OpenCV's Python bindings pass a Mat for every output, so needed() is true
    // there whether the caller asked or not.
    if (!refine && stdDeviations.needed())
        stdDeviations.release();
    if ((criteria.type & TermCriteria::COUNT) && criteria.maxCount < 0)
        CV_Error(Error::StsOutOfRange, "calibrateParacatadioptric: criteria.maxCount is negative");

    detail::ClosedFormOptions options;
    options.estimateAspect = !(flags & CALIB_FIX_ASPECT_RATIO);
    options.estimateSkew = !(flags & CALIB_FIX_SKEW);
    options.paper = (flags & CALIB_PAPER_ALGEBRAIC) != 0;
    if (flags & CALIB_USE_INTRINSIC_GUESS)
    {
        const detail::Intrinsics guess = detail::Intrinsics::fromCameraMatrix(K, "calibrateParacatadioptric");
        options.fixed.aspect = guess.aspect;
        options.fixed.skew = guess.skew;
    }
    const bool affine = options.estimateAspect || options.estimateSkew;
    const std::vector<Points2d> sets = readLineImages(lineImagePoints, affine ? 5 : 3,
                                                      "calibrateParacatadioptric");
    const int n = static_cast<int>(sets.size());

    // Which line images to use: all of them, or those RANSAC finds consistent.
    std::vector<bool> inliers(n, true);
    detail::InlierTest test;
    if (flags & CALIB_ROBUST)
    {
        // A floor keeps noise-free data from asking for agreement beyond rounding.
        test.sigma = std::max(detail::estimatePointNoise(sets), 1e-9);
        inliers = detail::findConsistentLineImages(sets, options, test, 0x6d69727266ull);
    }
    const std::vector<Points2d> used = detail::selected(sets, inliers);
    detail::Intrinsics intrinsics = detail::closedFormCalibration(used, options);

    // Distances to the refined line images of the inliers are the bundle's, exact; the others
    // are measured against the line images fitted with the final intrinsics.
    std::vector<double> exact;
    if (refine)
    {
        detail::FreeIntrinsics free;
        free.aspect = options.estimateAspect;
        free.skew = options.estimateSkew;
        const detail::MaskedRefinement refined =
                (flags & CALIB_ROBUST)
                        ? detail::refineRobustly(sets, inliers, intrinsics, free, criteria, test)
                        : detail::refineMasked(sets, inliers, intrinsics, free, criteria);
        inliers = refined.inliers;
        intrinsics = refined.bundle.intrinsics;
        if (stdDeviations.needed())
            writeStdDeviations(refined.result.covariance, stdDeviations);
        exact = detail::lineResidualRms(refined.bundle, detail::selected(sets, inliers));
    }
    std::vector<double> errors(n);
    for (int i = 0, k = 0; i < n; ++i)
        errors[i] = refine && inliers[i] ? exact[k++] : detail::lineImageRms(sets[i], intrinsics);
    // CV_64F, or the type of a fixed-type K (a Matx33f), which cannot become CV_64F.
    const int kType = K.fixedType() && (K.depth() == CV_32F || K.depth() == CV_64F) ? K.type()
                                                                                    : CV_64F;
    Mat(intrinsics.cameraMatrix()).convertTo(K, kType);

    double sum2 = 0;
    size_t count = 0;
    for (int i = 0; i < n; ++i)
        if (inliers[i])
        {
            sum2 += errors[i] * errors[i] * sets[i].size();
            count += sets[i].size();
        }
    if (perLineErrors.needed())
        Mat(errors, true).copyTo(perLineErrors);
    if (inlierMask.needed())
    {
        Mat mask(n, 1, CV_8U);
        for (int i = 0; i < n; ++i)
            mask.at<uchar>(i) = inliers[i] ? 1 : 0;
        mask.copyTo(inlierMask);
    }
    return std::sqrt(sum2 / count);
}

void computeCramerRaoBound(InputArrayOfArrays noiseFreeLineImagePoints, InputArray K, double sigma,
                           int flags, OutputArray stdDeviations, OutputArray covariance)
{
    if (!(sigma > 0) || !std::isfinite(sigma))
        CV_Error(Error::StsOutOfRange, "computeCramerRaoBound: sigma must be positive and finite");
    if (flags & ~(CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW))
        CV_Error(Error::StsBadFlag, "computeCramerRaoBound: only CALIB_FIX_ASPECT_RATIO and "
                                    "CALIB_FIX_SKEW apply");
    const detail::Intrinsics intrinsics = detail::Intrinsics::fromCameraMatrix(K, "computeCramerRaoBound");
    const std::vector<Points2d> sets =
            readLineImages(noiseFreeLineImagePoints, 2, "computeCramerRaoBound");
    detail::FreeIntrinsics free;
    free.aspect = !(flags & CALIB_FIX_ASPECT_RATIO);
    free.skew = !(flags & CALIB_FIX_SKEW);
    const Eigen::Matrix<double, 5, 5> bound = detail::cramerRaoBound(sets, intrinsics, sigma, free);
    if (!bound.allFinite())
        CV_Error(Error::StsBadArg, "computeCramerRaoBound: the scene does not determine the "
                                   "intrinsics (singular Fisher information)");
    writeStdDeviations(bound, stdDeviations);
    if (covariance.needed())
    {
        Mat c;
        eigen2cv(bound, c);
        c.copyTo(covariance);
    }
}

}  // namespace omnipara
}  // namespace cv
