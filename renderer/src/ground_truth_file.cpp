// The ground-truth files, written with cv::FileStorage (YAML, JSON or XML by the extension;
// a .gz suffix compresses). The file opens with the camera as cv::omnipara::writeCameraFile
// writes it, its keys copied from a camera file of the device's K, true distortion
// coefficients and xi = 1 (test_renderer.cpp checks that they agree), so that the truth and a
// calibration's output have one format, which cv::omnipara::readCameraFile and cv::omnidir
// users read as it is.
#include <opencv2/omnipara.hpp>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>

#include "device_math.hpp"
#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

namespace {

FileStorage openForWriting(const std::string& path)
{
    FileStorage fs;
    try
    {
        fs.open(path, FileStorage::WRITE);
    }
    catch (const cv::Exception& e)
    {
        CV_Error(Error::StsError, "cannot write ground truth " + path + ": " + e.err);
    }
    if (!fs.isOpened())
        CV_Error(Error::StsError, "cannot open ground-truth file for writing: " + path);
    return fs;
}

/// Copies a top-level key of a camera file: a string, a number or a matrix.
void copyNode(FileStorage& fs, const FileNode& node)
{
    const std::string name = node.name();
    if (node.isString())
        fs << name << node.string();
    else if (node.isInt())
        fs << name << static_cast<int>(node);
    else if (node.isReal())
        fs << name << static_cast<double>(node);
    else if (node.isMap())
    {
        Mat m;
        node >> m;
        fs << name << m;
    }
    else
        CV_Error(Error::StsError, "writeGroundTruth: unexpected key " + name +
                                  " in the camera file");
}

void writeCamera(FileStorage& fs, const Device& device)
{
    device.validate();
    // The keys of writeCameraFile, from a file of its own in the temporary directory (unique to
    // the process and the call), so that a change of the camera file's format reaches the
    // ground truth too.
    static std::atomic<unsigned> counter(0);
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
    if (ec)
        dir = ".";
    const std::string temp = (dir / cv::format("omnipara_truth_camera_%d_%u.yml",
                                               static_cast<int>(::getpid()), counter++))
                                     .string();
    {
        writeCameraFile(temp, device.cameraMatrix(), Mat(Matx14d(device.distortion.val)), 1.0,
                        device.imageSize);
        FileStorage camera(temp, FileStorage::READ);
        std::remove(temp.c_str());
        if (!camera.isOpened())
            CV_Error(Error::StsError, "writeGroundTruth: cannot read back the camera file " + temp);
        for (const FileNode& node : camera.root())
            copyNode(fs, node);
    }
    fs << "device" << "{";
    fs << "central" << (device.isCentral() ? 1 : 0);
    fs << "fov_degrees" << device.fov;
    fs << "lens_disc_angle_degrees" << device.lensDiscAngle;
    fs << "mirror_focal_m" << device.mirrorFocal;
    fs << "mirror_tilt_degrees" << device.mirrorTilt;
    fs << "mirror_shift_m" << Mat(device.mirrorShift).t();
    fs << "lens_distance_m" << device.lensDistance << "}";
}

void writePose(FileStorage& fs, const Pose& pose)
{
    fs << "{" << "R" << Mat(pose.R) << "t" << Mat(pose.t).t() << "}";
}

Mat asFloat(const Mat& m)
{
    Mat out;
    m.convertTo(out, CV_32F);
    return out;
}

}  // namespace

void writeGroundTruth(const std::string& path, const Device& device, const Pose& pose,
                      const GroundTruth& truth,
                      const std::vector<std::pair<std::string, std::string>>& notes)
{
    FileStorage fs = openForWriting(path);
    writeCamera(fs, device);
    fs << "pose_world_from_camera";
    writePose(fs, pose);
    fs << "notes" << "{";
    for (const auto& note : notes)
        fs << note.first << note.second;
    fs << "}";

    // Straight edges: camera-frame endpoints, the plane normal, the line image's pixel conic
    // (eq. 5, the ideal device) and the visible points through the device (CV_32F pixels).
    fs << "edges" << "[";
    for (const GroundTruth::EdgeImage& e : truth.edges)
    {
        fs << "{" << "object" << e.edge.object;
        fs << "p0" << Mat(e.edge.a).t() << "p1" << Mat(e.edge.b).t();
        fs << "normal" << Mat(e.normal).t() << "conic" << Mat(e.conic);
        fs << "points" << asFloat(e.points) << "}";
    }
    fs << "]";

    fs << "corners" << truth.corners << "corner_pixels" << truth.cornerPixels
       << "corner_visible" << truth.cornerVisible;
    fs << "rim" << "{" << "conic" << Mat(truth.rimConic)
       << "radius_normalised" << std::tan(device.fov * CV_PI / 720)
       << "points" << asFloat(truth.rimPoints) << "}";
    fs << "lens_disc" << "{" << "conic" << Mat(truth.lensDiscConic)
       << "radius_normalised" << std::tan(device.lensDiscAngle * CV_PI / 360) << "}";
    // Planes n . X = d in the scene (device) frame.
    fs << "planes" << "[";
    for (const Plane& plane : truth.planes)
        fs << "{" << "name" << plane.name << "normal" << Mat(plane.normal).t()
           << "distance" << plane.normal.dot(plane.point) << "}";
    fs << "]";
}

void writeVideoGroundTruth(const std::string& path, const Device& device,
                           const std::vector<Pose>& poses, double fps)
{
    FileStorage fs = openForWriting(path);
    writeCamera(fs, device);
    fs << "fps" << fps << "frame_count" << static_cast<int>(poses.size());
    fs << "poses_world_from_camera" << "[";
    for (const Pose& pose : poses)
        writePose(fs, pose);
    fs << "]";
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
