// Google Benchmark of line-image extraction (detection.hpp) beside cv::Canny, in one run so
// that the ratio means something on a shared machine: detectLineImages without K (the first
// pass of a calibration from a picture), with K (the second) and without K and without the
// correction of thin stripes, and cv::Canny alone with the detector's thresholds (20, 50, L2
// gradient) on the same image, its first stage.
//
// Images: the bundled 1024x1024 renders data/render/detect_room.png and detect_corridor.png
// (scripts/make_render_data.sh), K their true camera matrix.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

const int kRepetitions = 5;
const char* const kScenes[] = {"room", "corridor"};

struct Scene
{
    cv::Mat image;
    cv::Matx33d K;
};

Scene loadScene(const std::string& name)
{
    const std::string base = std::string(OMNIPARA_DATA_DIR) + "/render/detect_" + name;
    Scene s;
    s.image = cv::imread(base + ".png", cv::IMREAD_GRAYSCALE);
    cv::FileStorage fs(base + ".yml.gz", cv::FileStorage::READ);
    cv::Mat K;
    fs["camera_matrix"] >> K;
    if (s.image.empty() || K.empty())
    {
        std::fprintf(stderr, "omnipara_perf_detect: cannot read %s.png / .yml.gz\n", base.c_str());
        std::exit(1);
    }
    s.K = K;
    return s;
}

void BM_Canny(benchmark::State& state, const Scene& s)
{
    const op::LineImageDetectorParams p;
    cv::Mat edges;
    for (auto _ : state)
    {
        cv::Canny(s.image, edges, p.lowThreshold, p.highThreshold, 3, true);
        benchmark::DoNotOptimize(edges.data);
    }
}

void BM_Detect(benchmark::State& state, const Scene& s, bool withK, bool stripeCorrection)
{
    op::LineImageDetectorParams params;
    params.stripeCorrection = stripeCorrection;
    std::vector<cv::Mat> sets;
    for (auto _ : state)
    {
        op::detectLineImages(s.image, cv::noArray(), sets,
                             withK ? cv::_InputArray(s.K) : cv::_InputArray(), params);
        benchmark::DoNotOptimize(sets.data());
    }
    state.counters["line_images"] = static_cast<double>(sets.size());
}

/// Keeps the medians, for the ratios printed at the end.
class RecordingReporter : public benchmark::ConsoleReporter
{
public:
    /// In colour on a terminal only, as Google Benchmark's own console reporter (a reporter
    /// passed to RunSpecifiedBenchmarks does not see --benchmark_color).
    RecordingReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}

    void ReportRuns(const std::vector<Run>& runs) override
    {
        for (const Run& r : runs)
            if (r.aggregate_name == "median")
                medians[r.run_name.function_name] = r.GetAdjustedRealTime();
        ConsoleReporter::ReportRuns(runs);
    }
    std::map<std::string, double> medians;
};

}  // namespace

int main(int argc, char** argv)
{
    static std::map<std::string, Scene> scenes;
    for (const char* name : kScenes)
    {
        scenes[name] = loadScene(name);
        const Scene& s = scenes[name];
        benchmark::RegisterBenchmark(("BM_Canny/" + std::string(name)).c_str(), BM_Canny, s)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(kRepetitions)
                ->ReportAggregatesOnly(true);
        benchmark::RegisterBenchmark(("BM_Detect/" + std::string(name)).c_str(), BM_Detect, s, false,
                                     true)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(kRepetitions)
                ->ReportAggregatesOnly(true);
        benchmark::RegisterBenchmark(("BM_DetectWithK/" + std::string(name)).c_str(), BM_Detect, s,
                                     true, true)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(kRepetitions)
                ->ReportAggregatesOnly(true);
        // The cost of LineImageDetectorParams::stripeCorrection: the same without it.
        benchmark::RegisterBenchmark(("BM_DetectNoStripeCorrection/" + std::string(name)).c_str(),
                                     BM_Detect, s, false, false)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(kRepetitions)
                ->ReportAggregatesOnly(true);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    RecordingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    for (const char* name : kScenes)
    {
        const std::string n(name);
        const auto canny = reporter.medians.find("BM_Canny/" + n);
        if (canny == reporter.medians.end())
            continue;
        for (const char* kind : {"BM_Detect/", "BM_DetectWithK/", "BM_DetectNoStripeCorrection/"})
        {
            const auto detect = reporter.medians.find(kind + n);
            if (detect != reporter.medians.end())
                std::printf("%s%s: %.1f ms, %.1fx cv::Canny (%.1f ms), medians\n", kind, name,
                            detect->second, detect->second / canny->second, canny->second);
        }
    }
    benchmark::Shutdown();
    return 0;
}
