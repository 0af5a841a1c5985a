// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
//
// The reader of line-image points files: a cv::FileStorage file (YAML, JSON or XML) whose key
// `lines` is a sequence of Nx2 matrices, one per line image, and optionally
// `true_camera_matrix`, `image_width` and `image_height`. Used by omnipara_calibrate --points
// (samples/; omnipara_rectify --points opens its file with openStorage), by
// tests/test_file_readers.cpp and tests/test_fuzz_regressions.cpp, and by the fuzzing harness
// fuzz/fuzz_points_file.cpp, which all run this one header-only code. A detail of the module,
// not its API: opencv2/omnipara.hpp does not include it, and it needs C++17 (<filesystem>).
//
// Every failure throws std::runtime_error with one line that names the file, the entry and
// what was expected. Integer matrices (dt u, c, w, s, i) are accepted and converted: pixel
// coordinates from an edge detector are often integers.
#ifndef OPENCV_OMNIPARA_DETAIL_POINTS_FILE_HPP
#define OPENCV_OMNIPARA_DETAIL_POINTS_FILE_HPP

#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara/detail/file_storage.hpp>

namespace cv {
namespace omnipara {
namespace detail {

/// What a file node is, for the messages.
inline std::string describeNode(const cv::FileNode& node)
{
    if (node.isNone())
        return "nothing";
    if (node.isInt())
        return "an integer";
    if (node.isReal())
        return "a number";
    if (node.isString())
        return "a string";
    if (node.isSeq())
        return "a sequence of " + std::to_string(node.size()) + " elements";
    if (node.isMap())
        return "a map that is not a matrix";
    return "an unknown node";
}

/// Opens a file for reading with cv::FileStorage. `what` names the kind of file in the
/// messages ("points file").
inline cv::FileStorage openStorage(const std::string& path, const std::string& what)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw std::runtime_error(path + ": is a directory, not a " + what);
    if (std::filesystem::exists(path, ec) && std::filesystem::is_regular_file(path, ec) &&
        std::filesystem::file_size(path, ec) == 0 && !ec)
        throw std::runtime_error(path + ": the file is empty (expected a " + what +
                                 ": YAML, JSON or XML)");
    const std::string hazard = fileStorageHazard(path);
    if (!hazard.empty())
        throw std::runtime_error(path + ": cannot parse as YAML, JSON or XML (" + hazard + ")");
    cv::FileStorage fs;
    try
    {
        fs.open(path, cv::FileStorage::READ);
    }
    catch (const cv::Exception& e)
    {
        throw std::runtime_error(path + ": cannot parse as YAML, JSON or XML (" + e.err + ")");
    }
    catch (const std::exception& e)  // OpenCV 4.6's parsers also throw std::length_error
    {
        throw std::runtime_error(path + ": cannot parse as YAML, JSON or XML (" + e.what() + ")");
    }
    if (!fs.isOpened())
        throw std::runtime_error(path + ": cannot open the " + what);
    // fs["key"] asserts a map at the top level ("isMap()" and nothing else).
    if (!fs.root().isMap())
        throw std::runtime_error(path + ": expected a map of keys at the top level of the " +
                                 what + ", got " + describeNode(fs.root()));
    return fs;
}

/// Reads an OpenCV matrix node (a map with rows, cols, dt and data) as CV_64F with its
/// channels. `where` names it in the messages ("FILE: `lines` entry 3"). The sizes are checked
/// against the data before anything is allocated, so that a small file cannot ask for gigabytes.
inline cv::Mat readMatrixNode(const cv::FileNode& node, const std::string& where)
{
    const std::string expected = "expected a matrix (!!opencv-matrix: rows, cols, dt, data)";
    if (!node.isMap())
        throw std::runtime_error(where + ": " + expected + ", got " + describeNode(node));
    const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"],
                       data = node["data"];
    if (!rows.isInt() || !cols.isInt() || !dt.isString() || !data.isSeq())
        throw std::runtime_error(where + ": " + expected + ", got a map without " +
                                 (!rows.isInt() ? "an integer `rows`"
                                  : !cols.isInt() ? "an integer `cols`"
                                  : !dt.isString() ? "a string `dt`"
                                                   : "a sequence `data`"));
    const int r = static_cast<int>(rows), c = static_cast<int>(cols);
    // dt: an optional channel count and one of OpenCV's type letters.
    const std::string type = dt.string();
    size_t digits = 0;
    while (digits < type.size() && std::isdigit(static_cast<unsigned char>(type[digits])))
        ++digits;
    const std::string letters = "ucwsifd";
    const int channels =
            digits == 0 ? 1 : std::atoi(type.substr(0, std::min<size_t>(digits, 4)).c_str());
    if (type.size() != digits + 1 || letters.find(type[digits]) == std::string::npos ||
        channels < 1 || channels > 4)
        throw std::runtime_error(where + ": dt '" + type + "' is not a matrix type (one to "
                                 "four channels of u, c, w, s, i, f or d)");
    if (r < 0 || c < 0)
        throw std::runtime_error(where + ": rows and cols must not be negative, got " +
                                 std::to_string(r) + "x" + std::to_string(c));
    const double values = static_cast<double>(r) * c * channels;
    if (values != static_cast<double>(data.size()))
        throw std::runtime_error(where + ": " + std::to_string(r) + "x" + std::to_string(c) +
                                 " with " + std::to_string(channels) + " channel(s) needs " +
                                 cv::format("%.0f", values) + " values, `data` holds " +
                                 std::to_string(data.size()));
    cv::Mat m;
    try
    {
        node >> m;
    }
    catch (const cv::Exception& e)
    {
        throw std::runtime_error(where + ": " + expected + " (" + e.err + ")");
    }
    cv::Mat out;
    m.convertTo(out, CV_64F);
    return out;
}

/// Reads the `lines` sequence: one Nx2 (or Nx1 2-channel) matrix per line image, as CV_64F.
inline std::vector<cv::Mat> readLines(const cv::FileStorage& fs, const std::string& path)
{
    const cv::FileNode lines = fs["lines"];
    if (!lines.isSeq())
        throw std::runtime_error(path + ": expected a sequence `lines` of point matrices, got " +
                                 describeNode(lines));
    std::vector<cv::Mat> out;
    for (const cv::FileNode& node : lines)
    {
        const std::string where = path + ": `lines` entry " + std::to_string(out.size());
        const cv::Mat m = readMatrixNode(node, where);
        const bool nx2 = m.channels() == 1 && m.cols == 2;
        const bool pairs = m.channels() == 2 && (m.cols == 1 || m.rows == 1);
        if (m.empty() || (!nx2 && !pairs))
            throw std::runtime_error(where + ": expected an Nx2 matrix of points (x, y), got " +
                                     std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                                     " with " + std::to_string(m.channels()) + " channel(s)");
        out.push_back(m);
    }
    return out;
}

/// Reads the optional `true_camera_matrix` (empty when absent): a 3x3 CV_64F matrix.
inline cv::Mat readTrueCameraMatrix(const cv::FileStorage& fs, const std::string& path)
{
    const cv::FileNode node = fs["true_camera_matrix"];
    if (node.isNone())
        return cv::Mat();
    const std::string where = path + ": `true_camera_matrix`";
    const cv::Mat K = readMatrixNode(node, where);
    if (K.rows != 3 || K.cols != 3 || K.channels() != 1)
        throw std::runtime_error(where + ": expected a 3x3 matrix, got " + std::to_string(K.rows) +
                                 "x" + std::to_string(K.cols) + " with " +
                                 std::to_string(K.channels()) + " channel(s)");
    return K;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETAIL_POINTS_FILE_HPP
