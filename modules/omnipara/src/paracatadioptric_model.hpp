// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_PARACATADIOPTRIC_MODEL_HPP
#define OPENCV_OMNIPARA_PARACATADIOPTRIC_MODEL_HPP

#include <cmath>

#include <Eigen/Core>

namespace cv {
namespace omnipara {
namespace detail {

/// The paracatadioptric camera model (eqs. 1 and 2 of Geyer and Daniilidis, with the z axis
/// reversed so that it agrees with cv::omnidir at xi = 1).
///
/// Parameters, in this order: f, cx, cy, a, beta. With alpha = sqrt(a),
///   m = (x, y) / (z + |X|),
///   u = 2 f alpha m_x + 2 f beta m_y + cx,
///   v = 2 f / alpha m_y + cy.
/// Valid for every X except the half axis x = y = 0, z <= 0 (and X = 0).
template <typename Scalar>
struct ParacatadioptricModel
{
    static constexpr int kNumParams = 5;

    using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
    using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
    using Params = Eigen::Matrix<Scalar, kNumParams, 1>;
    using Mat23 = Eigen::Matrix<Scalar, 2, 3>;
    using Mat2P = Eigen::Matrix<Scalar, 2, kNumParams>;

    /// Projects X to a pixel; the Jacobians are filled only when asked for. Returns false,
    /// leaving the outputs untouched, for the points that do not project.
    static bool project(const Params& params, const Vec3& X, Vec2& pixel,
                        Mat23* dPixel_dX = nullptr, Mat2P* dPixel_dParams = nullptr)
    {
        using std::sqrt;
        const Scalar f = params[0], a = params[3], beta = params[4];
        const Scalar rho = X.norm();
        const Scalar denom = X.z() + rho;
        // On the negative half axis z + |X| vanishes; the test is relative so that it does
        // not depend on the scale of X.
        if (!(rho > Scalar(0)) || !(denom > rho * Eigen::NumTraits<Scalar>::epsilon()))
            return false;

        const Scalar alpha = sqrt(a);
        const Scalar fx = Scalar(2) * f * alpha, fy = Scalar(2) * f / alpha, s = Scalar(2) * f * beta;
        const Scalar mx = X.x() / denom, my = X.y() / denom;
        pixel << fx * mx + s * my + params[1], fy * my + params[2];

        if (dPixel_dX)
        {
            // dm/dX = (I_2x3 - m * d(denom)/dX) / denom, d(denom)/dX = X/rho + e_z.
            Vec3 dDenom = X / rho;
            dDenom.z() += Scalar(1);
            Mat23 dm;
            dm << Scalar(1) - mx * dDenom.x(), -mx * dDenom.y(), -mx * dDenom.z(),
                  -my * dDenom.x(), Scalar(1) - my * dDenom.y(), -my * dDenom.z();
            dm /= denom;
            dPixel_dX->row(0) = fx * dm.row(0) + s * dm.row(1);
            dPixel_dX->row(1) = fy * dm.row(1);
        }
        if (dPixel_dParams)
        {
            dPixel_dParams->setZero();
            // d/df, d/dcx, d/dcy, d/da (d alpha/da = 1 / (2 alpha)), d/dbeta.
            (*dPixel_dParams)(0, 0) = Scalar(2) * (alpha * mx + beta * my);
            (*dPixel_dParams)(1, 0) = Scalar(2) * my / alpha;
            (*dPixel_dParams)(0, 1) = Scalar(1);
            (*dPixel_dParams)(1, 2) = Scalar(1);
            (*dPixel_dParams)(0, 3) = f * mx / alpha;
            (*dPixel_dParams)(1, 3) = -f * my / (a * alpha);
            (*dPixel_dParams)(0, 4) = Scalar(2) * f * my;
        }
        return true;
    }

    /// Normalised coordinates m of a pixel (the inverse of the affine part, eq. 2).
    static Vec2 normalize(const Params& params, const Vec2& pixel)
    {
        using std::sqrt;
        const Scalar f = params[0], alpha = sqrt(params[3]), beta = params[4];
        const Scalar my = (pixel.y() - params[2]) * alpha / (Scalar(2) * f);
        const Scalar mx = (pixel.x() - params[1] - Scalar(2) * f * beta * my) / (Scalar(2) * f * alpha);
        return Vec2(mx, my);
    }

    /// The unit ray of a pixel: the inverse stereographic projection of m. Always defined.
    static Vec3 unproject(const Params& params, const Vec2& pixel)
    {
        const Vec2 m = normalize(params, pixel);
        const Scalar m2 = m.squaredNorm();
        return Vec3(Scalar(2) * m.x(), Scalar(2) * m.y(), Scalar(1) - m2) / (Scalar(1) + m2);
    }
};

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_PARACATADIOPTRIC_MODEL_HPP
