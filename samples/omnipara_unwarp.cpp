// omnipara_unwarp: unwarps the images or the video of a paracatadioptric camera into
// perspective, panorama and longitude-latitude views.
//
//   omnipara_unwarp --camera=camera.yml --input=IMAGE|VIDEO|DEVICE --view=SPEC [--view=SPEC ...]
//                   --output=PATH [--fov=360] [--save-maps=FILE.yml] [--save-ffmpeg-maps=PREFIX]
//
//   SPEC  perspective:yaw=0,pitch=0,roll=0,fov=90,size=640x480,yaw_rate=0
//         panorama:elev=-60..20,size=2048x512,yaw=0,yaw_rate=0
//         longlat:elev=-90..90,size=2048x1024,yaw=0,yaw_rate=0
//
// Angles are in degrees, with the conventions of viewRotation, panoramaViewMatrix (unwarp.hpp)
// and docs/unwarping.md. A view with yaw_rate turns about the mirror axis by that many degrees per
// second of the input: its Unwarper is made by Unwarper::createView and re-aimed with
// setRotation before every frame. A view that does not turn remaps through a table made once
// from initUnwarpMaps' maps (Unwarper::create), the same maps that --save-maps writes. A video
// is decoded, unwarped and encoded in three threads at once, a few frames apart
// (frame_pipeline.hpp).
//
// With one view the output is PATH; with several, view i of kind K goes to PATH's stem + "_i_K"
// + its extension (out.avi: out_0_perspective.avi, out_1_panorama.avi), and so do the files of
// --save-maps and --save-ffmpeg-maps.
//
// A failed run overwrites nothing: images and map files are written to a temporary file beside
// the output and renamed over it once complete; a video is renamed once it is closed and holds
// every frame. The frames of a video whose run fails half-way (a full disk, a broken input)
// are kept at STEM.partial.EXT; an image sequence keeps the images written, each whole.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/videoio.hpp>

#include "frame_pipeline.hpp"
#include "sample_utils.hpp"

namespace {

namespace op = cv::omnipara;

const char* const kKeys =
        "{help h usage ?  |     | print this message }"
        "{camera          |     | camera file (as omnipara_calibrate writes it; its distortion_coefficients and xi are used) }"
        "{input           |     | image, video file, image sequence (frame_%04d.png) or camera device index (0, 1, ...) }"
        "{view            |     | a view, repeatable: perspective:yaw=0,pitch=0,roll=0,fov=90,size=640x480,yaw_rate=0 or panorama:elev=-60..20,size=2048x512,yaw=0,yaw_rate=0 or longlat:elev=-90..90,size=2048x1024,yaw=0,yaw_rate=0 (degrees, degrees per second) }"
        "{output          |     | image (for an image input), video (.avi, .mkv: Motion JPEG; .mp4, .mov: H.264, else MPEG-4 part 2) or image sequence (frame_%04d.png); with several views PATH's stem + _INDEX_KIND }"
        "{fov             | 360 | the camera's full field of view in degrees: rays further than half of it from the mirror axis are black }"
        "{save-maps       |     | also write map_x and map_y (CV_32F, as cv::remap takes them) of each view to this cv::FileStorage file }"
        "{save-ffmpeg-maps|     | also write PREFIX_xmap.pgm and PREFIX_ymap.pgm for ffmpeg's remap filter (nearest pixel) }";

int gArgc = 0;
char** gArgv = nullptr;
volatile std::sig_atomic_t gInterrupted = 0;

void onInterrupt(int) { gInterrupted = 1; }

// ---------------------------------------------------------------------------------------------
// View specifications

enum class Kind { Perspective, Panorama, LongLat };

struct ViewSpec
{
    std::string text;  ///< as given, for the messages
    Kind kind = Kind::Perspective;
    std::string kindName;
    cv::Size size;
    double yaw = 0, pitch = 0, roll = 0, fov = 90, yawRate = 0;
    double minElevation = 0, maxElevation = 0;
};

[[noreturn]] void badView(const ViewSpec& spec, const std::string& what)
{
    throw std::runtime_error("--view '" + spec.text + "': " + what);
}

double parseNumber(const ViewSpec& spec, const std::string& key, const std::string& value)
{
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(x))
        badView(spec, "bad value '" + value + "' for " + key + " (expected a number)");
    return x;
}

cv::Size parseSize(const ViewSpec& spec, const std::string& value)
{
    int w = 0, h = 0;
    char x = 0, extra = 0;
    std::istringstream in(value);
    if (!(in >> w >> x >> h) || x != 'x' || in.get(extra) || w < 1 || h < 1 || w > 32767 ||
        h > 32767 || value.find_first_not_of("0123456789x") != std::string::npos)
        badView(spec, "bad size '" + value + "' (expected WIDTHxHEIGHT, each in [1, 32767], "
                      "e.g. 1280x720)");
    return cv::Size(w, h);
}

void parseElevations(ViewSpec& spec, const std::string& value)
{
    const size_t dots = value.find("..");
    if (dots == std::string::npos)
        badView(spec, "bad elev '" + value + "' (expected MIN..MAX in degrees, e.g. -60..20)");
    spec.minElevation = parseNumber(spec, "elev", value.substr(0, dots));
    spec.maxElevation = parseNumber(spec, "elev", value.substr(dots + 2));
}

/// Parses "kind:key=value,key=value".
ViewSpec parseViewSpec(const std::string& text)
{
    ViewSpec spec;
    spec.text = text;
    const size_t colon = text.find(':');
    spec.kindName = text.substr(0, colon);
    std::vector<std::string> keys = {"size", "yaw", "yaw_rate"};
    if (spec.kindName == "perspective")
    {
        spec.kind = Kind::Perspective;
        spec.size = cv::Size(640, 480);
        keys.insert(keys.end(), {"pitch", "roll", "fov"});
    }
    else if (spec.kindName == "panorama")
    {
        spec.kind = Kind::Panorama;
        spec.size = cv::Size(2048, 512);
        spec.minElevation = -60;
        spec.maxElevation = 20;
        keys.push_back("elev");
    }
    else if (spec.kindName == "longlat")
    {
        spec.kind = Kind::LongLat;
        spec.size = cv::Size(2048, 1024);
        spec.minElevation = -90;
        spec.maxElevation = 90;
        keys.push_back("elev");
    }
    else
        badView(spec, "unknown kind '" + spec.kindName + "' (known: perspective, panorama, longlat)");

    std::vector<std::string> seen;
    std::string rest = colon == std::string::npos ? std::string() : text.substr(colon + 1);
    std::istringstream items(rest);
    std::string item;
    while (std::getline(items, item, ','))
    {
        const size_t eq = item.find('=');
        const std::string key = item.substr(0, eq);
        if (eq == std::string::npos || key.empty())
            badView(spec, "bad item '" + item + "' (expected key=value)");
        if (std::find(keys.begin(), keys.end(), key) == keys.end())
        {
            std::string known;
            for (const std::string& k : keys)
                known += (known.empty() ? "" : ", ") + k;
            badView(spec, "unknown key '" + key + "' for a " + spec.kindName + " view (known: " +
                          known + ")");
        }
        if (std::find(seen.begin(), seen.end(), key) != seen.end())
            badView(spec, "key '" + key + "' given twice");
        seen.push_back(key);
        const std::string value = item.substr(eq + 1);
        if (key == "size")
            spec.size = parseSize(spec, value);
        else if (key == "elev")
            parseElevations(spec, value);
        else
        {
            const double x = parseNumber(spec, key, value);
            (key == "yaw" ? spec.yaw : key == "pitch" ? spec.pitch : key == "roll" ? spec.roll
                           : key == "fov" ? spec.fov : spec.yawRate) = x;
        }
    }
    if (spec.kind == Kind::Perspective && !(spec.fov > 0 && spec.fov < 180))
        badView(spec, "fov must be in (0, 180) degrees");
    if (spec.kind == Kind::Panorama &&
        !(spec.minElevation > -90 && spec.minElevation < spec.maxElevation && spec.maxElevation < 90))
        badView(spec, "a panorama needs -90 < MIN < MAX < 90 in elev=MIN..MAX");
    if (spec.kind == Kind::LongLat &&
        !(spec.minElevation >= -90 && spec.minElevation < spec.maxElevation && spec.maxElevation <= 90))
        badView(spec, "a longlat view needs -90 <= MIN < MAX <= 90 in elev=MIN..MAX");
    if (spec.kind == Kind::LongLat && spec.size.height < 2)
        badView(spec, "a longlat view needs at least 2 rows");
    return spec;
}

/// The --view arguments in their order (cv::CommandLineParser keeps only one of them).
std::vector<ViewSpec> viewSpecs()
{
    std::vector<ViewSpec> specs;
    for (int i = 1; i < gArgc; ++i)
    {
        std::string arg = gArgv[i];
        arg.erase(0, arg.find_first_not_of('-'));
        if (arg.compare(0, 4, "view") != 0 || (arg.size() > 4 && arg[4] != '='))
            continue;
        if (arg.size() <= 5)
            throw std::runtime_error("--view needs a specification: --view=perspective:pitch=60 "
                                     "(see --help)");
        specs.push_back(parseViewSpec(arg.substr(5)));
    }
    if (specs.empty())
        throw std::runtime_error("at least one --view is required (see --help)");
    return specs;
}

// ---------------------------------------------------------------------------------------------
// The geometry of the views (docs/unwarping.md, "Views")

struct ViewGeometry
{
    int view;
    cv::Matx33d newK;
    cv::Matx33d R;
};

ViewGeometry viewGeometry(const ViewSpec& spec, double yaw)
{
    switch (spec.kind)
    {
    case Kind::Perspective:
        return {op::VIEW_PERSPECTIVE, op::perspectiveViewMatrix(spec.size, spec.fov),
                op::viewRotation(yaw, spec.pitch, spec.roll)};
    case Kind::Panorama:
        return {op::VIEW_CYLINDRICAL,
                op::panoramaViewMatrix(spec.size, spec.minElevation, spec.maxElevation),
                op::viewRotation(yaw, 0, 0)};
    case Kind::LongLat:
        return {op::VIEW_LONGLAT,
                op::longLatViewMatrix(spec.size, spec.minElevation, spec.maxElevation),
                op::longLatViewRotation(yaw)};
    }
    CV_Error(cv::Error::StsInternal, "unknown view kind");
}

// ---------------------------------------------------------------------------------------------
// Files

/// PATH itself with one view; PATH's stem + "_index_kind" + its extension with several.
std::string perViewPath(const std::string& path, size_t index, size_t count, const std::string& kind)
{
    if (count == 1)
        return path;
    const std::filesystem::path p(path);
    const std::string tag = "_" + std::to_string(index) + "_" + kind;
    // A compressed name keeps both of its extensions: maps.yml.gz -> maps_0_panorama.yml.gz.
    std::filesystem::path stem = p.stem(), extension = p.extension();
    if (extension == ".gz" && stem.has_extension())
        extension = stem.extension().string() + ".gz", stem = stem.stem();
    return (p.parent_path() / (stem.string() + tag + extension.string())).string();
}

/// PREFIX (no extension to keep) with "_index_kind" appended with several views.
std::string perViewPrefix(const std::string& prefix, size_t index, size_t count, const std::string& kind)
{
    return count == 1 ? prefix : prefix + "_" + std::to_string(index) + "_" + kind;
}

/// Throws a one-line message unless path can be created or overwritten.
void checkWritable(const std::string& path)
{
    const std::filesystem::path p(path);
    const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
    if (::access(dir.c_str(), W_OK) != 0 ||
        (::access(path.c_str(), F_OK) == 0 && ::access(path.c_str(), W_OK) != 0))
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

bool isSequencePattern(const std::string& path)
{
    return path.find('%') != std::string::npos;
}

std::string lowerExtension(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

/// The fourccs tried, in order, for a video extension: each opens here without FFmpeg's
/// fallback to another tag (which prints on stderr). H.264 needs an encoder in FFmpeg
/// (libx264 in Debian's); MPEG-4 part 2 and Motion JPEG are FFmpeg's own.
std::vector<int> fourccsFor(const std::string& path)
{
    const std::string ext = lowerExtension(path);
    if (ext == ".avi" || ext == ".mkv")
        return {cv::VideoWriter::fourcc('M', 'J', 'P', 'G')};
    if (ext == ".mp4" || ext == ".mov")
        return {cv::VideoWriter::fourcc('a', 'v', 'c', '1'), cv::VideoWriter::fourcc('m', 'p', '4', 'v')};
    return {};
}

std::string fourccName(int fourcc)
{
    std::string s(4, ' ');
    for (int i = 0; i < 4; ++i)
        s[i] = static_cast<char>((fourcc >> (8 * i)) & 255);
    return s;
}

/// Encodes `image` by the extension of `path` and writes it whole (see writeFileReplacing).
void writeImage(const std::string& path, const cv::Mat& image, const std::vector<int>& params = {})
{
    std::vector<uchar> bytes;
    bool encoded = false;
    try
    {
        encoded = cv::imencode(std::filesystem::path(path).extension().string(), image, bytes,
                               params);
    }
    catch (const cv::Exception&)
    {
    }
    if (!encoded)
        throw std::runtime_error("cannot write " + path + ": cannot encode the image");
    omnipara_samples::writeFileReplacing(path, std::string(bytes.begin(), bytes.end()));
}

/// Whether a finished video file holds `frames` frames: its index says so and the last one
/// decodes (a muxer that could not write everything may still have rewritten its header).
bool holdsFrames(const std::string& path, int frames)
{
    cv::VideoCapture capture(path);
    if (!capture.isOpened() || capture.get(cv::CAP_PROP_FRAME_COUNT) != frames)
        return false;
    cv::Mat last;
    return frames == 0 ||
           (capture.set(cv::CAP_PROP_POS_FRAMES, frames - 1) && capture.read(last) &&
            !last.empty() && capture.get(cv::CAP_PROP_POS_FRAMES) == frames);
}

/// Whether at least one frame of path decodes.
bool hasReadableFrame(const std::string& path)
{
    cv::VideoCapture capture(path);
    cv::Mat frame;
    return capture.isOpened() && capture.read(frame) && !frame.empty();
}

/// One view's video output. A video file is written to a temporary file beside the output and
/// renamed to it once it is complete and holds every frame, so a failed run leaves what was at
/// the output untouched; the frames of a run that fails half-way are kept, in a closed and
/// readable file, at STEM.partial.EXT. An image sequence is written frame by frame, each image
/// whole.
class VideoOutput
{
public:
    VideoOutput(const std::string& path, double fps, cv::Size size, bool color) : path_(path)
    {
        if (isSequencePattern(path))
        {
            sequence_ = true;
            return;
        }
        const std::vector<int> fourccs = fourccsFor(path);
        if (fourccs.empty())
            throw std::runtime_error("unsupported video extension of " + path + " (known: .avi, "
                                     ".mkv, .mp4, .mov, or an image sequence such as "
                                     "frame_%04d.png)");
        temp_ = omnipara_samples::temporaryPathFor(path, "partial");
        std::string tried;
        for (int fourcc : fourccs)
        {
            if (writer_.open(temp_, fourcc, fps, size, color))
                return;
            tried += (tried.empty() ? "" : ", ") + fourccName(fourcc);
        }
        std::remove(temp_.c_str());
        throw std::runtime_error("cannot open " + path + " for writing with codec " + tried +
                                 " (not in this OpenCV's video backends?)");
    }
    VideoOutput(const VideoOutput&) = delete;
    VideoOutput& operator=(const VideoOutput&) = delete;
    ~VideoOutput()
    {
        if (!temp_.empty())
        {
            writer_.release();
            std::remove(temp_.c_str());
        }
    }

    void write(const cv::Mat& frame)
    {
        if (sequence_)
            writeImage(cv::format(path_.c_str(), frames_), frame);
        else
            writer_.write(frame);
        ++frames_;
    }

    /// Closes the video and renames it to the output; throws when the file does not hold
    /// every frame (the disk filled up, a write failed).
    void finish()
    {
        if (sequence_ || temp_.empty())
            return;
        writer_.release();
        if (!holdsFrames(temp_, frames_))
        {
            const std::string kept = keepPartial("what fitted in the file is in");
            throw std::runtime_error(cv::format("cannot write %s: the video file is incomplete "
                                                "(disk full?) after %d frames%s", path_.c_str(),
                                                frames_, kept.c_str()));
        }
        if (std::rename(temp_.c_str(), path_.c_str()) != 0)
        {
            const int error = errno;
            std::remove(temp_.c_str());
            temp_.clear();
            throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(error));
        }
        temp_.clear();
    }

    /// After a failure: closes the video and keeps the frames written so far at
    /// STEM.partial.EXT; returns the words to add to the error ("" when nothing is kept).
    std::string abandon()
    {
        if (sequence_)
            return frames_ > 0 ? cv::format("; %d frames written to %s", frames_, path_.c_str())
                               : std::string();
        if (temp_.empty())
            return "";
        writer_.release();
        return keepPartial("the frames written so far are in");
    }

private:
    /// Moves a video with a readable frame to STEM.partial.EXT and returns "; NOTE PATH";
    /// removes any other.
    std::string keepPartial(const char* note)
    {
        std::string kept;
        if (frames_ > 0 && hasReadableFrame(temp_))
        {
            const std::filesystem::path p(path_);
            const std::string partial =
                    (p.parent_path() / (p.stem().string() + ".partial" + p.extension().string()))
                            .string();
            if (std::rename(temp_.c_str(), partial.c_str()) == 0)
                kept = cv::format("; %s %s", note, partial.c_str());
        }
        std::remove(temp_.c_str());
        temp_.clear();
        return kept;
    }

    std::string path_, temp_;
    bool sequence_ = false;
    cv::VideoWriter writer_;
    int frames_ = 0;
};

void saveMaps(const std::string& path, const cv::Mat& mapX, const cv::Mat& mapY)
{
    if (std::filesystem::path(path).extension() == ".gz")
    {
        // cv::FileStorage compresses a file named *.gz itself (not one written to memory).
        cv::FileStorage fs(path, cv::FileStorage::WRITE);
        if (!fs.isOpened())
            throw std::runtime_error("cannot write " + path + ": not a YAML, JSON or XML file "
                                     "name with .gz");
        fs << "map_x" << mapX << "map_y" << mapY;
        fs.release();
        return;
    }
    cv::FileStorage fs = omnipara_samples::memoryStorageFor(path);
    fs << "map_x" << mapX << "map_y" << mapY;
    omnipara_samples::writeFileReplacing(path, fs.releaseAndGetString());
}

/// ffmpeg's remap filter takes two 16-bit gray images of the output's size: the source column
/// and row of each output pixel (nearest neighbour); a value beyond the source (x >= width or
/// y >= height) gives the fill color, black by default. Outside pixels get 65535 in both.
void saveFfmpegMaps(const std::string& prefix, const cv::Mat& mapX, const cv::Mat& mapY,
                    cv::Size srcSize)
{
    cv::Mat xmap(mapX.size(), CV_16UC1), ymap(mapX.size(), CV_16UC1);
    for (int v = 0; v < mapX.rows; ++v)
        for (int u = 0; u < mapX.cols; ++u)
        {
            const int x = cvRound(mapX.at<float>(v, u)), y = cvRound(mapY.at<float>(v, u));
            const bool inside = x >= 0 && y >= 0 && x < srcSize.width && y < srcSize.height;
            xmap.at<ushort>(v, u) = static_cast<ushort>(inside ? x : 65535);
            ymap.at<ushort>(v, u) = static_cast<ushort>(inside ? y : 65535);
        }
    const std::vector<int> binary = {cv::IMWRITE_PXM_BINARY, 1};
    for (const auto& [name, map] : {std::make_pair(prefix + "_xmap.pgm", xmap),
                                    std::make_pair(prefix + "_ymap.pgm", ymap)})
    {
        checkWritable(name);
        writeImage(name, map, binary);
    }
}

// ---------------------------------------------------------------------------------------------
// Input

struct Input
{
    std::string name;
    bool still = false;
    cv::VideoCapture capture;
    cv::Mat first;      ///< the first frame, or the image
    double fps = 25;    ///< of the input (25 when it does not say)
    int frameCount = 0; ///< announced by the input, 0 when unknown
};

Input openInput(const std::string& name)
{
    Input in;
    in.name = name;
    const bool device = !name.empty() && name.find_first_not_of("0123456789") == std::string::npos;
    if (device)
    {
        if (!in.capture.open(std::stoi(name)))
            throw std::runtime_error("cannot open camera device " + name);
    }
    else
    {
        if (!isSequencePattern(name) && !std::filesystem::exists(name))
            throw std::runtime_error("cannot read " + name + ": no such file");
        if (!isSequencePattern(name) && cv::haveImageReader(name))
        {
            in.still = true;
            // The decoders print what is wrong (a truncated JPEG still decodes, with a gray
            // bottom, after "Premature end of JPEG file"): a complaint is a damaged image.
            const std::string complaint = omnipara_samples::firstLine(
                    omnipara_samples::capturingStderr([&] {
                        in.first = cv::imread(name, cv::IMREAD_UNCHANGED);
                    }));
            if (in.first.empty() || complaint.find("Premature end") != std::string::npos ||
                complaint.find("Corrupt") != std::string::npos)
                throw std::runtime_error("cannot decode the image " + name +
                                         (complaint.empty() ? "" : ": " + complaint));
            if (in.first.depth() != CV_8U || in.first.channels() == 2)
                throw std::runtime_error(name + ": only 8-bit gray, BGR or BGRA images are handled");
            return in;
        }
        if (!in.capture.open(name))
            throw std::runtime_error("cannot read " + name + " as an image or a video");
    }
    const double fps = in.capture.get(cv::CAP_PROP_FPS);
    if (fps > 0 && std::isfinite(fps))
        in.fps = fps;
    const double count = in.capture.get(cv::CAP_PROP_FRAME_COUNT);
    if (count > 0 && std::isfinite(count))
        in.frameCount = static_cast<int>(count);
    if (!in.capture.read(in.first) || in.first.empty())
        throw std::runtime_error(name + ": no frame could be read");
    return in;
}

// ---------------------------------------------------------------------------------------------
// Progress on a terminal

class Progress
{
public:
    /// Shows the first frame at once, then every quarter of a second.
    explicit Progress(int total) : total_(total), start_(Clock::now()),
                                   last_(start_ - std::chrono::seconds(1)),
                                   enabled_(::isatty(STDERR_FILENO) != 0) {}
    ~Progress() { finish(); }

    /// Shows the last count and ends the line, before the summary or an error.
    void finish()
    {
        if (!shown_)
            return;
        show(frame_);
        std::fprintf(stderr, "\n");
        shown_ = false;
    }

    void update(int frame)
    {
        frame_ = frame;
        const Clock::time_point now = Clock::now();
        if (enabled_ && now - last_ >= std::chrono::milliseconds(250))
            show(frame);
    }

private:
    void show(int frame)
    {
        const Clock::time_point now = Clock::now();
        last_ = now;
        shown_ = true;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const double fps = elapsed > 0 ? frame / elapsed : 0;
        if (total_ > 0)
        {
            const int width = 30, done = std::min(width, width * frame / total_);
            const int eta = fps > 0 ? static_cast<int>(std::max(0, total_ - frame) / fps) : 0;
            std::fprintf(stderr, "\r[%s%s] frame %d/%d  %.1f fps  ETA %d:%02d ",
                         std::string(done, '#').c_str(), std::string(width - done, '.').c_str(),
                         frame, total_, fps, eta / 60, eta % 60);
        }
        else
            std::fprintf(stderr, "\rframe %d  %.1f fps ", frame, fps);
        std::fflush(stderr);
    }

    using Clock = std::chrono::steady_clock;
    int total_, frame_ = 0;
    Clock::time_point start_, last_;
    bool enabled_, shown_ = false;
};

// ---------------------------------------------------------------------------------------------

struct View
{
    ViewSpec spec;
    std::string output;
    cv::Ptr<op::Unwarper> unwarper;
    std::unique_ptr<VideoOutput> writer;
    cv::Mat frame;
};

/// The command line but the views.
struct Options
{
    std::string cameraPath, inputName, outputPath, mapsPath, ffmpegPrefix;
    double cameraFov = 360;
};

/// The options but the views (viewSpecs), checked before anything is read.
Options readOptions(const cv::CommandLineParser& parser)
{
    Options o;
    o.cameraPath = parser.get<std::string>("camera");
    o.inputName = parser.get<std::string>("input");
    o.outputPath = parser.get<std::string>("output");
    o.mapsPath = parser.get<std::string>("save-maps");
    o.ffmpegPrefix = parser.get<std::string>("save-ffmpeg-maps");
    o.cameraFov = parser.get<double>("fov");
    if (!parser.check())
        throw std::runtime_error("malformed option value (see --help)");
    if (o.cameraPath.empty())
        throw std::runtime_error("--camera is required (see --help)");
    if (o.outputPath.empty() && o.mapsPath.empty() && o.ffmpegPrefix.empty())
        throw std::runtime_error("--output (or --save-maps, --save-ffmpeg-maps) is required (see --help)");
    if (!o.outputPath.empty() && o.inputName.empty())
        throw std::runtime_error("--input is required with --output (see --help)");
    if (!(o.cameraFov > 0 && o.cameraFov <= 360))
        throw std::runtime_error("--fov must be in (0, 360] degrees");
    return o;
}

/// The camera of the unified model: K, the lens distortion and xi (the ideal camera for a file
/// without them), and the image size of the file (empty when it gives none).
struct Camera
{
    cv::Mat K, D;
    double xi = 1;
    cv::Size size;
};

/// Opens --input and checks its size against the camera file's.
void openInputForCamera(const std::string& name, const Camera& camera, Input& input)
{
    input = openInput(name);
    if (!camera.size.empty() && input.first.size() != camera.size)
        throw std::runtime_error(name + " is " + std::to_string(input.first.cols) + "x" +
                                 std::to_string(input.first.rows) + " but the camera file is for " +
                                 std::to_string(camera.size.width) + "x" +
                                 std::to_string(camera.size.height) + " images");
}

/// Names every view's output and checks that each can be written, before any is written.
void assignOutputs(std::vector<View>& views, const std::string& outputPath, bool stillInput)
{
    const bool imageOutput = !isSequencePattern(outputPath) && cv::haveImageWriter(outputPath);
    if (stillInput && !imageOutput)
        throw std::runtime_error("an image input needs an image output (.png, .jpg, ...), not " +
                                 outputPath);
    if (!stillInput && imageOutput)
        throw std::runtime_error("a video input needs a video output (.avi, .mkv, .mp4, .mov) or "
                                 "an image sequence (frame_%04d.png), not " + outputPath);
    if (!stillInput && !isSequencePattern(outputPath) && fourccsFor(outputPath).empty())
        throw std::runtime_error("unsupported video extension of " + outputPath + " (known: "
                                 ".avi, .mkv, .mp4, .mov, or an image sequence such as "
                                 "frame_%04d.png)");
    const size_t n = views.size();
    for (size_t i = 0; i < n; ++i)
    {
        views[i].output = perViewPath(outputPath, i, n, views[i].spec.kindName);
        checkWritable(views[i].output);
    }
}

/// Each view's maps at time 0: written for --save-maps and --save-ffmpeg-maps, and with
/// --output the view's Unwarper (a table from these maps for a view that does not turn).
void prepareViews(std::vector<View>& views, const Options& o, const Camera& camera,
                  cv::Size srcSize, int srcType)
{
    const size_t n = views.size();
    for (size_t i = 0; i < n; ++i)
    {
        View& view = views[i];
        const ViewGeometry g = viewGeometry(view.spec, view.spec.yaw);
        cv::Mat mapX, mapY;
        op::initUnwarpMaps(camera.K, camera.D, camera.xi, g.R, g.newK, view.spec.size, CV_32FC1,
                           mapX, mapY, g.view, o.cameraFov);
        if (!o.mapsPath.empty())
        {
            const std::string path = perViewPath(o.mapsPath, i, n, view.spec.kindName);
            checkWritable(path);
            saveMaps(path, mapX, mapY);
        }
        if (!o.ffmpegPrefix.empty())
            saveFfmpegMaps(perViewPrefix(o.ffmpegPrefix, i, n, view.spec.kindName), mapX, mapY, srcSize);
        if (o.outputPath.empty())
            continue;
        if (view.spec.yawRate == 0)
            view.unwarper = op::Unwarper::create(mapX, mapY, srcSize, srcType);
        else
            view.unwarper = op::Unwarper::createView(camera.K, camera.D, camera.xi, g.view, g.newK,
                                                     view.spec.size, srcSize, srcType, o.cameraFov);
    }
}

/// Unwarps an image through every view and writes each view's image.
int unwarpImage(std::vector<View>& views, const cv::Mat& image)
{
    for (View& view : views)
    {
        view.unwarper->apply(image, view.frame);
        writeImage(view.output, view.frame);
        std::printf("%s\n", view.output.c_str());
    }
    return 0;
}

/// The frames of a video run: written, and skipped because they did not decode.
struct FrameCounts
{
    int written = 0, skipped = 0;
};

/// A frame of the input and its position (skipped frames included), which sets its time.
struct InputFrame
{
    cv::Mat image;
    int index = 0;
};

/// Aims the views that turn at time t, then unwarps the frame through every view, one image
/// each in `out`.
void unwarpFrame(std::vector<View>& views, const cv::Mat& frame, double t, std::vector<cv::Mat>& out)
{
    out.resize(views.size());
    for (size_t v = 0; v < views.size(); ++v)
    {
        const ViewSpec& spec = views[v].spec;
        if (spec.yawRate != 0)
            views[v].unwarper->setRotation(viewGeometry(spec, spec.yaw + spec.yawRate * t).R);
        views[v].unwarper->apply(frame, out[v]);
    }
}

/// Reads the next frame that decodes and returns how many reads failed before it; -1 at the end
/// of the input or on an interrupt. A read that fails is a frame that did not decode if a later
/// one does, else the end.
int readNextFrame(cv::VideoCapture& capture, cv::Mat& frame)
{
    const int kMaxRetries = 8;
    int failures = 0;
    while (!(capture.read(frame) && !frame.empty()))
        if (++failures > kMaxRetries || gInterrupted)
            return -1;
    return failures;
}

/// Unwarps every frame of the input, from its first, until it ends or the user interrupts:
/// decoding, unwarping and encoding overlap (frame_pipeline.hpp). A failure half-way closes
/// every video and keeps the frames written so far.
FrameCounts unwarpFrames(std::vector<View>& views, Input& input, cv::Size srcSize, int srcType,
                         Progress& progress)
{
    auto abandonAll = [&](const std::string& message) {
        progress.finish();
        std::string kept;
        for (View& view : views)
            kept += view.writer->abandon();
        return std::runtime_error(message + kept);
    };
    FrameCounts counts;
    bool first = true;
    int nextIndex = 0;  // of the frame that the next read returns, if it decodes
    const std::function<bool(InputFrame&)> read = [&](InputFrame& in) {
        if (gInterrupted)
            return false;
        if (first)
        {
            first = false;
            in.image = input.first;
        }
        else
        {
            const int failures = readNextFrame(input.capture, in.image);
            if (failures < 0)
                return false;
            counts.skipped += failures;
            nextIndex += failures;
        }
        in.index = nextIndex++;
        return true;
    };
    const std::function<void(const InputFrame&, std::vector<cv::Mat>&)> unwarp =
            [&](const InputFrame& in, std::vector<cv::Mat>& out) {
                if (in.image.size() != srcSize || in.image.type() != srcType)
                    throw std::runtime_error(input.name + ": frame " + std::to_string(in.index) +
                                             " changes the size or type of the frames");
                unwarpFrame(views, in.image, in.index / input.fps, out);
            };
    const std::function<void(const std::vector<cv::Mat>&)> write = [&](const std::vector<cv::Mat>& out) {
        for (size_t v = 0; v < views.size(); ++v)
            views[v].writer->write(out[v]);
        ++counts.written;
        progress.update(counts.written);
    };
    try
    {
        omnipara_samples::runFramePipeline(read, unwarp, write);
    }
    catch (const cv::Exception& e)
    {
        throw abandonAll(e.err);
    }
    catch (const std::exception& e)
    {
        throw abandonAll(e.what());
    }
    return counts;
}

/// Finishes every video, even after one that fails; throws their failures in one line.
void finishVideos(std::vector<View>& views)
{
    std::string failure;
    for (View& view : views)
        try
        {
            view.writer->finish();
        }
        catch (const std::exception& e)
        {
            failure += (failure.empty() ? "" : "; ") + std::string(e.what());
        }
    if (!failure.empty())
        throw std::runtime_error(failure);
}

/// Prints what a video run wrote (on stderr after an interrupt) and returns the exit status.
int reportVideos(const std::vector<View>& views, const FrameCounts& counts, int frameCount)
{
    std::string outputs;
    for (const View& view : views)
        outputs += (outputs.empty() ? "" : ", ") + view.output;
    if (gInterrupted)
    {
        std::fprintf(stderr, "omnipara_unwarp: interrupted after %d frames; %s closed\n",
                     counts.written, outputs.c_str());
        return 130;
    }
    const int written = counts.written, skipped = counts.skipped;
    std::printf("%d frames written to %s", written, outputs.c_str());
    if (skipped > 0)
        std::printf("; skipped %d frame%s that failed to decode", skipped, skipped == 1 ? "" : "s");
    if (frameCount > 0 && written + skipped < frameCount)
        std::printf("; the input ended after %d of the %d frames it announces", written + skipped,
                    frameCount);
    std::printf("\n");
    return 0;
}

/// Unwarps a video, a sequence or a device through every view into the views' videos.
int unwarpVideo(std::vector<View>& views, Input& input, cv::Size srcSize, int srcType)
{
    const bool color = input.first.channels() != 1;
    for (View& view : views)
        view.writer = std::make_unique<VideoOutput>(view.output, input.fps, view.spec.size, color);
    Progress progress(input.frameCount);
    const FrameCounts counts = unwarpFrames(views, input, srcSize, srcType, progress);
    // An interrupted run keeps its frames at the outputs: the user chose to stop.
    progress.finish();
    finishVideos(views);
    return reportVideos(views, counts, input.frameCount);
}

int run(const cv::CommandLineParser& parser)
{
    std::signal(SIGINT, onInterrupt);
    const Options options = readOptions(parser);
    std::vector<View> views;
    for (const ViewSpec& spec : viewSpecs())
        views.push_back({spec, "", nullptr, nullptr, cv::Mat()});
    Camera camera;
    op::readCameraFile(options.cameraPath, camera.K, camera.D, camera.xi, camera.size);

    Input input;
    if (!options.inputName.empty())
        openInputForCamera(options.inputName, camera, input);
    const cv::Size srcSize = options.inputName.empty() ? camera.size : input.first.size();
    if (!options.ffmpegPrefix.empty() && srcSize.empty())
        throw std::runtime_error("--save-ffmpeg-maps needs the image size: from --input or the "
                                 "camera file's image_width and image_height");
    if (!options.outputPath.empty())
        assignOutputs(views, options.outputPath, input.still);
    const int srcType = input.first.empty() ? CV_8UC3 : input.first.type();
    prepareViews(views, options, camera, srcSize, srcType);
    if (options.outputPath.empty())
    {
        std::printf("maps of %zu view%s written\n", views.size(), views.size() == 1 ? "" : "s");
        return 0;
    }
    if (input.still)
        return unwarpImage(views, input.first);
    return unwarpVideo(views, input, srcSize, srcType);
}

}  // namespace

int main(int argc, char** argv)
{
    // FFmpeg's own log lines would break the one-line errors (OPENCV_FFMPEG_LOGLEVEL set by
    // the user wins).
    setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
    gArgc = argc;
    gArgv = argv;
    return omnipara_samples::runMain(argc, argv, "omnipara_unwarp", kKeys, run);
}
