// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_PARACATADIOPTRIC_MODEL_HPP
#define OPENCV_OMNIPARA_PARACATADIOPTRIC_MODEL_HPP

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

namespace cv {
namespace omnipara {
namespace detail {

/// The camera model: the unified model of cv::omnidir, whose ideal case (xi = 1, no
/// distortion) is the paracatadioptric camera of eqs. 1 and 2 of Geyer and Daniilidis with
/// the z axis reversed.
///
/// Parameters, in this order: f, cx, cy, a, beta, xi, k1, k2, p1, p2. With alpha = sqrt(a),
///   m = (x, y) / (z + xi |X|),
///   d = m (1 + k1 r^2 + k2 r^4) + (2 p1 m_x m_y + p2 (r^2 + 2 m_x^2),
///                                   p1 (r^2 + 2 m_y^2) + 2 p2 m_x m_y),   r^2 = |m|^2,
///   u = 2 f alpha d_x + 2 f beta d_y + cx,
///   v = 2 f / alpha d_y + cy,
/// which is cv::omnidir::projectPoints with fx = 2 f alpha, s = 2 f beta, fy = 2 f / alpha.
/// A point projects where z + xi |X| > 0: everywhere but the half axis x = y = 0, z <= 0 at
/// xi = 1, and outside a cone around -z for xi < 1.
template <typename Scalar>
struct ParacatadioptricModel
{
    static constexpr int kNumParams = 10;
    /// Positions in the parameter vector.
    enum { kF = 0, kCx = 1, kCy = 2, kAspect = 3, kSkew = 4, kXi = 5, kK1 = 6, kK2 = 7,
           kP1 = 8, kP2 = 9 };

    using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
    using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
    using Mat2 = Eigen::Matrix<Scalar, 2, 2>;
    using Params = Eigen::Matrix<Scalar, kNumParams, 1>;
    using Mat23 = Eigen::Matrix<Scalar, 2, 3>;
    using Mat2P = Eigen::Matrix<Scalar, 2, kNumParams>;

    /// True for xi = 1 and no distortion: line images are then circles (or lines).
    static bool isIdeal(const Params& params)
    {
        return params[kXi] == Scalar(1) && params[kK1] == Scalar(0) && params[kK2] == Scalar(0) &&
               params[kP1] == Scalar(0) && params[kP2] == Scalar(0);
    }

    static bool isDistorted(const Params& params)
    {
        return params[kK1] != Scalar(0) || params[kK2] != Scalar(0) || params[kP1] != Scalar(0) ||
               params[kP2] != Scalar(0);
    }

    /// Projects X to a pixel; the Jacobians are filled only when asked for. Returns false,
    /// leaving the outputs untouched, for the points that do not project.
    static bool project(const Params& params, const Vec3& X, Vec2& pixel,
                        Mat23* dPixel_dX = nullptr, Mat2P* dPixel_dParams = nullptr)
    {
        using std::sqrt;
        const Scalar f = params[kF], a = params[kAspect], beta = params[kSkew], xi = params[kXi];
        const Scalar r2xy = X.x() * X.x() + X.y() * X.y();
        const Scalar rho = sqrt(r2xy + X.z() * X.z());
        // z + xi rho cancels behind the mirror's horizon (z < 0); there it is computed as
        // (xi^2 (x^2 + y^2) + (xi^2 - 1) z^2) / (xi rho - z), which does not.
        const Scalar denom = X.z() >= Scalar(0)
                ? X.z() + xi * rho
                : (xi * xi * r2xy + (xi * xi - Scalar(1)) * X.z() * X.z()) / (xi * rho - X.z());
        // The test is relative so that it does not depend on the scale of X.
        if (!(rho > Scalar(0)) || !(denom > rho * Eigen::NumTraits<Scalar>::epsilon()))
            return false;

        const Vec2 m(X.x() / denom, X.y() / denom);
        Vec2 d = m;
        Mat2 dd_dm = Mat2::Identity();
        if (isDistorted(params))
            distort(params, m, d, &dd_dm);

        const Scalar alpha = sqrt(a);
        const Scalar fx = Scalar(2) * f * alpha, fy = Scalar(2) * f / alpha, s = Scalar(2) * f * beta;
        pixel << fx * d.x() + s * d.y() + params[kCx], fy * d.y() + params[kCy];

        Mat2 dPixel_dd;
        dPixel_dd << fx, s, Scalar(0), fy;
        if (dPixel_dX)
        {
            // dm/dX = (I_2x3 - m * d(denom)/dX) / denom, d(denom)/dX = xi X / rho + e_z.
            Vec3 dDenom = xi * X / rho;
            dDenom.z() += Scalar(1);
            Mat23 dm;
            dm << Scalar(1) - m.x() * dDenom.x(), -m.x() * dDenom.y(), -m.x() * dDenom.z(),
                  -m.y() * dDenom.x(), Scalar(1) - m.y() * dDenom.y(), -m.y() * dDenom.z();
            dm /= denom;
            *dPixel_dX = dPixel_dd * dd_dm * dm;
        }
        if (dPixel_dParams)
        {
            Mat2P& J = *dPixel_dParams;
            J.setZero();
            // d/df, d/dcx, d/dcy, d/da (d alpha/da = 1 / (2 alpha)), d/dbeta.
            J(0, kF) = Scalar(2) * (alpha * d.x() + beta * d.y());
            J(1, kF) = Scalar(2) * d.y() / alpha;
            J(0, kCx) = Scalar(1);
            J(1, kCy) = Scalar(1);
            J(0, kAspect) = f * d.x() / alpha;
            J(1, kAspect) = -f * d.y() / (a * alpha);
            J(0, kSkew) = Scalar(2) * f * d.y();
            // dm/dxi = -m rho / denom.
            J.col(kXi) = dPixel_dd * dd_dm * (-m * (rho / denom));
            const Scalar r2 = m.squaredNorm();
            Mat2 dd_dk, dd_dp;
            dd_dk << m.x() * r2, m.x() * r2 * r2, m.y() * r2, m.y() * r2 * r2;
            dd_dp << Scalar(2) * m.x() * m.y(), r2 + Scalar(2) * m.x() * m.x(),
                     r2 + Scalar(2) * m.y() * m.y(), Scalar(2) * m.x() * m.y();
            J.template block<2, 2>(0, kK1) = dPixel_dd * dd_dk;
            J.template block<2, 2>(0, kP1) = dPixel_dd * dd_dp;
        }
        return true;
    }

    /// The distortion of cv::omnidir, d(m), and its Jacobian dd/dm when asked for.
    static void distort(const Params& params, const Vec2& m, Vec2& d, Mat2* dd_dm = nullptr)
    {
        const Scalar k1 = params[kK1], k2 = params[kK2], p1 = params[kP1], p2 = params[kP2];
        const Scalar x = m.x(), y = m.y();
        const Scalar r2 = x * x + y * y;
        const Scalar radial = Scalar(1) + (k1 + k2 * r2) * r2;
        d << x * radial + Scalar(2) * p1 * x * y + p2 * (r2 + Scalar(2) * x * x),
             y * radial + p1 * (r2 + Scalar(2) * y * y) + Scalar(2) * p2 * x * y;
        if (dd_dm)
        {
            // d(radial)/dm = 2 (k1 + 2 k2 r^2) m.
            const Scalar g = Scalar(2) * (k1 + Scalar(2) * k2 * r2);
            (*dd_dm) << radial + g * x * x + Scalar(2) * p1 * y + Scalar(6) * p2 * x,
                        g * x * y + Scalar(2) * p1 * x + Scalar(2) * p2 * y,
                        g * x * y + Scalar(2) * p1 * x + Scalar(2) * p2 * y,
                        radial + g * y * y + Scalar(6) * p1 * y + Scalar(2) * p2 * x;
        }
    }

    /// Inverts the distortion by Newton's method from m = d. Returns false when it does not
    /// converge or ends where the distortion folds over (det dd/dm <= 0), where the inverse is
    /// not the one that the rays near the axis continue to.
    static bool undistort(const Params& params, const Vec2& d, Vec2& m)
    {
        using std::abs;
        m = d;
        if (!isDistorted(params))
            return true;
        const Scalar tolerance = Scalar(64) * Eigen::NumTraits<Scalar>::epsilon() *
                                 (Scalar(1) + d.norm());
        for (int it = 0; it < 50; ++it)
        {
            Vec2 dm;
            Mat2 J;
            distort(params, m, dm, &J);
            const Vec2 r = dm - d;
            const Scalar det = J.determinant();
            if (!(det > Scalar(0)))
                return false;
            if (r.norm() <= tolerance)
                return true;
            m -= J.inverse() * r;
            if (!m.allFinite())
                return false;
        }
        Vec2 dm;
        distort(params, m, dm);
        return (dm - d).norm() <= Scalar(1e3) * tolerance;
    }

    /// The normalised coordinates m of a pixel (the inverse of the affine part, eq. 2, and of
    /// the distortion); NaN where the distortion does not invert.
    static Vec2 normalize(const Params& params, const Vec2& pixel)
    {
        using std::sqrt;
        const Scalar f = params[kF], alpha = sqrt(params[kAspect]), beta = params[kSkew];
        const Scalar dy = (pixel.y() - params[kCy]) * alpha / (Scalar(2) * f);
        const Scalar dx = (pixel.x() - params[kCx] - Scalar(2) * f * beta * dy) / (Scalar(2) * f * alpha);
        Vec2 m;
        if (!undistort(params, Vec2(dx, dy), m))
            m.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
        return m;
    }

    /// The unit ray of normalised coordinates m, on the side of the sphere that the
    /// projection centre (0, 0, -xi) sees: eta (m, 1) - (0, 0, xi) with
    /// eta = (xi + sqrt(1 + (1 - xi^2) |m|^2)) / (1 + |m|^2). At xi = 1 the inverse
    /// stereographic projection, defined for every m; for xi > 1 NaN outside the image of the
    /// sphere's outline.
    static Vec3 rayOfNormalized(const Params& params, const Vec2& m)
    {
        using std::sqrt;
        const Scalar xi = params[kXi];
        const Scalar m2 = m.squaredNorm();
        if (xi == Scalar(1))
            return Vec3(Scalar(2) * m.x(), Scalar(2) * m.y(), Scalar(1) - m2) / (Scalar(1) + m2);
        const Scalar disc = Scalar(1) + (Scalar(1) - xi * xi) * m2;
        if (!(disc >= Scalar(0)))
            return Vec3::Constant(std::numeric_limits<Scalar>::quiet_NaN());
        const Scalar eta = (xi + sqrt(disc)) / (Scalar(1) + m2);
        return Vec3(eta * m.x(), eta * m.y(), eta - xi);
    }

    /// The unit ray of a pixel; NaN where it does not back-project (see normalize and
    /// rayOfNormalized). Every finite pixel back-projects in the ideal model.
    static Vec3 unproject(const Params& params, const Vec2& pixel)
    {
        return rayOfNormalized(params, normalize(params, pixel));
    }
};

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_PARACATADIOPTRIC_MODEL_HPP
