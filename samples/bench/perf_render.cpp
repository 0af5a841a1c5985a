// omnipara_perf_render: Google Benchmark of the renderer. The reference case is a
// 1024 x 1024 image at 16 samples a pixel (the room scene, 180 degrees, the mirror filling the
// image); the counter rays_per_second counts the primary samples (one scene ray each) per
// second of wall time. "CPU" is the process's CPU time, all threads: on a shared machine the
// wall time is longer than CPU / threads.
#include <benchmark/benchmark.h>

#include <omnipara/renderer.hpp>

namespace {

namespace r = cv::omnipara::render;

void renderScene(benchmark::State& state, const char* name)
{
    const int size = static_cast<int>(state.range(0)), spp = static_cast<int>(state.range(1));
    const r::Scene scene = r::makeScene(name);
    const r::Renderer renderer(scene);
    r::Device device;
    device.imageSize = cv::Size(size, size);
    device.center = cv::Point2d((size - 1) / 2.0, (size - 1) / 2.0);
    device.f = 0.24 * size;  // the rim (radius 2f) just inside the image
    r::RenderOptions options;
    options.samplesPerPixel = spp;
    for (auto _ : state)
    {
        cv::Mat image = renderer.render(device, scene.posePresets[0], options);
        benchmark::DoNotOptimize(image.data);
    }
    state.counters["rays_per_second"] = benchmark::Counter(
            static_cast<double>(size) * size * spp * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_RenderRoom(benchmark::State& state) { renderScene(state, "room"); }
void BM_RenderCorridor(benchmark::State& state) { renderScene(state, "corridor"); }

BENCHMARK(BM_RenderRoom)->Args({1024, 16})->Args({256, 16})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_RenderCorridor)->Args({1024, 16})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
