// Built with the flags of `pkg-config --cflags --libs omnipara` alone (scripts/test_install.sh).
#include <cmath>
#include <cstdio>

#include <opencv2/omnipara.hpp>

int main()
{
    const cv::Matx33d K = cv::omnipara::composeCameraMatrix(120, cv::Point2d(320, 240), 1.0, 0.0);
    double f, aspect, skew;
    cv::Point2d center;
    cv::omnipara::decomposeCameraMatrix(K, f, center, aspect, skew);
    std::printf("pkgconfig_consumer: f %.3f, center (%.3f, %.3f)\n", f, center.x, center.y);
    return std::abs(f - 120) < 1e-9 && cv::norm(center - cv::Point2d(320, 240)) < 1e-9 ? 0 : 1;
}
