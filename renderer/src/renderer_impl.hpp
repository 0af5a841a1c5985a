// The state a Renderer keeps: the scene and its tracer (shared by render.cpp and
// ground_truth.cpp).
#ifndef OMNIPARA_RENDERER_RENDERER_IMPL_HPP
#define OMNIPARA_RENDERER_RENDERER_IMPL_HPP

#include "omnipara/renderer.hpp"
#include "tracer.hpp"

namespace cv {
namespace omnipara {
namespace render {

struct Renderer::Impl
{
    explicit Impl(const Scene& s) : scene(s), tracer(s) {}
    Scene scene;
    detail::Tracer tracer;
};

namespace detail {

/// A camera-frame ray into the world frame of the pose, as the tracer takes it.
inline TraceRay toWorld(const Pose& pose, const Vec3d& origin, const Vec3d& direction,
                        double tfar)
{
    return {Vec3f(pose.R * origin + pose.t), Vec3f(pose.R * direction), static_cast<float>(tfar)};
}

}  // namespace detail
}  // namespace render
}  // namespace omnipara
}  // namespace cv

#endif  // OMNIPARA_RENDERER_RENDERER_IMPL_HPP
