// The image: stratified area samples of every pixel, each followed through the device
// (device.cpp) into the scene (the tracer), shaded by the material of the face it hits.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "device_math.hpp"
#include "renderer_impl.hpp"

namespace cv {
namespace omnipara {
namespace render {

namespace {

/// A small counter-based generator: the jitter of a sample depends only on (seed, pixel,
/// sample), so images do not depend on the number of threads.
inline uint64_t mix(uint64_t key)
{
    // splitmix64's finaliser
    key += 0x9E3779B97F4A7C15ull;
    key = (key ^ (key >> 30)) * 0xBF58476D1CE4E5B9ull;
    key = (key ^ (key >> 27)) * 0x94D049BB133111EBull;
    return key ^ (key >> 31);
}

/// A uniform number in [0, 1) from a key.
inline float jitter(uint64_t key)
{
    return static_cast<float>(mix(key) >> 40) * (1.0f / 16777216.0f);
}

inline double wrap(double x, double period)
{
    return x - period * std::floor(x / period);
}

/// The albedo (or radiance, for lights) of a face at the world point p.
Vec3f albedoAt(const Face& face, const Vec3f& point)
{
    const Material& m = face.material;
    if (m.type == Material::PLAIN || m.type == Material::EMISSIVE)
        return m.albedo;
    const Vec3d q = Vec3d(point) - face.origin;
    const double u = q.dot(face.u), v = q.dot(face.v);
    if (m.type == Material::CHECKER)
    {
        const long parity = static_cast<long>(std::floor(u / m.period)) +
                            static_cast<long>(std::floor(v / m.period));
        return (parity & 1) ? m.albedo2 : m.albedo;
    }
    // TILES: grout lines of width `line` centred on the multiples of the period (the edges
    // that Scene::addQuad lists).
    const double half = m.line / 2, du = wrap(u, m.period), dv = wrap(v, m.period);
    const bool grout = du < half || du > m.period - half || dv < half || dv > m.period - half;
    return grout ? m.albedo2 : m.albedo;
}

}  // namespace

Renderer::Renderer(const Scene& scene)
{
    if (scene.triangles.empty() || scene.triangleFace.size() != scene.triangles.size())
        CV_Error(Error::StsBadArg, "Renderer: the scene has no triangles or no face per triangle");
    impl_.reset(new Impl(scene));
}

Renderer::~Renderer() = default;

const Scene& Renderer::scene() const
{
    return impl_->scene;
}

Mat Renderer::render(const Device& device, const Pose& pose, const RenderOptions& options) const
{
    device.validate();
    const int n = static_cast<int>(std::lround(std::sqrt(std::max(options.samplesPerPixel, 0))));
    if (options.samplesPerPixel < 1 || n * n != options.samplesPerPixel)
        CV_Error(Error::StsBadArg, "Renderer::render: samplesPerPixel must be a square "
                                   "(1, 4, 9, 16, ...) for n x n stratified samples");
    const Scene& scene = impl_->scene;
    const detail::Tracer& tracer = impl_->tracer;
    Mat image(device.imageSize, CV_32FC3);
    const int spp = n * n;
    const float inf = std::numeric_limits<float>::infinity();

    if (!(options.ringWidth >= 1))
        CV_Error(Error::StsBadArg, "Renderer::render: ringWidth must be at least 1");
    const detail::DeviceGeometry geometry(device);
    const Matx33d Kinv = device.cameraMatrix().inv();
    const double ring = std::pow(options.ringWidth * std::tan(device.fov * CV_PI / 720), 2);
    const Matx33f R(pose.R);
    const Vec3f t(pose.t);

    parallel_for_(Range(0, image.rows), [&](const Range& rows) {
        std::vector<detail::TraceRay> rays(spp);
        std::vector<detail::TraceHit> hits(spp);
        for (int y = rows.start; y < rows.end; ++y)
        {
            Vec3f* out = image.ptr<Vec3f>(y);
            for (int x = 0; x < image.cols; ++x)
            {
                // Pixel (x, y) covers [x - 1/2, x + 1/2] x [y - 1/2, y + 1/2]: one jittered
                // sample in each of its n x n strata. The samples that leave the device into
                // the scene are traced together.
                const uint64_t key = mix(mix(mix(options.seed) + y) + x);
                Vec3f sum(0, 0, 0);
                int traced = 0;
                for (int s = 0; s < spp; ++s)
                {
                    const double sx = (s % n + jitter(key + 2 * s)) / n - 0.5;
                    const double sy = (s / n + jitter(key + 2 * s + 1)) / n - 0.5;
                    const DeviceRay ray = geometry.trace(Point2d(x + sx, y + sy));
                    if (ray.kind == DeviceRay::OUTSIDE_RIM)
                    {
                        const Vec3d m = Kinv * Vec3d(x + sx, y + sy, 1);
                        sum += m[0] * m[0] + m[1] * m[1] < ring ? options.ring : options.housing;
                    }
                    else if (ray.kind == DeviceRay::LENS_DISC)
                        sum += options.lens;  // the lens is 20 f0 from the focus; no scene is nearer
                    else
                        rays[traced++] = {R * Vec3f(ray.origin) + t, R * Vec3f(ray.direction), inf};
                }
                if (traced > 0)
                    tracer.intersect(rays.data(), hits.data(), traced);
                for (int s = 0; s < traced; ++s)
                {
                    if (!hits[s].hit)
                    {
                        sum += scene.background;
                        continue;
                    }
                    const Face& face = scene.faces[scene.triangleFace[hits[s].triangle]];
                    const Vec3f albedo = albedoAt(face, rays[s].origin + hits[s].t * rays[s].direction);
                    if (face.material.type == Material::EMISSIVE)
                        sum += albedo;
                    else
                    {
                        // Ambient light and a light at the eye: faces seen obliquely darken.
                        const float cosine = std::abs(hits[s].normal.dot(rays[s].direction));
                        sum += albedo * (0.55f + 0.45f * cosine);
                    }
                }
                out[x] = sum * (1.0f / spp);
            }
        }
    });
    return image;
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
