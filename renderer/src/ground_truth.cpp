// The ground truth of a render: where the scene's straight edges, corners, the mirror's rim
// and the lens disc image, computed from the geometry (not from the image).
#include <cmath>
#include <limits>

#include <opencv2/omnipara.hpp>

#include "device_math.hpp"
#include "renderer_impl.hpp"

namespace cv {
namespace omnipara {
namespace render {

namespace {

/// Whether the device sees the device-frame point X at `pixel`: inside the image, through
/// the mirror (not on the lens disc), and with nothing of the scene in between.
bool seen(const Device& device, const Pose& pose, const detail::Tracer& tracer, const Vec3d& X,
          Point2d& pixel)
{
    if (!projectThroughDevice(device, X, pixel))
        return false;
    if (!(pixel.x >= 0 && pixel.y >= 0 && pixel.x <= device.imageSize.width - 1 &&
          pixel.y <= device.imageSize.height - 1))
        return false;
    const DeviceRay ray = traceDevice(device, pixel);
    if (ray.kind != DeviceRay::MIRROR)
        return false;
    const Vec3d toX = X - ray.origin;
    const double distance = norm(toX);
    // The point lies on the faces it bounds: stop just short of it.
    return !tracer.occluded(detail::toWorld(pose, ray.origin, toX / distance, distance * (1 - 1e-5)));
}

/// The pixel conic of the circle |m| = r of the normalised plane: K^-T diag(1, 1, -r^2) K^-1.
Matx33d normalisedCircleConic(const Matx33d& K, double r)
{
    const Matx33d Kinv = K.inv();
    Matx33d C = Kinv.t() * Matx33d(1, 0, 0, 0, 1, 0, 0, 0, -r * r) * Kinv;
    return C * (1 / norm(C));
}

/// The rim through the device: the mirror's boundary circle seen along the lens rays.
Mat rimPoints(const Device& device)
{
    const double f0 = device.mirrorFocal, r = detail::rimRadius(device);
    const Matx33d R = detail::mirrorRotation(device), K = device.cameraMatrix();
    const int count = 720;
    Mat points(count, 2, CV_64F);
    for (int i = 0; i < count; ++i)
    {
        const double phi = 2 * CV_PI * i / count;
        const Vec3d q = R * Vec3d(r * std::cos(phi), r * std::sin(phi), f0 - r * r / (4 * f0)) +
                        device.mirrorShift;
        // Where the lens ray through q crosses z = 0 (along the axis for a telecentric lens).
        // The lens images the device's -y along the rows (see DeviceGeometry::trace).
        const double s = device.lensDistance == 0 ? 1 : device.lensDistance / (device.lensDistance - q[2]);
        const Vec2d m = detail::distort(device.distortion, Vec2d(s * q[0], -s * q[1]) / (2 * f0));
        points.at<double>(i, 0) = K(0, 0) * m[0] + K(0, 1) * m[1] + K(0, 2);
        points.at<double>(i, 1) = K(1, 1) * m[1] + K(1, 2);
    }
    return points;
}

/// The visible image points of the device-frame segment [a, b], about `spacing` pixels apart.
Mat edgePoints(const Device& device, const Pose& pose, const detail::Tracer& tracer,
               const Vec3d& a, const Vec3d& b, double spacing)
{
    // Sampled uniformly in the angle at the viewpoint, then resampled by image arc length.
    const Vec3d ua = normalize(a), ub = normalize(b);
    const double angle = std::acos(std::max(-1.0, std::min(1.0, ua.dot(ub))));
    auto pointAt = [&](double phi) {
        // The point of the segment seen in the direction at angle phi from a (in its plane).
        const double t = std::sin(phi) * norm(a) /
                         (std::sin(phi) * norm(a) + std::sin(angle - phi) * norm(b));
        return Vec3d(a + t * (b - a));
    };
    const int coarse = 512;
    std::vector<double> phis, arc;
    Point2d previous;
    bool havePrevious = false;
    double length = 0;
    for (int i = 0; i <= coarse; ++i)
    {
        const double phi = angle * i / coarse;
        Point2d p;
        if (!projectThroughDevice(device, pointAt(phi), p))
        {
            havePrevious = false;
            continue;
        }
        if (havePrevious)
            length += norm(p - previous);
        previous = p;
        havePrevious = true;
        phis.push_back(phi);
        arc.push_back(length);
    }
    std::vector<Point2d> visible;
    if (phis.size() < 2)
        return Mat();
    for (double s = 0; s <= length; s += spacing)
    {
        const size_t j = std::upper_bound(arc.begin(), arc.end(), s) - arc.begin();
        const size_t i1 = std::min(std::max<size_t>(j, 1), arc.size() - 1), i0 = i1 - 1;
        const double w = arc[i1] > arc[i0] ? (s - arc[i0]) / (arc[i1] - arc[i0]) : 0;
        Point2d pixel;
        if (seen(device, pose, tracer, pointAt(phis[i0] + w * (phis[i1] - phis[i0])), pixel))
            visible.push_back(pixel);
    }
    return visible.empty() ? Mat() : Mat(visible, true).reshape(1).clone();
}

}  // namespace

GroundTruth Renderer::groundTruth(const Device& device, const Pose& pose,
                                  const GroundTruthOptions& options) const
{
    device.validate();
    if (!(options.pointSpacing > 0.01))
        CV_Error(Error::StsBadArg, "groundTruth: pointSpacing must be more than 0.01 pixel");
    const Scene& scene = impl_->scene;
    const Matx33d K = device.cameraMatrix(), Rt = pose.R.t();
    auto toDevice = [&](const Vec3d& X) { return Vec3d(Rt * (X - pose.t)); };
    // The module's camera frame is the device frame with y reversed (projectCentral).
    auto toCamera = [](const Vec3d& X) { return Vec3d(X[0], -X[1], X[2]); };
    GroundTruth truth;

    for (const Edge& worldEdge : scene.edges)
    {
        const Vec3d a = toDevice(worldEdge.a), b = toDevice(worldEdge.b);
        GroundTruth::EdgeImage image;
        image.edge = {toCamera(a), toCamera(b), worldEdge.object};
        Vec3d n = image.edge.a.cross(image.edge.b);
        if (norm(n) < 1e-9 * norm(image.edge.a) * norm(image.edge.b))
            continue;  // the line passes through the viewpoint: it images to a point
        n = normalize(n);
        if (n[2] < 0)
            n = -n;
        image.normal = n;
        image.conic = lineImageConic(n, K);
        image.points = edgePoints(device, pose, impl_->tracer, a, b, options.pointSpacing);
        if (!image.points.empty())
            truth.edges.push_back(image);
    }

    const int corners = static_cast<int>(scene.corners.size());
    truth.corners.create(corners, 3, CV_64F);
    truth.cornerPixels.create(corners, 2, CV_64F);
    truth.cornerVisible = Mat::zeros(corners, 1, CV_8U);
    for (int i = 0; i < corners; ++i)
    {
        const Vec3d X = toDevice(scene.corners[i]), inCamera = toCamera(X);
        for (int c = 0; c < 3; ++c)
            truth.corners.at<double>(i, c) = inCamera[c];
        Point2d pixel(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
        const bool visible = seen(device, pose, impl_->tracer, X, pixel);
        if (!visible)
            projectThroughDevice(device, X, pixel);
        truth.cornerPixels.at<double>(i, 0) = pixel.x;
        truth.cornerPixels.at<double>(i, 1) = pixel.y;
        truth.cornerVisible.at<uchar>(i) = visible ? 1 : 0;
    }

    // The rim at fov/2 and the lens disc's outline: circles |m| = tan(angle / 2).
    truth.rimConic = normalisedCircleConic(K, std::tan(device.fov * CV_PI / 720));
    truth.rimPoints = rimPoints(device);
    truth.lensDiscConic = normalisedCircleConic(K, std::tan(device.lensDiscAngle * CV_PI / 360));

    for (const Plane& plane : scene.planes)
        truth.planes.push_back({plane.name, Rt * plane.normal, toDevice(plane.point)});
    return truth;
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
