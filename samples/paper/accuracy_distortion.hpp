// omnipara_accuracy --distortion: the calibration of a real device, with xi and lens
// distortion, on simulated scenes of long line images in the annulus a real picture shows
// (opencv2/omnipara/detail/annulus_scene.hpp) and on the paper's protocol with distortion
// added:
//   1. identifiability: the Cramer-Rao bound of every combination of free parameters and the
//      correlations that decide whether line images separate them;
//   2. Monte Carlo at sigma = 1 px: the RMS error of every estimated parameter against its
//      bound, and against the deviations the calibration reports;
//   3. the bias of the ideal model's calibration on the same distorted scenes.
#ifndef OMNIPARA_SAMPLES_ACCURACY_DISTORTION_HPP
#define OMNIPARA_SAMPLES_ACCURACY_DISTORTION_HPP

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/omnipara/detail/annulus_scene.hpp>

namespace omnipara_samples {
namespace distortion_study {

namespace op = cv::omnipara;
using namespace cv::omnipara::detail;  // AnnulusParams, AnnulusScene, annulusScene, parametersOf

const int kKnown = op::CALIB_FIX_ASPECT_RATIO | op::CALIB_FIX_SKEW;
const char* const kNames[10] = {"f", "cx", "cy", "a", "beta", "xi", "k1", "k2", "p1", "p2"};
const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);
/// Seeds of this study: kSeedBase + configuration * 100000 + trial.
const int kSeedBase = 20000000;

using Params10 = cv::Vec<double, 10>;

/// The free parameters of a flag combination (f, cx, cy always).
inline std::vector<int> freeOf(int flags)
{
    std::vector<int> idx = {0, 1, 2};
    if (!(flags & op::CALIB_FIX_ASPECT_RATIO)) idx.push_back(3);
    if (!(flags & op::CALIB_FIX_SKEW)) idx.push_back(4);
    if (flags & op::CALIB_ESTIMATE_XI) idx.push_back(5);
    if (flags & op::CALIB_RADIAL_DISTORTION) { idx.push_back(6); idx.push_back(7); }
    if (flags & op::CALIB_TANGENTIAL_DISTORTION) { idx.push_back(8); idx.push_back(9); }
    return idx;
}

inline double medianOf(std::vector<double> v)
{
    if (v.empty())
        return std::nan("");
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

struct Combination
{
    const char* label;
    int flags;
    double xi;          ///< true camera
    cv::Vec4d distortion;
};

/// 1. The bound's deviations (median over scenes) and the correlations that matter.
inline void printIdentifiability(const char* sceneLabel, const std::vector<Combination>& combos,
                                 int scenes, double sigma,
                                 const std::function<AnnulusScene(const Combination&, int)>& make)
{
    std::printf("\n%s, sigma = %.2g px: Cramer-Rao bound, median over %d scenes\n", sceneLabel,
                sigma, scenes);
    std::printf("%-26s %7s %6s %6s %8s %8s %8s %8s %8s | %7s %7s %7s %7s %9s\n", "free",
                "f px", "cx px", "cy px", "xi", "k1", "k2", "p1", "p2", "r(f,k1)", "r(f,xi)",
                "r(xi,k1)", "r(k1,k2)", "max|r(p,c)|");
    for (const Combination& c : combos)
    {
        std::vector<double> sd[10], rfk, rfx, rxk, rkk, rpc;
        int singular = 0;
        std::string message;
        for (int s = 0; s < scenes; ++s)
        {
            const AnnulusScene scene = make(c, s);
            cv::Mat dev, cov;
            try
            {
                op::computeCramerRaoBound(scene.clean, scene.K, scene.distortion, scene.xi, sigma,
                                          c.flags, dev, cov);
            }
            catch (const cv::Exception& e)
            {
                ++singular;
                message = e.err;
                continue;
            }
            for (int k = 0; k < 10; ++k)
                sd[k].push_back(dev.at<double>(k));
            auto r = [&](int a, int b) {
                const double da = dev.at<double>(a), db = dev.at<double>(b);
                return da > 0 && db > 0 ? cov.at<double>(a, b) / (da * db) : std::nan("");
            };
            rfk.push_back(r(0, 6));
            rfx.push_back(r(0, 5));
            rxk.push_back(r(5, 6));
            rkk.push_back(r(6, 7));
            double m = std::nan("");
            for (int p : {8, 9})
                for (int q : {1, 2})
                    if (std::isfinite(r(p, q)))
                        m = std::isfinite(m) ? std::max(m, std::abs(r(p, q))) : std::abs(r(p, q));
            rpc.push_back(m);
        }
        if (singular == scenes)
        {
            std::printf("%-26s singular on every scene: %s\n", c.label, message.c_str());
            continue;
        }
        std::printf("%-26s", c.label);
        std::printf(" %7.3f %6.3f %6.3f", medianOf(sd[0]), medianOf(sd[1]), medianOf(sd[2]));
        for (int k = 5; k < 10; ++k)
        {
            const double v = medianOf(sd[k]);
            if (v > 0)
                std::printf(" %8.2g", v);
            else
                std::printf(" %8s", "-");
        }
        std::printf(" |");
        for (const std::vector<double>* v : {&rfk, &rfx, &rxk, &rkk})
        {
            std::vector<double> finite;
            for (double x : *v)
                if (std::isfinite(x))
                    finite.push_back(x);
            if (finite.empty())
                std::printf(" %7s", "-");
            else
                std::printf(" %+7.3f", medianOf(finite));
        }
        std::vector<double> finite;
        for (double x : rpc)
            if (std::isfinite(x))
                finite.push_back(x);
        if (finite.empty())
            std::printf(" %9s", "-");
        else
            std::printf(" %9.3f", medianOf(finite));
        if (singular)
            std::printf("  (%d singular)", singular);
        std::printf("\n");
    }
}

/// 2. One Monte-Carlo configuration: per estimated parameter, the RMS over trials of
/// z = error / bound sd (the scene's own bound), RMS error / RMS bound, and the RMS of
/// error / reported sd.
struct MonteCarlo
{
    double rmsZ[10] = {}, rmsError[10] = {}, rmsBound[10] = {}, rmsHonest[10] = {};
    int trials = 0, failures = 0;
    double meanMs = 0;
};

inline MonteCarlo runMonteCarlo(const AnnulusParams& base, int flags, int trials, int firstSeed)
{
    struct Trial
    {
        bool ok = false;
        Params10 error, bound, reported;
        double ms = 0;
    };
    std::vector<Trial> out(trials);
    cv::parallel_for_(cv::Range(0, trials), [&](const cv::Range& range) {
        for (int t = range.start; t < range.end; ++t)
        {
            AnnulusParams p = base;
            p.seed = firstSeed + t;
            const AnnulusScene s = annulusScene(p);
            try
            {
                cv::Mat boundSd, sd, D;
                op::computeCramerRaoBound(s.clean, s.K, s.distortion, s.xi, p.sigma, flags, boundSd);
                cv::Matx33d K;
                double xi = 1;
                const int64 start = cv::getTickCount();
                op::calibrateParacatadioptric(s.noisy, K, D, xi, flags, kCriteria, sd);
                out[t].ms = (cv::getTickCount() - start) * 1000.0 / cv::getTickFrequency();
                out[t].error = parametersOf(K, D, xi) - parametersOf(s.K, cv::Mat(s.distortion), s.xi);
                out[t].bound = Params10(boundSd.ptr<double>());
                out[t].reported = Params10(sd.ptr<double>());
                out[t].ok = true;
            }
            catch (const cv::Exception&)
            {
            }
        }
    });
    MonteCarlo mc;
    for (const Trial& t : out)
    {
        if (!t.ok)
        {
            ++mc.failures;
            continue;
        }
        ++mc.trials;
        mc.meanMs += t.ms;
        for (int k : freeOf(flags))
        {
            mc.rmsZ[k] += std::pow(t.error[k] / t.bound[k], 2);
            mc.rmsError[k] += t.error[k] * t.error[k];
            mc.rmsBound[k] += t.bound[k] * t.bound[k];
            mc.rmsHonest[k] += std::pow(t.error[k] / t.reported[k], 2);
        }
    }
    for (int k = 0; k < 10; ++k)
    {
        mc.rmsZ[k] = std::sqrt(mc.rmsZ[k] / mc.trials);
        mc.rmsError[k] = std::sqrt(mc.rmsError[k] / mc.trials);
        mc.rmsBound[k] = std::sqrt(mc.rmsBound[k] / mc.trials);
        mc.rmsHonest[k] = std::sqrt(mc.rmsHonest[k] / mc.trials);
    }
    mc.meanMs /= std::max(1, mc.trials);
    return mc;
}

inline void printMonteCarlo(const char* label, int flags, const MonteCarlo& mc)
{
    std::printf("\n%s: %d trials (%d failed), %.1f ms a calibration (parallel)\n", label,
                mc.trials, mc.failures, mc.meanMs);
    std::printf("%-5s %12s %12s %10s %12s %14s\n", "param", "RMS error", "RMS bound",
                "ratio", "RMS(z bound)", "RMS(z reported)");
    for (int k : freeOf(flags))
        std::printf("%-5s %12.4g %12.4g %10.3f %12.3f %14.3f\n", kNames[k], mc.rmsError[k],
                    mc.rmsBound[k], mc.rmsError[k] / mc.rmsBound[k], mc.rmsZ[k], mc.rmsHonest[k]);
}

/// 3. The ideal model on distorted scenes: mean and RMS errors, and the RMS residual beside
/// that of the distortion model.
inline void printIdealBias(const AnnulusParams& base, int trials, int firstSeed)
{
    struct Trial
    {
        bool ok = false;
        double df = 0, dcx = 0, dcy = 0, rmsIdeal = 0, rmsFull = 0;
    };
    std::vector<Trial> out(trials);
    cv::parallel_for_(cv::Range(0, trials), [&](const cv::Range& range) {
        for (int t = range.start; t < range.end; ++t)
        {
            AnnulusParams p = base;
            p.seed = firstSeed + t;
            const AnnulusScene s = annulusScene(p);
            try
            {
                cv::Matx33d K, K2;
                cv::Mat D;
                double xi = 1;
                out[t].rmsIdeal = op::calibrateParacatadioptric(s.noisy, K, kKnown, kCriteria);
                out[t].rmsFull = op::calibrateParacatadioptric(
                        s.noisy, K2, D, xi,
                        kKnown | op::CALIB_RADIAL_DISTORTION | op::CALIB_TANGENTIAL_DISTORTION,
                        kCriteria);
                const Params10 e = parametersOf(K, cv::Mat(), 1) - parametersOf(s.K, cv::Mat(), 1);
                out[t].df = e[0];
                out[t].dcx = e[1];
                out[t].dcy = e[2];
                out[t].ok = true;
            }
            catch (const cv::Exception&)
            {
            }
        }
    });
    double sf = 0, sf2 = 0, scx = 0, scy = 0, sc2 = 0, ri = 0, rf = 0;
    int n = 0;
    for (const Trial& t : out)
        if (t.ok)
        {
            ++n;
            sf += t.df;
            sf2 += t.df * t.df;
            scx += t.dcx;
            scy += t.dcy;
            sc2 += t.dcx * t.dcx + t.dcy * t.dcy;
            ri += t.rmsIdeal;
            rf += t.rmsFull;
        }
    std::printf("\nIdeal model on distorted scenes (D = %g %g %g %g, sigma = %.2g px, f = %g): "
                "%d trials\n", base.distortion[0], base.distortion[1], base.distortion[2],
                base.distortion[3], base.sigma, base.f, n);
    std::printf("  f: mean error %+.3f px (%+.2f %%), RMS %.3f px\n", sf / n, 100 * sf / n / base.f,
                std::sqrt(sf2 / n));
    std::printf("  center: mean error (%+.3f, %+.3f) px, RMS distance %.3f px\n", scx / n, scy / n,
                std::sqrt(sc2 / n));
    std::printf("  RMS of the points to their line images: ideal model %.4f px, with the "
                "distortion estimated %.4f px\n", ri / n, rf / n);
}

/// The whole study; `trials` Monte-Carlo trials per configuration.
inline void run(int trials)
{
    const int64 start = cv::getTickCount();
    AnnulusParams device;  // 20 lines of 40 points, 25 to 98 degrees, f = 200, k1 = -0.06
    std::printf("Real-device scenes: %d lines of %d points, %g to %g degrees off the axis, arcs "
                "of %g to %g degrees, f = %g, center (%g, %g)\n",
                device.lines, device.pointsPerLine, device.minAngle, device.maxAngle,
                device.minArc, device.maxArc, device.f, device.center.x, device.center.y);
    const cv::Vec4d k1Only(-0.06, 0, 0, 0), full(-0.06, 0.005, 0.001, -0.0007), none(0, 0, 0, 0);
    const int R = op::CALIB_RADIAL_DISTORTION, T = op::CALIB_TANGENTIAL_DISTORTION,
              X = op::CALIB_ESTIMATE_XI;
    const std::vector<Combination> combos = {
            {"f, c (D known)", kKnown, 1, full},
            {"f, c, k1, k2", kKnown | R, 1, full},
            {"f, c, p1, p2", kKnown | T, 1, full},
            {"f, c, k1, k2, p1, p2", kKnown | R | T, 1, full},
            {"+ a, beta (full)", R | T, 1, full},
            {"f, c, xi (xi = 1, D = 0)", kKnown | X, 1, none},
            {"f, c, xi (xi = 0.9)", kKnown | X, 0.9, none},
            {"f, c, xi, p1, p2 (0.9)", kKnown | X | T, 0.9, full},
            {"f, c, xi, k1, k2 (1, 0)", kKnown | X | R, 1, none},
            {"f, c, xi, k1, k2 (0.9)", kKnown | X | R, 0.9, full},
    };
    const int scenes = 50;
    for (double sigma : {0.3, 1.0})
        printIdentifiability("Real-device scenes", combos, scenes, sigma,
                             [&](const Combination& c, int s) {
                                 AnnulusParams p = device;
                                 p.xi = c.xi;
                                 p.distortion = c.distortion;
                                 p.sigma = 0;
                                 p.seed = kSeedBase + s;
                                 return annulusScene(p);
                             });
    // The paper's protocol (20 lines of 20 points, f = 120, 180 degrees) with distortion.
    printIdentifiability("Paper's protocol", combos, scenes, 1.0, [&](const Combination& c, int s) {
        op::SimulationParams sp;
        sp.seed = kSeedBase + s;
        sp.xi = c.xi;
        sp.distortion = c.distortion;
        std::vector<cv::Mat> noisy;
        cv::Mat K, normals;
        AnnulusScene scene;
        op::simulateLineImages(sp, noisy, K, normals, scene.clean);
        scene.K = cv::Matx33d(K);
        scene.xi = c.xi;
        scene.distortion = c.distortion;
        return scene;
    });

    AnnulusParams noisy = device;
    noisy.sigma = 1.0;
    noisy.distortion = full;
    printMonteCarlo("Monte Carlo, sigma = 1 px, f, c, k1, k2, p1, p2 free", kKnown | R | T,
                    runMonteCarlo(noisy, kKnown | R | T, trials, kSeedBase + 100000));
    printMonteCarlo("Monte Carlo, sigma = 1 px, f, c, k1, k2 free", kKnown | R,
                    runMonteCarlo(noisy, kKnown | R, trials, kSeedBase + 200000));
    // At 1 px and 40 points a line f, k1 and k2 lie above the bound: the likelihood is not yet
    // quadratic along the valley of f and k1 over the errors' range. With lines as dense as
    // the line images of a real picture (one point a pixel along an arc: 60 to 500) the
    // information grows and the estimate reaches the bound.
    AnnulusParams dense = noisy;
    dense.pointsPerLine = 160;
    printMonteCarlo("Monte Carlo, sigma = 1 px, 160 points a line, f, c, k1, k2, p1, p2 free",
                    kKnown | R | T, runMonteCarlo(dense, kKnown | R | T, trials, kSeedBase + 500000));
    // xi with the radial distortion is not determined (section 1): the cameras with a free xi
    // have no radial distortion, or a known one.
    AnnulusParams withXi = noisy;
    withXi.xi = 0.9;
    withXi.distortion = cv::Vec4d(0, 0, 0, 0);
    printMonteCarlo("Monte Carlo, sigma = 1 px, xi = 0.9, f, c, xi free", kKnown | X,
                    runMonteCarlo(withXi, kKnown | X, trials, kSeedBase + 250000));
    withXi.distortion = cv::Vec4d(0, 0, 0.001, -0.0007);
    printMonteCarlo("Monte Carlo, sigma = 1 px, xi = 0.9, f, c, xi, p1, p2 free", kKnown | X | T,
                    runMonteCarlo(withXi, kKnown | X | T, trials, kSeedBase + 300000));

    for (double sigma : {0.3, 1.0})
    {
        AnnulusParams biased = device;
        biased.distortion = k1Only;
        biased.sigma = sigma;
        printIdealBias(biased, trials, kSeedBase + 400000);
    }
    std::printf("\nRun time: %.1f s with %d threads\n",
                (cv::getTickCount() - start) / cv::getTickFrequency(), cv::getNumThreads());
}

}  // namespace distortion_study
}  // namespace omnipara_samples

#endif  // OMNIPARA_SAMPLES_ACCURACY_DISTORTION_HPP
