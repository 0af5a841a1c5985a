// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <filesystem>
#include <string>
#include <system_error>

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

namespace {

[[noreturn]] void refuse(const String& filename, const std::string& what)
{
    CV_Error(Error::StsParseError, "camera file " + filename + ": " + what);
}

/// Reads an OpenCV matrix node as CV_64F, checking its sizes against its data before
/// cv::read allocates anything (rows: 100000, cols: 100000 and three values must not ask for
/// 80 GB). Integer depths are accepted and converted.
Mat readMatrix(const FileNode& node, const String& filename, const char* key)
{
    const std::string expected = cv::format("expected `%s` to be a matrix (!!opencv-matrix: rows, "
                                            "cols, dt, data)", key);
    if (node.isNone())
        refuse(filename, "has no `" + std::string(key) + "`; " + expected);
    if (!node.isMap())
        refuse(filename, expected + ", got " + (node.isString() ? "a string"
                                                : node.isSeq()  ? "a sequence"
                                                                : "a number"));
    const FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
    if (!rows.isInt() || !cols.isInt() || !dt.isString() || !data.isSeq())
        refuse(filename, expected + ", got a map without " +
                                 (!rows.isInt()   ? "an integer `rows`"
                                  : !cols.isInt() ? "an integer `cols`"
                                  : !dt.isString() ? "a string `dt`"
                                                   : "a sequence `data`"));
    const int r = static_cast<int>(rows), c = static_cast<int>(cols);
    const std::string type = dt.string();
    if (type.size() != 1 || std::string("ucwsifd").find(type[0]) == std::string::npos)
        refuse(filename, cv::format("`%s` has dt '%s'; expected one channel of u, c, w, s, i, f "
                                    "or d", key, type.c_str()));
    if (r < 0 || c < 0 || static_cast<double>(r) * c != static_cast<double>(data.size()))
        refuse(filename, cv::format("`%s` is %dx%d but `data` holds %zu values", key, r, c,
                                    data.size()));
    Mat m;
    try
    {
        node >> m;
    }
    catch (const cv::Exception& e)
    {
        refuse(filename, expected + " (" + e.err + ")");
    }
    Mat out;
    m.convertTo(out, CV_64F);
    return out;
}

}  // namespace

void readCameraFile(const String& filename, OutputArray K, Size& imageSize)
{
    // cv::FileStorage says only "buf" of an empty file or a directory.
    std::error_code ec;
    if (std::filesystem::is_directory(filename, ec))
        CV_Error(Error::StsError, "cannot open camera file " + filename + ": it is a directory");
    if (std::filesystem::is_regular_file(filename, ec) &&
        std::filesystem::file_size(filename, ec) == 0 && !ec)
        refuse(filename, "the file is empty (expected YAML, JSON or XML)");
    FileStorage fs;
    try
    {
        fs.open(filename, FileStorage::READ);
    }
    catch (const cv::Exception& e)
    {
        CV_Error(Error::StsParseError, "cannot parse camera file " + filename +
                                       " as YAML, JSON or XML: " + e.err);
    }
    catch (const std::exception& e)  // OpenCV 4.6's parsers also throw std::length_error
    {
        CV_Error(Error::StsParseError, "cannot parse camera file " + filename +
                                       " as YAML, JSON or XML: " + e.what());
    }
    if (!fs.isOpened())
        CV_Error(Error::StsError, "cannot open camera file: " + filename);
    // fs["key"] asserts a map at the top level ("isMap()" and nothing else).
    if (!fs.root().isMap())
        refuse(filename, "expected a map of keys (camera_model, camera_matrix, ...) at the top "
                         "level");
    const FileNode model = fs["camera_model"];
    if (!model.isString() || model.string() != kCameraModel)
        refuse(filename, "does not say camera_model: paracatadioptric");
    const Mat k = readMatrix(fs["camera_matrix"], filename, "camera_matrix");
    if (k.rows != 3 || k.cols != 3)
        refuse(filename, cv::format("expected a 3x3 camera_matrix, got %dx%d", k.rows, k.cols));
    // Validates the form of K and gives a message that names what is wrong.
    try
    {
        detail::Intrinsics::fromCameraMatrix(k);
    }
    catch (const cv::Exception& e)
    {
        refuse(filename, e.err);
    }
    k.copyTo(K);
    imageSize = Size();
    const FileNode w = fs["image_width"], h = fs["image_height"];
    if (w.isNone() && h.isNone())
        return;
    if (!w.isInt() || !h.isInt() || static_cast<int>(w) < 1 || static_cast<int>(h) < 1)
        refuse(filename, "expected image_width and image_height to be positive integers, "
                         "both or neither");
    imageSize = Size(static_cast<int>(w), static_cast<int>(h));
}

}  // namespace omnipara
}  // namespace cv
