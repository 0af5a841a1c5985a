// omnipara_synth_video: renders a short video of a paracatadioptric camera turning slowly
// about its mirror axis in a procedural scene, and writes its camera file.
//
//   omnipara_synth_video --output=demo_video.mp4 --camera=demo_video_camera.yml [--size=512]
//                        [--focal=85] [--fov=220] [--seconds=4] [--fps=25] [--turn=15]
//
// The scene is an equirectangular panorama drawn here (sky, ground tiles, colored blocks on the
// horizon, a grid every 30 degrees of azimuth and 15 of elevation, text labels that show a
// mirrored view at once). Every camera pixel is back-projected to its ray (backprojectPoints)
// and looks the panorama up at the ray's azimuth and elevation in the scene frame (the camera
// frame with y reversed), the elevation positive away from +z as in panoramaViewMatrix, so
// that -z is the sky: the frames are mirror images of the scene, as a real device's are. A
// dark disc around the mirror center stands for the lens seen in the mirror; outside the
// field of view the image is black. This is the bundled data/demo_video.mp4.
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/videoio.hpp>

#include "sample_utils.hpp"

namespace {

const char* const kKeys =
        "{help h usage ? |     | print this message }"
        "{output         |     | video to write (.mp4: H.264, else MPEG-4; .avi: Motion JPEG) }"
        "{camera         |     | camera file to write (YAML, JSON or XML) }"
        "{size           | 512 | width and height of the square frames in pixels }"
        "{focal          | 85  | focal length f in pixels (the horizon is the circle of radius 2f) }"
        "{fov            | 220 | field of view in degrees }"
        "{seconds        | 4   | length of the video }"
        "{fps            | 25  | frames per second }"
        "{turn           | 15  | rotation of the camera about its axis in degrees per second }";

// The panorama: column j is the azimuth -180 + (j + 0.5) * 360 / W degrees (0 = camera +x,
// increasing towards the scene frame's +y), row i the elevation 90 - (i + 0.5) * 180 / H.
const int kPanoWidth = 2048, kPanoHeight = 1024;
// The lens seen in the mirror covers the rays within this angle of +z.
const double kLensHalfAngle = 18;

cv::Point panoPixel(double azimuthDeg, double elevationDeg)
{
    return cv::Point(cvRound((azimuthDeg + 180) / 360 * kPanoWidth - 0.5),
                     cvRound((90 - elevationDeg) / 180 * kPanoHeight - 0.5));
}

void drawLabel(cv::Mat& pano, const std::string& text, double azimuthDeg, double elevationDeg,
               double scale, const cv::Scalar& color)
{
    const int thickness = std::max(1, cvRound(scale * 2));
    int baseline = 0;
    const cv::Size box = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
    const cv::Point center = panoPixel(azimuthDeg, elevationDeg);
    const cv::Point origin(center.x - box.width / 2, center.y + box.height / 2);
    cv::putText(pano, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar::all(0),
                thickness + 4, cv::LINE_AA);
    cv::putText(pano, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

cv::Mat drawPanorama()
{
    cv::Mat pano(kPanoHeight, kPanoWidth, CV_8UC3);
    for (int i = 0; i < kPanoHeight; ++i)
    {
        const double elevation = 90 - (i + 0.5) * 180 / kPanoHeight;
        for (int j = 0; j < kPanoWidth; ++j)
        {
            const double azimuth = -180 + (j + 0.5) * 360 / kPanoWidth;
            cv::Vec3b& px = pano.at<cv::Vec3b>(i, j);
            if (elevation >= 0)  // sky: pale at the horizon, deep blue above
            {
                const double t = elevation / 90;
                px = cv::Vec3b(cv::saturate_cast<uchar>(235 - 60 * t),
                               cv::saturate_cast<uchar>(200 - 120 * t),
                               cv::saturate_cast<uchar>(150 - 120 * t));
            }
            else  // ground: tiles of 10 x 10 degrees
            {
                const bool dark = (static_cast<int>(std::floor(azimuth / 10)) +
                                   static_cast<int>(std::floor(elevation / 10))) % 2 != 0;
                px = dark ? cv::Vec3b(60, 110, 80) : cv::Vec3b(90, 150, 120);
            }
        }
    }
    // Blocks standing on the horizon, each its own color.
    const cv::Scalar blockColors[] = {{40, 40, 220}, {40, 200, 230}, {200, 60, 200},
                                      {220, 200, 40}, {30, 140, 255}, {230, 230, 230}};
    for (int k = 0; k < 6; ++k)
    {
        const double azimuth = -165 + 60 * k;
        cv::rectangle(pano, panoPixel(azimuth - 12, 8 + 2 * k), panoPixel(azimuth + 12, -6),
                      blockColors[k], cv::FILLED);
    }
    // The grid: azimuth every 30 degrees, elevation every 15.
    for (int azimuth = -180; azimuth < 180; azimuth += 30)
        cv::line(pano, panoPixel(azimuth, 90), panoPixel(azimuth, -90), cv::Scalar::all(255), 2);
    for (int elevation = -75; elevation <= 75; elevation += 15)
        cv::line(pano, panoPixel(-180, elevation), panoPixel(180, elevation),
                 elevation == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar::all(255), 2);
    // Labels: the azimuth of each grid line, and words one cannot misread mirrored.
    for (int azimuth = -180; azimuth < 180; azimuth += 30)
        drawLabel(pano, std::to_string(azimuth), azimuth + 6, -22, 1.2,
                  cv::Scalar(0, 255, 255));
    drawLabel(pano, "NORTH", 15, -40, 2.0, cv::Scalar::all(255));
    drawLabel(pano, "EAST", 105, -40, 2.0, cv::Scalar::all(255));
    drawLabel(pano, "SOUTH", -165, -40, 2.0, cv::Scalar::all(255));
    drawLabel(pano, "WEST", -75, -40, 2.0, cv::Scalar::all(255));
    drawLabel(pano, "omnipara R->", 60, 3, 1.4, cv::Scalar::all(20));
    drawLabel(pano, "SKY 12", -45, 15, 1.2, cv::Scalar(40, 40, 40));
    return pano;
}

/// .avi: Motion JPEG (OpenCV's own encoder, always there); .mp4: H.264 where FFmpeg has an
/// encoder for it (the bundled video: a tenth of the size of Motion JPEG), else MPEG-4 part 2.
cv::VideoWriter openWriter(const std::string& path, double fps, cv::Size size)
{
    const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : std::string();
    cv::VideoWriter writer;
    if (ext == ".avi")
    {
        if (writer.open(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                        fps, size))
            writer.set(cv::VIDEOWRITER_PROP_QUALITY, 80);
    }
    else if (ext == ".mp4")
    {
        if (!writer.open(path, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, size))
            writer.open(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size);
    }
    else
        throw std::runtime_error(path + ": the video must be .avi (Motion JPEG) or .mp4 (H.264)");
    if (!writer.isOpened())
        throw std::runtime_error(path + ": cannot open for writing");
    return writer;
}

int run(const cv::CommandLineParser& parser)
{
    const std::string outputPath = parser.get<std::string>("output");
    const std::string cameraPath = parser.get<std::string>("camera");
    const int side = parser.get<int>("size");
    const double f = parser.get<double>("focal"), fov = parser.get<double>("fov");
    const double seconds = parser.get<double>("seconds"), fps = parser.get<double>("fps");
    const double turn = parser.get<double>("turn");
    if (!parser.check())
        throw std::runtime_error("malformed option value (see --help)");
    if (outputPath.empty() || cameraPath.empty())
        throw std::runtime_error("--output and --camera are required (see --help)");
    if (side < 16 || side > 4096 || !(f > 0) || !(fov > 0 && fov <= 360) || !(fps > 0) ||
        !(seconds > 0))
        throw std::runtime_error("need 16 <= --size <= 4096, --focal > 0, 0 < --fov <= 360, "
                                 "--fps > 0 and --seconds > 0");

    const cv::Size size(side, side);
    const cv::Point2d center((side - 1) / 2.0, (side - 1) / 2.0);
    const cv::Matx33d K = cv::omnipara::composeCameraMatrix(f, center);

    // Render at twice the resolution, then average 2x2 blocks: pixel x of the frame is
    // 2x + 0.5 of the fine grid, so the fine camera has 2f and the center 2c + 0.5.
    const int fine = 2 * side;
    const cv::Matx33d fineK = cv::omnipara::composeCameraMatrix(
            2 * f, cv::Point2d(2 * center.x + 0.5, 2 * center.y + 0.5));
    cv::Mat pixels(fine * fine, 1, CV_32FC2);
    for (int y = 0; y < fine; ++y)
        for (int x = 0; x < fine; ++x)
            pixels.at<cv::Vec2f>(y * fine + x) = cv::Vec2f(static_cast<float>(x), static_cast<float>(y));
    cv::Mat rays;
    cv::omnipara::backprojectPoints(pixels, rays, fineK);

    // Where each ray looks in the panorama at time 0, and which rays are lens or outside.
    cv::Mat baseX(fine, fine, CV_32F), mapY(fine, fine, CV_32F);
    cv::Mat outside(fine, fine, CV_8U), lens(fine, fine, CV_8U);
    const double cosHalfFov = std::cos(fov / 2 * CV_PI / 180);
    const double cosLens = std::cos(kLensHalfAngle * CV_PI / 180);
    for (int y = 0; y < fine; ++y)
        for (int x = 0; x < fine; ++x)
        {
            const cv::Vec3f r = rays.at<cv::Vec3f>(y * fine + x);
            const double azimuth = std::atan2(-r[1], r[0]);  // in the scene frame
            const double elevation = std::asin(std::max(-1.f, std::min(1.f, -r[2])));
            baseX.at<float>(y, x) = static_cast<float>((azimuth + CV_PI) / (2 * CV_PI) * kPanoWidth - 0.5);
            mapY.at<float>(y, x) = static_cast<float>((CV_PI / 2 - elevation) / CV_PI * kPanoHeight - 0.5);
            outside.at<uchar>(y, x) = fov < 360 && r[2] < cosHalfFov ? 255 : 0;
            lens.at<uchar>(y, x) = r[2] > cosLens ? 255 : 0;
        }

    const cv::Mat pano = drawPanorama();
    cv::VideoWriter writer = openWriter(outputPath, fps, size);
    const int frames = std::max(1, cvRound(seconds * fps));
    cv::Mat mapX, fineFrame, frame;
    for (int k = 0; k < frames; ++k)
    {
        // The camera turns by +turn * t about its axis: a scene point at azimuth a appears at
        // the camera's azimuth a + turn * t, so a view with yaw_rate = turn stays on it.
        const double shift = std::fmod(turn * k / fps / 360, 1.0) * kPanoWidth;
        mapX = baseX - shift;
        cv::remap(pano, fineFrame, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_WRAP);
        fineFrame.setTo(cv::Scalar(25, 25, 25), lens);
        cv::circle(fineFrame, cv::Point(fine / 2, fine / 2), fine / 60, cv::Scalar(70, 70, 70),
                   cv::FILLED, cv::LINE_AA);  // the lens' glint
        fineFrame.setTo(cv::Scalar::all(0), outside);
        cv::resize(fineFrame, frame, size, 0, 0, cv::INTER_AREA);
        writer.write(frame);
    }
    writer.release();
    cv::omnipara::writeCameraFile(cameraPath, K, size);
    std::printf("%d frames of %dx%d (f = %g, field of view %g degrees, %g degrees/s) written to "
                "%s, camera to %s\n",
                frames, side, side, f, fov, turn, outputPath.c_str(), cameraPath.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_synth_video", kKeys, run);
}
