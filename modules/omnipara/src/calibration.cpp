// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "affine_step.hpp"
#include "circle_fit.hpp"
#include "input_arrays.hpp"
#include "line_image.hpp"

namespace cv {
namespace omnipara {

namespace {

using detail::Circle;
using detail::Points2d;

const int kKnownFlags = CALIB_USE_INTRINSIC_GUESS | CALIB_FIX_ASPECT_RATIO | CALIB_FIX_SKEW |
                        CALIB_PAPER_ALGEBRAIC;

/// Below this ratio of the smallest to the largest singular value, the spheres' equations are
/// taken as rank deficient: the line images are coaxal (section 3.1).
const double kMinSphereConditioning = 1e-10;

std::vector<Points2d> readLineImages(InputArrayOfArrays lineImagePoints, size_t minPoints)
{
    if (lineImagePoints.kind() != _InputArray::STD_VECTOR_MAT &&
        lineImagePoints.kind() != _InputArray::STD_VECTOR_VECTOR &&
        lineImagePoints.kind() != _InputArray::STD_ARRAY_MAT &&
        lineImagePoints.kind() != _InputArray::STD_VECTOR_UMAT)
        CV_Error(Error::StsBadArg, "calibrateParacatadioptric: lineImagePoints must be a vector "
                                   "of point arrays, one per line image");
    const int n = static_cast<int>(lineImagePoints.total());
    if (n < 3)
        CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: need at least 3 line "
                                              "images, got %d", n));
    std::vector<Points2d> sets(n);
    for (int i = 0; i < n; ++i)
    {
        const std::string what = cv::format("calibrateParacatadioptric: line image %d", i);
        sets[i] = detail::readPoints2d(lineImagePoints.getMat(i), what);
        if (sets[i].size() < minPoints)
            CV_Error(Error::StsBadArg, cv::format("%s has %d points, needs at least %d",
                                                  what.c_str(), static_cast<int>(sets[i].size()),
                                                  static_cast<int>(minPoints)));
        std::vector<std::pair<double, double>> sorted;
        sorted.reserve(sets[i].size());
        for (const Eigen::Vector2d& p : sets[i])
            sorted.emplace_back(p.x(), p.y());
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
            CV_Error(Error::StsBadArg, what + " has a repeated point");
    }
    return sets;
}

/// The frame in which the closed form runs: all points moved to their centroid and scaled to
/// unit RMS spread, so that every linear system holds O(1) numbers.
struct Frame
{
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    double scale = 1;
};

Frame frameOf(const std::vector<Points2d>& sets)
{
    Frame frame;
    size_t count = 0;
    for (const Points2d& set : sets)
        for (const Eigen::Vector2d& p : set)
        {
            frame.mean += p;
            ++count;
        }
    frame.mean /= static_cast<double>(count);
    double spread2 = 0;
    for (const Points2d& set : sets)
        for (const Eigen::Vector2d& p : set)
            spread2 += (p - frame.mean).squaredNorm();
    frame.scale = std::sqrt(spread2 / count);
    return frame;
}

/// Step 4: the point (xi, 2f) common to the spheres whose equators are the line images. Each
/// circle A |p|^2 + D p_x + E p_y + F = 0 gives A w + D xi_x + E xi_y + F = 0 with
/// w = |xi|^2 + 4 f^2 (Corollary 1); a straight line (A = 0) says that it passes through xi.
void intersectSpheres(const std::vector<Circle>& circles, bool paperWeights, Eigen::Vector2d& xi,
                      double& f)
{
    const int n = static_cast<int>(circles.size());
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i)
    {
        // The circles come with D^2 + E^2 - 4AF = 1, which makes each equation's residual the
        // distance of (xi, 2f) to the sphere, to first order. The paper weighs the equations
        // with A = 1 instead, in units of r^2 - d^2.
        const Circle c = paperWeights ? Circle(circles[i] / circles[i][0]) : circles[i];
        A.row(i) << c[1], c[2], c[0];
        b[i] = -c[3];
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::Vector3d sigma = svd.singularValues();
    if (sigma[2] <= kMinSphereConditioning * sigma[0])
        CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: the line images are "
                                              "coaxal (their planes share one line through the "
                                              "viewpoint, as for parallel 3D lines): the mirror "
                                              "center and focal length are not determined "
                                              "(conditioning %.3g)", sigma[2] / sigma[0]));
    const Eigen::Vector3d x = svd.solve(b);
    xi = x.head<2>();
    const double f2 = (x[2] - xi.squaredNorm()) / 4;
    if (!(f2 > 0))
        CV_Error(Error::StsNoConv, "calibrateParacatadioptric: the spheres of the line images do "
                                   "not meet above the image plane (no real focal length); the "
                                   "points are not images of lines");
    f = std::sqrt(f2);
}

}  // namespace

double calibrateParacatadioptric(InputArrayOfArrays lineImagePoints, InputOutputArray K, int flags,
                                 OutputArray perLineErrors)
{
    if (flags & ~kKnownFlags)
        CV_Error(Error::StsBadFlag, cv::format("calibrateParacatadioptric: unknown flags 0x%x",
                                               flags & ~kKnownFlags));
    const bool estimateAspect = !(flags & CALIB_FIX_ASPECT_RATIO);
    const bool estimateSkew = !(flags & CALIB_FIX_SKEW);
    const bool paper = (flags & CALIB_PAPER_ALGEBRAIC) != 0;
    const int circleFit = paper ? CIRCLE_FIT_ALGEBRAIC : CIRCLE_FIT_HYPER;

    detail::AspectSkew fixed;
    if (flags & CALIB_USE_INTRINSIC_GUESS)
    {
        const detail::Intrinsics guess = detail::Intrinsics::fromCameraMatrix(K);
        fixed.aspect = guess.aspect;
        fixed.skew = guess.skew;
    }

    const std::vector<Points2d> sets =
            readLineImages(lineImagePoints, estimateAspect || estimateSkew ? 5 : 3);
    const int n = static_cast<int>(sets.size());
    const Frame frame = frameOf(sets);
    std::vector<Points2d> q(n);
    for (int i = 0; i < n; ++i)
        for (const Eigen::Vector2d& p : sets[i])
            q[i].push_back((p - frame.mean) / frame.scale);

    // Step 2: aspect ratio and skew. The paper sums the circle residuals as they are; a
    // residual |p - c|^2 - r^2 is about 2r times the distance, so dividing by 4r^2 = 1/A^2
    // (circles normalised as fitCircle does) weighs every line image by distances, and a
    // straight one, which says nothing about the affine map, by zero.
    std::vector<double> weights(n, 1.0);
    if (!paper && (estimateAspect || estimateSkew))
        for (int i = 0; i < n; ++i)
        {
            const double A = detail::fitCircle(q[i], CIRCLE_FIT_HYPER)[0];
            weights[i] = A * A;
        }
    const detail::AspectSkew as =
            detail::estimateAspectSkew(q, weights, estimateAspect, estimateSkew, fixed);

    // Step 3: circles in the frame where the line images are circles, p = T^-1 q.
    detail::Intrinsics intrinsics;
    intrinsics.aspect = as.aspect;
    intrinsics.skew = as.skew;
    const Eigen::Matrix2d T = intrinsics.affine();
    const Eigen::Matrix2d Tinv = T.inverse();
    std::vector<Circle> circles(n);
    for (int i = 0; i < n; ++i)
    {
        Points2d p(q[i].size());
        for (size_t j = 0; j < p.size(); ++j)
            p[j] = Tinv * q[i][j];
        circles[i] = detail::fitCircle(p, circleFit);
        if (paper && circles[i][0] == 0)
            CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: line image %d is "
                                                  "straight, which CALIB_PAPER_ALGEBRAIC cannot "
                                                  "use", i));
    }

    // Step 4, then back to pixels: xi = T xi_p in the normalised frame.
    Eigen::Vector2d xi;
    double f;
    intersectSpheres(circles, paper, xi, f);
    intrinsics.center = frame.mean + frame.scale * (T * xi);
    intrinsics.f = frame.scale * f;
    const Matx33d Kout = intrinsics.cameraMatrix();
    Mat(Kout).copyTo(K);

    // The paper's measure of fit: distances to the line images fitted with these intrinsics.
    Mat errors(n, 1, CV_64F);
    double sum2 = 0;
    size_t count = 0;
    for (int i = 0; i < n; ++i)
    {
        const Eigen::Vector3d normal = detail::fitLineImage(sets[i], intrinsics);
        double line2 = 0;
        for (double d : detail::lineImageDistances(sets[i], normal, intrinsics))
            line2 += d * d;
        errors.at<double>(i) = std::sqrt(line2 / sets[i].size());
        sum2 += line2;
        count += sets[i].size();
    }
    if (perLineErrors.needed())
        errors.copyTo(perLineErrors);
    return std::sqrt(sum2 / count);
}

}  // namespace omnipara
}  // namespace cv
