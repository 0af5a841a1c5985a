// omnipara_experiments: reproduces Experiments 1 and 2 of section 4.1 of the paper, the
// simulations of Fig. 3a to 3d, with simulateLineImages and calibrateParacatadioptric.
//
//   omnipara_experiments [--trials=1000] [--out=DIR]
//
// Every configuration (number of lines, noise, field of view, aspect ratio) is calibrated
// twice on the same simulated scenes, with the closed form alone (CALIB_CLOSED_FORM, no
// refinement): with its default weights ("ours": hyper circle fit, residuals weighted as
// distances in pixels, spheres by their variance) and with CALIB_PAPER_ALGEBRAIC ("paper":
// the paper's algebraic weights). The tables go to stdout, the plots (RMS errors) to DIR as PNG.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

#include "../sample_utils.hpp"

namespace {

namespace op = cv::omnipara;
using omnipara_samples::FailureLog;
using omnipara_samples::kMaxTrials;
using omnipara_samples::kSeedStride;

const char* const kKeys =
        "{help h usage ? |      | print this message }"
        "{trials         | 1000 | simulated scenes per point of every curve (1 to 1000000) }"
        "{out            | .    | directory to write the PNG plots into (must exist) }";

// The two variants of the closed form compared in every cell.
const int kNumMethods = 2;
const char* const kMethodNames[kNumMethods] = {"ours", "paper"};
const int kMethodFlags[kNumMethods] = {op::CALIB_CLOSED_FORM,
                                       op::CALIB_CLOSED_FORM | op::CALIB_PAPER_ALGEBRAIC};

// The two panels of each figure: error of the mirror center and of the focal length.
enum Quantity { CENTER = 0, FOCAL = 1, kNumQuantities = 2 };

/// RMS and median of the absolute errors over the trials that did not fail (NaN if none).
struct ErrorStats
{
    double rms = std::numeric_limits<double>::quiet_NaN();
    double median = std::numeric_limits<double>::quiet_NaN();
};

/// One point of one curve: the statistics of both methods on the same scenes.
struct CellResult
{
    ErrorStats stats[kNumMethods][kNumQuantities];
    int failures[kNumMethods] = {0, 0};
};

struct Curve
{
    std::string label;
    std::vector<CellResult> cells;  // one per x value
};

/// The result of one experiment: the curves of a figure's two panels against one variable.
struct Sweep
{
    std::string xName;
    std::vector<double> xs;
    std::vector<Curve> curves;
};

/// The state shared by all configurations of a run.
struct Run
{
    int trials = 0;
    int nextConfiguration = 0;  // k of the seeds
    FailureLog failures;
};

ErrorStats statsOf(const std::vector<double>& errors)
{
    ErrorStats s;
    s.rms = omnipara_samples::rms(errors);
    s.median = omnipara_samples::median(errors);
    return s;
}

/// The outcome of one simulated scene: the absolute errors, or why the calibration failed.
struct TrialOutcome
{
    double error[kNumQuantities] = {0, 0};
    std::string failure;  // empty when the calibration succeeded
};

TrialOutcome runTrial(const op::SimulationParams& scene, int flags)
{
    TrialOutcome out;
    try
    {
        std::vector<cv::Mat> lines;
        cv::Mat trueK, normals;
        op::simulateLineImages(scene, lines, trueK, normals);
        cv::Matx33d K;
        op::calibrateParacatadioptric(lines, K, flags);

        double f, trueF, aspect, skew;
        cv::Point2d center, trueCenter;
        op::decomposeCameraMatrix(K, f, center, aspect, skew);
        op::decomposeCameraMatrix(trueK, trueF, trueCenter, aspect, skew);
        out.error[CENTER] = cv::norm(center - trueCenter);
        out.error[FOCAL] = std::abs(f - trueF);
        if (!std::isfinite(out.error[CENTER]) || !std::isfinite(out.error[FOCAL]))
            out.failure = "non-finite estimate without an exception";
    }
    catch (const cv::Exception& e)
    {
        out.failure = e.err;
    }
    return out;
}

/// The trial loop: `trials` scenes of `scene`, trial t with the seed firstSeed + t, each
/// calibrated with `flags`. Failed trials are counted and logged, and left out of the stats.
void runTrials(op::SimulationParams scene, int flags, int trials, int firstSeed,
               const char* method, FailureLog& log, ErrorStats stats[kNumQuantities],
               int& failures)
{
    std::vector<TrialOutcome> outcomes(trials);
    // Each trial has its own generator (its seed), so the order of the threads does not matter.
    cv::parallel_for_(cv::Range(0, trials), [&](const cv::Range& range) {
        op::SimulationParams params = scene;
        for (int t = range.start; t < range.end; ++t)
        {
            params.seed = firstSeed + t;
            outcomes[t] = runTrial(params, flags);
        }
    });

    std::vector<double> errors[kNumQuantities];
    failures = 0;
    for (const TrialOutcome& o : outcomes)
    {
        if (!o.failure.empty())
        {
            ++failures;
            ++log[std::string(method) + ": " + omnipara_samples::withoutNumbers(o.failure)];
            continue;
        }
        for (int q = 0; q < kNumQuantities; ++q)
            errors[q].push_back(o.error[q]);
    }
    for (int q = 0; q < kNumQuantities; ++q)
        stats[q] = statsOf(errors[q]);
}

/// One configuration, both methods on the same seeds.
CellResult runConfiguration(const op::SimulationParams& scene, int flags, Run& run)
{
    const int firstSeed = run.nextConfiguration++ * kSeedStride;
    CellResult cell;
    for (int m = 0; m < kNumMethods; ++m)
        runTrials(scene, flags | kMethodFlags[m], run.trials, firstSeed, kMethodNames[m],
                  run.failures, cell.stats[m], cell.failures[m]);
    return cell;
}

/// The paper's scene (section 4.1) with 20 lines of 20 points, 180 degrees, aspect 1, 1 px.
op::SimulationParams paperScene()
{
    op::SimulationParams scene;
    scene.numLines = 20;
    scene.pointsPerLine = 20;
    scene.fieldOfView = 180;
    scene.aspectRatio = 1;
    scene.skew = 0;
    scene.noiseSigma = 1;
    return scene;
}

/// Experiment 1 (Fig. 3a, 3b): noise 0.5 to 3 px, 3, 5, 10 and 20 lines, aspect 1 known.
Sweep runExperiment1(Run& run)
{
    Sweep sweep;
    sweep.xName = "sigma (px)";
    sweep.xs = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
    for (int numLines : {3, 5, 10, 20})
    {
        Curve curve;
        curve.label = std::to_string(numLines) + " lines";
        for (double sigma : sweep.xs)
        {
            op::SimulationParams scene = paperScene();
            scene.numLines = numLines;
            scene.noiseSigma = sigma;
            curve.cells.push_back(runConfiguration(
                    scene, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW, run));
        }
        sweep.curves.push_back(curve);
    }
    return sweep;
}

/// Experiment 2 (Fig. 3c, 3d): field of view 90 to 270 degrees, 20 lines, 1 px; aspect 1
/// known (the paper's full lines) or aspect 1.1 estimated (its dashed lines), skew 0 known.
Sweep runExperiment2(Run& run)
{
    struct Variant
    {
        const char* label;
        double trueAspect;
        int flags;
    };
    const Variant variants[] = {
            {"aspect known", 1.0, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW},
            {"aspect estimated", 1.1, op::CALIB_FIX_SKEW}};

    Sweep sweep;
    sweep.xName = "fov (deg)";
    sweep.xs = {90, 135, 180, 225, 270};
    for (const Variant& variant : variants)
    {
        Curve curve;
        curve.label = variant.label;
        for (double fov : sweep.xs)
        {
            op::SimulationParams scene = paperScene();
            scene.fieldOfView = fov;
            scene.aspectRatio = variant.trueAspect;
            curve.cells.push_back(runConfiguration(scene, variant.flags, run));
        }
        sweep.curves.push_back(curve);
    }
    return sweep;
}

// ---- Text output ------------------------------------------------------------------------

void printProtocol(int trials)
{
    const op::SimulationParams s = paperScene();
    std::printf("Geyer & Daniilidis 2002, section 4.1: Experiments 1 and 2 (Fig. 3a-d)\n");
    std::printf("Scene: f = %g px, mirror center uniform in [-%g, %g]^2 px, %d points per line,\n"
                "  maximum subtended angle N(%g, %g) deg truncated to [%g, %g], Gaussian noise\n"
                "  of standard deviation sigma on each coordinate.\n",
                s.focalLength, s.centerRange, s.centerRange, s.pointsPerLine, s.subtendedMean,
                s.subtendedStddev, s.subtendedMin, s.subtendedMax);
    std::printf("Trials: %d per cell; trial t of configuration k uses seed k*%d + t; \"ours\" and\n"
                "  \"paper\" calibrate the same scenes.\n",
                trials, kSeedStride);
    std::printf("Methods: the closed form alone (CALIB_CLOSED_FORM). ours = default weights\n"
                "  (hyper circle fit, residuals weighted as pixel distances, spheres by their\n"
                "  variance); paper = CALIB_PAPER_ALGEBRAIC (the paper's algebraic weights).\n");
    std::printf("Errors: center = |xi_est - xi_true|, focal = |f_est - f_true|, in px. rms and\n"
                "  med (median) are over the trials that did not fail; fail = trials where\n"
                "  calibrateParacatadioptric threw (left out of rms and med).\n\n");
}

std::string formatValue(double v)
{
    return std::isfinite(v) ? cv::format("%8.3f", v) : std::string("       -");
}

/// One table of one figure panel: rows are the x values, columns the curves, each with the
/// rms, median and failure count of both methods.
void printTable(const std::string& title, const Sweep& sweep, Quantity q)
{
    const std::string methodHeader = "     rms      med  fail";  // one method's columns
    std::printf("%s\n", title.c_str());
    std::printf("%-10s", "");
    const int groupWidth = kNumMethods * static_cast<int>(methodHeader.size() + 1) - 1;
    for (size_t i = 0; i < sweep.curves.size(); ++i)
        std::printf(" | %-*s", i + 1 < sweep.curves.size() ? groupWidth : 0,
                    sweep.curves[i].label.c_str());
    std::printf("\n%-10s", "");
    for (size_t i = 0; i < sweep.curves.size(); ++i)
        for (int m = 0; m < kNumMethods; ++m)
        {
            const bool last = i + 1 == sweep.curves.size() && m + 1 == kNumMethods;
            std::printf("%s%-*s", m == 0 ? " | " : " ",
                        last ? 0 : static_cast<int>(methodHeader.size()), kMethodNames[m]);
        }
    std::printf("\n%-10s", sweep.xName.c_str());
    for (size_t i = 0; i < sweep.curves.size(); ++i)
        std::printf(" | %s %s", methodHeader.c_str(), methodHeader.c_str());
    std::printf("\n");
    for (size_t x = 0; x < sweep.xs.size(); ++x)
    {
        std::printf("%-10g", sweep.xs[x]);
        for (const Curve& c : sweep.curves)
        {
            std::printf(" |");
            for (int m = 0; m < kNumMethods; ++m)
            {
                const ErrorStats& s = c.cells[x].stats[m][q];
                std::printf(" %s %s %5d", formatValue(s.rms).c_str(),
                            formatValue(s.median).c_str(), c.cells[x].failures[m]);
            }
        }
        std::printf("\n");
    }
    std::printf("\n");
}

// ---- Plots ------------------------------------------------------------------------------

const cv::Scalar kBlack(0, 0, 0), kGrey(200, 200, 200), kWhite(255, 255, 255);
const cv::Scalar kCurveColors[] = {cv::Scalar(200, 80, 0), cv::Scalar(0, 0, 220),
                                   cv::Scalar(0, 150, 0), cv::Scalar(170, 0, 170)};
const int kFont = cv::FONT_HERSHEY_SIMPLEX;

/// A step of 1, 2 or 5 times a power of ten giving about `ticks` intervals over `range`.
double niceStep(double range, int ticks)
{
    const double raw = range / ticks;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * power >= raw)
            return m * power;
    return 10 * power;
}

/// A dashed segment, for the curves of CALIB_PAPER_ALGEBRAIC.
void drawDashedLine(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& color)
{
    const double dash = 8, length = cv::norm(b - a);
    for (double s = 0; s < length; s += 2 * dash)
    {
        const double e = std::min(s + dash, length);
        cv::line(img, a + (b - a) * (s / length), a + (b - a) * (e / length), color, 2,
                 cv::LINE_AA);
    }
}

void putCentered(cv::Mat& img, const std::string& text, cv::Point at, double scale)
{
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
    cv::putText(img, text, at - cv::Point(size.width / 2, 0), kFont, scale, kBlack, 1,
                cv::LINE_AA);
}

/// Plots the RMS error of quantity q against x: one colour per curve, "ours" solid and
/// "paper" dashed, with axes, ticks and a legend; writes it to path.
void plotPanel(const std::string& title, const std::string& yName, const Sweep& sweep,
               Quantity q, const std::string& path)
{
    const cv::Size size(900, 600);
    const cv::Rect plot(90, 60, 560, 460);  // the axes' box; the legend is on its right
    cv::Mat img(size, CV_8UC3, kWhite);

    double yMax = 0;
    for (const Curve& c : sweep.curves)
        for (const CellResult& cell : c.cells)
            for (int m = 0; m < kNumMethods; ++m)
                if (std::isfinite(cell.stats[m][q].rms))
                    yMax = std::max(yMax, cell.stats[m][q].rms);
    const double yStep = niceStep(yMax > 0 ? yMax : 1.0, 6);
    const double yTop = yStep * std::ceil((yMax > 0 ? yMax : 1.0) / yStep);
    const double x0 = sweep.xs.front(), x1 = sweep.xs.back();
    const double xPad = (x1 - x0) * 0.05;
    auto toPixel = [&](double x, double y) {
        return cv::Point2d(plot.x + (x - x0 + xPad) / (x1 - x0 + 2 * xPad) * plot.width,
                           plot.y + plot.height - y / yTop * plot.height);
    };

    // Grid, ticks and tick labels.
    const int yDecimals = std::max(0, -static_cast<int>(std::floor(std::log10(yStep))));
    for (double y = 0; y <= yTop + yStep / 2; y += yStep)
    {
        const cv::Point2d p = toPixel(x0 - xPad, y);
        cv::line(img, p, cv::Point2d(plot.x + plot.width, p.y), kGrey, 1);
        cv::putText(img, cv::format("%.*f", yDecimals, y), cv::Point(10, int(p.y) + 5), kFont,
                    0.5, kBlack, 1, cv::LINE_AA);
    }
    for (double x : sweep.xs)
    {
        const cv::Point2d p = toPixel(x, 0);
        cv::line(img, p, p + cv::Point2d(0, 6), kBlack, 1);
        putCentered(img, cv::format("%g", x), cv::Point(int(p.x), plot.y + plot.height + 24),
                    0.5);
    }
    cv::rectangle(img, plot, kBlack, 1);
    putCentered(img, sweep.xName, cv::Point(plot.x + plot.width / 2, size.height - 20), 0.6);
    cv::putText(img, yName, cv::Point(10, plot.y - 12), kFont, 0.55, kBlack, 1, cv::LINE_AA);
    putCentered(img, title, cv::Point(size.width / 2, 24), 0.6);

    // Curves, skipping points where every trial failed.
    for (size_t i = 0; i < sweep.curves.size(); ++i)
    {
        const cv::Scalar& color = kCurveColors[i % 4];
        for (int m = 0; m < kNumMethods; ++m)
        {
            const std::vector<CellResult>& cells = sweep.curves[i].cells;
            for (size_t x = 0; x + 1 < cells.size(); ++x)
            {
                const double ya = cells[x].stats[m][q].rms, yb = cells[x + 1].stats[m][q].rms;
                if (!std::isfinite(ya) || !std::isfinite(yb))
                    continue;
                const cv::Point2d a = toPixel(sweep.xs[x], ya), b = toPixel(sweep.xs[x + 1], yb);
                if (m == 0)
                    cv::line(img, a, b, color, 2, cv::LINE_AA);
                else
                    drawDashedLine(img, a, b, color);
            }
            for (size_t x = 0; x < cells.size(); ++x)
                if (std::isfinite(cells[x].stats[m][q].rms))
                    cv::circle(img, toPixel(sweep.xs[x], cells[x].stats[m][q].rms), 3, color,
                               cv::FILLED, cv::LINE_AA);
        }
    }

    // Legend: colour = curve, line style = method.
    int y = plot.y + 10;
    const int lx = plot.x + plot.width + 20;
    for (size_t i = 0; i < sweep.curves.size(); ++i, y += 24)
    {
        cv::line(img, cv::Point(lx, y), cv::Point(lx + 40, y), kCurveColors[i % 4], 3);
        cv::putText(img, sweep.curves[i].label, cv::Point(lx + 50, y + 5), kFont, 0.5, kBlack,
                    1, cv::LINE_AA);
    }
    y += 12;
    cv::line(img, cv::Point(lx, y), cv::Point(lx + 40, y), kBlack, 2, cv::LINE_AA);
    cv::putText(img, "ours (default)", cv::Point(lx + 50, y + 5), kFont, 0.5, kBlack, 1,
                cv::LINE_AA);
    y += 24;
    drawDashedLine(img, cv::Point(lx, y), cv::Point(lx + 40, y), kBlack);
    cv::putText(img, "paper weights", cv::Point(lx + 50, y + 5), kFont, 0.5, kBlack, 1,
                cv::LINE_AA);

    if (!cv::imwrite(path, img))
        throw std::runtime_error(path + ": cannot write the plot");
}

// ---- Command line -----------------------------------------------------------------------


int run(const cv::CommandLineParser& parser)
{
    const int trials = parser.get<int>("trials");
    const std::string outDir = parser.get<std::string>("out");
    if (!parser.check())
        throw std::runtime_error("malformed option value (see --help)");
    if (trials < 1 || trials > kMaxTrials)
        throw std::runtime_error(cv::format("--trials must be in [1, %d], got %d", kMaxTrials,
                                            trials));
    if (!std::filesystem::is_directory(outDir))
        throw std::runtime_error("--out: '" + outDir + "' is not a directory");

    const int64 start = cv::getTickCount();
    Run state;
    state.trials = trials;
    printProtocol(trials);

    // Fig. 3a and 3b.
    const Sweep noise = runExperiment1(state);
    printTable("Fig. 3a: error of the mirror center (px) against noise; 180 deg, aspect 1 "
               "known", noise, CENTER);
    printTable("Fig. 3b: error of the focal length f (px) against noise; 180 deg, aspect 1 "
               "known", noise, FOCAL);

    // Fig. 3c and 3d.
    const Sweep fov = runExperiment2(state);
    printTable("Fig. 3c: error of the mirror center (px) against field of view; 20 lines, "
               "sigma 1 px (estimated: true aspect 1.1)", fov, CENTER);
    printTable("Fig. 3d: error of the focal length f (px) against field of view; 20 lines, "
               "sigma 1 px (estimated: true aspect 1.1)", fov, FOCAL);
    omnipara_samples::printFailures(state.failures);

    const std::filesystem::path dir(outDir);
    const std::string trialsNote = cv::format(", RMS over %d trials", trials);
    plotPanel("Fig. 3a: mirror center vs noise" + trialsNote, "RMS center error (px)", noise,
              CENTER, (dir / "fig3a_center_vs_noise.png").string());
    plotPanel("Fig. 3b: focal length vs noise" + trialsNote, "RMS focal length error (px)",
              noise, FOCAL, (dir / "fig3b_focal_vs_noise.png").string());
    plotPanel("Fig. 3c: mirror center vs field of view" + trialsNote, "RMS center error (px)",
              fov, CENTER, (dir / "fig3c_center_vs_fov.png").string());
    plotPanel("Fig. 3d: focal length vs field of view" + trialsNote,
              "RMS focal length error (px)", fov, FOCAL,
              (dir / "fig3d_focal_vs_fov.png").string());
    std::printf("Plots written to %s (fig3a_center_vs_noise.png, fig3b_focal_vs_noise.png,\n"
                "  fig3c_center_vs_fov.png, fig3d_focal_vs_fov.png)\n",
                outDir.c_str());
    std::printf("Run time: %.1f s with %d threads\n",
                (cv::getTickCount() - start) / cv::getTickFrequency(), cv::getNumThreads());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_experiments", kKeys, run);
}
