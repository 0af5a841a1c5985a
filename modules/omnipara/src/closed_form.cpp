// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "closed_form.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "circle_fit.hpp"
#include "intrinsics.hpp"
#include "line_image_fit.hpp"
#include "point_frame.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

/// Below this ratio of the smallest to the largest singular value, the spheres' equations are
/// taken as rank deficient: the line images are coaxal (section 3.1).
const double kMinSphereConditioning = 1e-10;

/// The frame of all the sets' points (pointFrameOf), in which the closed form runs.
PointFrame frameOf(const std::vector<Points2d>& sets)
{
    const PointFrame frame = pointFrameOf([&](const auto& visit) {
        for (const Points2d& set : sets)
            for (const Eigen::Vector2d& p : set)
                visit(p);
    });
    if (!isUsable(frame))
        CV_Error(Error::StsBadArg, "calibrateParacatadioptric: the points of the line images "
                                   "have no spread that a double can hold");
    return frame;
}

/// The covariance, up to the noise variance, of a circle fitted to `points` and normalised as
/// fitCircle does: the inverse Fisher information of the geometric fit, whose first-order
/// accuracy the hyper fit shares, on the plane tangent to D^2 + E^2 - 4AF = 1.
Eigen::Matrix4d circleCovariance(const Circle& c, const Points2d& points)
{
    Eigen::Matrix4d information = Eigen::Matrix4d::Zero();
    for (const Eigen::Vector2d& p : points)
    {
        const Eigen::Vector4d z(p.squaredNorm(), p.x(), p.y(), 1);
        // The residual's gradient in the image has unit norm on the circle: divide by it at p.
        const double gradient2 = (2 * c[0] * p + c.segment<2>(1)).squaredNorm();
        information += z * z.transpose() / std::max(gradient2, 1e-300);
    }
    const Eigen::Vector4d constraint(-4 * c[3], 2 * c[1], 2 * c[2], -4 * c[0]);
    const Eigen::Matrix4d Q =
            Eigen::HouseholderQR<Eigen::Vector4d>(constraint.normalized()).householderQ() *
            Eigen::Matrix4d::Identity();
    const Eigen::Matrix<double, 4, 3> B = Q.rightCols<3>();
    return B * (B.transpose() * information * B).inverse() * B.transpose();
}

/// Step 4: the point (xi, 2f) common to the spheres whose equators are the line images. Each
/// circle A |p|^2 + D p_x + E p_y + F = 0 gives A w + D xi_x + E xi_y + F = 0 with
/// w = |xi|^2 + 4 f^2 (Corollary 1); a straight line (A = 0) says that it passes through xi.
/// `variances`, when given, weigh the equations; the conditioning is checked unweighted.
Eigen::Vector3d solveSpheres(const std::vector<Circle>& circles, bool paperWeights,
                             const std::vector<double>* variances)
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
        const double w = variances ? 1 / std::sqrt((*variances)[i]) : 1.0;
        A.row(i) << w * c[1], w * c[2], w * c[0];
        b[i] = -w * c[3];
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::Vector3d sigma = svd.singularValues();
    if (!variances && sigma[2] <= kMinSphereConditioning * sigma[0])
        CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: the line images are "
                                              "coaxal (their planes share one line through the "
                                              "viewpoint, as for parallel 3D lines): the mirror "
                                              "center and focal length are not determined "
                                              "(conditioning %.3g)", sigma[2] / sigma[0]));
    return svd.solve(b);
}

/// Steps 3 and 4 for a given aspect ratio and skew: circles in the frame where the line images
/// are circles, p = T^-1 q, then the spheres' common point. Returns the mirror center in the
/// frame of q and the focal length.
void centerAndFocal(const std::vector<Points2d>& q, const AspectSkew& as, bool paper,
                    Eigen::Vector2d& center, double& f)
{
    const int n = static_cast<int>(q.size());
    Intrinsics intrinsics;
    intrinsics.aspect = as.aspect;
    intrinsics.skew = as.skew;
    const Eigen::Matrix2d T = intrinsics.affine();
    const Eigen::Matrix2d Tinv = T.inverse();
    std::vector<Points2d> p(n);
    std::vector<Circle> circles(n);
    for (int i = 0; i < n; ++i)
    {
        p[i].reserve(q[i].size());
        for (const Eigen::Vector2d& qj : q[i])
            p[i].push_back(Tinv * qj);
        circles[i] = fitCircle(p[i], paper ? CIRCLE_FIT_ALGEBRAIC : CIRCLE_FIT_HYPER);
        if (paper && circles[i][0] == 0)
            CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: line image %d is "
                                                  "straight, which CALIB_PAPER_ALGEBRAIC cannot "
                                                  "use", i));
    }

    // Beyond the paper, the equations are then weighted by their variance: a short arc pins
    // its circle, and so its sphere, far less than a long one.
    Eigen::Vector3d x = solveSpheres(circles, paper, nullptr);
    if (!paper)
    {
        std::vector<Eigen::Matrix4d> covariances(n);
        for (int i = 0; i < n; ++i)
            covariances[i] = circleCovariance(circles[i], p[i]);
        const int kReweightings = 2;
        for (int pass = 0; pass < kReweightings; ++pass)
        {
            const Eigen::Vector4d g(x[2], x[0], x[1], 1);
            std::vector<double> variances(n);
            for (int i = 0; i < n; ++i)
                variances[i] = std::max(g.dot(covariances[i] * g), 1e-300);
            x = solveSpheres(circles, false, &variances);
        }
    }
    const Eigen::Vector2d xi = x.head<2>();
    const double f2 = (x[2] - xi.squaredNorm()) / 4;
    if (!(f2 > 0))
        CV_Error(Error::StsNoConv, "calibrateParacatadioptric: the spheres of the line images do "
                                   "not meet above the image plane (no real focal length); the "
                                   "points are not images of lines");
    center = T * xi;
    f = std::sqrt(f2);
}

/// estimateAspectSkewWithInvariant from a start, then steps 3 and 4 again, in the frame of q.
/// (A second pass adds nothing once the better of two starts is kept.)
Intrinsics withInvariant(const std::vector<Points2d>& q, const std::vector<double>& weights,
                         const ClosedFormOptions& options, const AspectSkew& start,
                         const Eigen::Vector2d& startCenter, double startF)
{
    const AspectSkew as = estimateAspectSkewWithInvariant(
            q, weights, startCenter, startF, options.estimateAspect, options.estimateSkew,
            options.fixed, start);
    Intrinsics intrinsics;
    intrinsics.aspect = as.aspect;
    intrinsics.skew = as.skew;
    centerAndFocal(q, as, false, intrinsics.center, intrinsics.f);
    return intrinsics;
}

}  // namespace

Intrinsics closedFormCalibration(const std::vector<Points2d>& sets, const ClosedFormOptions& options)
{
    const int n = static_cast<int>(sets.size());
    const PointFrame frame = frameOf(sets);
    std::vector<Points2d> q(n);
    for (int i = 0; i < n; ++i)
        for (const Eigen::Vector2d& p : sets[i])
            q[i].push_back((p - frame.mean) / frame.scale);

    // Step 2: aspect ratio and skew. The paper sums the circle residuals as they are; a
    // residual |p - c|^2 - r^2 is about 2r times the distance, so dividing by 4r^2 = 1/A^2
    // (circles normalised as fitCircle does) weighs every line image by distances, and a
    // straight one, which says nothing about the affine map, by zero.
    const bool affine = options.estimateAspect || options.estimateSkew;
    std::vector<double> weights(n, 1.0);
    if (!options.paper && affine)
        for (int i = 0; i < n; ++i)
        {
            const double A = fitCircle(q[i], CIRCLE_FIT_HYPER)[0];
            weights[i] = A * A;
        }
    const AspectSkew as = estimateAspectSkew(q, weights, options.estimateAspect,
                                             options.estimateSkew, options.fixed);

    // Steps 3 and 4.
    Intrinsics intrinsics;
    if (!affine || options.paper)
    {
        centerAndFocal(q, as, options.paper, intrinsics.center, intrinsics.f);
        intrinsics.aspect = as.aspect;
        intrinsics.skew = as.skew;
    }
    else
    {
        // Beyond the paper: the aspect ratio and skew once more, with the invariant. With few
        // line images the first estimate can be far off, in another basin (or leave no real
        // focal length); the same passes from the fixed aspect ratio and skew (1 and 0, or the
        // guess) are a second start, and the better fitting of the two wins.
        std::vector<Intrinsics> candidates;
        std::vector<cv::Exception> failures;
        for (const AspectSkew& start : {as, options.fixed})
        {
            try
            {
                Eigen::Vector2d center;
                double f;
                centerAndFocal(q, start, false, center, f);
                candidates.push_back(withInvariant(q, weights, options, start, center, f));
            }
            catch (const cv::Exception& e)
            {
                failures.push_back(e);
            }
        }
        if (candidates.empty())
            throw failures.front();
        intrinsics = candidates.front();
        for (const Intrinsics& c : candidates)
            if (lineImageSumOfSquares(q, c) < lineImageSumOfSquares(q, intrinsics))
                intrinsics = c;
    }

    // Back to pixels.
    intrinsics.center = frame.mean + frame.scale * intrinsics.center;
    intrinsics.f *= frame.scale;
    return intrinsics;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
