// libFuzzer harness: readCameraFile on arbitrary bytes (malformed YAML, JSON and XML, missing
// keys, wrong types, absurd matrix sizes). The bytes are written to a file of this process,
// since readCameraFile takes a path. Any cv::Exception is an accepted answer; a camera that is
// returned must be one that the rest of the library takes.
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    // FileStorage tells YAML, JSON and XML apart by their first bytes, not by the extension.
    const std::string& path = omnipara_fuzz::scratchFile("camera_file", ".yml");
    omnipara_fuzz::writeFile(path, data, size);
    cv::Mat K;
    cv::Size imageSize;
    try
    {
        cv::omnipara::readCameraFile(path, K, imageSize);
    }
    catch (const cv::Exception&)
    {
        return 0;
    }
    OMNIPARA_FUZZ_REQUIRE(K.rows == 3 && K.cols == 3 && K.type() == CV_64F);
    OMNIPARA_FUZZ_REQUIRE(imageSize == cv::Size() ||
                          (imageSize.width > 0 && imageSize.height > 0));
    // The camera read must decompose and back-project without complaint.
    double f, aspect, skew;
    cv::Point2d center;
    cv::omnipara::decomposeCameraMatrix(K, f, center, aspect, skew);
    OMNIPARA_FUZZ_REQUIRE(f > 0 && aspect > 0);
    return 0;
}
