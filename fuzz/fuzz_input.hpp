// Structured input for the libFuzzer harnesses: the fuzzer's bytes decoded into the values a
// hostile caller passes (special doubles, arrays of every depth and layout, cameras, views),
// so that NaN, Inf, huge and tiny numbers, wrong shapes and near-valid inputs are all a few
// bytes away. Header-only; each harness is one file beside it.
#ifndef OMNIPARA_FUZZ_FUZZ_INPUT_HPP
#define OMNIPARA_FUZZ_FUZZ_INPUT_HPP

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/omnipara.hpp>

namespace omnipara_fuzz {

/// Stops the run as a crash: a property of the output that the library promises is broken.
#define OMNIPARA_FUZZ_REQUIRE(cond)                                                   \
    do                                                                                \
    {                                                                                 \
        if (!(cond))                                                                  \
        {                                                                             \
            std::fprintf(stderr, "%s:%d: broken promise: %s\n", __FILE__, __LINE__, #cond); \
            std::abort();                                                             \
        }                                                                             \
    } while (0)

/// OpenCV logs nothing and runs single-threaded in a harness: libFuzzer measures one thread,
/// and parallel_for_ would only add noise to its timing (the thread-safety of the kernels is
/// the ThreadSanitizer test's subject, not the fuzzers').
inline void quietOpenCV()
{
    static const bool done = [] {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        cv::setNumThreads(0);
        return true;
    }();
    (void)done;
}

/// A double: a special value, a small integer, a value of any magnitude, a pixel-sized value
/// or raw bits.
inline double takeDouble(FuzzedDataProvider& in)
{
    static const double specials[] = {
            0.0, -0.0, 1.0, -1.0, 0.5, 2.0,
            std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::max(),
            -std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
            std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::epsilon(),
            1e-12, 1e12, 3.4e38, 1e39, 32767.0, 32768.0, 2147483648.0};
    switch (in.ConsumeIntegralInRange<int>(0, 4))
    {
    case 0: return in.PickValueInArray(specials);
    case 1: return in.ConsumeIntegralInRange<int>(-1000, 1000);
    case 2:
        return in.ConsumeFloatingPointInRange<double>(-1, 1) *
               std::pow(10.0, in.ConsumeIntegralInRange<int>(-320, 308));
    case 3: return in.ConsumeFloatingPointInRange<double>(-2000, 2000);
    default:
    {
        const uint64_t bits = in.ConsumeIntegral<uint64_t>();
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
    }
    }
}

/// Usually a finite value in [lo, hi], sometimes anything takeDouble gives.
inline double takeNear(FuzzedDataProvider& in, double lo, double hi)
{
    if (in.ConsumeIntegralInRange<int>(0, 15) == 0)
        return takeDouble(in);
    return in.ConsumeFloatingPointInRange<double>(lo, hi);
}

/// `m` (single-channel CV_64F, rows x cols) as one of the arrays a caller may pass: CV_64F or
/// CV_32F, contiguous or a view into a wider matrix, cols-channel rows or columns, transposed,
/// of an integer depth, with a column too many or too few.
inline cv::Mat asArray(FuzzedDataProvider& in, const cv::Mat& m)
{
    switch (in.ConsumeIntegralInRange<int>(0, 9))
    {
    case 0: return m;
    case 1: { cv::Mat f; m.convertTo(f, CV_32F); return f; }
    case 2: return m.reshape(m.cols, m.rows);                       // Nx1, cols channels
    case 3: { cv::Mat f; m.convertTo(f, CV_32F); return f.reshape(m.cols, 1); }  // 1xN
    case 4:
    {
        cv::Mat wide(m.rows, m.cols + 3, CV_64F, cv::Scalar(-7));
        m.copyTo(wide.colRange(1, 1 + m.cols));
        return wide.colRange(1, 1 + m.cols);                         // not contiguous
    }
    case 5: return m.t();
    case 6: { cv::Mat i; m.convertTo(i, CV_32S); return i; }
    case 7: { cv::Mat wide; cv::hconcat(m, cv::Mat::ones(m.rows, 1, CV_64F), wide); return wide; }
    case 8: return m.cols > 1 ? cv::Mat(m.colRange(0, m.cols - 1)) : m;
    default: { cv::Mat f; m.convertTo(f, CV_16F); return f; }
    }
}

/// A camera matrix: usually a valid one (composeCameraMatrix of nearly anything), sometimes 9
/// arbitrary numbers, in any array form.
inline cv::Mat takeCameraMatrix(FuzzedDataProvider& in)
{
    cv::Mat K(3, 3, CV_64F);
    if (in.ConsumeBool())
    {
        const double f = takeNear(in, 10, 1000);
        const cv::Point2d c(takeNear(in, -100, 1000), takeNear(in, -100, 1000));
        const double aspect = takeNear(in, 0.5, 2), skew = takeNear(in, -0.1, 0.1);
        K = cv::Mat(cv::Matx33d(2 * f * std::sqrt(std::fabs(aspect)), 2 * f * skew, c.x,
                                0, 2 * f / std::sqrt(std::fabs(aspect)), c.y, 0, 0, 1));
    }
    else
    {
        for (int i = 0; i < 9; ++i)
            K.at<double>(i / 3, i % 3) = takeDouble(in);
    }
    return in.ConsumeIntegralInRange<int>(0, 3) == 0 ? asArray(in, K) : K;
}

/// A rotation: empty, viewRotation of any angles, a Rodrigues vector, 9 arbitrary numbers, or
/// an array of a wrong size or type.
inline cv::Mat takeRotation(FuzzedDataProvider& in)
{
    switch (in.ConsumeIntegralInRange<int>(0, 5))
    {
    case 0: return cv::Mat();
    case 1:
    {
        const double yaw = takeNear(in, -360, 360), pitch = takeNear(in, -180, 180),
                     roll = takeNear(in, -360, 360);
        try
        {
            return cv::Mat(cv::omnipara::viewRotation(yaw, pitch, roll));
        }
        catch (const cv::Exception&)
        {
            return cv::Mat::eye(3, 3, CV_64F);
        }
    }
    case 2:
    {
        cv::Mat r(3, 1, CV_64F);
        for (int i = 0; i < 3; ++i)
            r.at<double>(i) = takeNear(in, -4, 4);
        return in.ConsumeBool() ? r : asArray(in, r);
    }
    case 3:
    {
        cv::Mat R(3, 3, CV_64F);
        for (int i = 0; i < 9; ++i)
            R.at<double>(i / 3, i % 3) = takeDouble(in);
        return asArray(in, R);
    }
    default:
    {
        const int rows = in.ConsumeIntegralInRange<int>(1, 4);
        const int cols = in.ConsumeIntegralInRange<int>(1, 4);
        cv::Mat R(rows, cols, CV_64F, cv::Scalar(takeDouble(in)));
        return asArray(in, R);
    }
    }
}

/// A size: small (what the harness can afford to allocate), zero or negative, at the library's
/// limits, or absurd. Sides in [2, 32767] with an area above maxArea are shrunk to keep the
/// harness within its memory: the library itself must refuse the sides beyond 32767.
inline cv::Size takeSize(FuzzedDataProvider& in, int maxArea)
{
    static const int specials[] = {0, -1, 1, 2, 3, 16, 32767, 32768, 100000,
                                   std::numeric_limits<int>::max(),
                                   std::numeric_limits<int>::min()};
    auto side = [&] {
        return in.ConsumeBool() ? in.ConsumeIntegralInRange<int>(1, 64)
                                : in.PickValueInArray(specials);
    };
    cv::Size s(side(), side());
    const bool accepted = s.width >= 1 && s.height >= 1 && s.width <= 32767 && s.height <= 32767;
    if (accepted && static_cast<double>(s.width) * s.height > maxArea)
    {
        if (s.width > s.height)
            s.width = std::max(1, maxArea / s.height);
        else
            s.height = std::max(1, maxArea / s.width);
    }
    return s;
}

/// A map or image type: the ones the library takes, and others.
inline int takeType(FuzzedDataProvider& in)
{
    static const int types[] = {CV_8UC1, CV_8UC3, CV_8UC4, CV_8UC2, CV_16UC1, CV_16SC1,
                                CV_16SC2, CV_32FC1, CV_32FC2, CV_32FC3, CV_64FC1, CV_64FC2,
                                CV_32SC2, -1, 4096};
    return in.PickValueInArray(types);
}

/// The name of a file of this process for the readers' harnesses (one per harness and
/// process, so parallel fuzzing jobs do not share it), removed at exit.
inline const std::string& scratchFile(const char* harness, const char* extension)
{
    static std::string path;
    if (path.empty())
    {
        const char* dir = std::getenv("TMPDIR");
        path = std::string(dir && *dir ? dir : "/tmp") + "/omnipara_fuzz_" + harness + "_" +
               std::to_string(static_cast<long>(getpid())) + extension;
        std::atexit([] { std::remove(path.c_str()); });
    }
    return path;
}

/// Writes the bytes to the file; aborts if it cannot (the harness would test nothing).
inline void writeFile(const std::string& path, const uint8_t* data, size_t size)
{
    FILE* f = std::fopen(path.c_str(), "wb");
    OMNIPARA_FUZZ_REQUIRE(f != nullptr);
    OMNIPARA_FUZZ_REQUIRE(std::fwrite(data, 1, size, f) == size || size == 0);
    OMNIPARA_FUZZ_REQUIRE(std::fclose(f) == 0);
}

}  // namespace omnipara_fuzz

#endif  // OMNIPARA_FUZZ_FUZZ_INPUT_HPP
