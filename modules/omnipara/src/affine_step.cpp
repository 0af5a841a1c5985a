// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "affine_step.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "polynomial.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

/// Curvature of chi below which the estimated parameters count as undetermined, per point, in
/// the frame where the points have unit RMS spread.
const double kMinCurvaturePerPoint = 1e-12;

[[noreturn]] void throwUndetermined(const char* what)
{
    CV_Error(Error::StsBadArg, cv::format("calibrateParacatadioptric: the line images do not "
                                          "determine the %s (too few of them are curved)", what));
}

/// The part of the columns of W orthogonal to the span of the columns of X, with a
/// rank-revealing basis of the span: collinear points span fewer dimensions than X has columns.
Eigen::MatrixXd orthogonalPart(const Eigen::MatrixXd& X, const Eigen::MatrixXd& W)
{
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
    qr.setThreshold(1e-12);
    const Eigen::MatrixXd U = qr.householderQ() * Eigen::MatrixXd::Identity(X.rows(), qr.rank());
    return W - U * (U.transpose() * W);
}

/// One line image's share of M: W^T P W, where W has rows (x^2, 2xy, y^2) and P projects out
/// the span of the columns (x, y, 1), over which the circle's center and radius are free.
Eigen::Matrix3d circleResidualForm(const Points2d& points)
{
    const int n = static_cast<int>(points.size());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points)
        mean += p;
    mean /= n;
    // Translating the points adds to (x^2, 2xy, y^2) only terms in the span of (x, y, 1), so
    // centering them changes nothing but the conditioning.
    Eigen::MatrixXd X(n, 3), W(n, 3);
    for (int i = 0; i < n; ++i)
    {
        const Eigen::Vector2d p = points[i] - mean;
        X.row(i) << p.x(), p.y(), 1;
        W.row(i) << p.x() * p.x(), 2 * p.x() * p.y(), p.y() * p.y();
    }
    const Eigen::MatrixXd R = orthogonalPart(X, W);
    return R.transpose() * R;
}

/// det Q = theta1 theta3 - theta2^2 = theta^T N theta.
Eigen::Matrix3d detForm()
{
    Eigen::Matrix3d N;
    N << 0, 0, 0.5,
         0, -1, 0,
         0.5, 0, 0;
    return N;
}

/// Q = T^-T T^-1 for T = [[alpha, beta], [0, 1/alpha]] is [[1/a, -beta/alpha], ., beta^2 + a]:
/// the aspect ratio and skew of theta = (Q11, Q12, Q22) with det Q = 1 and Q11 > 0.
AspectSkew aspectSkewOf(const Eigen::Vector3d& theta)
{
    AspectSkew as;
    as.aspect = 1 / theta[0];
    as.skew = -theta[1] * std::sqrt(as.aspect);
    return as;
}

double quadraticForm(const Eigen::Matrix3d& M, const Eigen::Vector3d& theta)
{
    return theta.dot(M * theta);
}

/// Both free: the generalised eigenproblem M theta = lambda N theta. N has one positive
/// eigenvalue, so exactly one eigenvector has det Q > 0; its lambda = chi is the global minimum.
AspectSkew solveBoth(const Eigen::Matrix3d& M, double minCurvature)
{
    const Eigen::Matrix3d N = detForm();
    const Eigen::EigenSolver<Eigen::Matrix3d> eig(N.inverse() * M);
    double bestChi = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
    {
        const Eigen::Vector3d theta = eig.eigenvectors().col(k).real();
        const double det = quadraticForm(N, theta);
        if (!(det > 0))
            continue;
        const double chi = quadraticForm(M, theta) / det;
        if (chi < bestChi)
        {
            bestChi = chi;
            best = theta / std::sqrt(det);
        }
    }
    if (!std::isfinite(bestChi))
        CV_Error(Error::StsNoConv, "calibrateParacatadioptric: no affine map turns the line "
                                   "images into circles (no positive definite solution)");
    if (best[0] < 0)
        best = -best;

    // Second-order check on the constraint surface: the Hessian of the Lagrangian
    // M - chi N on the plane tangent to det Q = 1 at the solution.
    const Eigen::Vector3d g = (N * best).normalized();
    const Eigen::Matrix3d tangent =
            Eigen::HouseholderQR<Eigen::Vector3d>(g).householderQ() * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 3, 2> B = tangent.rightCols<2>();
    const Eigen::Matrix2d H = B.transpose() * (M - bestChi * N) * B;
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(H).eigenvalues()[0] <= minCurvature)
        throwUndetermined("aspect ratio and skew");
    return aspectSkewOf(best);
}

/// chi along a curve theta(x) = numerator(x) / denominator(x) (a vector of polynomials over a
/// scalar polynomial): chi = P(x) / d(x)^2 with P = num^T M num.
struct CurveChi
{
    Polynomial P;
    Polynomial denominator;

    CurveChi(const Eigen::Matrix3d& M, const Polynomial num[3], Polynomial den)
        : denominator(std::move(den))
    {
        P = {0.0};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                P = P + M(i, j) * (num[i] * num[j]);
    }

    double operator()(double x) const
    {
        const double d = evaluate(denominator, x);
        return evaluate(P, x) / (d * d);
    }

    /// The stationary points: roots of P' d - 2 P d'.
    std::vector<double> stationaryPoints() const
    {
        return realRoots(derivative(P) * denominator + (-2.0) * (P * derivative(denominator)));
    }
};

/// The minimum of chi over the admissible roots, with its curvature checked.
double minimizeOnCurve(const CurveChi& chi, bool positiveOnly, double minCurvature,
                       const char* what)
{
    double bestX = std::numeric_limits<double>::quiet_NaN();
    double bestChi = std::numeric_limits<double>::infinity();
    for (double x : chi.stationaryPoints())
    {
        if (positiveOnly && !(x > 0))
            continue;
        const double value = chi(x);
        if (value < bestChi)
        {
            bestChi = value;
            bestX = x;
        }
    }
    // Curvature in a relative step (for the aspect, a step in log alpha) or an absolute one.
    const double h = 1e-4;
    const double step = positiveOnly ? h * bestX : h;
    const double curvature = std::isfinite(bestX)
            ? (chi(bestX + step) - 2 * bestChi + chi(bestX - step)) / (h * h)
            : 0.0;
    if (!(curvature > minCurvature))
        throwUndetermined(what);
    return bestX;
}

}  // namespace

AspectSkew estimateAspectSkew(const std::vector<Points2d>& sets, const std::vector<double>& weights,
                              bool estimateAspect, bool estimateSkew, const AspectSkew& fixed)
{
    if (!estimateAspect && !estimateSkew)
        return fixed;

    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    size_t count = 0;
    for (size_t i = 0; i < sets.size(); ++i)
    {
        if (weights[i] != 0)
            M += weights[i] * circleResidualForm(sets[i]);
        count += sets[i].size();
    }
    const double minCurvature = kMinCurvaturePerPoint * static_cast<double>(count);
    // No curved line image at all (straight ones weigh zero): nothing to solve.
    if (!(M.trace() > minCurvature))
        throwUndetermined(estimateAspect && estimateSkew ? "aspect ratio and skew"
                          : estimateAspect ? "aspect ratio" : "skew");

    if (estimateAspect && estimateSkew)
        return solveBoth(M, minCurvature);

    AspectSkew as = fixed;
    if (estimateAspect)
    {
        // With alpha = x: theta = (1, -beta x, beta^2 x^2 + x^4) / x^2, so chi = P(x) / x^4;
        // for beta = 0 its minimum is x^8 = M11 / M33, the paper's alpha^8 = A / C.
        const double b = fixed.skew;
        const Polynomial num[3] = {{1.0}, {0.0, -b}, {0.0, 0.0, b * b, 0.0, 1.0}};
        const double alpha = minimizeOnCurve(CurveChi(M, num, {0.0, 0.0, 1.0}), true,
                                             minCurvature, "aspect ratio");
        as.aspect = alpha * alpha;
    }
    else
    {
        // With beta = x and alpha fixed: theta = (1 / a, -x / alpha, x^2 + a), chi quartic in x.
        const double a = fixed.aspect, alpha = std::sqrt(a);
        const Polynomial num[3] = {{1 / a}, {0.0, -1 / alpha}, {a, 0.0, 1.0}};
        as.skew = minimizeOnCurve(CurveChi(M, num, {1.0}), false, minCurvature, "skew");
    }
    return as;
}

AspectSkew estimateAspectSkewWithInvariant(const std::vector<Points2d>& sets,
                                           const std::vector<double>& weights,
                                           const Eigen::Vector2d& xi, double f,
                                           bool estimateAspect, bool estimateSkew,
                                           const AspectSkew& fixed, const AspectSkew& first)
{
    // Least squares in theta = (Q11, Q12, Q22) with each line's m_i eliminated: residuals
    // P (W theta - 4 f^2), P projecting out the columns (x, y) of the points relative to xi.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < sets.size(); ++i)
    {
        if (weights[i] == 0)
            continue;
        const int n = static_cast<int>(sets[i].size());
        // Columns of Wb: the three of W, then the constant 4 f^2.
        Eigen::MatrixXd X(n, 2), Wb(n, 4);
        for (int j = 0; j < n; ++j)
        {
            const Eigen::Vector2d d = sets[i][j] - xi;
            X.row(j) << d.x(), d.y();
            Wb.row(j) << d.x() * d.x(), 2 * d.x() * d.y(), d.y() * d.y(), 4 * f * f;
        }
        const Eigen::MatrixXd R = orthogonalPart(X, Wb);
        H += weights[i] * R.leftCols<3>().transpose() * R.leftCols<3>();
        g += weights[i] * R.leftCols<3>().transpose() * R.col(3);
    }
    const Eigen::Vector3d theta = H.ldlt().solve(g);
    const double det = theta[0] * theta[2] - theta[1] * theta[1];
    if (!theta.allFinite() || !(det > 0) || !(theta[0] > 0))
        return first;
    const AspectSkew both = aspectSkewOf(theta / std::sqrt(det));
    AspectSkew as = fixed;
    if (estimateAspect)
        as.aspect = both.aspect;
    if (estimateSkew)
        as.skew = both.skew;
    return as;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
