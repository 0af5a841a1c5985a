// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
//
// OpenCV-style perf tests (opencv_perf_omnipara, built by OpenCV's own build with
// BUILD_PERF_TESTS=ON) of calibrateParacatadioptric on the paper's scenes (section 4.1). The
// standalone build's reference for speed is the Google Benchmark in samples/bench/.
#include "perf_precomp.hpp"

namespace opencv_test { namespace {

/// Lines, points per line.
typedef tuple<int, int> Scene_t;
typedef perf::TestBaseWithParam<Scene_t> Calibration;

std::vector<Mat> simulatedScene(const Scene_t& size)
{
    omnipara::SimulationParams params;
    params.numLines = get<0>(size);
    params.pointsPerLine = get<1>(size);
    params.seed = 1;
    std::vector<Mat> lines;
    Mat K, normals;
    omnipara::simulateLineImages(params, lines, K, normals);
    return lines;
}

const int kKnownAspect = omnipara::CALIB_FIX_ASPECT_RATIO | omnipara::CALIB_FIX_SKEW;

PERF_TEST_P(Calibration, closedForm, testing::Values(Scene_t(20, 20), Scene_t(100, 100)))
{
    const std::vector<Mat> lines = simulatedScene(GetParam());
    Matx33d K;
    TEST_CYCLE() omnipara::calibrateParacatadioptric(lines, K, kKnownAspect | omnipara::CALIB_CLOSED_FORM);
    SANITY_CHECK_NOTHING();
}

PERF_TEST_P(Calibration, refined, testing::Values(Scene_t(20, 20), Scene_t(100, 100)))
{
    const std::vector<Mat> lines = simulatedScene(GetParam());
    Matx33d K;
    TEST_CYCLE() omnipara::calibrateParacatadioptric(lines, K, kKnownAspect);
    SANITY_CHECK_NOTHING();
}

}}  // namespace
