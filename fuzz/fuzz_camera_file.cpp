// libFuzzer harness: readCameraFile on arbitrary bytes (malformed YAML, JSON and XML, missing
// keys, wrong types, absurd matrix sizes, bad distortion_coefficients and xi). The bytes are
// written to a file of this process, since readCameraFile takes a path. Any cv::Exception is an
// accepted answer; a camera that is returned must be one that the rest of the library takes,
// and the two forms must agree: the form with D and xi reads what the form with K alone reads,
// and the form with K alone refuses every camera with distortion or xi != 1.
#include <cmath>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    omnipara_fuzz::quietOpenCV();
    // FileStorage tells YAML, JSON and XML apart by their first bytes, not by the extension.
    const std::string& path = omnipara_fuzz::scratchFile("camera_file", ".yml");
    omnipara_fuzz::writeFile(path, data, size);
    // The form with K alone: whether it reads the file, and what.
    cv::Mat K2;
    cv::Size size2;
    auto readsWithKAlone = [&] {
        try
        {
            cv::omnipara::readCameraFile(path, K2, size2);
            return true;
        }
        catch (const cv::Exception&)
        {
            return false;
        }
    };
    cv::Mat K, D;
    double xi = -1;
    cv::Size imageSize;
    try
    {
        cv::omnipara::readCameraFile(path, K, D, xi, imageSize);
    }
    catch (const cv::Exception&)
    {
        // The form with K alone reads nothing that the full form refuses.
        OMNIPARA_FUZZ_REQUIRE(!readsWithKAlone());
        return 0;
    }
    OMNIPARA_FUZZ_REQUIRE(K.rows == 3 && K.cols == 3 && K.type() == CV_64F);
    OMNIPARA_FUZZ_REQUIRE(D.rows == 1 && D.cols == 4 && D.type() == CV_64F);
    OMNIPARA_FUZZ_REQUIRE(cv::checkRange(D));
    OMNIPARA_FUZZ_REQUIRE(std::isfinite(xi) && xi >= 0);
    OMNIPARA_FUZZ_REQUIRE(imageSize == cv::Size() ||
                          (imageSize.width > 0 && imageSize.height > 0));
    // The camera read must decompose and back-project without complaint.
    double f, aspect, skew;
    cv::Point2d center;
    cv::omnipara::decomposeCameraMatrix(K, f, center, aspect, skew);
    OMNIPARA_FUZZ_REQUIRE(f > 0 && aspect > 0);
    cv::Mat rays;
    cv::omnipara::backprojectPoints(cv::Mat(1, 1, CV_64FC2, cv::Scalar(center.x, center.y)), rays,
                                    K, D, xi);
    // The form with K alone: the same K for an ideal camera, a refusal for any other.
    const bool ideal = xi == 1 && cv::countNonZero(D) == 0;
    const bool read = readsWithKAlone();
    OMNIPARA_FUZZ_REQUIRE(read == ideal);
    if (read)
        OMNIPARA_FUZZ_REQUIRE(cv::norm(K2, K, cv::NORM_INF) == 0 && size2 == imageSize);
    return 0;
}
