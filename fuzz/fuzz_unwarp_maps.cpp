// libFuzzer harness: initUnwarpMaps with hostile K, D, xi, R, newK, sizes, map types, views and
// fields of view. Sizes the library accepts are kept small (fuzz_input.hpp's takeSize) so the
// harness stays within libFuzzer's memory limit; sides beyond 32767 still reach the library,
// which must refuse them before allocating. Any cv::Exception is an accepted answer; maps that
// are returned must have the documented size and types.
#include "fuzz_input.hpp"

namespace {

cv::Mat takeDistortion(FuzzedDataProvider& in)
{
    switch (in.ConsumeIntegralInRange<int>(0, 3))
    {
    case 0: return cv::Mat();
    case 1:
    {
        cv::Mat D(1, 4, CV_64F);
        for (int i = 0; i < 4; ++i)
            D.at<double>(i) = omnipara_fuzz::takeNear(in, -0.3, 0.3);
        return D;
    }
    case 2:
    {
        cv::Mat D(1, 4, CV_64F);
        for (int i = 0; i < 4; ++i)
            D.at<double>(i) = omnipara_fuzz::takeDouble(in);
        return omnipara_fuzz::asArray(in, D);
    }
    default: return cv::Mat(1, in.ConsumeIntegralInRange<int>(1, 8), CV_64F, cv::Scalar(0.01));
    }
}

cv::Mat takeViewMatrix(FuzzedDataProvider& in, cv::Size size)
{
    try
    {
        switch (in.ConsumeIntegralInRange<int>(0, 2))
        {
        case 0:
            return cv::Mat(cv::omnipara::perspectiveViewMatrix(
                    size, omnipara_fuzz::takeNear(in, 1, 179)));
        case 1:
            return cv::Mat(cv::omnipara::panoramaViewMatrix(
                    size, omnipara_fuzz::takeNear(in, -89, 0), omnipara_fuzz::takeNear(in, 0, 89)));
        default: break;
        }
    }
    catch (const cv::Exception&)
    {
    }
    return omnipara_fuzz::takeCameraMatrix(in);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    FuzzedDataProvider in(data, size);
    const cv::Mat K = omnipara_fuzz::takeCameraMatrix(in);
    const cv::Mat D = takeDistortion(in);
    const double xi = in.ConsumeBool() ? 1.0 : omnipara_fuzz::takeDouble(in);
    const cv::Mat R = omnipara_fuzz::takeRotation(in);
    const cv::Size viewSize = omnipara_fuzz::takeSize(in, 64 * 64);
    const cv::Mat newK = takeViewMatrix(in, viewSize);
    static const int m1types[] = {CV_32FC1, CV_32FC2, CV_16SC2, CV_16SC1, CV_64FC2, -1, 1000};
    const int m1type = in.PickValueInArray(m1types);
    const int view = in.ConsumeIntegralInRange<int>(-1, 4);
    const double fov = in.ConsumeBool() ? 360.0 : omnipara_fuzz::takeDouble(in);

    cv::Mat map1, map2;
    try
    {
        cv::omnipara::initUnwarpMaps(K, D, xi, R, newK, viewSize, m1type, map1, map2, view, fov);
    }
    catch (const cv::Exception&)
    {
        return 0;
    }
    OMNIPARA_FUZZ_REQUIRE(map1.size() == viewSize && map1.type() == m1type);
    if (m1type == CV_32FC1)
        OMNIPARA_FUZZ_REQUIRE(map2.size() == viewSize && map2.type() == CV_32FC1);
    if (m1type == CV_32FC2)
        OMNIPARA_FUZZ_REQUIRE(map2.empty());
    if (m1type == CV_16SC2)
        OMNIPARA_FUZZ_REQUIRE(map2.size() == viewSize && map2.type() == CV_16UC1);
    return 0;
}
