// omnipara_rectify_noise: the noise study of the plane's orientation (section 3.2). For each
// pixel noise level, simulated planes with two sets of parallel lines: the RMS angle between
// the estimated and the true normal, for the paper's closed form and for the
// maximum-likelihood refinement, against the refinement's predicted standard deviation.
//
//   omnipara_rectify_noise [--trials=200] [--lines=6] [--points=30] [--focal=150]
//
// Each trial draws a plane tilted 0 to 40 degrees from facing the mirror axis, at a random
// azimuth, two directions on it 50 to 130 degrees apart, `lines` parallel lines of each
// 0.5 m apart at 1.5 m from the viewpoint, `points` points on each within the camera's 180
// degrees, and Gaussian noise on the pixels. Trial t of noise level k uses seed k * 1e6 + t.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

#include "../sample_utils.hpp"

namespace {

namespace op = cv::omnipara;

const char* const kKeys =
        "{help h usage ? |     | print this message }"
        "{trials         | 200 | trials per noise level }"
        "{lines          | 6   | lines in each set }"
        "{points         | 30  | points on each line }"
        "{focal          | 150 | focal length f in pixels (640x480 image) }";

struct Trial
{
    cv::Matx33d K;
    cv::Vec3d N;
    std::vector<cv::Mat> lines;
    std::vector<int> groups;
};

Trial simulate(cv::RNG& rng, int linesPerSet, int points, double focal, double sigma)
{
    Trial t;
    t.K = op::composeCameraMatrix(focal, cv::Point2d(319.5, 239.5));
    const double tilt = rng.uniform(0.0, 40.0) * CV_PI / 180, az = rng.uniform(0.0, 2 * CV_PI);
    t.N = -cv::Vec3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt));
    const cv::Vec3d e1 = cv::normalize(cv::Vec3d(1, 0, 0) - t.N[0] * t.N);
    const cv::Vec3d e2 = t.N.cross(e1);
    const double a = rng.uniform(0.0, CV_PI);
    const double between = rng.uniform(50.0, 130.0) * CV_PI / 180;
    const double d = 1.5, reach = 6;
    for (int s = 0; s < 2; ++s)
    {
        const double phi = a + s * between;
        const cv::Vec3d u = std::cos(phi) * e1 + std::sin(phi) * e2;
        const cv::Vec3d w = t.N.cross(u);
        const double shift = rng.uniform(0.0, 0.5);
        for (int k = 0; k < linesPerSet; ++k)
        {
            const cv::Vec3d base = -d * t.N + (shift + 0.5 * (k - linesPerSet / 2)) * w;
            std::vector<cv::Vec3d> X;
            for (int i = 0; i < points; ++i)
            {
                const cv::Vec3d p = base + (-reach + 2 * reach * i / (points - 1)) * u;
                if (p[2] > 0.05 * cv::norm(p))
                    X.push_back(p);
            }
            if (X.size() < 5)
                continue;
            cv::Mat pixels;
            op::projectPoints(X, pixels, t.K);
            pixels = pixels.reshape(1, static_cast<int>(X.size())).clone();
            cv::Mat noise(pixels.size(), CV_64F);
            rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
            t.lines.push_back(pixels + noise);
            t.groups.push_back(s);
        }
    }
    return t;
}

/// The angle in degrees between a normal that estimatePlaneOrientation gives (in the scene
/// frame) and the true one of the simulation (in the camera frame, where the lines were
/// projected): the scene frame is the camera frame with y reversed.
double angle(const cv::Mat& n, const cv::Vec3d& cameraTruth)
{
    const cv::Vec3d v(n.reshape(1, 3));
    const cv::Vec3d truth(cameraTruth[0], -cameraTruth[1], cameraTruth[2]);
    return std::acos(std::max(-1.0, std::min(1.0, v.dot(truth)))) * 180 / CV_PI;
}

int run(const cv::CommandLineParser& parser)
{
    const int trials = parser.get<int>("trials");
    const int linesPerSet = parser.get<int>("lines");
    const int points = parser.get<int>("points");
    const double focal = parser.get<double>("focal");
    if (trials < 1 || trials > omnipara_samples::kMaxTrials)
        throw std::runtime_error("--trials must be in [1, 1000000]");
    if (linesPerSet < 2 || points < 5 || !(focal > 0))
        throw std::runtime_error("--lines must be >= 2, --points >= 5, --focal > 0");

    std::printf("Plane orientation from two sets of %d parallel lines (%d points each, f = %g), "
                "%d trials per noise level\n", linesPerSet, points, focal, trials);
    std::printf("angles in degrees: RMS error of the closed form (paper, section 3.2) and of the "
                "maximum likelihood, the ML's predicted RMS (root mean of its reported "
                "variances), their ratio, and how often the ML error exceeds 2 and 3 predicted "
                "sigmas of a 2-D Gaussian (expected 13.5 %% and 1.1 %%)\n\n");
    std::printf("%8s %12s %12s %12s %8s %8s %8s %6s\n", "noise px", "closed form", "ML",
                "ML predicted", "ratio", ">2 sig", ">3 sig", "fails");
    const double levels[] = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0};
    omnipara_samples::FailureLog failures;
    for (int k = 0; k < 6; ++k)
    {
        std::vector<double> closedErr, mlErr, predicted;
        int over2 = 0, over3 = 0, failed = 0;
        for (int t = 0; t < trials; ++t)
        {
            cv::RNG rng(static_cast<uint64>(k) * omnipara_samples::kSeedStride + t);
            const Trial trial = simulate(rng, linesPerSet, points, focal, levels[k]);
            try
            {
                cv::Mat closed, ml, sd;
                op::estimatePlaneOrientation(trial.lines, trial.groups, trial.K, closed,
                                             cv::noArray(), cv::noArray(), cv::noArray(),
                                             op::PLANE_CLOSED_FORM);
                op::estimatePlaneOrientation(trial.lines, trial.groups, trial.K, ml, sd);
                closedErr.push_back(angle(closed, trial.N));
                mlErr.push_back(angle(ml, trial.N));
                const double p = cv::norm(sd) * 180 / CV_PI;
                predicted.push_back(p);
                // Per-trial sigma of one axis of the 2-D error: p / sqrt(2).
                const double s1 = p / std::sqrt(2.0);
                over2 += mlErr.back() > 2 * s1 ? 1 : 0;
                over3 += mlErr.back() > 3 * s1 ? 1 : 0;
            }
            catch (const cv::Exception& e)
            {
                ++failed;
                ++failures[omnipara_samples::withoutNumbers(e.err)];
            }
        }
        const double n = static_cast<double>(mlErr.size());
        std::printf("%8.2f %12.5f %12.5f %12.5f %8.3f %7.1f%% %7.1f%% %6d\n", levels[k],
                    omnipara_samples::rms(closedErr), omnipara_samples::rms(mlErr),
                    omnipara_samples::rms(predicted),
                    omnipara_samples::rms(mlErr) / omnipara_samples::rms(predicted),
                    100 * over2 / n, 100 * over3 / n, failed);
    }
    std::printf("\n");
    omnipara_samples::printFailures(failures);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_rectify_noise", kKeys, run);
}
