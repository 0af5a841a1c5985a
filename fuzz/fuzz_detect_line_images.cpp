// libFuzzer harness: detectLineImages on arbitrary pictures (noise, flat images, drawn circles,
// lines and rims), of any size and type, with masks of any size and content, a rough K from
// takeCameraMatrix (valid, singular, NaN) and parameters out of their ranges. Any
// cv::Exception is an accepted answer; an answer must keep the header's promises: Nx1 CV_64FC2
// sets of finite points inside the image, longest first, at most maxLineImages of them.
#include <opencv2/imgproc.hpp>

#include "fuzz_input.hpp"

namespace {

/// A picture of line images: circles and straight lines of random gray levels on a random
/// background, optionally noisy; or noise alone; or one flat value.
cv::Mat takePicture(FuzzedDataProvider& in, cv::Size size, int type)
{
    if (size.width < 1 || size.height < 1 || size.width > 160 || size.height > 160 || type < 0 ||
        type > CV_64FC4)
        return cv::Mat();
    cv::Mat image(size, type);
    cv::RNG rng(in.ConsumeIntegral<uint32_t>());
    const int mode = in.ConsumeIntegralInRange<int>(0, 2);
    if (mode == 0)
        rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    else
        image.setTo(cv::Scalar::all(in.ConsumeIntegralInRange<int>(0, 255)));
    if (mode == 2)
    {
        const int shapes = in.ConsumeIntegralInRange<int>(0, 12);
        for (int k = 0; k < shapes; ++k)
        {
            const cv::Point c(in.ConsumeIntegralInRange<int>(-200, 360),
                              in.ConsumeIntegralInRange<int>(-200, 360));
            const cv::Scalar gray = cv::Scalar::all(in.ConsumeIntegralInRange<int>(0, 255));
            const int thickness = in.ConsumeIntegralInRange<int>(-1, 4);
            if (in.ConsumeBool())
                cv::circle(image, c, in.ConsumeIntegralInRange<int>(1, 400), gray,
                           thickness == 0 ? 1 : thickness, cv::LINE_AA);
            else
                cv::line(image, c, cv::Point(in.ConsumeIntegralInRange<int>(-200, 360),
                                             in.ConsumeIntegralInRange<int>(-200, 360)),
                         gray, std::max(1, thickness), cv::LINE_AA);
        }
    }
    return image;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    FuzzedDataProvider in(data, size);
    const cv::Size imageSize = omnipara_fuzz::takeSize(in, 160 * 160);
    const int imageType = in.ConsumeBool() ? CV_8UC1 : omnipara_fuzz::takeType(in);
    const cv::Mat image = takePicture(in, imageSize, imageType);

    cv::Mat mask;
    switch (in.ConsumeIntegralInRange<int>(0, 3))
    {
    case 0: break;  // no mask
    case 1:         // a disc, as users pass the mirror's
        if (!image.empty())
        {
            mask = cv::Mat::zeros(image.size(), CV_8UC1);
            cv::circle(mask, cv::Point(image.cols / 2, image.rows / 2),
                       in.ConsumeIntegralInRange<int>(0, 200), cv::Scalar(255), -1);
        }
        break;
    case 2: mask = takePicture(in, omnipara_fuzz::takeSize(in, 160 * 160), CV_8UC1); break;
    default: mask = takePicture(in, imageSize, omnipara_fuzz::takeType(in)); break;
    }
    const cv::Mat K = in.ConsumeBool() ? cv::Mat() : omnipara_fuzz::takeCameraMatrix(in);

    cv::omnipara::LineImageDetectorParams params;
    if (in.ConsumeBool())
    {
        params.blurSigma = omnipara_fuzz::takeNear(in, 0, 3);
        params.lowThreshold = omnipara_fuzz::takeNear(in, 0, 100);
        params.highThreshold = omnipara_fuzz::takeNear(in, 0, 200);
        params.maskMargin = in.ConsumeIntegralInRange<int>(-2, 20);
        params.maxGap = in.ConsumeIntegralInRange<int>(-2, 40);
        params.minChainLength = in.ConsumeIntegralInRange<int>(-2, 60);
        params.cornerAngle = omnipara_fuzz::takeNear(in, 0, 200);
        params.minArcLength = in.ConsumeIntegralInRange<int>(-2, 60);
        params.inlierThreshold = omnipara_fuzz::takeNear(in, 0, 5);
        params.ransacIterations = in.ConsumeIntegralInRange<int>(-2, 300);
        params.maxArcRms = omnipara_fuzz::takeNear(in, 0, 3);
        params.mergeThreshold = omnipara_fuzz::takeNear(in, 0, 5);
        params.minRadius = omnipara_fuzz::takeNear(in, -1, 200);
        params.darkLevel = omnipara_fuzz::takeNear(in, -1, 255);
        params.maxLineImages = in.ConsumeIntegralInRange<int>(-1, 200);
        params.seed = in.ConsumeIntegral<int>();
    }

    std::vector<cv::Mat> sets;
    try
    {
        cv::omnipara::detectLineImages(image, mask, sets, K, params);
    }
    catch (const cv::Exception&)
    {
        return 0;
    }
    OMNIPARA_FUZZ_REQUIRE(params.maxLineImages <= 0 ||
                          sets.size() <= static_cast<size_t>(params.maxLineImages));
    for (size_t i = 0; i < sets.size(); ++i)
    {
        const cv::Mat& s = sets[i];
        OMNIPARA_FUZZ_REQUIRE(s.type() == CV_64FC2 && s.cols == 1 && s.rows >= 3);
        OMNIPARA_FUZZ_REQUIRE(i == 0 || s.rows <= sets[i - 1].rows);
        for (int k = 0; k < s.rows; ++k)
        {
            const cv::Point2d p = s.at<cv::Point2d>(k);
            OMNIPARA_FUZZ_REQUIRE(std::isfinite(p.x) && std::isfinite(p.y));
            OMNIPARA_FUZZ_REQUIRE(p.x >= -0.5 && p.y >= -0.5 && p.x <= image.cols - 0.5 &&
                                  p.y <= image.rows - 0.5);
        }
    }
    return 0;
}
