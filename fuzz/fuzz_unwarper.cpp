// libFuzzer harness: Unwarper::create from arbitrary maps (any type and size pairing, any
// coordinates, NaN and huge ones included) and Unwarper::createView from hostile cameras, then
// apply() to images of matching or mismatched sizes and types, views into larger images and
// the output aliasing the input, and setRotation(). Any cv::Exception is an accepted answer.
#include "fuzz_input.hpp"

namespace {

/// A map of the given type with coordinates around a source of `src` pixels, or anything.
cv::Mat takeMap(FuzzedDataProvider& in, cv::Size size, int type, cv::Size src)
{
    if (size.width < 1 || size.height < 1 || size.width > 64 || size.height > 64 || type < 0 ||
        type > CV_64FC4)
        return cv::Mat();
    cv::Mat m(size, type);
    const int mode = in.ConsumeIntegralInRange<int>(0, 3);
    cv::RNG rng(in.ConsumeIntegral<uint32_t>());
    const double extent = std::max(src.width, src.height) + 4.0;
    if (mode == 0)
        rng.fill(m, cv::RNG::UNIFORM, -4, extent);
    else if (mode == 1)
        rng.fill(m, cv::RNG::UNIFORM, -40000, 40000);
    else
        m.setTo(cv::Scalar::all(omnipara_fuzz::takeDouble(in)));
    if (mode == 3 && m.total() > 0)  // one special value in a sane map
    {
        rng.fill(m, cv::RNG::UNIFORM, -1, extent);
        const double v = omnipara_fuzz::takeDouble(in);
        if (m.depth() == CV_32F)
            m.ptr<float>(0)[in.ConsumeIntegralInRange<size_t>(0, m.total() * m.channels() - 1)] =
                    static_cast<float>(v);
    }
    return m;
}

/// An Unwarper made from maps of any types and sizes (Unwarper::create).
cv::Ptr<cv::omnipara::Unwarper> takeTableUnwarper(FuzzedDataProvider& in, cv::Size srcSize,
                                                  int srcType)
{
    const cv::Size mapSize = omnipara_fuzz::takeSize(in, 48 * 48);
    const int type1 = omnipara_fuzz::takeType(in);
    const int type2 = in.ConsumeBool() ? -1 : omnipara_fuzz::takeType(in);
    const cv::Size size2 = in.ConsumeBool() ? mapSize : omnipara_fuzz::takeSize(in, 48 * 48);
    const cv::Mat map1 = takeMap(in, mapSize, type1, srcSize);
    const cv::Mat map2 = type2 < 0 ? cv::Mat() : takeMap(in, size2, type2, srcSize);
    return cv::omnipara::Unwarper::create(map1, map2, srcSize, srcType);
}

/// An Unwarper of a hostile camera and view (Unwarper::createView).
cv::Ptr<cv::omnipara::Unwarper> takeViewUnwarper(FuzzedDataProvider& in, cv::Size srcSize,
                                                 int srcType)
{
    const cv::Mat K = omnipara_fuzz::takeCameraMatrix(in);
    cv::Mat D;
    if (in.ConsumeBool())
    {
        D.create(1, 4, CV_64F);
        for (int i = 0; i < 4; ++i)
            D.at<double>(i) = omnipara_fuzz::takeNear(in, -0.3, 0.3);
    }
    const double xi = in.ConsumeBool() ? 1.0 : omnipara_fuzz::takeDouble(in);
    const int view = in.ConsumeIntegralInRange<int>(-1, 4);
    const cv::Size viewSize = omnipara_fuzz::takeSize(in, 48 * 48);
    const cv::Mat newK = omnipara_fuzz::takeCameraMatrix(in);
    const double fov = in.ConsumeBool() ? 360.0 : omnipara_fuzz::takeDouble(in);
    return cv::omnipara::Unwarper::createView(K, D, xi, view, newK, viewSize, srcSize, srcType,
                                              fov);
}

/// One round: perhaps a new rotation, then apply() to the expected source, another size or
/// type, or a view into a larger image, into a new image, the source itself, or a wrong-sized
/// one. Throws cv::Exception where the library refuses.
void applyRound(FuzzedDataProvider& in, cv::omnipara::Unwarper& unwarper, int round,
                cv::Size srcSize, int srcType)
{
    if (in.ConsumeIntegralInRange<int>(0, 3) == 0)
        unwarper.setRotation(omnipara_fuzz::takeRotation(in));
    const cv::Size s = in.ConsumeBool() ? srcSize : omnipara_fuzz::takeSize(in, 64 * 64);
    const int t = in.ConsumeBool() ? srcType : omnipara_fuzz::takeType(in);
    if (s.width < 1 || s.height < 1 || s.width > 64 * 64 || s.height > 64 * 64 || t < 0 ||
        t > CV_64FC4)
        return;
    cv::Mat big(s.height + 2, s.width + 3, t);
    cv::RNG(round).fill(big, cv::RNG::UNIFORM, 0, 256);
    cv::Mat src = in.ConsumeBool() ? big(cv::Rect(1, 1, s.width, s.height))
                                   : big(cv::Rect(0, 0, s.width, s.height)).clone();
    switch (in.ConsumeIntegralInRange<int>(0, 2))
    {
    case 0:
    {
        cv::Mat dst;
        unwarper.apply(src, dst);
        OMNIPARA_FUZZ_REQUIRE(dst.size() == unwarper.dstSize() && dst.type() == srcType);
        break;
    }
    case 1:
        unwarper.apply(src, src);
        OMNIPARA_FUZZ_REQUIRE(src.size() == unwarper.dstSize() && src.type() == srcType);
        break;
    default:
    {
        cv::Mat dst(3, 5, CV_16UC2);
        unwarper.apply(src, dst);
        OMNIPARA_FUZZ_REQUIRE(dst.size() == unwarper.dstSize() && dst.type() == srcType);
        break;
    }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    FuzzedDataProvider in(data, size);
    const cv::Size srcSize = omnipara_fuzz::takeSize(in, 64 * 64);
    const int srcType = omnipara_fuzz::takeType(in);

    cv::Ptr<cv::omnipara::Unwarper> unwarper;
    try
    {
        unwarper = in.ConsumeBool() ? takeTableUnwarper(in, srcSize, srcType)
                                    : takeViewUnwarper(in, srcSize, srcType);
    }
    catch (const cv::Exception&)
    {
        return 0;
    }
    OMNIPARA_FUZZ_REQUIRE(!unwarper.empty());
    OMNIPARA_FUZZ_REQUIRE(unwarper->srcSize() == srcSize && unwarper->srcType() == srcType);

    for (int round = 0; round < 3 && in.remaining_bytes() > 0; ++round)
    {
        try
        {
            applyRound(in, *unwarper, round, srcSize, srcType);
        }
        catch (const cv::Exception&)
        {
        }
    }
    return 0;
}
