// Helpers shared by the sample programs: the seeds of the simulated trials, the statistics of
// their errors and the grouping of their failures (omnipara_experiments, omnipara_accuracy),
// the check of the command line (all of them), and the writing of output files that a failure
// cannot leave half-written. Header-only; the samples are single files otherwise.
#ifndef OMNIPARA_SAMPLES_SAMPLE_UTILS_HPP
#define OMNIPARA_SAMPLES_SAMPLE_UTILS_HPP

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

namespace omnipara_samples {

// Trial t of configuration k uses the seed k * kSeedStride + t, so a run with fewer trials
// repeats the first scenes of a longer one.
const int kSeedStride = 1000000;
const int kMaxTrials = kSeedStride;

/// The median of v (NaN if v is empty).
inline double median(std::vector<double> v)
{
    if (v.empty())
        return std::numeric_limits<double>::quiet_NaN();
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    if (v.size() % 2 == 1)
        return v[mid];
    return (v[mid] + *std::max_element(v.begin(), v.begin() + mid)) / 2;
}

/// The root mean square of v (NaN if v is empty).
inline double rms(const std::vector<double>& v)
{
    if (v.empty())
        return std::numeric_limits<double>::quiet_NaN();
    double sumSquares = 0;
    for (double e : v)
        sumSquares += e * e;
    return std::sqrt(sumSquares / v.size());
}

/// Groups messages that differ only in their numbers (line indices, condition numbers).
inline std::string withoutNumbers(const std::string& message)
{
    std::string out;
    for (size_t i = 0; i < message.size(); ++i)
    {
        if (std::isdigit(static_cast<unsigned char>(message[i])))
        {
            while (i + 1 < message.size() &&
                   (std::isalnum(static_cast<unsigned char>(message[i + 1])) ||
                    message[i + 1] == '.' || message[i + 1] == '-' || message[i + 1] == '+'))
                ++i;
            out += '#';
        }
        else
            out += message[i];
    }
    return out;
}

/// Failure reasons over the whole run, by method, with their counts.
using FailureLog = std::map<std::string, int>;

inline void printFailures(const FailureLog& log)
{
    std::printf("Failure reasons over the whole run (numbers replaced by #):\n");
    if (log.empty())
        std::printf("  none\n");
    for (const auto& entry : log)
        std::printf("  %6d  %s\n", entry.second, entry.first.c_str());
    std::printf("\n");
}

/// The option names of a cv::CommandLineParser key string: "{name alias | default | help}...".
inline std::vector<std::string> optionNames(const std::string& keys)
{
    std::vector<std::string> names;
    for (size_t open = keys.find('{'); open != std::string::npos; open = keys.find('{', open + 1))
    {
        const std::string field = keys.substr(open + 1, keys.find('|', open) - open - 1);
        size_t start = field.find_first_not_of(' ');
        while (start != std::string::npos)
        {
            const size_t end = field.find(' ', start);
            names.push_back(field.substr(start, end - start));
            start = end == std::string::npos ? end : field.find_first_not_of(' ', end);
        }
    }
    return names;
}

/// cv::CommandLineParser ignores options it does not know: a typo would silently fall back to
/// the default. Throws a one-line message for any argument that is not one of `keys`' options.
inline void rejectUnknownOptions(int argc, char** argv, const char* keys)
{
    const std::vector<std::string> known = optionNames(keys);
    for (int i = 1; i < argc; ++i)
    {
        std::string arg = argv[i];
        if (arg.empty() || arg[0] != '-')
            throw std::runtime_error("unexpected argument '" + arg + "' (see --help)");
        arg.erase(0, arg.find_first_not_of('-'));
        const std::string name = arg.substr(0, arg.find('='));
        if (std::find(known.begin(), known.end(), name) == known.end())
            throw std::runtime_error("unknown option '" + std::string(argv[i]) +
                                     "' (see --help)");
    }
}

/// A path beside `path` for the file that becomes `path` once it is complete: same directory
/// (so that the rename does not cross file systems) and same extension (which picks the format
/// or container). Unique to this process.
inline std::string temporaryPathFor(const std::string& path, const std::string& tag = "tmp")
{
    const std::filesystem::path p(path);
    const std::string name = "." + p.stem().string() + "." + tag + std::to_string(::getpid()) +
                             p.extension().string();
    return (p.parent_path() / name).string();
}

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path`. Throws
/// "cannot write PATH: reason" (a full disk, a missing or read-only directory) and leaves what
/// was at `path` untouched.
inline void writeFileReplacing(const std::string& path, const std::string& bytes)
{
    // A symbolic link, a device or a pipe (/dev/stdout) is written in place: a rename would
    // replace the link or the device node itself.
    struct stat target;
    const bool inPlace = ::lstat(path.c_str(), &target) == 0 && !S_ISREG(target.st_mode);
    const std::string temp = inPlace ? path : temporaryPathFor(path);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    size_t done = 0;
    int error = 0;
    while (done < bytes.size() && error == 0)
    {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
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
        throw std::runtime_error("cannot write " + path + ": " + std::strerror(error));
    }
}

/// A cv::FileStorage written in memory (the extension of `path` picks YAML, JSON or XML);
/// writeFileReplacing(path, storage.releaseAndGetString()) then writes it.
inline cv::FileStorage memoryStorageFor(const std::string& path)
{
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    if (!fs.isOpened())
        throw std::runtime_error("cannot write " + path + ": not a YAML, JSON or XML file name");
    return fs;
}

/// Runs f with the process's stderr (fd 2) captured, and returns what was written there: the
/// image libraries print their complaints ("Premature end of JPEG file") instead of
/// returning them.
template <class F>
std::string capturingStderr(F f)
{
    std::fflush(stderr);
    std::FILE* capture = std::tmpfile();
    const int saved = capture ? ::dup(STDERR_FILENO) : -1;
    if (saved < 0)
    {
        if (capture)
            std::fclose(capture);
        f();
        return "";
    }
    ::dup2(::fileno(capture), STDERR_FILENO);
    try
    {
        f();
    }
    catch (...)
    {
        std::fflush(stderr);
        ::dup2(saved, STDERR_FILENO);
        ::close(saved);
        std::fclose(capture);
        throw;
    }
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
    std::string text;
    std::rewind(capture);
    char buffer[512];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, capture)) > 0;)
        text.append(buffer, n);
    std::fclose(capture);
    return text;
}

/// The first line of text, without its newline.
inline std::string firstLine(const std::string& text)
{
    const size_t start = text.find_first_not_of("\r\n \t");
    if (start == std::string::npos)
        return "";
    return text.substr(start, text.find_first_of("\r\n", start) - start);
}

/// The main of every sample: --help prints the usage; an unknown option, a cv::Exception or
/// another exception from `run` ends the program with status 1 and one line on stderr, in
/// place of OpenCV's log.
inline int runMain(int argc, char** argv, const char* name, const char* keys,
                   int (*run)(const cv::CommandLineParser&))
{
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    const cv::CommandLineParser parser(argc, argv, keys);
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    try
    {
        rejectUnknownOptions(argc, argv, keys);
        return run(parser);
    }
    catch (const cv::Exception& e)
    {
        std::fprintf(stderr, "%s: %s\n", name, e.err.c_str());
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "%s: %s\n", name, e.what());
    }
    return 1;
}

}  // namespace omnipara_samples

#endif  // OMNIPARA_SAMPLES_SAMPLE_UTILS_HPP
