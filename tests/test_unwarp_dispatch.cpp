// The unwarping tests run once per instruction set (tests/CMakeLists.txt); this checks that each
// run really has the instruction sets it claims, so that a misspelt OPENCV_CPU_DISABLE cannot
// turn the narrower runs into repeats of the widest.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

TEST(UnwarpKernels, RunWithTheInstructionSetsTheirTestClaims)
{
    const char* disabled = std::getenv("OPENCV_CPU_DISABLE");
    if (!disabled)
        GTEST_SKIP() << "the run of the widest instruction set";
    const std::string features(disabled);
    if (features.find("AVX512VBMI") != std::string::npos)
    {
        EXPECT_FALSE(cv::checkHardwareSupport(CV_CPU_AVX_512VBMI));
    }
    if (features.find("AVX512-SKX") != std::string::npos)
    {
        EXPECT_FALSE(cv::checkHardwareSupport(CV_CPU_AVX512_SKX));
    }
    if (features.find("AVX2") != std::string::npos)
    {
        EXPECT_FALSE(cv::checkHardwareSupport(CV_CPU_AVX2));
    }
}
