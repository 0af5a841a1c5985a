#include <gtest/gtest.h>
#include <opencv2/omnipara.hpp>
TEST(Smoke, NoiseFree)
{
    cv::omnipara::SimulationParams p;
    p.noiseSigma = 0;
    std::vector<cv::Mat> lines;
    cv::Mat K, N;
    cv::omnipara::simulateLineImages(p, lines, K, N);
    cv::Matx33d Kest;
    double rms = cv::omnipara::calibrateParacatadioptric(lines, Kest);
    std::cout << K << "\n" << cv::Mat(Kest) << "\n" << rms << "\n";
}
