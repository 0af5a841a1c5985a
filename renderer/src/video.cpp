// Camera paths through the scenes, and videos written with OpenCV's videoio (Motion-JPEG in
// AVI: OpenCV encodes it itself, with no codec library to depend on).
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

std::vector<Pose> cameraPath(const Scene& scene, int frames)
{
    if (frames < 1)
        CV_Error(Error::StsBadArg, "cameraPath: frames must be at least 1");
    std::vector<Pose> poses;
    for (int i = 0; i < frames; ++i)
    {
        const double s = frames == 1 ? 0 : static_cast<double>(i) / (frames - 1);
        if (scene.name == "corridor")
            // A walk of 6 m along the corridor, swaying by 0.25 m and turning by 15 degrees.
            poses.push_back(poseFromVector(Vec3d(0, 0, 15 * std::sin(2 * CV_PI * s)),
                                           Vec3d(-3 + 6 * s, 0.25 * std::sin(2 * CV_PI * s), 1.0)));
        else if (scene.name == "room")
            // A circle around the room's middle, heading along it, tilting by 5 degrees.
            poses.push_back(poseFromVector(Vec3d(5 * std::sin(2 * CV_PI * s), 0, 360 * s),
                                           Vec3d(0.9 * std::cos(2 * CV_PI * s),
                                                 0.7 * std::sin(2 * CV_PI * s), 1.2)));
        else
            CV_Error(Error::StsBadArg, "cameraPath: paths exist for the room and the corridor, "
                                       "not for '" + scene.name + "'");
    }
    return poses;
}

struct VideoWriter::Impl
{
    cv::VideoWriter writer;
    Size size;
    std::string path;
};

VideoWriter::VideoWriter(const std::string& path, Size frameSize, double fps) : impl_(new Impl)
{
    if (path.size() < 4 || path.substr(path.size() - 4) != ".avi")
        CV_Error(Error::StsBadArg, "VideoWriter: " + path + ": videos are Motion-JPEG .avi files");
    if (!(fps > 0) || frameSize.empty())
        CV_Error(Error::StsBadArg, "VideoWriter: fps and the frame size must be positive");
    impl_->size = frameSize;
    impl_->path = path;
    impl_->writer.open(path, CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                       frameSize, true);
    if (!impl_->writer.isOpened())
        CV_Error(Error::StsError, "cannot open video for writing: " + path);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const Mat& radiance)
{
    if (radiance.size() != impl_->size || radiance.type() != CV_32FC3)
        CV_Error(Error::StsBadArg, "VideoWriter::write: frames must be CV_32FC3 of the video's size");
    Mat rgb8, bgr8;
    radiance.convertTo(rgb8, CV_8U, 255.0);  // saturates to [0, 255]
    cvtColor(rgb8, bgr8, COLOR_RGB2BGR);      // videoio takes BGR
    impl_->writer.write(bgr8);
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
