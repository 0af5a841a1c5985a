// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "circle_fit.hpp"

#include <cmath>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "point_frame.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

/// Points moved to their centroid and scaled to unit RMS distance from it (pointFrameOf), so
/// that the fits below work on O(1) numbers whatever the pixel coordinates are.
struct Normalized
{
    Points2d points;
    Eigen::Vector2d mean;
    double scale;
};

Normalized normalize(const Points2d& points)
{
    const PointFrame frame = pointFrameOf([&](const auto& visit) {
        for (const Eigen::Vector2d& p : points)
            visit(p);
    });
    if (!isUsable(frame))
        CV_Error(Error::StsBadArg, "fitCircle: all points are equal");
    Normalized n;
    n.mean = frame.mean;
    n.scale = frame.scale;
    n.points.reserve(points.size());
    for (const Eigen::Vector2d& p : points)
        n.points.push_back((p - n.mean) / n.scale);
    return n;
}

/// The circle of normalised coordinates in the original ones, D^2 + E^2 - 4AF = 1, A >= 0.
Circle denormalize(const Circle& a, const Normalized& n)
{
    // With p' = (p - mean) / scale, multiplying a(p') = 0 by scale^2 gives a polynomial in p,
    // whose D^2 + E^2 - 4AF is s^2 times that of a: translation invariant, and taken from the
    // normalised coefficients, where it suffers no cancellation. Each coefficient is divided
    // by s once before it is formed (mu / s is O(1)), so that coordinates near the ends of the
    // double range neither overflow nor underflow on the way.
    const double pratt = a[1] * a[1] + a[2] * a[2] - 4 * a[0] * a[3];
    if (!(pratt > 0))
        CV_Error(Error::StsNoConv, "fitCircle: the points do not determine a real circle");
    const double s = n.scale;
    const Eigen::Vector2d& mu = n.mean;
    const Eigen::Vector2d muOverS = mu / s;
    Circle c(a[0] / s,
             a[1] - 2 * a[0] * muOverS.x(),
             a[2] - 2 * a[0] * muOverS.y(),
             a[0] * muOverS.dot(mu) - (a[1] * mu.x() + a[2] * mu.y()) + s * a[3]);
    c /= std::sqrt(pratt);
    if (!c.allFinite())
        CV_Error(Error::StsNoConv, "fitCircle: the circle's coefficients are beyond the range of a "
                                   "double");
    if (c[0] < 0)
        c = -c;
    return c;
}

/// A circle whose sagitta over the (unit) spread of the points, about A / 4, is below 1e-12 of
/// it is their line to working precision: A = 0 exactly, as documented for straight lines.
Circle asLineIfFlat(Circle a)
{
    const double pratt = a[1] * a[1] + a[2] * a[2] - 4 * a[0] * a[3];
    if (pratt > 0 && std::abs(a[0]) <= 4e-12 * std::sqrt(pratt))
        a[0] = 0;
    return a;
}

/// The paper's fit (eqs. 6 to 8) in centered coordinates, where its sums reduce to the 2x2
/// system S (D, E) = -(sum x z, sum y z) with F = -mean(z), z = x^2 + y^2.
Circle fitKasa(const Points2d& p)
{
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    double zMean = 0;
    for (const Eigen::Vector2d& q : p)
    {
        const double z = q.squaredNorm();
        S += q * q.transpose();
        b += z * q;
        zMean += z;
    }
    zMean /= static_cast<double>(p.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(S);
    if (eig.eigenvalues()[0] <= 1e-12 * eig.eigenvalues()[1])
    {
        // Collinear to the precision of this 2x2 solve (deviations from the line below about
        // 1e-6 of the spread): no circle with A = 1 fits reliably; return the line through
        // the centroid (the origin here) with the normal of least spread.
        const Eigen::Vector2d normal = eig.eigenvectors().col(0);
        return Circle(0, normal.x(), normal.y(), 0);
    }
    const Eigen::Vector2d de = -S.ldlt().solve(b);
    return Circle(1, de.x(), de.y(), -zMean);
}

/// The hyper-accurate fit of Al-Sharadqah and Chernov (2009), "Error analysis for circle
/// fitting algorithms", as their HyperSVD: minimise |Z a|^2 under a^T N a = 1, where Z has
/// rows (z, x, y, 1) and N (for centered data) cancels the fit's essential bias.
Circle fitHyper(const Points2d& p)
{
    const int n = static_cast<int>(p.size());
    Eigen::Matrix<double, Eigen::Dynamic, 4> Z(n, 4);
    double zMean = 0;
    for (int i = 0; i < n; ++i)
    {
        const double z = p[i].squaredNorm();
        Z.row(i) << z, p[i].x(), p[i].y(), 1;
        zMean += z;
    }
    zMean /= n;
    if (n < 4)
    {
        // The circle through three points: the null vector of Z (the full V of its SVD).
        const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 4>> svd(Z, Eigen::ComputeFullV);
        return svd.matrixV().col(3);
    }
    // Z = QR: R has Z's singular values and right singular vectors, and its SVD is 4x4.
    const Eigen::Matrix4d R = Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 4>>(Z)
                                      .matrixQR().topRows<4>().triangularView<Eigen::Upper>();
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(R, Eigen::ComputeFullV);
    const Eigen::Matrix4d V = svd.matrixV();
    const Eigen::Vector4d sigma = svd.singularValues();
    if (sigma[3] <= 1e-12 * sigma[0])
        return V.col(3);  // the points lie on a circle or line to working precision

    // M a = eta N a with M = V S^2 V^T: with Y = V S V^T, (Y N^-1 Y) (Y a) = eta (Y a).
    const Eigen::Matrix4d Y = V * sigma.asDiagonal() * V.transpose();
    Eigen::Matrix4d Ninv;
    Ninv << 0, 0, 0, 0.5,
            0, 1, 0, 0,
            0, 0, 1, 0,
            0.5, 0, 0, -2 * zMean;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(Y * Ninv * Y);
    // N has one negative eigenvalue, so exactly one eta is negative and the fit is the second
    // smallest (sorted ascending). Not "the smallest positive": on nearly exact data the fit's
    // eta is zero to rounding and may come out negative.
    const int best = 1;
    const Eigen::Vector4d Yinv_diag = sigma.cwiseInverse();
    return V * Yinv_diag.asDiagonal() * V.transpose() * eig.eigenvectors().col(best);
}

}  // namespace

Circle fitCircle(const Points2d& points, int method)
{
    if (points.size() < 3)
        CV_Error(Error::StsBadArg, cv::format("fitCircle: need at least 3 points, got %d",
                                              static_cast<int>(points.size())));
    const Normalized n = normalize(points);
    switch (method)
    {
    case CIRCLE_FIT_ALGEBRAIC:
        return denormalize(fitKasa(n.points), n);
    case CIRCLE_FIT_HYPER:
        return denormalize(asLineIfFlat(fitHyper(n.points)), n);
    default:
        CV_Error(Error::StsBadFlag, cv::format("fitCircle: unknown method %d", method));
    }
}

}  // namespace detail

Vec4d fitCircle(InputArray points, int method)
{
    const detail::Circle c = detail::fitCircle(detail::readPoints2d(points, "fitCircle"), method);
    return Vec4d(c[0], c[1], c[2], c[3]);
}

}  // namespace omnipara
}  // namespace cv
