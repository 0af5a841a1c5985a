// Google Benchmark of calibrateParacatadioptric on the paper's scenes (section 4.1): the closed
// form alone, with the maximum-likelihood refinement, and CALIB_ROBUST (on clean scenes: the
// price of the tests), for 20 lines of 20 points and for 100 lines of 100 points, and the
// refinement with the four distortion coefficients free on a distorted camera. Run build/bin/omnipara_perf; the machine's load moves absolute
// times, the ratios between the rows of one run hold.
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

std::vector<cv::Mat> scene(int lines, int points, bool distorted = false)
{
    op::SimulationParams p;
    p.numLines = lines;
    p.pointsPerLine = points;
    p.seed = 1;
    if (distorted)
        p.distortion = cv::Vec4d(-0.06, 0.005, 0.001, -0.0007);
    std::vector<cv::Mat> out;
    cv::Mat K, normals;
    op::simulateLineImages(p, out, K, normals);
    return out;
}

/// Arguments: lines, points per line.
void BM_Calibrate(benchmark::State& state, int flags)
{
    const std::vector<cv::Mat> lines = scene(static_cast<int>(state.range(0)),
                                             static_cast<int>(state.range(1)));
    cv::Matx33d K;
    for (auto _ : state)
        benchmark::DoNotOptimize(op::calibrateParacatadioptric(lines, K, flags));
}

/// The overload with D and xi on a distorted camera. Arguments: lines, points per line.
void BM_CalibrateDistorted(benchmark::State& state, int flags)
{
    const std::vector<cv::Mat> lines = scene(static_cast<int>(state.range(0)),
                                             static_cast<int>(state.range(1)), true);
    cv::Matx33d K;
    cv::Mat D;
    double xi = 1;
    for (auto _ : state)
        benchmark::DoNotOptimize(op::calibrateParacatadioptric(lines, K, D, xi, flags));
}

const int kKnownAspect = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;

BENCHMARK_CAPTURE(BM_Calibrate, closed_form, kKnownAspect | op::CALIB_CLOSED_FORM)
        ->ArgNames({"lines", "points"})->Args({20, 20})->Args({100, 100})
        ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Calibrate, refined, kKnownAspect)
        ->ArgNames({"lines", "points"})->Args({20, 20})->Args({100, 100})
        ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Calibrate, robust, kKnownAspect | op::CALIB_ROBUST)
        ->ArgNames({"lines", "points"})->Args({20, 20})->Args({100, 100})
        ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Calibrate, refined_aspect, int(op::CALIB_FIX_SKEW))
        ->ArgNames({"lines", "points"})->Args({20, 20})->Args({100, 100})
        ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Calibrate, refined_aspect_skew, 0)
        ->ArgNames({"lines", "points"})->Args({20, 20})->Args({100, 100})
        ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_CalibrateDistorted, refined_full_distortion,
                  kKnownAspect | op::CALIB_RADIAL_DISTORTION | op::CALIB_TANGENTIAL_DISTORTION)
        ->ArgNames({"lines", "points"})->Args({20, 20})->Args({100, 100})
        ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CalibrateDistorted, robust_full_distortion,
                  kKnownAspect | op::CALIB_RADIAL_DISTORTION | op::CALIB_TANGENTIAL_DISTORTION |
                  op::CALIB_ROBUST)
        ->ArgNames({"lines", "points"})->Args({20, 20})
        ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
