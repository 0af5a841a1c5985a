// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "line_image_fit.hpp"

#include <cmath>
#include <limits>

#include "circle_fit.hpp"
#include "intrinsics.hpp"
#include "paracatadioptric_model.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

using Model = ParacatadioptricModel<double>;

Eigen::Vector3d canonicalNormal(Eigen::Vector3d n)
{
    n.normalize();
    return n.z() < 0 ? Eigen::Vector3d(-n) : n;
}

/// The conic of the line image in normalised coordinates m (eq. 5 divided by 4 f^2):
/// n_z (|m|^2 - 1) - 2 (n_x m_x + n_y m_y) = 0.
Eigen::Matrix3d normalizedConic(const Eigen::Vector3d& n)
{
    Eigen::Matrix3d C;
    C << n.z(), 0, -n.x(),
         0, n.z(), -n.y(),
         -n.x(), -n.y(), -n.z();
    return C;
}

/// The ray of a pixel and the gradient in pixels of n . ray at it, for the unified model
/// (xi != 1 or distortion), where the line image n . ray(pixel) = 0 is no conic.
struct RayAndGradient
{
    Eigen::Vector3d ray;
    Eigen::Vector2d gradient;  ///< d(n . ray)/d(pixel)
    bool ok = false;
};

RayAndGradient rayAndGradient(const Model::Params& params, const Eigen::Vector2d& pixel,
                              const Eigen::Vector3d& n)
{
    RayAndGradient out;
    out.ray = Model::unproject(params, pixel);
    Eigen::Vector2d reprojected;
    Model::Mat23 dPixel_dX;
    if (!out.ray.allFinite() || !Model::project(params, out.ray, reprojected, &dPixel_dX))
        return out;
    // On the unit sphere dX = B a for a tangent basis B, so d(pixel) = (J B) a and
    // dX/d(pixel) = B (J B)^-1.
    const Eigen::Vector3d b1 = out.ray.unitOrthogonal(), b2 = out.ray.cross(b1);
    Eigen::Matrix<double, 3, 2> B;
    B << b1, b2;
    const Eigen::Matrix2d JB = dPixel_dX * B;
    if (!(std::abs(JB.determinant()) > 0))
        return out;
    out.gradient = (n.transpose() * B * JB.inverse()).transpose();
    out.ok = out.gradient.allFinite();
    return out;
}

/// fitLineImage for the unified model: the plane through the viewpoint closest to the
/// back-projected rays, each weighted by the inverse square of the gradient of n . ray in
/// pixels (Sampson's approximation of the pixel distance), reweighted twice. The points that
/// do not back-project are left out; when fewer than 2 do (a distortion estimate in the middle
/// of a refinement can fold over inside the picture), the ideal camera's fit is returned, a
/// start that every set has.
Eigen::Vector3d fitLineImageUnified(const Points2d& pixels, const Intrinsics& intrinsics)
{
    const Model::Params params = intrinsics.params();
    std::vector<Eigen::Vector3d> rays;
    std::vector<Eigen::Vector2d> kept;
    for (const Eigen::Vector2d& p : pixels)
    {
        const Eigen::Vector3d r = Model::unproject(params, p);
        if (r.allFinite())
        {
            rays.push_back(r);
            kept.push_back(p);
        }
    }
    if (rays.size() < 2)
    {
        Intrinsics ideal = intrinsics;
        ideal.xi = 1;
        ideal.distortion.setZero();
        return fitLineImage(pixels, ideal);
    }
    std::vector<double> w(rays.size(), 1.0);
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    const int kReweightings = 2;
    for (int pass = 0; pass <= kReweightings; ++pass)
    {
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (size_t j = 0; j < rays.size(); ++j)
            S += w[j] * rays[j] * rays[j].transpose();
        normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvectors().col(0);
        if (pass == kReweightings)
            break;
        for (size_t j = 0; j < rays.size(); ++j)
        {
            const RayAndGradient rg = rayAndGradient(params, kept[j], normal);
            const double g2 = rg.ok ? rg.gradient.squaredNorm() : 0;
            w[j] = g2 > 1e-300 ? 1 / g2 : 1.0;
        }
    }
    return canonicalNormal(normal);
}

}  // namespace

Eigen::Vector3d fitLineImage(const Points2d& pixels, const Intrinsics& intrinsics)
{
    if (!intrinsics.isIdeal())
        return fitLineImageUnified(pixels, intrinsics);
    const Model::Params params = intrinsics.params();
    const int n = static_cast<int>(pixels.size());
    std::vector<Eigen::Vector2d> m(n);
    std::vector<Eigen::Vector3d> v(n);
    for (int j = 0; j < n; ++j)
    {
        m[j] = Model::normalize(params, pixels[j]);
        // The residual n . v_j is linear in n: eq. 9 with the invariant built in.
        v[j] = Eigen::Vector3d(-2 * m[j].x(), -2 * m[j].y(), m[j].squaredNorm() - 1);
    }
    // dm/dpixel is the inverse of the 2x2 affine part of K; the gradient of the residual in
    // pixels is its transpose times d(residual)/dm = 2 (n_z m - n_xy).
    Eigen::Matrix2d dm_dpixel = (2 * intrinsics.f * intrinsics.affine()).inverse();

    std::vector<double> w(n, 1.0);
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    const int kReweightings = 2;
    for (int pass = 0; pass <= kReweightings; ++pass)
    {
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (int j = 0; j < n; ++j)
            S += w[j] * v[j] * v[j].transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
        normal = eig.eigenvectors().col(0);
        if (pass == kReweightings)
            break;
        for (int j = 0; j < n; ++j)
        {
            const Eigen::Vector2d dg_dm = 2 * (normal.z() * m[j] - normal.head<2>());
            const double g2 = (dm_dpixel.transpose() * dg_dm).squaredNorm();
            // A point at the circle's center has no gradient; it is far from the line image
            // (by at least 2f), so any finite weight serves.
            w[j] = g2 > 1e-300 ? 1 / g2 : 1.0;
        }
    }
    return canonicalNormal(normal);
}

std::vector<double> lineImageDistances(const Points2d& pixels, const Eigen::Vector3d& normal,
                                       const Intrinsics& intrinsics)
{
    const Eigen::Vector3d n = canonicalNormal(normal);
    if (!intrinsics.isIdeal())
    {
        // To first order the signed distance is -(n . ray) / |d(n . ray)/d(pixel)|: the sign
        // of the ideal case, where n . ray < 0 outside the circle. NaN where the pixel does
        // not back-project.
        const Model::Params params = intrinsics.params();
        std::vector<double> d(pixels.size());
        for (size_t j = 0; j < pixels.size(); ++j)
        {
            const RayAndGradient rg = rayAndGradient(params, pixels[j], n);
            const double len = rg.ok ? rg.gradient.norm() : 0;
            d[j] = len > 0 ? -n.dot(rg.ray) / len : std::numeric_limits<double>::quiet_NaN();
        }
        return d;
    }
    const double f = intrinsics.f;
    const Eigen::Matrix2d T = intrinsics.affine();
    const Eigen::Matrix2d Tinv = T.inverse();
    // In u = T^-1 (pixel - center) the line image is the circle of eq. 5; normalised so that
    // D^2 + E^2 - 4AF = 1 it is (n_z / 4f, -n_x, -n_y, -f n_z).
    const Circle circle(n.z() / (4 * f), -n.x(), -n.y(), -f * n.z());
    std::vector<double> d(pixels.size());
    for (size_t j = 0; j < pixels.size(); ++j)
    {
        const Eigen::Vector2d u = Tinv * (pixels[j] - intrinsics.center);
        const double du = circleDistance(circle, u);
        // The circle's unit normal at u, mapped to pixels: a step du along it in u is a
        // step du / |T^-T nu| across the curve in pixels.
        Eigen::Vector2d nu = 2 * circle[0] * u + circle.segment<2>(1);
        const double len = nu.norm();
        nu = len > 0 ? Eigen::Vector2d(nu / len) : Eigen::Vector2d::UnitX();
        d[j] = du / (Tinv.transpose() * nu).norm();
    }
    return d;
}

double lineImageRms(const Points2d& set, const Intrinsics& intrinsics)
{
    double sum2 = 0;
    for (double d : lineImageDistances(set, fitLineImage(set, intrinsics), intrinsics))
        sum2 += d * d;
    return std::sqrt(sum2 / set.size());
}

std::vector<double> lineImageRms(const std::vector<Points2d>& sets, const Intrinsics& intrinsics)
{
    std::vector<double> rms;
    for (const Points2d& set : sets)
        rms.push_back(lineImageRms(set, intrinsics));
    return rms;
}

double lineImageSumOfSquares(const std::vector<Points2d>& sets, const Intrinsics& intrinsics)
{
    double sum = 0;
    for (const Points2d& set : sets)
        sum += std::pow(lineImageRms(set, intrinsics), 2) * set.size();
    return sum;
}

}  // namespace detail

Vec3d fitLineImage(InputArray points, InputArray K, InputArray D, double xi)
{
    const detail::Intrinsics intrinsics = detail::Intrinsics::fromCamera(K, D, xi, "fitLineImage");
    const detail::Points2d p = detail::readPoints2d(points, "fitLineImage");
    if (p.size() < 2)
        CV_Error(Error::StsBadArg, cv::format("fitLineImage: need at least 2 points, got %d",
                                              static_cast<int>(p.size())));
    bool distinct = false;
    for (size_t j = 1; j < p.size() && !distinct; ++j)
        distinct = p[j] != p[0];
    if (!distinct)
        CV_Error(Error::StsBadArg, "fitLineImage: all points are equal");
    if (!intrinsics.isIdeal())
    {
        int backprojected = 0;
        for (const Eigen::Vector2d& q : p)
            backprojected += detail::ParacatadioptricModel<double>::unproject(intrinsics.params(), q).allFinite();
        if (backprojected < 2)
            CV_Error(Error::StsBadArg, cv::format("fitLineImage: only %d of the points "
                                                  "back-project through the camera's distortion "
                                                  "and xi; it needs 2", backprojected));
    }
    const Eigen::Vector3d n = detail::fitLineImage(p, intrinsics);
    return Vec3d(n.x(), n.y(), n.z());
}

Matx33d lineImageConic(const Vec3d& normal, InputArray K)
{
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    if (!(n.norm() > 0) || !std::isfinite(n.norm()))
        CV_Error(Error::StsBadArg, "lineImageConic: the normal must be finite and not zero");
    Eigen::Matrix3d Kinv;
    cv2eigen(Matx33d(detail::Intrinsics::fromCameraMatrix(K, "lineImageConic").cameraMatrix()), Kinv);
    Kinv = Kinv.inverse().eval();
    // m~ = K^-1 q~, so C_pixel = K^-T C_m K^-1.
    Eigen::Matrix3d C = Kinv.transpose() * detail::normalizedConic(n.normalized()) * Kinv;
    C /= C.norm();
    Matx33d out;
    eigen2cv(C, out);
    return out;
}

Vec3d lineImageNormal(const Matx33d& conic, InputArray K)
{
    if (!cv::checkRange(conic, true))
        CV_Error(Error::StsBadArg, "lineImageNormal: the conic contains NaN or Inf");
    Eigen::Matrix3d Kmat, C;
    cv2eigen(Matx33d(detail::Intrinsics::fromCameraMatrix(K, "lineImageNormal").cameraMatrix()), Kmat);
    cv2eigen(conic, C);
    const Eigen::Matrix3d Cm = Kmat.transpose() * C * Kmat;
    // Least squares on the entries of normalizedConic(n): n_z from the diagonal, n_x and n_y
    // from the last column and row.
    const Eigen::Vector3d n(-(Cm(0, 2) + Cm(2, 0)) / 2, -(Cm(1, 2) + Cm(2, 1)) / 2,
                            (Cm(0, 0) + Cm(1, 1) - Cm(2, 2)) / 3);
    if (!(n.norm() > 0))
        CV_Error(Error::StsBadArg, "lineImageNormal: the conic is not close to any line image");
    const Eigen::Vector3d unit = n.z() < 0 ? Eigen::Vector3d(-n.normalized()) : n.normalized();
    return Vec3d(unit.x(), unit.y(), unit.z());
}

double lineImageDistances(InputArray points, const Vec3d& normal, InputArray K, InputArray D,
                          double xi, OutputArray distances)
{
    const detail::Intrinsics intrinsics = detail::Intrinsics::fromCamera(K, D, xi, "lineImageDistances");
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    if (!(n.norm() > 0) || !std::isfinite(n.norm()))
        CV_Error(Error::StsBadArg, "lineImageDistances: the normal must be finite and not zero");
    const std::vector<double> d = detail::lineImageDistances(
            detail::readPoints2d(points, "lineImageDistances"), n, intrinsics);
    double sum2 = 0;
    for (double x : d)
        sum2 += x * x;
    if (!std::isfinite(sum2))
        CV_Error(Error::StsBadArg, "lineImageDistances: some points do not back-project through "
                                   "the camera's distortion and xi");
    if (distances.needed())
        Mat(d, true).copyTo(distances);
    return d.empty() ? 0.0 : std::sqrt(sum2 / d.size());
}

}  // namespace omnipara
}  // namespace cv
