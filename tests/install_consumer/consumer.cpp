// Uses the installed omnipara through its public header only: calibrates a simulated scene
// and compares the estimate with the truth. Exits non-zero when it is off.
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/omnipara.hpp>

int main()
{
    cv::omnipara::SimulationParams scene;  // the paper's: 20 lines of 20 points, 1 px noise
    std::vector<cv::Mat> lines;
    cv::Mat trueK, normals;
    cv::omnipara::simulateLineImages(scene, lines, trueK, normals);

    cv::Matx33d K;
    const double rms = cv::omnipara::calibrateParacatadioptric(lines, K);

    double f, aspect, skew, trueF, trueAspect, trueSkew;
    cv::Point2d center, trueCenter;
    cv::omnipara::decomposeCameraMatrix(K, f, center, aspect, skew);
    cv::omnipara::decomposeCameraMatrix(trueK, trueF, trueCenter, trueAspect, trueSkew);
    std::printf("consumer: rms %.3f px, f %.2f (true %.2f), center (%.2f, %.2f) "
                "(true (%.2f, %.2f))\n",
                rms, f, trueF, center.x, center.y, trueCenter.x, trueCenter.y);
    // 1 px noise on 400 points: the paper's Fig. 3 puts the error of f at a few pixels.
    const bool ok = std::abs(f - trueF) < 5 && cv::norm(center - trueCenter) < 5 && rms < 2;
    return ok ? 0 : 1;
}
