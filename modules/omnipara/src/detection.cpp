// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// detectLineImages: the checks of its input and the stages in order (detection_stages.hpp).
#include <opencv2/imgproc.hpp>

#include "detection_stages.hpp"
#include "intrinsics.hpp"

namespace cv {
namespace omnipara {

namespace {

void checkParams(const LineImageDetectorParams& p)
{
    if (!(p.blurSigma >= 0) || !(p.blurSigma <= 50))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::blurSigma must be in [0, 50]");
    if (!(p.lowThreshold > 0) || !(p.highThreshold >= p.lowThreshold) ||
        !std::isfinite(p.highThreshold))
        CV_Error(Error::StsOutOfRange,
                 "LineImageDetectorParams: need 0 < lowThreshold <= highThreshold (finite)");
    if (p.maskMargin < 0)
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::maskMargin must be >= 0");
    if (p.maxGap < 0)
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::maxGap must be >= 0");
    if (p.minChainLength < 3)
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::minChainLength must be >= 3");
    if (!(p.cornerAngle > 0) || !(p.cornerAngle <= 180))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::cornerAngle must be in (0, 180]");
    if (p.minArcLength < 3)
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::minArcLength must be >= 3");
    if (!(p.inlierThreshold > 0) || !std::isfinite(p.inlierThreshold))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::inlierThreshold must be > 0");
    if (p.ransacIterations < 1)
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::ransacIterations must be >= 1");
    if (!(p.maxArcRms > 0) || !std::isfinite(p.maxArcRms))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::maxArcRms must be > 0");
    if (!(p.mergeThreshold > 0) || !std::isfinite(p.mergeThreshold))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::mergeThreshold must be > 0");
    if (!(p.axisMergeAngle >= 0) || !(p.axisMergeAngle <= 90))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::axisMergeAngle must be in [0, 90]");
    if (!(p.minRadius >= 0) || !std::isfinite(p.minRadius))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::minRadius must be >= 0");
    if (std::isnan(p.darkLevel))
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::darkLevel must not be NaN");
    if (std::isnan(p.imageBlurSigma) || !(p.imageBlurSigma <= 50))
        CV_Error(Error::StsOutOfRange,
                 "LineImageDetectorParams::imageBlurSigma must be at most 50 (negative: estimated)");
    if (p.maxLineImages < 0)
        CV_Error(Error::StsOutOfRange, "LineImageDetectorParams::maxLineImages must be >= 0");
}

}  // namespace

void detectLineImages(InputArray image, InputArray mask, OutputArrayOfArrays lineImagePoints,
                      InputArray K, const LineImageDetectorParams& params)
{
    detectLineImages(image, mask, lineImagePoints, K, noArray(), 1.0, params);
}

void detectLineImages(InputArray image, InputArray mask, OutputArrayOfArrays lineImagePoints,
                      InputArray K, InputArray D, double xi, const LineImageDetectorParams& params)
{
    if (image.empty())
        CV_Error(Error::StsBadArg, "detectLineImages: the image is empty");
    const int type = image.type();
    if (type != CV_8UC1 && type != CV_8UC3)
        CV_Error(Error::StsUnsupportedFormat,
                 "detectLineImages: the image must be CV_8UC1 or CV_8UC3 (BGR), got " +
                         typeToString(type));
    Mat grey;
    if (type == CV_8UC3)
        cvtColor(image, grey, COLOR_BGR2GRAY);
    else
        grey = image.getMat();
    if (grey.rows < 8 || grey.cols < 8)
        CV_Error(Error::StsBadSize, "detectLineImages: the image must be at least 8x8 pixels");

    Mat usable;
    if (!mask.empty())
    {
        if (mask.type() != CV_8UC1)
            CV_Error(Error::StsUnsupportedFormat,
                     "detectLineImages: the mask must be CV_8UC1, got " + typeToString(mask.type()));
        if (mask.size() != grey.size())
            CV_Error(Error::StsUnmatchedSizes,
                     cv::format("detectLineImages: the mask is %dx%d, the image %dx%d",
                                mask.cols(), mask.rows(), grey.cols, grey.rows));
        usable = mask.getMat();
    }

    detail::Intrinsics intrinsics;
    const bool haveK = !K.empty();
    if (haveK)
        intrinsics = detail::Intrinsics::fromCamera(K, D, xi, "detectLineImages");
    else if (!D.empty() || xi != 1)
        CV_Error(Error::StsBadArg, "detectLineImages: distortion D and xi need the camera "
                                   "matrix K too");
    checkParams(params);

    const detail::EdgeMap edges = detail::detectEdges(grey, usable, params);
    const std::vector<std::vector<int>> chains = detail::linkChains(edges, params);
    const std::vector<detail::Points2d> found =
            detail::findLineImages(edges, chains, haveK ? &intrinsics : nullptr, params);

    const int n = static_cast<int>(found.size());
    lineImagePoints.create(n, 1, CV_64FC2, -1, true);
    for (int i = 0; i < n; ++i)
    {
        const int count = static_cast<int>(found[i].size());
        lineImagePoints.create(count, 1, CV_64FC2, i, true);
        Mat dst = lineImagePoints.getMat(i);
        for (int j = 0; j < count; ++j)
            dst.at<Vec2d>(j) = Vec2d(found[i][j].x(), found[i][j].y());
    }
}

}  // namespace omnipara
}  // namespace cv
