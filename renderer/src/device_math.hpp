// Helpers of the device model shared by the renderer's files (not part of the public API).
#ifndef OMNIPARA_RENDERER_DEVICE_MATH_HPP
#define OMNIPARA_RENDERER_DEVICE_MATH_HPP

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {
namespace detail {

/// cv::omnidir's distortion of a normalised point, (k1, k2, p1, p2).
Vec2d distort(const Vec4d& k, const Vec2d& m);
/// Its inverse by Newton's method; false where it does not converge.
bool undistort(const Vec4d& k, const Vec2d& md, Vec2d& m);
/// Rotation of the mirror's frame into the lens frame (the tilt about x).
Matx33d mirrorRotation(const Device& device);
/// Distance of the mirror's rim from its axis, meters.
double rimRadius(const Device& device);
/// Height of the camera's own lens (the black disc) above the focus, meters.
double lensDiscHeight(const Device& device);

/// The device with what every ray needs computed once: the renderer's per-sample path.
struct DeviceGeometry
{
    explicit DeviceGeometry(const Device& device);
    /// traceDevice.
    DeviceRay trace(Point2d pixel) const;

    Device device;
    double f0, alpha;
    Matx33d R;  ///< mirrorRotation
    double rim2, discHeight, disc2;  ///< squared rim radius, lens disc height and squared radius
    double discCos;  ///< cosine of lensDiscAngle (2 without a disc)
    bool distorted, central;
    double xScale, yScale, skewScale;  ///< of the inverse of eq. 2
};

}  // namespace detail
}  // namespace render
}  // namespace omnipara
}  // namespace cv

#endif  // OMNIPARA_RENDERER_DEVICE_MATH_HPP
