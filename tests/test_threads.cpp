// The library called from several threads at once: one Unwarper shared by threads applying it
// to different frames, calibrations, maps, simulations and camera files concurrently, each
// result equal to the one computed on a single thread. A stress test (several threads,
// several rounds, OpenCV's own parallel_for_ inside each call). Under a race detector
// (ThreadSanitizer, valgrind's helgrind) it also checks that the calls share no unsynchronised
// state; OMNIPARA_TEST_OPENCV_THREADS=1 then keeps OpenCV's own pool (TBB in Debian's build,
// whose synchronisation such tools do not see) out of the way:
//
//   OMNIPARA_TEST_OPENCV_THREADS=1 valgrind --tool=helgrind build/bin/omnipara_tests
//       --gtest_filter=Threads.* (on one line)
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/omnipara.hpp>

namespace {

namespace op = cv::omnipara;

const int kThreads = 4;

/// Sets the threads of OpenCV's parallel_for_ from OMNIPARA_TEST_OPENCV_THREADS, when given.
class OpenCVThreads : public ::testing::Environment
{
public:
    void SetUp() override
    {
        if (const char* n = std::getenv("OMNIPARA_TEST_OPENCV_THREADS"))
            cv::setNumThreads(std::atoi(n));
    }
};
const ::testing::Environment* const kOpenCVThreads =
        ::testing::AddGlobalTestEnvironment(new OpenCVThreads);

/// Runs work(t) on kThreads threads at once, t = 0 .. kThreads - 1.
void onThreads(const std::function<void(int)>& work)
{
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back(work, t);
    for (std::thread& thread : threads)
        thread.join();
}

bool sameMat(const cv::Mat& a, const cv::Mat& b)
{
    return a.size() == b.size() && a.type() == b.type() &&
           (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

const cv::Matx33d kK = op::composeCameraMatrix(110, cv::Point2d(170, 125));

std::vector<cv::Mat> frames(int count, cv::Size size, int type)
{
    cv::RNG rng(77);
    std::vector<cv::Mat> out(count);
    for (cv::Mat& f : out)
    {
        f.create(size, type);
        rng.fill(f, cv::RNG::UNIFORM, 0, 256);
    }
    return out;
}

/// Each thread applies `unwarper` to its share of the frames, several rounds over them.
void expectSharedApplyIsSequential(const op::Unwarper& unwarper)
{
    const std::vector<cv::Mat> src = frames(16, unwarper.srcSize(), unwarper.srcType());
    std::vector<cv::Mat> sequential(src.size());
    for (size_t i = 0; i < src.size(); ++i)
        unwarper.apply(src[i], sequential[i]);
    std::vector<int> mismatches(kThreads, 0);
    onThreads([&](int t) {
        for (int round = 0; round < 3; ++round)
            for (size_t i = (t + round) % kThreads; i < src.size(); i += kThreads)
            {
                cv::Mat dst;
                unwarper.apply(src[i], dst);
                mismatches[t] += !sameMat(dst, sequential[i]);
            }
    });
    for (int t = 0; t < kThreads; ++t)
        EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST(Threads, OneUnwarperFromMapsSharedByThreadsEqualsSequentialApply)
{
    const cv::Size size(200, 150);
    cv::Mat m1, m2;
    op::initUnwarpMaps(kK, cv::noArray(), 1, op::viewRotation(20, 70, 0),
                       op::perspectiveViewMatrix(size, 90), size, CV_16SC2, m1, m2);
    expectSharedApplyIsSequential(*op::Unwarper::create(m1, m2, cv::Size(340, 250), CV_8UC3));
}

TEST(Threads, OneViewUnwarperSharedByThreadsEqualsSequentialApply)
{
    const cv::Size size(360, 90);
    const cv::Ptr<op::Unwarper> unwarper = op::Unwarper::createView(
            kK, cv::noArray(), 1, op::VIEW_CYLINDRICAL, op::panoramaViewMatrix(size, -70, 0), size,
            cv::Size(340, 250), CV_8UC1);
    unwarper->setRotation(op::viewRotation(33, 0, 0));
    expectSharedApplyIsSequential(*unwarper);
}

TEST(Threads, ViewUnwarpersTurnedOnTheirOwnThreadsEqualSequentialOnes)
{
    // setRotation on one object while other objects apply: no state shared between them.
    const cv::Size size(160, 120), srcSize(340, 250);
    const std::vector<cv::Mat> src = frames(kThreads, srcSize, CV_8UC3);
    auto make = [&] {
        return op::Unwarper::createView(kK, cv::noArray(), 1, op::VIEW_PERSPECTIVE,
                                        op::perspectiveViewMatrix(size, 80), size, srcSize,
                                        CV_8UC3);
    };
    const int turns = 6;
    std::vector<std::vector<cv::Mat>> sequential(kThreads, std::vector<cv::Mat>(turns));
    const cv::Ptr<op::Unwarper> single = make();
    for (int t = 0; t < kThreads; ++t)
        for (int k = 0; k < turns; ++k)
        {
            single->setRotation(op::viewRotation(60 * k + 7 * t, 50, 0));
            single->apply(src[t], sequential[t][k]);
        }
    std::vector<int> mismatches(kThreads, 0);
    onThreads([&](int t) {
        const cv::Ptr<op::Unwarper> own = make();
        for (int k = 0; k < turns; ++k)
        {
            own->setRotation(op::viewRotation(60 * k + 7 * t, 50, 0));
            cv::Mat dst;
            own->apply(src[t], dst);
            mismatches[t] += !sameMat(dst, sequential[t][k]);
        }
    });
    for (int t = 0; t < kThreads; ++t)
        EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST(Threads, ConcurrentInitUnwarpMapsEqualsSequential)
{
    const int views[] = {op::VIEW_PERSPECTIVE, op::VIEW_CYLINDRICAL, op::VIEW_LONGLAT,
                         op::VIEW_STEREOGRAPHIC};
    const cv::Size size(180, 120);
    auto maps = [&](int t, cv::Mat& m1, cv::Mat& m2) {
        const int view = views[t % 4];
        const cv::Matx33d newK = view == op::VIEW_CYLINDRICAL
                                         ? op::panoramaViewMatrix(size, -60, 10)
                                         : op::perspectiveViewMatrix(size, 100);
        op::initUnwarpMaps(kK, cv::Vec4d(0.01, 0, 0, 0.001), 1, op::viewRotation(15 * t, 40, 5),
                           newK, size, t % 2 ? CV_32FC1 : CV_16SC2, m1, m2, view, 220);
    };
    std::vector<cv::Mat> seq1(kThreads), seq2(kThreads);
    for (int t = 0; t < kThreads; ++t)
        maps(t, seq1[t], seq2[t]);
    std::vector<int> mismatches(kThreads, 0);
    onThreads([&](int t) {
        for (int round = 0; round < 3; ++round)
        {
            cv::Mat m1, m2;
            maps(t, m1, m2);
            mismatches[t] += !sameMat(m1, seq1[t]) || !sameMat(m2, seq2[t]);
        }
    });
    for (int t = 0; t < kThreads; ++t)
        EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

/// A calibration of thread t's scene: a different scene and flags on each thread, robust on
/// some (RANSAC has a random generator of its own).
struct Calibration
{
    double rms = 0;
    cv::Mat K, sd, errors, mask;
};

Calibration calibrate(int t)
{
    op::SimulationParams scene;
    scene.numLines = 8;
    scene.pointsPerLine = 12;
    scene.aspectRatio = t % 2 ? 1.05 : 1.0;
    scene.seed = 100 + t;
    std::vector<cv::Mat> lines;
    cv::Mat trueK, normals;
    op::simulateLineImages(scene, lines, trueK, normals);
    int flags = op::CALIB_FIX_SKEW | (t % 2 ? 0 : op::CALIB_FIX_ASPECT_RATIO);
    if (t % 4 >= 2)
        flags |= op::CALIB_ROBUST;
    Calibration c;
    c.rms = op::calibrateParacatadioptric(lines, c.K, flags,
                                          cv::TermCriteria(cv::TermCriteria::COUNT, 30, 0), c.sd,
                                          c.errors, c.mask);
    return c;
}

TEST(Threads, ConcurrentCalibrationsEqualSequentialOnes)
{
    std::vector<Calibration> sequential;
    for (int t = 0; t < kThreads; ++t)
        sequential.push_back(calibrate(t));
    std::vector<int> mismatches(kThreads, 0);
    onThreads([&](int t) {
        for (int round = 0; round < 2; ++round)
        {
            const Calibration c = calibrate(t);
            const Calibration& s = sequential[t];
            mismatches[t] += c.rms != s.rms || !sameMat(c.K, s.K) || !sameMat(c.sd, s.sd) ||
                             !sameMat(c.errors, s.errors) || !sameMat(c.mask, s.mask);
        }
    });
    for (int t = 0; t < kThreads; ++t)
        EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST(Threads, ConcurrentCalibrationsOfOneSceneEqualTheSequentialOne)
{
    const Calibration s = calibrate(2);
    std::vector<int> mismatches(kThreads, 0);
    onThreads([&](int t) {
        const Calibration c = calibrate(2);
        mismatches[t] += c.rms != s.rms || !sameMat(c.K, s.K) || !sameMat(c.sd, s.sd);
    });
    for (int t = 0; t < kThreads; ++t)
        EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST(Threads, ConcurrentWritesOfOneCameraFileLeaveOneWholeFile)
{
    // Each write goes to a file of its own and is renamed over the target: whichever comes
    // last, the file is one whole camera, never a mixture or a truncated one.
    const std::string path = ::testing::TempDir() + "/omnipara_threads_camera_" +
                             std::to_string(::getpid()) + ".yml";
    std::vector<cv::Matx33d> Ks;
    for (int t = 0; t < kThreads; ++t)
        Ks.push_back(op::composeCameraMatrix(100 + t, cv::Point2d(160 + t, 120 - t)));
    onThreads([&](int t) {
        for (int round = 0; round < 20; ++round)
            op::writeCameraFile(path, Ks[t], cv::Size(320, 240), 0.5);
    });
    cv::Mat K;
    cv::Size size;
    ASSERT_NO_THROW(op::readCameraFile(path, K, size));
    bool known = false;
    for (const cv::Matx33d& k : Ks)
        known = known || sameMat(K, cv::Mat(k));
    EXPECT_TRUE(known) << K;
    EXPECT_EQ(size, cv::Size(320, 240));
    std::remove(path.c_str());
}

}  // namespace
