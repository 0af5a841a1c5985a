// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include "input_arrays.hpp"

namespace cv {
namespace omnipara {

namespace {
const char* const kCameraModel = "paracatadioptric";
}

void writeCameraFile(const String& filename, InputArray K, Size imageSize, double rms,
                     InputArray stdDeviations)
{
    const detail::Intrinsics in = detail::Intrinsics::fromCameraMatrix(K);
    Mat deviations;
    if (!stdDeviations.empty())
    {
        if (stdDeviations.total() != 5 || stdDeviations.channels() != 1)
            CV_Error(Error::StsBadSize, "writeCameraFile: stdDeviations must have 5 elements "
                                        "(f, cx, cy, aspect ratio, skew)");
        stdDeviations.getMat().reshape(1, 5).convertTo(deviations, CV_64F);
    }
    FileStorage fs(filename, FileStorage::WRITE);
    if (!fs.isOpened())
        CV_Error(Error::StsError, "cannot open camera file for writing: " + filename);
    fs << "camera_model" << kCameraModel;
    if (!imageSize.empty())
        fs << "image_width" << imageSize.width << "image_height" << imageSize.height;
    fs << "camera_matrix" << Mat(in.cameraMatrix());
    fs << "f" << in.f << "cx" << in.center.x() << "cy" << in.center.y();
    fs << "aspect_ratio" << in.aspect << "skew" << in.skew;
    if (rms >= 0)
        fs << "rms" << rms;
    if (!deviations.empty())
        fs << "std_deviations" << deviations;
    // The same camera for cv::omnidir: the unified model with xi = 1 and no distortion.
    fs << "xi" << 1.0;
    fs << "distortion_coefficients" << Mat::zeros(1, 4, CV_64F);
}

void readCameraFile(const String& filename, OutputArray K, Size& imageSize)
{
    FileStorage fs;
    try
    {
        fs.open(filename, FileStorage::READ);
    }
    catch (const cv::Exception& e)
    {
        CV_Error(Error::StsParseError, "cannot parse camera file " + filename + ": " + e.err);
    }
    if (!fs.isOpened())
        CV_Error(Error::StsError, "cannot open camera file: " + filename);
    const FileNode model = fs["camera_model"];
    if (!model.isString() || model.string() != kCameraModel)
        CV_Error(Error::StsParseError, "camera file " + filename +
                 " does not say camera_model: paracatadioptric");
    Mat k;
    fs["camera_matrix"] >> k;
    if (k.rows != 3 || k.cols != 3)
        CV_Error(Error::StsParseError, "camera file " + filename + " has no 3x3 camera_matrix");
    // Validates the form of K and gives a message that names what is wrong.
    detail::Intrinsics::fromCameraMatrix(k);
    k.convertTo(K, CV_64F);
    imageSize = Size();
    const FileNode w = fs["image_width"], h = fs["image_height"];
    if (w.isInt() && h.isInt())
        imageSize = Size(static_cast<int>(w), static_cast<int>(h));
}

}  // namespace omnipara
}  // namespace cv
