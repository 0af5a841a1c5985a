// Scene building blocks: quads and boxes as triangles, with their faces and straight edges.
// The edge list is made from the same numbers as the geometry and the textures, so that the
// ground truth names every straight edge the image shows.
#include <cmath>

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

Pose poseFromVector(const Vec3d& rotationDegrees, const Vec3d& position)
{
    // Rodrigues' formula: R = I + sin(a) [k]x + (1 - cos(a)) [k]x^2, a = |r|, k = r / a.
    Pose pose;
    pose.t = position;
    const Vec3d r = rotationDegrees * (CV_PI / 180);
    const double a = norm(r);
    if (a == 0)
        return pose;
    const Vec3d k = r / a;
    const Matx33d K(0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0);
    pose.R = Matx33d::eye() + std::sin(a) * K + (1 - std::cos(a)) * K * K;
    return pose;
}

namespace {

/// The grout edges of a TILES texture along s: both sides of every line u = k * period.
void addTileEdges(Scene& scene, const Vec3d& p, const Vec3d& s, const Vec3d& t,
                  const Material& material)
{
    const double length = norm(s);
    const Vec3d u = s / length;
    const int lines = static_cast<int>(std::floor(length / material.period)) + 1;
    for (int k = 0; k <= lines; ++k)
        for (double side : {-0.5, 0.5})
        {
            const double e = k * material.period + side * material.line;
            if (e > 0 && e < length)
                scene.edges.push_back({p + e * u, p + e * u + t, "tile"});
        }
}

}  // namespace

void Scene::addQuad(const Vec3d& p, const Vec3d& s, const Vec3d& t, const Material& material,
                    const std::string& object, bool withEdges)
{
    if (!(norm(s) > 0 && norm(t) > 0 && std::abs(s.dot(t)) < 1e-9 * norm(s) * norm(t)))
        CV_Error(Error::StsBadArg, "Scene::addQuad: the sides s and t must be non-zero and perpendicular");
    const int first = static_cast<int>(vertices.size());
    for (const Vec3d& q : {p, Vec3d(p + s), Vec3d(p + s + t), Vec3d(p + t)})
        vertices.push_back(Vec3f(q));
    const int face = static_cast<int>(faces.size());
    triangles.push_back(Vec3i(first, first + 1, first + 2));
    triangles.push_back(Vec3i(first, first + 2, first + 3));
    triangleFace.push_back(face);
    triangleFace.push_back(face);
    faces.push_back({material, p, s / norm(s), t / norm(t)});
    if (!withEdges)
        return;
    edges.push_back({p, p + s, object});
    edges.push_back({p + s, p + s + t, object});
    edges.push_back({p + s + t, p + t, object});
    edges.push_back({p + t, p, object});
    if (material.type == Material::TILES)
    {
        addTileEdges(*this, p, s, t, material);
        addTileEdges(*this, p, t, s, material);
    }
}

void Scene::addBox(const Vec3d& lo, const Vec3d& hi, const Material& material,
                   const std::string& object)
{
    const Vec3d d = hi - lo, x(d[0], 0, 0), y(0, d[1], 0), z(0, 0, d[2]);
    addQuad(lo, x, y, material, object, false);       // bottom
    addQuad(lo + z, x, y, material, object, false);   // top
    addQuad(lo, x, z, material, object, false);       // y = lo
    addQuad(lo + y, x, z, material, object, false);   // y = hi
    addQuad(lo, y, z, material, object, false);       // x = lo
    addQuad(lo + x, y, z, material, object, false);   // x = hi
    // The twelve edges: four along each axis.
    for (const Vec3d& along : {x, y, z})
    {
        const Vec3d a = along == x ? y : x, b = along == z ? y : z;
        for (const Vec3d& offset : {Vec3d(0, 0, 0), a, b, Vec3d(a + b)})
            edges.push_back({lo + offset, lo + offset + along, object});
    }
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
