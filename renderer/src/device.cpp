// The device: pixel -> lens ray -> paraboloid mirror -> ray into the scene, in the device
// frame (the module's scene frame). Everything here is closed form.
//
// Why the mirror is not an Embree geometry: every lens ray meets the mirror first (nothing lies
// between lens and mirror), so the mirror needs no acceleration structure, and its analytic
// intersection (a quadratic in the ray parameter) is exact for every device, central or not.
// A tessellated mesh would bend the reflected rays by its facets and interpolated normals, and
// the ideal device's images would then not follow the model they are meant to validate. For
// the ideal device the reflected ray passes exactly through the focus (paper, Fig. 1): the
// viewing direction of the mirror point P is P / |P|.
#include <cmath>

#include <opencv2/omnipara.hpp>

#include "device_math.hpp"
#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

Matx33d Device::cameraMatrix() const
{
    return composeCameraMatrix(f, center, aspect, skew);
}

bool Device::isCentral() const
{
    return mirrorTilt == 0 && mirrorShift == Vec3d(0, 0, 0) && lensDistance == 0;
}

namespace {
bool finite(double x) { return std::isfinite(x); }
}  // namespace

void Device::validate() const
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, "Device: imageSize must be positive");
    if (!(f > 0) || !finite(f))
        CV_Error(Error::StsBadArg, "Device: f must be a positive number of pixels");
    if (!finite(center.x) || !finite(center.y))
        CV_Error(Error::StsBadArg, "Device: center must be finite");
    if (!(aspect > 0) || !finite(aspect))
        CV_Error(Error::StsBadArg, "Device: aspect must be positive");
    if (!finite(skew))
        CV_Error(Error::StsBadArg, "Device: skew must be finite");
    if (!(fov > 0 && fov <= 270))
        CV_Error(Error::StsBadArg, "Device: fov must be in (0, 270] degrees");
    if (!(lensDiscAngle >= 0 && lensDiscAngle < fov / 2 && lensDiscAngle < 90))
        CV_Error(Error::StsBadArg, "Device: lensDiscAngle must be in [0, min(fov/2, 90)) degrees");
    for (int i = 0; i < 4; ++i)
        if (!finite(distortion[i]))
            CV_Error(Error::StsBadArg, "Device: distortion coefficients must be finite");
    if (!(mirrorFocal > 0) || !finite(mirrorFocal))
        CV_Error(Error::StsBadArg, "Device: mirrorFocal must be positive");
    if (!(std::abs(mirrorTilt) < 45))
        CV_Error(Error::StsBadArg, "Device: mirrorTilt must be within (-45, 45) degrees");
    for (int i = 0; i < 3; ++i)
        if (!(std::abs(mirrorShift[i]) < 10 * mirrorFocal))
            CV_Error(Error::StsBadArg, "Device: mirrorShift must be within 10 mirrorFocal");
    if (!(lensDistance == 0 || (lensDistance > 4 * mirrorFocal && finite(lensDistance))))
        CV_Error(Error::StsBadArg, "Device: lensDistance must be 0 (telecentric) or more than "
                                   "4 mirrorFocal");
}

namespace detail {

Vec2d distort(const Vec4d& k, const Vec2d& m)
{
    // cv::omnidir's distortion: radial k1, k2 and tangential p1, p2 on the normalised plane.
    const double x = m[0], y = m[1], r2 = x * x + y * y;
    const double radial = 1 + k[0] * r2 + k[1] * r2 * r2;
    return Vec2d(x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x),
                 y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y);
}

bool undistort(const Vec4d& k, const Vec2d& md, Vec2d& m)
{
    m = md;
    if (k == Vec4d(0, 0, 0, 0))
        return true;
    // Newton's method on distort(m) = md, from m = md.
    for (int iteration = 0; iteration < 30; ++iteration)
    {
        const double x = m[0], y = m[1], r2 = x * x + y * y;
        const double radial = 1 + k[0] * r2 + k[1] * r2 * r2;
        const double dRadial = 2 * k[0] + 4 * k[1] * r2;  // d(radial)/dx = dRadial * x
        const double j00 = radial + dRadial * x * x + 2 * k[2] * y + 6 * k[3] * x;
        const double j01 = dRadial * x * y + 2 * k[2] * x + 2 * k[3] * y;
        const double j10 = dRadial * x * y + 2 * k[2] * x + 2 * k[3] * y;
        const double j11 = radial + dRadial * y * y + 6 * k[2] * y + 2 * k[3] * x;
        const Vec2d r = distort(k, m) - md;
        const double det = j00 * j11 - j01 * j10;
        if (!(std::abs(det) > 1e-12))
            return false;
        const Vec2d step((j11 * r[0] - j01 * r[1]) / det, (j00 * r[1] - j10 * r[0]) / det);
        m -= step;
        if (std::abs(step[0]) + std::abs(step[1]) < 1e-15 * (1 + std::abs(m[0]) + std::abs(m[1])))
            return norm(distort(k, m) - md) < 1e-10;
    }
    return norm(distort(k, m) - md) < 1e-10;
}

Matx33d mirrorRotation(const Device& device)
{
    const double a = device.mirrorTilt * CV_PI / 180, c = std::cos(a), s = std::sin(a);
    return Matx33d(1, 0, 0, 0, c, -s, 0, s, c);
}

double rimRadius(const Device& device)
{
    // The rim seen from the focus at fov/2 from the axis: the mirror point of direction theta
    // lies at distance 2 f0 tan(theta / 2) from the axis (its m is tan(theta / 2)).
    return 2 * device.mirrorFocal * std::tan(device.fov * CV_PI / 720);
}

double lensDiscHeight(const Device& device)
{
    return 20 * device.mirrorFocal;
}


DeviceGeometry::DeviceGeometry(const Device& d)
    : device(d), f0(d.mirrorFocal), alpha(std::sqrt(d.aspect)),
      R(mirrorRotation(d)), rim2(rimRadius(d) * rimRadius(d)), discHeight(lensDiscHeight(d)),
      disc2(std::pow(lensDiscHeight(d) * std::tan(d.lensDiscAngle * CV_PI / 180), 2)),
      discCos(d.lensDiscAngle > 0 ? std::cos(d.lensDiscAngle * CV_PI / 180) : 2),
      distorted(d.distortion != Vec4d(0, 0, 0, 0)), central(d.isCentral()),
      xScale(1 / (2 * d.f * alpha)), yScale(alpha / (2 * d.f)), skewScale(2 * d.f * d.skew)
{
}

DeviceRay DeviceGeometry::trace(Point2d pixel) const
{
    DeviceRay ray;
    // Normalised (distorted) point, the inverse of eq. 2.
    const double myd = (pixel.y - device.center.y) * yScale;
    const double mxd = (pixel.x - device.center.x - skewScale * myd) * xScale;
    Vec2d m(mxd, myd);
    if (distorted && !undistort(device.distortion, Vec2d(mxd, myd), m))
        return ray;
    // A right-handed lens looking along -z: the image's columns along +x and its rows, whose y
    // grows downwards, along -y. (Mapping rows to +y would be a mirror-image lens, whose
    // reflection would cancel the mirror's.)
    m[1] = -m[1];

    if (central)
    {
        // The ideal device in closed form: the lens ray x = 2 f0 m meets the mirror at
        // P = (2 f0 m, f0 (1 - |m|^2)), and the reflected ray leaves along P / |P| (through the
        // focus), the inverse stereographic projection of m. The general path below gives the
        // same ray (test_renderer.cpp compares them); this one costs one division.
        const double m2 = m.dot(m);
        if (4 * f0 * f0 * m2 > rim2)
            return ray;
        ray.origin = Vec3d(2 * f0 * m[0], 2 * f0 * m[1], f0 * (1 - m2));
        ray.direction = Vec3d(2 * m[0], 2 * m[1], 1 - m2) * (1 / (1 + m2));
        ray.kind = ray.direction[2] >= discCos ? DeviceRay::LENS_DISC : DeviceRay::MIRROR;
        return ray;
    }

    // The lens ray: m scaled by 2 f0 is where it crosses the plane z = 0 (for the ideal
    // device, where it meets the mirror).
    Vec3d o, d;
    if (device.lensDistance == 0)
    {
        o = Vec3d(2 * f0 * m[0], 2 * f0 * m[1], 100 * f0);
        d = Vec3d(0, 0, -1);
    }
    else
    {
        o = Vec3d(0, 0, device.lensDistance);
        d = normalize(Vec3d(2 * f0 * m[0], 2 * f0 * m[1], 0) - o);
    }

    // Into the mirror's frame, where the mirror is z = f0 - (x^2 + y^2) / (4 f0).
    const Vec3d om = R.t() * (o - device.mirrorShift), dm = R.t() * d;

    // F(o + t d) = a t^2 + b t + c with F(p) = p_z - f0 + (p_x^2 + p_y^2) / (4 f0).
    const double a = (dm[0] * dm[0] + dm[1] * dm[1]) / (4 * f0);
    const double b = dm[2] + (om[0] * dm[0] + om[1] * dm[1]) / (2 * f0);
    const double c = om[2] - f0 + (om[0] * om[0] + om[1] * om[1]) / (4 * f0);
    const double disc = b * b - 4 * a * c;
    if (disc < 0)
        return ray;
    // The stable pair of roots; a = 0 (a ray along the axis) leaves the single root c / q.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    double t = q != 0 ? c / q : -1;
    if (a > 0)
    {
        const double t2 = q / a;
        if (t2 > 0 && (t <= 0 || t2 < t))
            t = t2;
    }
    if (!(t > 0))
        return ray;
    const Vec3d h = om + t * dm;
    if (h[0] * h[0] + h[1] * h[1] > rim2)
        return ray;

    // Reflection about the surface normal, the gradient of F.
    const Vec3d n = normalize(Vec3d(h[0] / (2 * f0), h[1] / (2 * f0), 1));
    const Vec3d reflected = dm - 2 * dm.dot(n) * n;
    ray.origin = R * h + device.mirrorShift;
    ray.direction = normalize(R * reflected);
    ray.kind = DeviceRay::MIRROR;

    // The camera's own lens: a black disc of angular radius lensDiscAngle (seen from the
    // focus) in the plane z = H.
    if (disc2 > 0 && ray.direction[2] > 0)
    {
        const double s = (discHeight - ray.origin[2]) / ray.direction[2];
        const Vec3d p = ray.origin + s * ray.direction;
        if (p[0] * p[0] + p[1] * p[1] <= disc2)
            ray.kind = DeviceRay::LENS_DISC;
    }
    return ray;
}

}  // namespace detail

DeviceRay traceDevice(const Device& device, Point2d pixel)
{
    return detail::DeviceGeometry(device).trace(pixel);
}

namespace {

/// The pixel of device-frame direction X for the central device: eq. 1 of its camera-frame
/// ray (x, -y, z), then distortion.
bool projectCentral(const Device& device, const Vec3d& X, Point2d& pixel)
{
    const double rho = norm(X), denom = X[2] + rho;
    if (!(rho > 0) || !(denom > rho * 1e-15))
        return false;
    const Vec2d m = detail::distort(device.distortion, Vec2d(X[0] / denom, -X[1] / denom));
    const Matx33d K = device.cameraMatrix();
    pixel = Point2d(K(0, 0) * m[0] + K(0, 1) * m[1] + K(0, 2), K(1, 1) * m[1] + K(1, 2));
    return true;
}

}  // namespace

bool projectThroughDevice(const Device& device, const Vec3d& X, Point2d& pixel)
{
    Point2d p;
    if (!projectCentral(device, X, p))
        return false;
    if (device.isCentral())
    {
        if (X[2] < norm(X) * std::cos(device.fov * CV_PI / 360))
            return false;
        pixel = p;
        return true;
    }
    // Non-central: Gauss-Newton on the pixel so that its ray passes through X, from the
    // central projection. Residual: the ray direction minus the direction to X.
    auto residual = [&](const Point2d& q, Vec3d& r) {
        const DeviceRay ray = traceDevice(device, q);
        if (ray.kind == DeviceRay::OUTSIDE_RIM)
            return false;
        r = ray.direction - normalize(X - ray.origin);
        return true;
    };
    const double h = 1e-4;
    for (int iteration = 0; iteration < 30; ++iteration)
    {
        Vec3d r, rx, ry;
        if (!residual(p, r) || !residual(p + Point2d(h, 0), rx) || !residual(p + Point2d(0, h), ry))
            return false;
        const Vec3d jx = (rx - r) / h, jy = (ry - r) / h;
        const double a = jx.dot(jx), b = jx.dot(jy), c = jy.dot(jy);
        const double gx = jx.dot(r), gy = jy.dot(r), det = a * c - b * b;
        if (!(det > 0))
            return false;
        const Point2d step((c * gx - b * gy) / det, (a * gy - b * gx) / det);
        p -= step;
        if (std::abs(step.x) + std::abs(step.y) < 1e-9)
            break;
    }
    Vec3d r;
    if (!residual(p, r) || norm(r) > 1e-9)
        return false;
    pixel = p;
    return true;
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
