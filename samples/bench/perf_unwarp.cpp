// Google Benchmark of the unwarping (unwarp.hpp) beside its references, in one run so that the
// ratios mean something on a shared machine: building the maps (ours against
// cv::omnidir::initUndistortRectifyMap, and writing the maps' bytes as the floor), and one
// frame (Unwarper::apply from CV_32FC1 maps, cv::remap with CV_32FC1 and with CV_16SC2 maps,
// the createView Unwarper re-aimed before every frame and not, and a memcpy of the output's
// bytes as the floor). The maps and the frame are also timed with the universal-intrinsics
// kernels only, the reference of those in raw intrinsics.
//
// Camera: f = 500, mirror center (1023.5, 1023.5), xi = 1, no distortion, 220 degrees, a
// 2048x2048 random source. Views: 1920x1080 perspective of 90 degrees, tilted 45 degrees off
// the mirror axis; a 360-degree 4096x1024 panorama from -70 to 5 degrees of elevation.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara/camera.hpp>
#include <opencv2/omnipara/unwarp.hpp>

namespace {

namespace op = cv::omnipara;

const cv::Size kSourceSize(2048, 2048);
const double kFieldOfView = 220;
/// Each benchmark runs this many times unless --benchmark_repetitions says otherwise; the table
/// shows their mean, median and spread, and the ratios use the medians (the machine is shared:
/// single runs are noisy).
int repetitions = 5;

struct Camera
{
    cv::Matx33d K = op::composeCameraMatrix(500, cv::Point2d(1023.5, 1023.5));
    cv::Mat D = cv::Mat::zeros(1, 4, CV_64F);  // omnidir wants a typed D
    double xi = 1;
};

struct View
{
    std::string name;
    int view;
    cv::Size size;
    cv::Matx33d newK;
    cv::Matx33d R;
    cv::Matx33d otherR;  // a second aim for the re-aimed view
};

std::vector<View> views()
{
    const cv::Size perspective(1920, 1080), panorama(4096, 1024);
    return {{"perspective", op::VIEW_PERSPECTIVE, perspective,
             op::perspectiveViewMatrix(perspective, 90), op::viewRotation(30, 45, 0),
             op::viewRotation(35, 47, 2)},
            {"panorama", op::VIEW_CYLINDRICAL, panorama, op::panoramaViewMatrix(panorama, -70, 5),
             op::viewRotation(0, 0, 0), op::viewRotation(3, 0, 0)}};
}

std::string typeName(int type)
{
    switch (type)
    {
    case CV_8UC1: return "8UC1";
    case CV_8UC3: return "8UC3";
    case CV_8UC4: return "8UC4";
    }
    return cv::typeToString(type);
}

cv::Mat randomSource(int type)
{
    cv::Mat src(kSourceSize, type);
    cv::RNG rng(1);
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    return src;
}

void ourMaps(const Camera& cam, const View& v, cv::Mat& x, cv::Mat& y)
{
    op::initUnwarpMaps(cam.K, cv::noArray(), cam.xi, v.R, v.newK, v.size, CV_32FC1, x, y, v.view,
                       kFieldOfView);
}

/// The fastest repetition: on a shared machine the one least disturbed by the others' work.
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void setBytes(benchmark::State& state, const cv::Mat& out)
{
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(out.total() * out.elemSize()));
}

/// While alive, the unwarping builds its maps and Unwarpers with the universal-intrinsics
/// kernels only (OMNIPARA_UNIVERSAL_INTRINSICS=1): the reference of the kernels written in raw
/// intrinsics, on a CPU that runs those (AVX-512); elsewhere the two are the same kernels.
class UniversalIntrinsicsOnly
{
public:
    UniversalIntrinsicsOnly()
    {
        const char* before = std::getenv(kName);
        had_ = before != nullptr;
        before_ = had_ ? before : "";
        setenv(kName, "1", 1);
    }
    ~UniversalIntrinsicsOnly()
    {
        if (had_)
            setenv(kName, before_.c_str(), 1);
        else
            unsetenv(kName);
    }

private:
    static constexpr const char* kName = "OMNIPARA_UNIVERSAL_INTRINSICS";
    bool had_;
    std::string before_;  ///< the variable's value before, restored after
};

// ---- map building

void BM_Maps_omnipara(benchmark::State& state, const Camera& cam, const View& v)
{
    cv::Mat x, y;
    for (auto _ : state)
    {
        ourMaps(cam, v, x, y);
        benchmark::DoNotOptimize(x.data);
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(v.size.area()) * 8);
}

void BM_Maps_universal(benchmark::State& state, const Camera& cam, const View& v)
{
    const UniversalIntrinsicsOnly universal;
    BM_Maps_omnipara(state, cam, v);
}

void BM_Maps_omnidir(benchmark::State& state, const Camera& cam, const View& v)
{
    cv::Mat x, y;
    const cv::Mat xi(1, 1, CV_64F, cv::Scalar(cam.xi));
    for (auto _ : state)
    {
        cv::omnidir::initUndistortRectifyMap(cam.K, cam.D, xi, v.R, v.newK, v.size, CV_32FC1, x, y,
                                             v.view);
        benchmark::DoNotOptimize(x.data);
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(v.size.area()) * 8);
}

/// The floor of building CV_32FC1 maps: writing their bytes (two float planes of the view).
void BM_Maps_write(benchmark::State& state, const Camera&, const View& v)
{
    cv::Mat x(v.size, CV_32FC1), y(v.size, CV_32FC1);
    for (auto _ : state)
    {
        x.setTo(cv::Scalar::all(-1));
        y.setTo(cv::Scalar::all(-1));
        benchmark::DoNotOptimize(x.data);
        benchmark::DoNotOptimize(y.data);
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(v.size.area()) * 8);
}

// ---- one frame

void BM_Frame_omnipara(benchmark::State& state, const Camera& cam, const View& v, int type)
{
    const cv::Mat src = randomSource(type);
    cv::Mat x, y, dst;
    ourMaps(cam, v, x, y);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::create(x, y, src.size(), type);
    for (auto _ : state)
    {
        unwarper->apply(src, dst);
        benchmark::DoNotOptimize(dst.data);
        benchmark::ClobberMemory();
    }
    setBytes(state, dst);
}

void BM_Frame_universal(benchmark::State& state, const Camera& cam, const View& v, int type)
{
    const UniversalIntrinsicsOnly universal;
    BM_Frame_omnipara(state, cam, v, type);
}

void BM_Frame_remap32F(benchmark::State& state, const Camera& cam, const View& v, int type)
{
    const cv::Mat src = randomSource(type);
    cv::Mat x, y, dst;
    ourMaps(cam, v, x, y);
    for (auto _ : state)
    {
        cv::remap(src, dst, x, y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
        benchmark::DoNotOptimize(dst.data);
        benchmark::ClobberMemory();
    }
    setBytes(state, dst);
}

void BM_Frame_remap16S(benchmark::State& state, const Camera& cam, const View& v, int type)
{
    const cv::Mat src = randomSource(type);
    cv::Mat x, y, fixed, frac, dst;
    ourMaps(cam, v, x, y);
    cv::convertMaps(x, y, fixed, frac, CV_16SC2);
    for (auto _ : state)
    {
        cv::remap(src, dst, fixed, frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
        benchmark::DoNotOptimize(dst.data);
        benchmark::ClobberMemory();
    }
    setBytes(state, dst);
}

cv::Ptr<op::Unwarper> makeView(const Camera& cam, const View& v, int type)
{
    return op::Unwarper::createView(cam.K, cv::noArray(), cam.xi, v.view, v.newK, v.size,
                                    kSourceSize, type, kFieldOfView);
}

void BM_Frame_viewReaimed(benchmark::State& state, const Camera& cam, const View& v, int type)
{
    const cv::Mat src = randomSource(type);
    cv::Mat dst;
    const cv::Ptr<op::Unwarper> unwarper = makeView(cam, v, type);
    const cv::Mat aims[2] = {cv::Mat(v.R), cv::Mat(v.otherR)};
    int i = 0;
    for (auto _ : state)
    {
        unwarper->setRotation(aims[i++ & 1]);  // a new rotation before every frame
        unwarper->apply(src, dst);
        benchmark::DoNotOptimize(dst.data);
        benchmark::ClobberMemory();
    }
    setBytes(state, dst);
}

void BM_Frame_viewFixed(benchmark::State& state, const Camera& cam, const View& v, int type)
{
    const cv::Mat src = randomSource(type);
    cv::Mat dst;
    const cv::Ptr<op::Unwarper> unwarper = makeView(cam, v, type);
    unwarper->setRotation(v.R);
    for (auto _ : state)
    {
        unwarper->apply(src, dst);
        benchmark::DoNotOptimize(dst.data);
        benchmark::ClobberMemory();
    }
    setBytes(state, dst);
}

void BM_Frame_memcpy(benchmark::State& state, const Camera&, const View& v, int type)
{
    const cv::Mat from(v.size, type, cv::Scalar::all(7));
    cv::Mat to(v.size, type);
    const size_t bytes = from.total() * from.elemSize();
    for (auto _ : state)
    {
        std::memcpy(to.data, from.data, bytes);
        benchmark::DoNotOptimize(to.data);
        benchmark::ClobberMemory();
    }
    setBytes(state, to);
}

/// Prints the usual console table and keeps each benchmark's median real time per iteration
/// (over its repetitions), for the ratio table printed after the run: the ratios come from the
/// timings of this same run.
class RecordingReporter : public benchmark::ConsoleReporter
{
public:
    /// In colour on a terminal only, as Google Benchmark's own console reporter (a reporter
    /// passed to RunSpecifiedBenchmarks does not see --benchmark_color).
    RecordingReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}

    void ReportRuns(const std::vector<Run>& reports) override
    {
        for (const Run& run : reports)
        {
            if (run.error_occurred)
                continue;
            const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
            if (single || (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median"))
                realMs[baseName(run.benchmark_name())] = run.GetAdjustedRealTime();
            if (single || (run.run_type == Run::RT_Aggregate && run.aggregate_name == "min"))
                cpuMs[baseName(run.benchmark_name())] = run.GetAdjustedCPUTime();
        }
        ConsoleReporter::ReportRuns(reports);
    }
    std::map<std::string, double> realMs;
    /// The least CPU time of the calling thread over the repetitions: with --threads=1 the
    /// work of a frame, which a machine loaded by others stretches
    /// less than the real time (it takes the processor from us, and real time counts the wait).
    std::map<std::string, double> cpuMs;

private:
    /// The name without the suffixes that Google Benchmark adds ("/repeats:3", "/real_time",
    /// "_median").
    static std::string baseName(const std::string& name)
    {
        size_t pos = std::min(name.find("/repeats:"), name.find("/real_time"));
        return pos == std::string::npos ? name : name.substr(0, pos);
    }
};

/// The bytes a frame must move, over those of its output: the output written, the source
/// read once and, from a table, its entries read (8 bytes a pixel: offset and weights).
double trafficPerOutputByte(const View& v, int type, bool table)
{
    const double output = double(v.size.area()) * CV_MAT_CN(type);
    const double source = double(kSourceSize.area()) * CV_MAT_CN(type);
    const double entries = table ? 8. * v.size.area() : 0.;
    return (output + source + entries) / output;
}

void printRatios(const RecordingReporter& reporter)
{
    std::map<std::string, double> t = reporter.realMs, c = reporter.cpuMs;
    auto ratio = [&](const std::string& a, const std::string& b, const char* label,
                     double scale = 1) {
        if (t.count(a) && t.count(b) && t[b] > 0 && c.count(a) && c.count(b) && c[b] > 0)
            std::printf("  %-44s %-36s %7.2f %7.2f\n", a.c_str(), label, t[a] / (scale * t[b]),
                        c[a] / (scale * c[b]));
    };
    std::printf("\nRatios from the runs above (< 1: the first is faster), of the median real time "
                "and of the least CPU time\n(the second is the work per frame with "
                "--threads=1; with threads it counts the calling thread only). A frame's\n"
                "memory-traffic limit is the time its bytes (output, source once, 8-byte table "
                "entries if any) take\nat the copy rate of the memcpy of its output:\n"
                "  %-44s %-36s %7s %7s\n", "", "", "real", "cpu");
    for (const View& v : views())
    {
        ratio("BM_Maps/omnipara/" + v.name, "BM_Maps/omnidir/" + v.name, "/ omnidir maps");
        ratio("BM_Maps/omnipara/" + v.name, "BM_Maps/write/" + v.name, "/ writing the maps' bytes");
        ratio("BM_Maps/omnipara/" + v.name, "BM_Maps/universal/" + v.name, "/ universal intrinsics only");
        for (int type : {CV_8UC1, CV_8UC3, CV_8UC4})
        {
            const std::string tail = "/" + typeName(type) + "/" + v.name;
            if (!t.count("BM_Frame/omnipara" + tail))
                continue;
            ratio("BM_Frame/omnipara" + tail, "BM_Frame/remap_32F" + tail, "/ remap 32F maps");
            ratio("BM_Frame/omnipara" + tail, "BM_Frame/remap_16S" + tail, "/ remap 16S maps");
            ratio("BM_Frame/omnipara" + tail, "BM_Frame/universal" + tail, "/ universal intrinsics only");
            ratio("BM_Frame/view_reaimed" + tail, "BM_Frame/remap_32F" + tail, "/ remap 32F maps");
            ratio("BM_Frame/view_reaimed" + tail, "BM_Frame/view_fixed" + tail,
                  "/ same view not re-aimed");
            ratio("BM_Frame/view_reaimed" + tail, "BM_Frame/omnipara" + tail, "/ Unwarper from maps");
            ratio("BM_Frame/view_fixed" + tail, "BM_Frame/omnipara" + tail, "/ Unwarper from maps");
            ratio("BM_Frame/omnipara" + tail, "BM_Frame/memcpy" + tail, "/ memcpy of the output");
            ratio("BM_Frame/omnipara" + tail, "BM_Frame/memcpy" + tail,
                  "/ its memory-traffic limit", trafficPerOutputByte(v, type, true));
            ratio("BM_Frame/view_fixed" + tail, "BM_Frame/memcpy" + tail,
                  "/ its memory-traffic limit", trafficPerOutputByte(v, type, false));
        }
    }
}

}  // namespace

int main(int argc, char** argv)
{
    // --threads=N: cv::setNumThreads(N) before the run, so that with N = 1 every parallel_for_
    // runs in the calling thread and its CPU time is the whole work. (OPENCV_FOR_THREADS_NUM=1
    // alone does not do that with Debian's TBB backend: the work is shared between the calling
    // thread and a worker, one at a time, and the calling thread's CPU time counts about half.)
    int kept = 1;
    for (int i = 1; i < argc; ++i)
    {
        if (std::strncmp(argv[i], "--benchmark_repetitions=", 24) == 0)
            repetitions = std::max(1, std::atoi(argv[i] + 24));
        if (std::strncmp(argv[i], "--threads=", 10) == 0)
        {
            const int threads = std::atoi(argv[i] + 10);
            if (threads < 1)
            {
                std::fprintf(stderr, "omnipara_perf_unwarp: --threads needs a positive count, got '%s'\n",
                             argv[i] + 10);
                return 1;
            }
            cv::setNumThreads(threads);
            continue;
        }
        argv[kept++] = argv[i];
    }
    argc = kept;
    static const Camera cam;
    static const std::vector<View> vs = views();
    for (const View& v : vs)
    {
        benchmark::RegisterBenchmark(("BM_Maps/omnipara/" + v.name).c_str(), BM_Maps_omnipara, cam,
                                     v)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(repetitions)->ComputeStatistics("min", minimum)
                ->ReportAggregatesOnly(true);
        benchmark::RegisterBenchmark(("BM_Maps/universal/" + v.name).c_str(), BM_Maps_universal,
                                     cam, v)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(repetitions)->ComputeStatistics("min", minimum)
                ->ReportAggregatesOnly(true);
        benchmark::RegisterBenchmark(("BM_Maps/write/" + v.name).c_str(), BM_Maps_write, cam, v)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(repetitions)->ComputeStatistics("min", minimum)
                ->ReportAggregatesOnly(true);
        benchmark::RegisterBenchmark(("BM_Maps/omnidir/" + v.name).c_str(), BM_Maps_omnidir, cam, v)
                ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(repetitions)->ComputeStatistics("min", minimum)
                ->ReportAggregatesOnly(true);
        const std::vector<int> types = v.view == op::VIEW_PERSPECTIVE
                                               ? std::vector<int>{CV_8UC3, CV_8UC1, CV_8UC4}
                                               : std::vector<int>{CV_8UC3};
        for (int type : types)
        {
            const std::string tail = "/" + typeName(type) + "/" + v.name;
            using Frame = void (*)(benchmark::State&, const Camera&, const View&, int);
            const std::pair<const char*, Frame> frames[] = {
                    {"BM_Frame/omnipara", BM_Frame_omnipara},
                    {"BM_Frame/universal", BM_Frame_universal},
                    {"BM_Frame/remap_32F", BM_Frame_remap32F},
                    {"BM_Frame/remap_16S", BM_Frame_remap16S},
                    {"BM_Frame/view_reaimed", BM_Frame_viewReaimed},
                    {"BM_Frame/view_fixed", BM_Frame_viewFixed},
                    {"BM_Frame/memcpy", BM_Frame_memcpy}};
            for (const auto& f : frames)
                benchmark::RegisterBenchmark((f.first + tail).c_str(), f.second, cam, v, type)
                        ->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(repetitions)->ComputeStatistics("min", minimum)
                ->ReportAggregatesOnly(true);
        }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    RecordingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    printRatios(reporter);
    benchmark::Shutdown();
    return 0;
}
