// The ray tracer of the scene's triangles. Its implementation, embree_tracer.cpp, holds every
// Embree call of the project.
#ifndef OMNIPARA_RENDERER_TRACER_HPP
#define OMNIPARA_RENDERER_TRACER_HPP

#include <memory>

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {
namespace detail {

struct TraceRay
{
    Vec3f origin, direction;
    float tfar;
};

struct TraceHit
{
    bool hit;
    float t;
    int triangle;
    Vec3f normal;  ///< unit geometric normal
};

class Tracer
{
public:
    explicit Tracer(const Scene& scene);
    ~Tracer();
    Tracer(const Tracer&) = delete;
    Tracer& operator=(const Tracer&) = delete;

    /// Closest hits of n rays (a coherent bundle, such as the samples of a few pixels).
    void intersect(const TraceRay* rays, TraceHit* hits, int n) const;
    /// Whether anything lies on the ray before tfar.
    bool occluded(const TraceRay& ray) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace detail
}  // namespace render
}  // namespace omnipara
}  // namespace cv

#endif  // OMNIPARA_RENDERER_TRACER_HPP
