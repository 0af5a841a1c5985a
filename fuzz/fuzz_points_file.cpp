// libFuzzer harness: the points-file reader of omnipara_calibrate
// (opencv2/omnipara/detail/points_file.hpp) on arbitrary bytes. Its failures are
// std::runtime_error with one line (what the sample prints); no other exception, no crash, and
// what it returns is what calibrateParacatadioptric takes.
#include <stdexcept>

#include <opencv2/omnipara/detail/points_file.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    const std::string& path = omnipara_fuzz::scratchFile("points_file", ".yml");
    omnipara_fuzz::writeFile(path, data, size);
    std::vector<cv::Mat> lines;
    cv::Mat truth;
    try
    {
        const cv::FileStorage fs = cv::omnipara::detail::openStorage(path, "points file");
        lines = cv::omnipara::detail::readLines(fs, path);
        truth = cv::omnipara::detail::readTrueCameraMatrix(fs, path);
    }
    catch (const std::runtime_error& e)
    {
        const std::string message = e.what();
        // One line that names the file.
        OMNIPARA_FUZZ_REQUIRE(message.compare(0, path.size(), path) == 0);
        OMNIPARA_FUZZ_REQUIRE(message.find('\n') == std::string::npos);
        return 0;
    }
    for (const cv::Mat& m : lines)
        OMNIPARA_FUZZ_REQUIRE(m.depth() == CV_64F && !m.empty() &&
                              ((m.channels() == 1 && m.cols == 2) || m.channels() == 2));
    OMNIPARA_FUZZ_REQUIRE(truth.empty() || (truth.rows == 3 && truth.cols == 3));
    // The sample hands the lines to the calibration: it must answer or throw cv::Exception.
    if (lines.size() <= 8)
    {
        cv::Matx33d K;
        try
        {
            cv::omnipara::calibrateParacatadioptric(lines, K);
        }
        catch (const cv::Exception&)
        {
        }
    }
    return 0;
}
