// omnipara_accuracy: how close calibrateParacatadioptric comes to the Cramer-Rao bound on the
// simulated scenes of section 4.1 of the paper, whether the standard deviations it reports are
// honest, how long it takes, and how CALIB_ROBUST copes with point sets that are not line
// images.
//
//   omnipara_accuracy [--trials=1000] [--distortion]
//
// Every configuration (5, 10 or 20 lines; aspect ratio known or estimated) calibrates the same
// simulated scenes with the closed form alone (CALIB_CLOSED_FORM) and with the refinement, and
// evaluates the Cramer-Rao bound on their noise-free points. A sequential pass on the first
// scenes times the calls. The last experiment replaces 6 of 20 line images by arcs of random
// circles. The tables go to stdout. --distortion runs the study of a real device's calibration
// with xi and lens distortion instead (accuracy_distortion.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/omnipara.hpp>

#include "accuracy_distortion.hpp"
#include "../sample_utils.hpp"

namespace {

namespace op = cv::omnipara;
using omnipara_samples::FailureLog;
using omnipara_samples::kMaxTrials;
using omnipara_samples::kSeedStride;
using omnipara_samples::median;
using omnipara_samples::rms;

const char* const kKeys =
        "{help h usage ? |      | print this message }"
        "{trials         | 1000 | simulated scenes per configuration (1 to 1000000) }"
        "{distortion     |      | the study of xi and lens distortion instead (identifiability, "
        "Monte Carlo against the bound, the ideal model's bias) }";

const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);

// The sequential timing pass uses the first scenes of each configuration, at most this many.
const int kTimingTrials = 200;
const int kLargeTimingTrials = 20;  // for 100 lines of 100 points
const int kLargeLines = 100, kLargePoints = 100;

// The configurations' k in the seeds k * kSeedStride + t.
const int kFirstLargeConfiguration = 6;  // 6, 7: 100 x 100, aspect known and estimated
const int kOutlierConfiguration = 8;

// The outlier experiment: kImpostors of kOutlierLines point sets are arcs of random circles.
const int kOutlierLines = 20;
const int kImpostors = 6;
const double kImpostorOffset = 400;  // circle center = mirror center + U[-400, 400]^2
const double kImpostorMinRadius = 30, kImpostorMaxRadius = 400;
const unsigned long long kImpostorSeedMask = 0x696d706f73746f72ull;  // "impostor"
// The 99.9 % quantile of the chi-square distribution with 18 degrees of freedom: the
// threshold on m * rms^2 / sigma^2 of a line image of m = 20 points fitted with 2 parameters.
const double kChiSquare999Dof18 = 42.31;

/// The entries of stdDeviations: (f, cx, cy, a, beta).
enum Parameter { F = 0, CX = 1, CY = 2, A = 3, kNumParameters = 5 };
using Parameters = cv::Vec<double, kNumParameters>;

/// The errors of table 1: |xi_est - xi_true|, |f_est - f_true|, |a_est - a_true|.
enum Quantity { CENTER = 0, FOCAL = 1, ASPECT = 2, kNumQuantities = 3 };
const char* const kQuantityNames[kNumQuantities] = {"center", "f", "a"};

enum Method { CLOSED = 0, REFINED = 1, kNumMethods = 2 };
const char* const kMethodNames[kNumMethods] = {"closed", "refined"};

/// The two cases of every table; the skew is 0 and known in both.
struct AspectCase
{
    const char* label;
    double trueAspect;
    int flags;
};
const AspectCase kCases[] = {
        {"known", 1.0, op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW},
        {"estimated", 1.1, op::CALIB_FIX_SKEW}};
const int kNumCases = 2;
const int kLineCounts[] = {5, 10, 20};

Parameters parametersOf(const cv::Matx33d& K)
{
    double f, aspect, skew;
    cv::Point2d center;
    op::decomposeCameraMatrix(K, f, center, aspect, skew);
    return Parameters(f, center.x, center.y, aspect, skew);
}

Parameters toParameters(const cv::Mat& deviations)
{
    CV_Assert(deviations.type() == CV_64F && deviations.total() == kNumParameters);
    return Parameters(deviations.ptr<double>());
}

/// The paper's scene (section 4.1): 20 points per line, 180 degrees, 1 px, skew 0.
op::SimulationParams paperScene(int numLines, double aspect, int seed)
{
    op::SimulationParams scene;
    scene.numLines = numLines;
    scene.pointsPerLine = 20;
    scene.fieldOfView = 180;
    scene.aspectRatio = aspect;
    scene.skew = 0;
    scene.noiseSigma = 1;
    scene.seed = seed;
    return scene;
}

// ---- One calibration --------------------------------------------------------------------

/// One call of calibrateParacatadioptric: its errors, or why it failed.
struct Calibration
{
    std::string failure;  // empty when the calibration succeeded
    Parameters error;     // estimate - truth, of (f, cx, cy, a, beta)
    Parameters reportedSd;  // stdDeviations, when asked for
    cv::Mat inlierMask;   // n x 1 CV_8U, 1 = kept
    double milliseconds = 0;  // wall time of the call

    bool ok() const { return failure.empty(); }
    double absError(Quantity q) const
    {
        return q == CENTER ? std::hypot(error[CX], error[CY])
                           : std::abs(error[q == FOCAL ? F : A]);
    }
};

Calibration calibrate(const std::vector<cv::Mat>& sets, const Parameters& truth, int flags,
                      bool withDeviations)
{
    Calibration out;
    try
    {
        cv::Matx33d K;
        cv::Mat deviations;
        const auto start = std::chrono::steady_clock::now();
        if (withDeviations)
            op::calibrateParacatadioptric(sets, K, flags, kCriteria, deviations, cv::noArray(),
                                          out.inlierMask);
        else
            op::calibrateParacatadioptric(sets, K, flags, kCriteria, cv::noArray(),
                                          cv::noArray(), out.inlierMask);
        out.milliseconds = std::chrono::duration<double, std::milli>(
                                   std::chrono::steady_clock::now() - start).count();
        out.error = parametersOf(K) - truth;
        if (withDeviations)
            out.reportedSd = toParameters(deviations);
        for (int p = 0; p < kNumParameters; ++p)
            if (!std::isfinite(out.error[p]))
                out.failure = "non-finite estimate without an exception";
    }
    catch (const cv::Exception& e)
    {
        out.failure = e.err;
    }
    return out;
}

void logFailure(FailureLog& log, const std::string& method, const Calibration& c)
{
    if (!c.ok())
        ++log[method + ": " + omnipara_samples::withoutNumbers(c.failure)];
}

// ---- 1 to 3: accuracy, honesty, timing --------------------------------------------------

/// One scene of a configuration: both methods and the bound.
struct AccuracyTrial
{
    Calibration method[kNumMethods];
    std::string boundFailure;  // empty when the bound was computed
    Parameters boundSd;
};

AccuracyTrial runAccuracyTrial(const op::SimulationParams& scene, int flags)
{
    AccuracyTrial t;
    std::vector<cv::Mat> sets, noiseFree;
    cv::Mat trueK, normals;
    try
    {
        op::simulateLineImages(scene, sets, trueK, normals, noiseFree);
    }
    catch (const cv::Exception& e)
    {
        // No scene: every method fails with the simulation's message.
        for (Calibration& c : t.method)
            c.failure = e.err;
        t.boundFailure = e.err;
        return t;
    }
    const Parameters truth = parametersOf(trueK);
    t.method[CLOSED] = calibrate(sets, truth, flags | op::CALIB_CLOSED_FORM, false);
    t.method[REFINED] = calibrate(sets, truth, flags, true);
    try
    {
        cv::Mat deviations;
        op::computeCramerRaoBound(noiseFree, trueK, scene.noiseSigma, flags, deviations);
        t.boundSd = toParameters(deviations);
    }
    catch (const cv::Exception& e)
    {
        t.boundFailure = e.err;
    }
    return t;
}

/// The statistics of one configuration over its trials, each over the trials where the
/// method did not fail.
struct AccuracySummary
{
    int numLines = 0;
    const AspectCase* aspectCase = nullptr;
    double rmsError[kNumMethods][kNumQuantities] = {};
    double bound[kNumQuantities] = {};  // sqrt of the mean of the bound's variances
    int failures[kNumMethods] = {0, 0};
    int boundFailures = 0;
    // Honesty: normalised errors (est - true) / reported sd of f, cx, cy, a.
    double zRms[A + 1] = {}, zMean[A + 1] = {}, zRobustSd[A + 1] = {};
    int zTrials[A + 1] = {0, 0, 0, 0};
    // Timing: median milliseconds per call over the sequential pass.
    double medianMs[kNumMethods] = {};
    int timedTrials = 0;
};

AccuracySummary summarise(const std::vector<AccuracyTrial>& trials, int numLines,
                          const AspectCase& aspectCase, FailureLog& log)
{
    AccuracySummary s;
    s.numLines = numLines;
    s.aspectCase = &aspectCase;
    const std::string label = cv::format("%d lines, aspect %s, ", numLines, aspectCase.label);

    std::vector<double> errors[kNumMethods][kNumQuantities];
    double boundVariance[kNumQuantities] = {0, 0, 0};
    int boundTrials = 0;
    std::vector<double> z[A + 1];
    for (const AccuracyTrial& t : trials)
    {
        for (int m = 0; m < kNumMethods; ++m)
        {
            const Calibration& c = t.method[m];
            logFailure(log, label + kMethodNames[m], c);
            if (!c.ok())
            {
                ++s.failures[m];
                continue;
            }
            for (int q = 0; q < kNumQuantities; ++q)
                errors[m][q].push_back(c.absError(static_cast<Quantity>(q)));
        }
        const Calibration& refined = t.method[REFINED];
        if (refined.ok())
            for (int p = F; p <= A; ++p)
            {
                const double sd = refined.reportedSd[p];
                if (sd > 0 && std::isfinite(sd))  // 0 for a fixed parameter
                    z[p].push_back(refined.error[p] / sd);
            }
        if (!t.boundFailure.empty())
        {
            ++s.boundFailures;
            ++log[label + "bound: " + omnipara_samples::withoutNumbers(t.boundFailure)];
            continue;
        }
        // The scenes where a method fails are the ill-conditioned ones, with the largest
        // bounds: averaged over them too, the bound would flatter the methods.
        if (!t.method[CLOSED].ok() || !t.method[REFINED].ok())
            continue;
        ++boundTrials;
        const Parameters& sd = t.boundSd;
        boundVariance[CENTER] += sd[CX] * sd[CX] + sd[CY] * sd[CY];
        boundVariance[FOCAL] += sd[F] * sd[F];
        boundVariance[ASPECT] += sd[A] * sd[A];
    }
    for (int m = 0; m < kNumMethods; ++m)
        for (int q = 0; q < kNumQuantities; ++q)
            s.rmsError[m][q] = rms(errors[m][q]);
    for (int q = 0; q < kNumQuantities; ++q)
        s.bound[q] = boundTrials > 0 ? std::sqrt(boundVariance[q] / boundTrials)
                                     : std::numeric_limits<double>::quiet_NaN();
    for (int p = F; p <= A; ++p)
    {
        s.zTrials[p] = static_cast<int>(z[p].size());
        s.zRms[p] = rms(z[p]);
        s.zMean[p] = z[p].empty() ? std::numeric_limits<double>::quiet_NaN()
                                  : std::accumulate(z[p].begin(), z[p].end(), 0.0) /
                                            z[p].size();
        // 1.4826 = 1 / Phi^-1(3/4): the median of |z| is 0.6745 for a standard normal.
        std::vector<double> absZ(z[p].size());
        std::transform(z[p].begin(), z[p].end(), absZ.begin(),
                       [](double v) { return std::abs(v); });
        s.zRobustSd[p] = 1.4826 * median(absZ);
    }
    return s;
}

/// Runs `trials` scenes of a configuration in parallel; trial t has the seed firstSeed + t.
std::vector<AccuracyTrial> runAccuracyTrials(int numLines, const AspectCase& aspectCase,
                                             int trials, int firstSeed)
{
    std::vector<AccuracyTrial> outcomes(trials);
    // Each trial has its own generator (its seed), so the order of the threads does not matter.
    cv::parallel_for_(cv::Range(0, trials), [&](const cv::Range& range) {
        for (int t = range.start; t < range.end; ++t)
            outcomes[t] = runAccuracyTrial(
                    paperScene(numLines, aspectCase.trueAspect, firstSeed + t), aspectCase.flags);
    });
    return outcomes;
}

/// The timing pass: `trials` scenes one after the other, both methods timed around the call
/// alone. medianMs gets the median over the calls that succeeded (the accuracy pass counts
/// the failures of the same scenes).
void timeCalibrations(op::SimulationParams scene, int flags, int trials, int firstSeed,
                      double medianMs[kNumMethods])
{
    std::vector<double> ms[kNumMethods];
    for (int t = 0; t < trials; ++t)
    {
        scene.seed = firstSeed + t;
        std::vector<cv::Mat> sets;
        cv::Mat trueK, normals;
        try
        {
            op::simulateLineImages(scene, sets, trueK, normals);
        }
        catch (const cv::Exception&)
        {
            continue;
        }
        const Parameters truth = parametersOf(trueK);
        const Calibration c[kNumMethods] = {
                calibrate(sets, truth, flags | op::CALIB_CLOSED_FORM, false),
                calibrate(sets, truth, flags, true)};
        for (int m = 0; m < kNumMethods; ++m)
            if (c[m].ok())
                ms[m].push_back(c[m].milliseconds);
    }
    for (int m = 0; m < kNumMethods; ++m)
        medianMs[m] = median(ms[m]);
}

// ---- 4: outliers ------------------------------------------------------------------------

/// An arc of a random circle near the mirror: center, radius, arc angle and start drawn as
/// the header says, pointsPerLine points uniform along it, Gaussian noise sigma on each
/// coordinate.
cv::Mat impostorArc(cv::RNG& rng, const cv::Point2d& mirrorCenter,
                    const op::SimulationParams& scene)
{
    const cv::Point2d center =
            mirrorCenter + cv::Point2d(rng.uniform(-kImpostorOffset, kImpostorOffset),
                                       rng.uniform(-kImpostorOffset, kImpostorOffset));
    const double radius = rng.uniform(kImpostorMinRadius, kImpostorMaxRadius);
    double arcDegrees;  // the line images' maximum subtended angle, same truncation by redraw
    do
        arcDegrees = scene.subtendedMean + rng.gaussian(scene.subtendedStddev);
    while (arcDegrees < scene.subtendedMin || arcDegrees > scene.subtendedMax);
    const double arc = arcDegrees * CV_PI / 180;
    const double start = rng.uniform(0.0, 2 * CV_PI);

    cv::Mat points(scene.pointsPerLine, 2, CV_64F);
    for (int j = 0; j < points.rows; ++j)
    {
        const double phi = start + rng.uniform(0.0, arc);
        points.at<double>(j, 0) = center.x + radius * std::cos(phi) +
                                  rng.gaussian(scene.noiseSigma);
        points.at<double>(j, 1) = center.y + radius * std::sin(phi) +
                                  rng.gaussian(scene.noiseSigma);
    }
    return points;
}

/// One contaminated scene and the three calibrations of it.
struct OutlierTrial
{
    Calibration genuineOnly;   // (a) refined, the genuine sets alone
    Calibration robust;        // (b) CALIB_ROBUST, all sets
    Calibration contaminated;  // (c) refined, all sets
    std::vector<bool> impostor;           // per set of the contaminated scene
    std::vector<bool> indistinguishable;  // per set: an impostor that fits the true camera
    std::string sceneFailure;  // the simulation threw: no scene at all
};

OutlierTrial runOutlierTrial(const op::SimulationParams& scene)
{
    OutlierTrial t;
    std::vector<cv::Mat> sets;
    cv::Mat trueK, normals;
    try
    {
        op::simulateLineImages(scene, sets, trueK, normals);
    }
    catch (const cv::Exception& e)
    {
        t.sceneFailure = e.err;
        return t;
    }
    const Parameters truth = parametersOf(trueK);
    const cv::Point2d mirrorCenter(truth[CX], truth[CY]);

    // Which sets to replace: the first kImpostors of a random permutation. A generator of its
    // own, so the scene is the one simulateLineImages gives for this seed.
    cv::RNG rng(kImpostorSeedMask ^ static_cast<unsigned long long>(scene.seed));
    const int n = static_cast<int>(sets.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (int i = 0; i < kImpostors; ++i)
        std::swap(order[i], order[rng.uniform(i, n)]);
    t.impostor.assign(n, false);
    t.indistinguishable.assign(n, false);
    std::vector<cv::Mat> genuine;
    for (int i = 0; i < kImpostors; ++i)
        t.impostor[order[i]] = true;
    for (int i = 0; i < n; ++i)
    {
        if (!t.impostor[i])
        {
            genuine.push_back(sets[i]);
            continue;
        }
        sets[i] = impostorArc(rng, mirrorCenter, scene);
        // Could any test tell it from a line image of the true camera? Its RMS distance to
        // the best line image, against the chi-square quantile of the noise alone.
        const double rmsDistance = op::lineImageDistances(
                sets[i], op::fitLineImage(sets[i], trueK), trueK);
        t.indistinguishable[i] =
                rmsDistance <= scene.noiseSigma * std::sqrt(kChiSquare999Dof18 / sets[i].rows);
    }

    const int flags = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;
    t.genuineOnly = calibrate(genuine, truth, flags, false);
    t.robust = calibrate(sets, truth, flags | op::CALIB_ROBUST, false);
    t.contaminated = calibrate(sets, truth, flags, false);
    return t;
}

/// The errors of one method of the outlier experiment.
struct MethodStats
{
    double rmsCenter, rmsFocal, medianCenter, medianFocal;
    int failures = 0;
};

MethodStats statsOf(const std::vector<OutlierTrial>& trials, Calibration OutlierTrial::*method,
                    const std::string& label, FailureLog& log)
{
    MethodStats s;
    std::vector<double> center, focal;
    for (const OutlierTrial& t : trials)
    {
        const Calibration& c = t.*method;
        if (!t.sceneFailure.empty())
        {
            ++s.failures;
            ++log[label + ": " + omnipara_samples::withoutNumbers(t.sceneFailure)];
            continue;
        }
        logFailure(log, label, c);
        if (!c.ok())
        {
            ++s.failures;
            continue;
        }
        center.push_back(c.absError(CENTER));
        focal.push_back(c.absError(FOCAL));
    }
    s.rmsCenter = rms(center);
    s.rmsFocal = rms(focal);
    s.medianCenter = median(center);
    s.medianFocal = median(focal);
    return s;
}

// ---- Text output ------------------------------------------------------------------------

std::string formatValue(double v, int width, int decimals)
{
    return std::isfinite(v) ? cv::format("%*.*f", width, decimals, v)
                            : cv::format("%*s", width, "-");
}

std::string percent(int count, int total)
{
    return total > 0 ? cv::format("%6.2f %% (%d of %d)", 100.0 * count / total, count, total)
                     : std::string("- (none)");
}

void printProtocol(int trials)
{
    const op::SimulationParams s = paperScene(20, 1, 0);
    std::printf("omnipara_accuracy: calibrateParacatadioptric against the Cramer-Rao bound,\n"
                "  protocol of Geyer & Daniilidis 2002, section 4.1\n");
    std::printf("Scene: f = %g px, mirror center uniform in [-%g, %g]^2 px, %d points per line,\n"
                "  field of view %g deg, maximum subtended angle N(%g, %g) deg truncated to\n"
                "  [%g, %g], Gaussian noise sigma = %g px on each coordinate; skew 0 known.\n",
                s.focalLength, s.centerRange, s.centerRange, s.pointsPerLine, s.fieldOfView,
                s.subtendedMean, s.subtendedStddev, s.subtendedMin, s.subtendedMax,
                s.noiseSigma);
    std::printf("Cases: aspect known = true aspect 1, CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW;\n"
                "  aspect estimated = true aspect 1.1, CALIB_FIX_SKEW.\n");
    std::printf("Methods: closed = flags | CALIB_CLOSED_FORM; refined = flags (maximum\n"
                "  likelihood, TermCriteria(COUNT + EPS, 100, 1e-10)); bound = sqrt of the\n"
                "  Cramer-Rao bound, computeCramerRaoBound(noise-free points, true K, sigma,\n"
                "  flags), as sqrt(mean(sd_cx^2 + sd_cy^2)) for the center, sqrt(mean(sd_f^2))\n"
                "  for f, sqrt(mean(sd_a^2)) for a, the means over the trials where neither\n"
                "  closed nor refined failed.\n");
    std::printf("Trials: %d per configuration, in parallel on %d threads; trial t of\n"
                "  configuration k uses seed k*%d + t, k = 0 to 5 for 5, 10, 20 lines x aspect\n"
                "  known, estimated; k = %d, %d for %d x %d timing; k = %d for the outliers. All\n"
                "  methods of a configuration calibrate the same scenes. RMS errors are over\n"
                "  the trials where the method did not fail; failures are counted beside them.\n\n",
                trials, cv::getNumThreads(), kSeedStride, kFirstLargeConfiguration,
                kFirstLargeConfiguration + 1, kLargeLines, kLargePoints, kOutlierConfiguration);
}

void printAccuracy(const std::vector<AccuracySummary>& summaries)
{
    std::printf("1. Accuracy against the bound: RMS errors (px; a unitless)\n");
    std::printf("%-17s %-7s %10s %10s %10s %14s %14s   %s\n", "", "", "closed", "refined",
                "bound", "closed/bound", "refined/bound", "failures");
    std::printf("%-5s %-11s %-7s %10s %10s %10s %14s %14s   %s\n", "lines", "aspect", "error",
                "", "", "", "target <= 2", "target <= 1.1", "closed refined bound");
    for (const AccuracySummary& s : summaries)
    {
        const bool estimated = !(s.aspectCase->flags & op::CALIB_FIX_ASPECT_RATIO);
        for (int q = 0; q < (estimated ? kNumQuantities : ASPECT); ++q)
        {
            const int decimals = q == ASPECT ? 5 : 3;
            std::printf("%5d %-11s %-7s %s %s %s %s %s   %6d %7d %5d\n", s.numLines,
                        s.aspectCase->label, kQuantityNames[q],
                        formatValue(s.rmsError[CLOSED][q], 10, decimals).c_str(),
                        formatValue(s.rmsError[REFINED][q], 10, decimals).c_str(),
                        formatValue(s.bound[q], 10, decimals).c_str(),
                        formatValue(s.rmsError[CLOSED][q] / s.bound[q], 14, 2).c_str(),
                        formatValue(s.rmsError[REFINED][q] / s.bound[q], 14, 2).c_str(),
                        s.failures[CLOSED], s.failures[REFINED], s.boundFailures);
        }
    }
    std::printf("\n");
}

void printHonesty(const std::vector<AccuracySummary>& summaries)
{
    std::printf("2. Honesty of the reported deviations (refined, stdDeviations): z = (est - true)\n"
                "   / reported sd over the trials where the refinement succeeded. rms(z) near 1\n"
                "   is honest (above 1: the sd is too optimistic); mean(z) is the bias in sd; rsd =\n"
                "   1.4826 median(|z|), the same spread without the tails.\n");
    std::printf("%-5s %-11s %7s", "lines", "aspect", "trials");
    for (const char* name : {"f", "cx", "cy", "a"})
        std::printf(" %7s %6s %6s", (std::string(name) + " rms").c_str(), "mean", "rsd");
    std::printf("\n");
    for (const AccuracySummary& s : summaries)
    {
        std::printf("%5d %-11s %7d", s.numLines, s.aspectCase->label, s.zTrials[F]);
        for (int p = F; p <= A; ++p)
            std::printf(" %s %s %s", formatValue(s.zRms[p], 7, 3).c_str(),
                        formatValue(s.zMean[p], 6, 3).c_str(),
                        formatValue(s.zRobustSd[p], 6, 3).c_str());
        std::printf("\n");
    }
    std::printf("\n");
}

void printTiming(const std::vector<AccuracySummary>& summaries,
                 const std::vector<AccuracySummary>& large)
{
    std::printf("3. Timing: median wall time per calibrateParacatadioptric call (ms), sequential\n"
                "   pass on one thread over the first scenes of each configuration, steady_clock\n"
                "   around the call alone (refined with stdDeviations). Indicative only: the\n"
                "   Google Benchmark in perf/ is the reference.\n");
    std::printf("%-14s %-11s %7s %10s %10s\n", "lines x points", "aspect", "trials", "closed",
                "refined");
    for (const std::vector<AccuracySummary>* group : {&summaries, &large})
        for (const AccuracySummary& s : *group)
        {
            const int points = group == &large ? kLargePoints : 20;
            std::printf("%-14s %-11s %7d %s %s\n",
                        cv::format("%d x %d", s.numLines, points).c_str(), s.aspectCase->label,
                        s.timedTrials, formatValue(s.medianMs[CLOSED], 10, 3).c_str(),
                        formatValue(s.medianMs[REFINED], 10, 3).c_str());
        }
    std::printf("\n");
}

void printOutliers(const std::vector<OutlierTrial>& trials, FailureLog& log)
{
    const char* const labels[] = {"(a) refined, the 14 genuine sets only",
                                  "(b) CALIB_ROBUST, 20 sets with 6 impostors",
                                  "(c) refined, 20 sets with 6 impostors"};
    Calibration OutlierTrial::*const methods[] = {
            &OutlierTrial::genuineOnly, &OutlierTrial::robust, &OutlierTrial::contaminated};
    MethodStats stats[3];
    for (int i = 0; i < 3; ++i)
        stats[i] = statsOf(trials, methods[i], cv::format("outliers %.3s", labels[i]), log);

    int impostors = 0, flagged = 0, genuine = 0, rejected = 0;
    int indistinguishable = 0, impostorsSeen = 0;
    int distinguishable = 0, flaggedDistinguishable = 0;
    int indistinguishableSeen = 0, flaggedIndistinguishable = 0;
    for (const OutlierTrial& t : trials)
    {
        if (!t.sceneFailure.empty())
            continue;
        for (size_t i = 0; i < t.impostor.size(); ++i)
            if (t.impostor[i])
            {
                ++impostorsSeen;
                indistinguishable += t.indistinguishable[i];
            }
        if (!t.robust.ok())
            continue;
        CV_Assert(t.robust.inlierMask.total() == t.impostor.size());
        for (size_t i = 0; i < t.impostor.size(); ++i)
        {
            const bool out = t.robust.inlierMask.at<uchar>(static_cast<int>(i)) == 0;
            if (t.impostor[i])
            {
                ++impostors;
                flagged += out;
                if (t.indistinguishable[i])
                {
                    ++indistinguishableSeen;
                    flaggedIndistinguishable += out;
                }
                else
                {
                    ++distinguishable;
                    flaggedDistinguishable += out;
                }
            }
            else
            {
                ++genuine;
                rejected += out;
            }
        }
    }

    std::printf("4. Outliers: %d lines, aspect known, %d of them (chosen at random per trial)\n"
                "   replaced by arcs of random circles: center = true mirror center + U[-%g,\n"
                "   %g]^2 px, radius U[%g, %g] px, arc N(90, 28) deg truncated to [45, 180],\n"
                "   start uniform, 20 points uniform along it, noise sigma. Impostors drawn\n"
                "   with cv::RNG(0x%llx ^ seed).\n",
                kOutlierLines, kImpostors, kImpostorOffset, kImpostorOffset, kImpostorMinRadius,
                kImpostorMaxRadius, kImpostorSeedMask);
    std::printf("%-44s %10s %10s %10s %10s\n", "", "center", "f", "center", "f");
    std::printf("%-44s %10s %10s %10s %10s %9s\n", "method", "rms", "rms", "median", "median",
                "failures");
    for (int i = 0; i < 3; ++i)
        std::printf("%-44s %s %s %s %s %9d\n", labels[i],
                    formatValue(stats[i].rmsCenter, 10, 3).c_str(),
                    formatValue(stats[i].rmsFocal, 10, 3).c_str(),
                    formatValue(stats[i].medianCenter, 10, 3).c_str(),
                    formatValue(stats[i].medianFocal, 10, 3).c_str(), stats[i].failures);
    std::printf("%-44s %s %s\n", "ratio (b)/(a) of the rms, target <= 1.2",
                formatValue(stats[1].rmsCenter / stats[0].rmsCenter, 10, 3).c_str(),
                formatValue(stats[1].rmsFocal / stats[0].rmsFocal, 10, 3).c_str());
    std::printf("Impostors flagged by (b) (inlierMask 0), target >= 95 %%: %s\n",
                percent(flagged, impostors).c_str());
    std::printf("Genuine sets wrongly rejected by (b):                %s\n",
                percent(rejected, genuine).c_str());
    std::printf("Diagnostic: impostors indistinguishable from a line image of the TRUE camera\n"
                "  (rms distance to fitLineImage(points, true K) <= sigma sqrt(%.2f / 20), the\n"
                "  99.9 %% chi-square quantile with 18 dof): %s\n",
                kChiSquare999Dof18, percent(indistinguishable, impostorsSeen).c_str());
    std::printf("  flagged among the distinguishable impostors:   %s\n",
                percent(flaggedDistinguishable, distinguishable).c_str());
    std::printf("  flagged among the indistinguishable impostors: %s\n\n",
                percent(flaggedIndistinguishable, indistinguishableSeen).c_str());
}

// ---- Command line -----------------------------------------------------------------------

int run(const cv::CommandLineParser& parser)
{
    const int trials = parser.get<int>("trials");
    if (!parser.check())
        throw std::runtime_error("malformed option value (see --help)");
    if (trials < 1 || trials > kMaxTrials)
        throw std::runtime_error(cv::format("--trials must be in [1, %d], got %d", kMaxTrials,
                                            trials));
    if (parser.has("distortion"))
    {
        omnipara_samples::distortion_study::run(trials);
        return 0;
    }

    const int64 start = cv::getTickCount();
    printProtocol(trials);
    FailureLog failures;

    // 1 and 2: the parallel pass.
    std::vector<AccuracySummary> summaries;
    int configuration = 0;
    for (int numLines : kLineCounts)
        for (const AspectCase& aspectCase : kCases)
        {
            const int firstSeed = configuration++ * kSeedStride;
            summaries.push_back(summarise(
                    runAccuracyTrials(numLines, aspectCase, trials, firstSeed), numLines,
                    aspectCase, failures));
        }

    // 3: the sequential pass, on one thread so that the calls do not compete for the cores.
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    configuration = 0;
    for (AccuracySummary& s : summaries)
    {
        s.timedTrials = std::min(trials, kTimingTrials);
        timeCalibrations(paperScene(s.numLines, s.aspectCase->trueAspect, 0),
                         s.aspectCase->flags, s.timedTrials, configuration++ * kSeedStride,
                         s.medianMs);
    }
    std::vector<AccuracySummary> large;
    for (int c = 0; c < kNumCases; ++c)
    {
        AccuracySummary s;
        s.numLines = kLargeLines;
        s.aspectCase = &kCases[c];
        s.timedTrials = std::min(trials, kLargeTimingTrials);
        op::SimulationParams scene = paperScene(kLargeLines, kCases[c].trueAspect, 0);
        scene.pointsPerLine = kLargePoints;
        timeCalibrations(scene, kCases[c].flags, s.timedTrials,
                         (kFirstLargeConfiguration + c) * kSeedStride, s.medianMs);
        large.push_back(s);
    }
    cv::setNumThreads(threads);

    // 4: outliers, in parallel.
    std::vector<OutlierTrial> outliers(trials);
    cv::parallel_for_(cv::Range(0, trials), [&](const cv::Range& range) {
        for (int t = range.start; t < range.end; ++t)
            outliers[t] = runOutlierTrial(
                    paperScene(kOutlierLines, 1, kOutlierConfiguration * kSeedStride + t));
    });

    printAccuracy(summaries);
    printHonesty(summaries);
    printTiming(summaries, large);
    printOutliers(outliers, failures);
    omnipara_samples::printFailures(failures);
    std::printf("Run time: %.1f s with %d threads\n",
                (cv::getTickCount() - start) / cv::getTickFrequency(), threads);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_accuracy", kKeys, run);
}
