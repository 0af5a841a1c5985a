// omnipara_render: renders a scene through a simulated paracatadioptric device (Embree), and
// writes the image (OpenImageIO) or a video, with its ground truth.
//
//   omnipara_render --scene=room|ceiling|grid|checkerboard|corridor [--pose=N|rx,ry,rz,x,y,z]
//                   [--f=150] [--center=X,Y] [--aspect=1] [--skew=0] [--fov=180]
//                   [--size=640x480] [--spp=16] [--noise=PHOTONS[,READ]] [--blur=R]
//                   [--vignetting=V] [--jpeg=Q] [--distortion=k1,k2,p1,p2] ...
//                   --output=IMAGE [--ground-truth=FILE.yml] [--video=FRAMES]
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <omnipara/renderer.hpp>

#include "sample_utils.hpp"

namespace {

namespace r = cv::omnipara::render;

const char* const kKeys =
        "{help h usage ? |         | print this message }"
        "{scene          | room    | ceiling, room, grid, checkerboard or corridor }"
        "{pose           | 0       | a preset of the scene (0, 1, ...), or rx,ry,rz,x,y,z: the camera's "
        "rotation vector in degrees (camera to world) and position in meters }"
        "{size           | 640x480 | image size WxH }"
        "{f              | 150     | combined focal length in pixels }"
        "{center         |         | mirror center X,Y in pixels (default: the image center) }"
        "{aspect         | 1       | aspect ratio }"
        "{skew           | 0       | skew }"
        "{fov            | 180     | field of view in degrees (up to 270) }"
        "{lens-disc      | 8       | half-angle in degrees of the camera's own lens seen in the mirror (0: none) }"
        "{spp            | 16      | samples per pixel, a square (stratified n x n) }"
        "{seed           | 0       | seed of the sampling and of the noise }"
        "{noise          |         | sensor noise PHOTONS[,READ]: photons at radiance 1 (Poisson) and read noise in photons }"
        "{blur           | 0       | defocus blur: radius in pixels of the disc kernel }"
        "{vignetting     | 0       | relative loss of brightness at the rim, in [0, 1] }"
        "{jpeg           |         | JPEG quality 1-100 of a .jpg output (default 95) }"
        "{distortion     | 0,0,0,0 | lens distortion k1,k2,p1,p2 (cv::omnidir, xi = 1) }"
        "{mirror-focal   | 0.01    | focal length of the paraboloid in meters }"
        "{mirror-tilt    | 0       | non-central: tilt of the mirror against the lens axis, degrees }"
        "{mirror-shift   | 0,0,0   | non-central: shift of the mirror's focus, meters }"
        "{lens-distance  | 0       | non-central: distance of a perspective lens from the focus in meters (0: telecentric) }"
        "{bit-depth      | 8       | bits of a .png output: 8 or 16 }"
        "{gray           |         | write one grey channel instead of RGB }"
        "{output         |         | image to write (.png, .jpg, .exr), or with --video a .avi }"
        "{ground-truth   |         | ground-truth file to write (YAML; .yml.gz compresses) }"
        "{spacing        | 1       | pixels between the ground-truth points of an edge }"
        "{video          | 0       | frames of a video along the scene's camera path (room, corridor) }"
        "{fps            | 10      | frames per second of the video }";

std::vector<double> numbers(const std::string& text, char separator, size_t count,
                            const std::string& option)
{
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, separator))
    {
        size_t used = 0;
        double value = 0;
        try
        {
            value = std::stod(item, &used);
        }
        catch (const std::exception&)
        {
            used = 0;
        }
        if (used == 0 || used != item.size())
            throw std::runtime_error("--" + option + ": '" + item + "' is not a number");
        values.push_back(value);
    }
    if (values.size() != count)
        throw std::runtime_error("--" + option + " takes " + std::to_string(count) +
                                 " numbers separated by '" + separator + "'");
    return values;
}

std::string extensionOf(const std::string& path)
{
    const size_t dot = path.find_last_of('.');
    return dot == std::string::npos ? "" : path.substr(dot + 1);
}

r::Pose choosePose(const r::Scene& scene, const std::string& text)
{
    if (text.find(',') == std::string::npos)
    {
        const int preset = static_cast<int>(numbers(text, ',', 1, "pose")[0]);
        if (preset < 0 || preset >= static_cast<int>(scene.posePresets.size()) ||
            std::to_string(preset) != text)
            throw std::runtime_error("--pose: scene " + scene.name + " has presets 0 to " +
                                     std::to_string(scene.posePresets.size() - 1));
        return scene.posePresets[preset];
    }
    const std::vector<double> v = numbers(text, ',', 6, "pose");
    return r::poseFromVector(cv::Vec3d(v[0], v[1], v[2]), cv::Vec3d(v[3], v[4], v[5]));
}

r::Device chooseDevice(const cv::CommandLineParser& parser)
{
    r::Device device;
    const std::vector<double> size = numbers(parser.get<std::string>("size"), 'x', 2, "size");
    device.imageSize = cv::Size(static_cast<int>(size[0]), static_cast<int>(size[1]));
    if (device.imageSize.width != size[0] || device.imageSize.height != size[1])
        throw std::runtime_error("--size takes whole numbers WxH");
    device.center = cv::Point2d((device.imageSize.width - 1) / 2.0, (device.imageSize.height - 1) / 2.0);
    if (!parser.get<std::string>("center").empty())
    {
        const std::vector<double> c = numbers(parser.get<std::string>("center"), ',', 2, "center");
        device.center = cv::Point2d(c[0], c[1]);
    }
    device.f = parser.get<double>("f");
    device.aspect = parser.get<double>("aspect");
    device.skew = parser.get<double>("skew");
    device.fov = parser.get<double>("fov");
    device.lensDiscAngle = parser.get<double>("lens-disc");
    const std::vector<double> k = numbers(parser.get<std::string>("distortion"), ',', 4, "distortion");
    device.distortion = cv::Vec4d(k[0], k[1], k[2], k[3]);
    device.mirrorFocal = parser.get<double>("mirror-focal");
    device.mirrorTilt = parser.get<double>("mirror-tilt");
    const std::vector<double> s = numbers(parser.get<std::string>("mirror-shift"), ',', 3, "mirror-shift");
    device.mirrorShift = cv::Vec3d(s[0], s[1], s[2]);
    device.lensDistance = parser.get<double>("lens-distance");
    if (!parser.check())
        throw std::runtime_error("a number option is malformed (see --help)");
    device.validate();
    return device;
}

r::Degradations chooseDegradations(const cv::CommandLineParser& parser)
{
    r::Degradations d;
    d.defocusRadius = parser.get<double>("blur");
    d.vignetting = parser.get<double>("vignetting");
    d.seed = parser.get<unsigned>("seed");
    const std::string noise = parser.get<std::string>("noise");
    if (!noise.empty())
    {
        const bool withRead = noise.find(',') != std::string::npos;
        const std::vector<double> v = numbers(noise, ',', withRead ? 2 : 1, "noise");
        d.photons = v[0];
        d.readNoise = withRead ? v[1] : 0;
        if (!(d.photons > 0))
            throw std::runtime_error("--noise: the photon count must be positive");
    }
    return d;
}

std::string describe(const r::Degradations& d, const std::string& jpeg)
{
    std::ostringstream s;
    s << "blur " << d.defocusRadius << " px, vignetting " << d.vignetting << ", photons "
      << d.photons << ", read noise " << d.readNoise << ", jpeg " << (jpeg.empty() ? "none" : jpeg);
    return s.str();
}

cv::Mat finish(const cv::Mat& radiance, const r::Device& device, const r::Degradations& d,
               bool gray)
{
    cv::Mat image = d.any() ? r::degrade(radiance, device, d) : radiance;
    if (gray)
        cv::cvtColor(image, image, cv::COLOR_RGB2GRAY);
    return image;
}

int run(const cv::CommandLineParser& parser)
{
    const std::string output = parser.get<std::string>("output");
    if (output.empty())
        throw std::runtime_error("--output is required (see --help)");
    const r::Scene scene = r::makeScene(parser.get<std::string>("scene"));
    const r::Device device = chooseDevice(parser);
    r::Degradations degradations = chooseDegradations(parser);
    r::RenderOptions options;
    options.samplesPerPixel = parser.get<int>("spp");
    options.seed = parser.get<unsigned>("seed");
    const int frames = parser.get<int>("video");
    const int bitDepth = parser.get<int>("bit-depth");
    const double fps = parser.get<double>("fps"), spacing = parser.get<double>("spacing");
    const std::string jpeg = parser.get<std::string>("jpeg");
    const std::string groundTruth = parser.get<std::string>("ground-truth");
    const bool gray = parser.has("gray");
    if (!parser.check())
        throw std::runtime_error("a number option is malformed (see --help)");
    const std::string ext = extensionOf(output);
    if (!jpeg.empty() && ext != "jpg" && ext != "jpeg")
        throw std::runtime_error("--jpeg sets the quality of a .jpg or .jpeg output");
    const int quality = jpeg.empty() ? 95 : static_cast<int>(numbers(jpeg, ',', 1, "jpeg")[0]);
    if (frames < 0)
        throw std::runtime_error("--video takes a number of frames");
    if (frames > 0 && gray)
        throw std::runtime_error("--gray applies to images, not to videos");
    if (frames > 0 && parser.get<std::string>("pose") != "0")
        throw std::runtime_error("--pose does not apply to --video: the scene's path sets the poses");
    const r::Renderer renderer(scene);

    const auto start = std::chrono::steady_clock::now();
    if (frames > 0)
    {
        const std::vector<r::Pose> poses = r::cameraPath(scene, frames);
        r::VideoWriter video(output, device.imageSize, fps);
        for (int i = 0; i < frames; ++i)
        {
            options.seed = parser.get<unsigned>("seed") + i;
            degradations.seed = options.seed;
            video.write(finish(renderer.render(device, poses[i], options), device, degradations, false));
        }
        if (!groundTruth.empty())
            r::writeVideoGroundTruth(groundTruth, device, poses, fps);
    }
    else
    {
        const r::Pose pose = choosePose(scene, parser.get<std::string>("pose"));
        const cv::Mat image = finish(renderer.render(device, pose, options), device, degradations, gray);
        r::writeImage(output, image, bitDepth, quality);
        if (!groundTruth.empty())
        {
            r::GroundTruthOptions truthOptions;
            truthOptions.pointSpacing = spacing;
            r::writeGroundTruth(groundTruth, device, pose, renderer.groundTruth(device, pose, truthOptions),
                                {{"scene", scene.name},
                                 {"pose", parser.get<std::string>("pose")},
                                 {"samples_per_pixel", std::to_string(options.samplesPerPixel)},
                                 {"degradations", describe(degradations, jpeg)}});
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s: %s, %dx%d, %d spp, %d frame(s), %.2f s\n", output.c_str(), scene.name.c_str(),
                device.imageSize.width, device.imageSize.height, options.samplesPerPixel,
                frames > 0 ? frames : 1, seconds);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_render", kKeys, run);
}
