// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "input_arrays.hpp"
#include "intrinsics.hpp"
#include "opencv2/omnipara/detail/file_storage.hpp"

namespace cv {
namespace omnipara {

namespace {

const char* const kCameraModel = "paracatadioptric";

/// Writes `text` to a new file beside `path`, then renames it over `path`: a failed write (a
/// full disk, a missing directory) throws, naming the file and the reason, and leaves what
/// was at `path` untouched.
void replaceFile(const std::string& path, const std::string& text, const char* caller)
{
    static std::atomic<unsigned> counter(0);
    // A symbolic link, a device or a pipe (/dev/stdout) is written in place: a rename would
    // replace the link or the device node itself.
    struct stat target;
    const bool inPlace = ::lstat(path.c_str(), &target) == 0 && !S_ISREG(target.st_mode);
    const std::string temp = inPlace ? path
                                     : cv::format("%s.tmp%d_%u", path.c_str(),
                                                  static_cast<int>(::getpid()), counter++);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CLOEXEC |
                                                (inPlace ? O_TRUNC : O_CREAT | O_EXCL), 0666);
    if (fd < 0)
        CV_Error(Error::StsError, cv::format("%s: cannot write %s: %s", caller, path.c_str(),
                                             std::strerror(errno)));
    size_t done = 0;
    int error = 0;
    while (done < text.size() && error == 0)
    {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno != EINTR)
            error = errno;
        else if (n > 0)
            done += static_cast<size_t>(n);
    }
    if (error == 0 && !inPlace && ::fsync(fd) != 0 && errno != EINVAL)
        error = errno;
    if (::close(fd) != 0 && error == 0)
        error = errno;
    if (error == 0 && !inPlace && std::rename(temp.c_str(), path.c_str()) != 0)
        error = errno;
    if (error != 0)
    {
        if (!inPlace)
            ::unlink(temp.c_str());
        CV_Error(Error::StsError, cv::format("%s: cannot write %s: %s", caller, path.c_str(),
                                             std::strerror(error)));
    }
}

bool endsWith(const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

namespace {

/// The standard deviations as 5 (f, cx, cy, a, beta) or 10 (..., xi, k1, k2, p1, p2) CV_64F
/// values in a column, or empty.
Mat readDeviations(InputArray stdDeviations)
{
    Mat deviations;
    if (stdDeviations.empty())
        return deviations;
    const int n = static_cast<int>(stdDeviations.total());
    if ((n != 5 && n != 10) || stdDeviations.channels() != 1)
        CV_Error(Error::StsBadSize, cv::format("writeCameraFile: stdDeviations must have 5 "
                                               "elements (f, cx, cy, aspect ratio, skew) or 10 "
                                               "(and xi, k1, k2, p1, p2), got %d",
                                               static_cast<int>(stdDeviations.total() *
                                                                stdDeviations.channels())));
    const Mat m = stdDeviations.getMat();
    (m.isContinuous() ? m : m.clone()).reshape(1, n).convertTo(deviations, CV_64F);
    return deviations;
}

void writeCamera(const String& filename, const detail::Intrinsics& in, Size imageSize,
                 double rms, const Mat& deviations)
{
    // In memory first (the extension still picks the format), then to the file in one piece;
    // a compressed file (.gz) is written by FileStorage itself.
    const bool compressed = endsWith(filename, ".gz");
    FileStorage fs(filename, FileStorage::WRITE | (compressed ? 0 : FileStorage::MEMORY));
    if (!fs.isOpened())
        CV_Error(Error::StsError, "writeCameraFile: cannot open camera file for writing: " +
                                  filename);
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
    // The same camera for cv::omnidir: the unified model's xi and distortion, under the keys
    // that its samples use.
    fs << "xi" << in.xi;
    fs << "distortion_coefficients" << in.distortionCoefficients();
    if (!compressed)
        replaceFile(filename, fs.releaseAndGetString(), "writeCameraFile");
}

}  // namespace

void writeCameraFile(const String& filename, InputArray K, Size imageSize, double rms,
                     InputArray stdDeviations)
{
    const detail::Intrinsics in = detail::Intrinsics::fromCameraMatrix(K, "writeCameraFile");
    writeCamera(filename, in, imageSize, rms, readDeviations(stdDeviations));
}

void writeCameraFile(const String& filename, InputArray K, InputArray D, double xi,
                     Size imageSize, double rms, InputArray stdDeviations)
{
    const detail::Intrinsics in = detail::Intrinsics::fromCamera(K, D, xi, "writeCameraFile");
    writeCamera(filename, in, imageSize, rms, readDeviations(stdDeviations));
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

/// The number of a node that holds an integer or a real, NaN for anything else.
double readNumber(const FileNode& node)
{
    return node.isInt() || node.isReal() ? static_cast<double>(node)
                                         : std::numeric_limits<double>::quiet_NaN();
}

/// The node of a quantity that a file names `name` (as writeCameraFile writes it) or `alias`
/// (as cv::omnidir::calibrate's users often keep it), None when neither is there. Both at once
/// is refused: they could disagree.
FileNode nodeOf(const FileStorage& fs, const String& filename, const char* name, const char* alias)
{
    const FileNode a = fs[name], b = fs[alias];
    if (!a.isNone() && !b.isNone())
        refuse(filename, cv::format("has both `%s` and `%s`; expected one of them", name, alias));
    return a.isNone() ? b : a;
}

/// Opens a camera file for reading into `fs`, refusing a directory, an empty file, a file
/// that cv::FileStorage would misread and one that is no map of keys, each with its reason.
void openCameraFile(const String& filename, FileStorage& fs)
{
    // cv::FileStorage says only "buf" of an empty file or a directory.
    std::error_code ec;
    if (std::filesystem::is_directory(filename, ec))
        CV_Error(Error::StsError, "cannot open camera file " + filename + ": it is a directory");
    if (std::filesystem::is_regular_file(filename, ec) &&
        std::filesystem::file_size(filename, ec) == 0 && !ec)
        refuse(filename, "the file is empty (expected YAML, JSON or XML)");
    const std::string hazard = detail::fileStorageHazard(filename);
    if (!hazard.empty())
        CV_Error(Error::StsParseError, "cannot parse camera file " + filename +
                                       " as YAML, JSON or XML: " + hazard);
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
}

/// Refuses a camera_model other than ours; without camera_model the file is cv::omnidir's
/// (K, D and xi of a catadioptric camera).
void checkCameraModel(const FileStorage& fs, const String& filename)
{
    const FileNode model = fs["camera_model"];
    if (!model.isNone() && (!model.isString() || model.string() != kCameraModel))
        refuse(filename, "says camera_model: " + (model.isString() ? model.string() : "(not a string)") +
                                 "; expected paracatadioptric, or no camera_model (a cv::omnidir camera)");
}

/// K (`camera_matrix` or `K`) into `k` as CV_64F, and the ideal camera it describes, validated.
detail::Intrinsics readCameraMatrix(const FileStorage& fs, const String& filename, Mat& k)
{
    const FileNode kNode = nodeOf(fs, filename, "camera_matrix", "K");
    if (kNode.isNone())
        refuse(filename, "has no camera matrix: expected `camera_matrix` or `K`, a 3x3 matrix "
                         "(!!opencv-matrix), with optional `distortion_coefficients` or `D` "
                         "and `xi`");
    const char* const kKey = fs["camera_matrix"].isNone() ? "K" : "camera_matrix";
    k = readMatrix(kNode, filename, kKey);
    if (k.rows != 3 || k.cols != 3)
        refuse(filename, cv::format("expected a 3x3 %s, got %dx%d", kKey, k.rows, k.cols));
    // Validates the form of K and gives a message that names what is wrong.
    return detail::Intrinsics::fromCameraMatrix(k, "readCameraFile: camera file " + filename);
}

/// xi: a number, or a 1x1 matrix (as cv::omnidir::calibrate returns it), finite and >= 0;
/// `xi` is left as it is when the key is absent.
void readXi(const FileStorage& fs, const String& filename, double& xi)
{
    const FileNode xiNode = fs["xi"];
    if (xiNode.isNone())
        return;
    double value = readNumber(xiNode);
    if (xiNode.isMap())
    {
        const Mat m = readMatrix(xiNode, filename, "xi");
        if (m.total() != 1)
            refuse(filename, cv::format("`xi` must be a number or a 1x1 matrix, got %dx%d",
                                        m.rows, m.cols));
        value = m.at<double>(0);
    }
    if (!(value >= 0) || !std::isfinite(value))
        refuse(filename, xiNode.isInt() || xiNode.isReal() || xiNode.isMap()
                                 ? cv::format("`xi` must be finite and >= 0, got %g", value)
                                 : std::string("`xi` must be a number or a 1x1 matrix"));
    xi = value;
}

/// distortion_coefficients (or D): a matrix (as FileStorage writes a cv::Mat) or a sequence
/// of the 4 finite values k1, k2, p1, p2; `distortion` is left as it is when absent.
void readDistortion(const FileStorage& fs, const String& filename, Eigen::Vector4d& distortion)
{
    const FileNode dNode = nodeOf(fs, filename, "distortion_coefficients", "D");
    const char* const dKey = fs["distortion_coefficients"].isNone() ? "D" : "distortion_coefficients";
    if (dNode.isNone())
        return;
    std::vector<double> values;
    if (dNode.isSeq())
    {
        for (const FileNode& v : dNode)
            values.push_back(readNumber(v));
    }
    else
    {
        const Mat d = readMatrix(dNode, filename, dKey);
        values.assign(d.begin<double>(), d.end<double>());
    }
    if (values.size() != 4)
        refuse(filename, cv::format("`%s` must hold 4 values, cv::omnidir's (k1, k2, p1, "
                                    "p2), got %zu (a camera of another model?)", dKey,
                                    values.size()));
    for (int i = 0; i < 4; ++i)
    {
        if (!std::isfinite(values[i]))
            refuse(filename, cv::format("`%s` must hold 4 finite numbers (k1, k2, p1, "
                                        "p2); it has NaN, Inf or a value that is not a "
                                        "number", dKey));
        distortion[i] = values[i];
    }
}

/// image_width and image_height, positive integers, both or neither (an empty size).
Size readImageSize(const FileStorage& fs, const String& filename)
{
    const FileNode w = fs["image_width"], h = fs["image_height"];
    if (w.isNone() && h.isNone())
        return Size();
    if (!w.isInt() || !h.isInt() || static_cast<int>(w) < 1 || static_cast<int>(h) < 1)
        refuse(filename, "expected image_width and image_height to be positive integers, "
                         "both or neither");
    return Size(static_cast<int>(w), static_cast<int>(h));
}

/// Reads a whole camera file: K (validated; `k` as the file gives it, CV_64F), the distortion
/// and xi (the ideal values when their keys are absent) and the image size.
detail::Intrinsics readCamera(const String& filename, Mat& k, Size& imageSize)
{
    FileStorage fs;
    openCameraFile(filename, fs);
    checkCameraModel(fs, filename);
    detail::Intrinsics in = readCameraMatrix(fs, filename, k);
    readXi(fs, filename, in.xi);
    readDistortion(fs, filename, in.distortion);
    imageSize = readImageSize(fs, filename);
    return in;
}

}  // namespace

void readCameraFile(const String& filename, OutputArray K, Size& imageSize)
{
    Size size;
    Mat k;
    const detail::Intrinsics in = readCamera(filename, k, size);
    if (!in.isIdeal())
        refuse(filename, cv::format("holds a camera with lens distortion or xi != 1 (xi = %g, "
                                    "distortion_coefficients = [%g, %g, %g, %g]) that this "
                                    "form, which returns K alone, would read as ideal; read it "
                                    "with readCameraFile(filename, K, D, xi, imageSize)",
                                    in.xi, in.distortion[0], in.distortion[1],
                                    in.distortion[2], in.distortion[3]));
    k.copyTo(K);
    imageSize = size;
}

void readCameraFile(const String& filename, OutputArray K, OutputArray D, double& xi,
                    Size& imageSize)
{
    Size size;
    Mat k;
    const detail::Intrinsics in = readCamera(filename, k, size);
    k.copyTo(K);
    in.distortionCoefficients().copyTo(D);
    xi = in.xi;
    imageSize = size;
}

namespace detail {

std::string fileStorageHazard(const std::string& path)
{
    std::string suffix = path.size() >= 3 ? path.substr(path.size() - 3) : path;
    for (char& c : suffix)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (suffix == ".gz")
        return "";
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find('\0') != std::string::npos)
        return "the file holds a NUL byte";
    const size_t first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || text[first] != '<')
        return "";
    enum class State { Text, Tag, Quoted, Comment } state = State::Text;
    char quote = 0;
    for (size_t i = first; i < text.size(); ++i)
    {
        const char c = text[i];
        switch (state)
        {
        case State::Text:
            if (c == '<')
                state = text.compare(i, 4, "<!--") == 0 ? State::Comment : State::Tag;
            break;
        case State::Tag:
            if (c == '"' || c == '\'')
                state = State::Quoted, quote = c;
            else if (c == '>')
                state = State::Text;
            break;
        case State::Quoted:
            if (c == quote)
                state = State::Tag;
            break;
        case State::Comment:
            if (text.compare(i, 3, "-->") == 0)
                state = State::Text, i += 2;
            break;
        }
    }
    return state == State::Tag || state == State::Quoted ? "the XML ends inside a tag" : "";
}

}  // namespace detail

}  // namespace omnipara
}  // namespace cv
