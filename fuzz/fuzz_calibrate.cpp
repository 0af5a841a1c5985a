// libFuzzer harness: calibrateParacatadioptric on arbitrary point sets and flags.
//
// The bytes choose a scene (points of true line images of a camera, all straight line images,
// coaxal line images, or arbitrary numbers), then spoil it: noise, one coordinate NaN or Inf or
// huge, repeated points, collinear points, all coordinates scaled, and any depth and layout of
// the arrays. Any cv::Exception is an accepted answer; a returned calibration must be finite.
#include <vector>

#include "fuzz_input.hpp"

namespace {

using omnipara_fuzz::takeDouble;
using omnipara_fuzz::takeNear;

/// The points of one line image of normal n (eq. 5) under K = [[2fa, 2fb, cx], [0, 2f/a, cy]],
/// over an arc of `span` radians from `start` (a segment through the center when n_z = 0).
cv::Mat lineImagePoints(const cv::Vec3d& n, double f, double alpha, double beta, cv::Point2d c,
                        int count, double start, double span)
{
    cv::Mat p(count, 2, CV_64F);
    const double nz = n[2];
    for (int i = 0; i < count; ++i)
    {
        const double t = start + span * (count > 1 ? double(i) / (count - 1) : 0.0);
        double x, y;  // in the frame K = diag(2f, 2f, 1), divided by 2f
        if (std::fabs(nz) > 1e-12)
        {
            x = n[0] / nz + std::cos(t) / std::fabs(nz);
            y = n[1] / nz + std::sin(t) / std::fabs(nz);
        }
        else
        {
            x = -n[1] * t;
            y = n[0] * t;
        }
        p.at<double>(i, 0) = 2 * f * (alpha * x + beta * y) + c.x;
        p.at<double>(i, 1) = 2 * f * y / alpha + c.y;
    }
    return p;
}

/// The scene that the bytes choose, its camera, and how it is spoilt as a whole.
struct Scene
{
    /// 0 arbitrary numbers, 1 line images of arbitrary planes, 2 coaxal line images (planes
    /// through one axis), 3 straight line images only.
    int kind = 0;
    double f = 0, alpha = 1, beta = 0;
    cv::Point2d c;
    cv::Vec3d axis;
    double noise = 0, scale = 1;
};

Scene takeScene(FuzzedDataProvider& in)
{
    Scene s;
    s.kind = in.ConsumeIntegralInRange<int>(0, 3);
    const double f = takeNear(in, 20, 400), alpha = takeNear(in, 0.7, 1.4),
                 beta = takeNear(in, -0.05, 0.05);
    s.f = f, s.alpha = alpha, s.beta = beta;
    const cv::Point2d c(takeNear(in, 0, 800), takeNear(in, 0, 600));
    s.c = c;
    s.axis = cv::normalize(cv::Vec3d(takeNear(in, -1, 1), takeNear(in, -1, 1),
                                     takeNear(in, -1, 1) + 1e-9));
    s.noise = in.ConsumeBool() ? 0.0 : takeNear(in, 0, 2);
    s.scale = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? takeDouble(in) : 1.0;
    return s;
}

/// The `count` points of a line image of the scene, before it is spoilt.
cv::Mat takeCleanLineImage(FuzzedDataProvider& in, const Scene& s, int count)
{
    cv::Mat p;
    if (s.kind == 0)
    {
        p.create(count, 2, CV_64F);
        for (int i = 0; i < 2 * count; ++i)
            p.at<double>(i / 2, i % 2) = takeDouble(in);
        return p;
    }
    cv::Vec3d n(takeNear(in, -1, 1), takeNear(in, -1, 1), takeNear(in, 0, 1));
    if (s.kind == 2)
        n -= s.axis * s.axis.dot(n);  // n perpendicular to the axis: the planes share it
    if (s.kind == 3)
        n[2] = 0;
    const double nn = cv::norm(n);
    n = nn > 0 && std::isfinite(nn) ? n / nn : cv::Vec3d(1, 0, 0);
    const double start = takeNear(in, -7, 7), span = takeNear(in, -7, 7);
    return lineImagePoints(n, s.f, s.alpha, s.beta, s.c, count, start, span);
}

/// Spoils a line image of count > 0 points: a repeated point, a special coordinate, or the
/// points on one line.
void spoil(FuzzedDataProvider& in, cv::Mat& p, int count)
{
    switch (in.ConsumeIntegralInRange<int>(0, 7))
    {
    case 0:
        p.row(in.ConsumeIntegralInRange<int>(0, count - 1)).copyTo(
                p.row(in.ConsumeIntegralInRange<int>(0, count - 1)));
        break;
    case 1:
        p.at<double>(in.ConsumeIntegralInRange<int>(0, count - 1),
                     in.ConsumeIntegralInRange<int>(0, 1)) = takeDouble(in);
        break;
    case 2:
        for (int i = 0; i < count; ++i)
            p.at<double>(i, 1) = p.at<double>(i, 0) * 0.5 + 3;
        break;
    default: break;
    }
}

/// The line images of the scene, noisy and spoilt, in any depth and layout of the arrays.
std::vector<cv::Mat> takeLineImages(FuzzedDataProvider& in, const Scene& s, int flags)
{
    const int lineCount = in.ConsumeIntegralInRange<int>(0, 12);
    std::vector<cv::Mat> lines;
    for (int l = 0; l < lineCount && in.remaining_bytes() > 0; ++l)
    {
        // CALIB_ROBUST runs up to 500 closed forms: fewer points keep the harness fast (under
        // ASan 12 lines of 40 points take seconds, which is work, not a hang).
        const int count = in.ConsumeIntegralInRange<int>(
                0, (flags & cv::omnipara::CALIB_ROBUST) ? 16 : 40);
        cv::Mat p = takeCleanLineImage(in, s, count);
        if (count == 0)
        {
            lines.push_back(in.ConsumeBool() ? cv::Mat() : p);  // an empty line image
            continue;
        }
        if (s.noise > 0 && std::isfinite(s.noise))
        {
            cv::Mat e(p.size(), CV_64F);
            cv::RNG rng(l + 1);
            rng.fill(e, cv::RNG::NORMAL, 0, s.noise);
            p += e;
        }
        spoil(in, p, count);
        if (s.scale != 1.0)
            p *= s.scale;
        lines.push_back(omnipara_fuzz::asArray(in, p));
    }
    return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    FuzzedDataProvider in(data, size);

    int flags = in.ConsumeIntegral<uint8_t>() & 0x3f;
    if (in.ConsumeIntegralInRange<int>(0, 31) == 0)
        flags = in.ConsumeIntegral<int>();  // unknown bits too
    const Scene scene = takeScene(in);
    const std::vector<cv::Mat> lines = takeLineImages(in, scene, flags);

    cv::Mat K;
    if (in.ConsumeBool())
        K = omnipara_fuzz::takeCameraMatrix(in);
    const int maxCount = in.ConsumeIntegralInRange<int>(-1, 60);
    const double eps = in.ConsumeBool() ? 1e-10 : takeDouble(in);
    const int criteriaType = in.ConsumeIntegralInRange<int>(0, 3);
    const cv::TermCriteria criteria(criteriaType, maxCount, eps);

    cv::Mat stdDeviations, perLineErrors, inlierMask;
    double rms;
    try
    {
        rms = cv::omnipara::calibrateParacatadioptric(lines, K, flags, criteria, stdDeviations,
                                                      perLineErrors, inlierMask);
    }
    catch (const cv::Exception&)
    {
        return 0;
    }
    // What a caller relies on when the call returns.
    OMNIPARA_FUZZ_REQUIRE(rms >= 0);  // false for NaN too
    OMNIPARA_FUZZ_REQUIRE(K.rows == 3 && K.cols == 3 && K.type() == CV_64F);
    OMNIPARA_FUZZ_REQUIRE(cv::checkRange(K));
    OMNIPARA_FUZZ_REQUIRE(K.at<double>(0, 0) > 0 && K.at<double>(1, 1) > 0);
    OMNIPARA_FUZZ_REQUIRE(perLineErrors.total() == lines.size());
    OMNIPARA_FUZZ_REQUIRE(inlierMask.total() == lines.size());
    return 0;
}
