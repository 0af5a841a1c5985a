// omnipara_simulate: writes a scene of simulated line images (section 4.1 of the paper).
//
//   omnipara_simulate --output=lines.yml [--lines=20] [--points-per-line=20] [--noise=1]
//                     [--fov=180] [--aspect=1] [--skew=0] [--seed=0]
//
// The file holds `lines` (the noisy points, one Nx2 matrix per line image, the input of
// omnipara_calibrate), `true_camera_matrix` and `true_normals`.
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

#include "../sample_utils.hpp"

namespace {

const char* const kKeys =
        "{help h usage ? |     | print this message }"
        "{output         |     | points file to write (YAML, JSON or XML) }"
        "{lines          | 20  | number of line images }"
        "{points-per-line| 20  | points on each line image }"
        "{noise          | 1   | standard deviation of the pixel noise }"
        "{fov            | 180 | field of view in degrees }"
        "{focal          | 120 | focal length f in pixels }"
        "{aspect         | 1   | aspect ratio of the true camera }"
        "{skew           | 0   | skew of the true camera }"
        "{seed           | 0   | random seed }";

int run(const cv::CommandLineParser& parser)
{
    const std::string outputPath = parser.get<std::string>("output");
    if (outputPath.empty())
        throw std::runtime_error("--output is required (see --help)");
    cv::omnipara::SimulationParams params;
    params.numLines = parser.get<int>("lines");
    params.pointsPerLine = parser.get<int>("points-per-line");
    params.noiseSigma = parser.get<double>("noise");
    params.fieldOfView = parser.get<double>("fov");
    params.focalLength = parser.get<double>("focal");
    params.aspectRatio = parser.get<double>("aspect");
    params.skew = parser.get<double>("skew");
    params.seed = parser.get<int>("seed");
    if (!parser.check())
        throw std::runtime_error("malformed option value (see --help)");

    std::vector<cv::Mat> lines;
    cv::Mat K, normals;
    cv::omnipara::simulateLineImages(params, lines, K, normals);

    // In memory, then written whole: a failed write leaves what was at outputPath untouched.
    cv::FileStorage fs = omnipara_samples::memoryStorageFor(outputPath);
    fs << "lines" << "[";
    for (const cv::Mat& m : lines)
        fs << m;
    fs << "]";
    fs << "true_camera_matrix" << K << "true_normals" << normals;
    fs << "noise_sigma" << params.noiseSigma << "field_of_view" << params.fieldOfView;
    fs << "seed" << params.seed;
    omnipara_samples::writeFileReplacing(outputPath, fs.releaseAndGetString());
    std::printf("%d line images of %d points written to %s\n", params.numLines,
                params.pointsPerLine, outputPath.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_simulate", kKeys, run);
}
