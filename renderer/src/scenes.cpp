// The scenes of omnipara_render, in meters, world z up. The device's axis (camera z, the
// direction imaged at the mirror center) points up to the ceiling in the indoor scenes and
// down to the target in the grid and checkerboard scenes.
#include <cmath>

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

namespace {

Material plain(float grey)
{
    Material m;
    m.albedo = Vec3f(grey, grey, grey);
    return m;
}

Material plain(float r, float g, float b)
{
    Material m;
    m.albedo = Vec3f(r, g, b);
    return m;
}

Material tiles(float grey, float grout, double period, double line)
{
    Material m;
    m.type = Material::TILES;
    m.albedo = Vec3f(grey, grey, grey);
    m.albedo2 = Vec3f(grout, grout, grout);
    m.period = period;
    m.line = line;
    return m;
}

Material light()
{
    Material m;
    m.type = Material::EMISSIVE;
    m.albedo = Vec3f(1.5f, 1.5f, 1.5f);
    return m;
}

const Vec3d X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

/// A ceiling at height h over [x0, x1] x [y0, y1] carrying two families of dark bars, along x
/// and along y, `spacing` apart and `width` wide, hanging 1 and 2 cm below it (the paper's
/// Fig. 5). The bars are flat strips, so each has two long straight edges.
void addBarCeiling(Scene& scene, double x0, double x1, double y0, double y1, double h,
                   double spacing, double width)
{
    scene.addQuad(Vec3d(x0, y0, h), (x1 - x0) * X, (y1 - y0) * Y, plain(0.85f), "ceiling");
    const Material bar = plain(0.12f, 0.12f, 0.14f);
    for (double y = std::ceil(y0 / spacing) * spacing; y + width < y1; y += spacing)
        scene.addQuad(Vec3d(x0, y, h - 0.01), (x1 - x0) * X, width * Y, bar, "bar");
    for (double x = std::ceil(x0 / spacing) * spacing; x + width < x1; x += spacing)
        scene.addQuad(Vec3d(x, y0, h - 0.02), width * X, (y1 - y0) * Y, bar, "bar");
    scene.planes.push_back({"ceiling", Vec3d(0, 0, -1), Vec3d(0, 0, h)});
}

/// Walls of a box room [x0, x1] x [y0, y1] x [0, h].
void addWalls(Scene& scene, double x0, double x1, double y0, double y1, double h,
              const Material& wall)
{
    scene.addQuad(Vec3d(x0, y0, 0), (x1 - x0) * X, h * Z, wall, "wall");
    scene.addQuad(Vec3d(x0, y1, 0), (x1 - x0) * X, h * Z, wall, "wall");
    scene.addQuad(Vec3d(x0, y0, 0), (y1 - y0) * Y, h * Z, wall, "wall");
    scene.addQuad(Vec3d(x1, y0, 0), (y1 - y0) * Y, h * Z, wall, "wall");
}

Scene ceilingScene()
{
    Scene scene;
    scene.name = "ceiling";
    addBarCeiling(scene, -10, 10, -10, 10, 2.5, 0.5, 0.05);
    // Off the bars' grid, so that no bar passes through the mirror center.
    scene.posePresets = {poseFromVector(Vec3d(0, 0, 0), Vec3d(0.12, 0.07, 1.0)),
                         poseFromVector(Vec3d(20, 0, 0), Vec3d(0.12, 0.07, 1.0)),
                         poseFromVector(Vec3d(15, -20, 10), Vec3d(-0.2, 0.3, 1.3))};
    return scene;
}

Scene roomScene()
{
    Scene scene;
    scene.name = "room";
    const double x0 = -3, x1 = 3, y0 = -2.5, y1 = 2.5, h = 2.8;
    addBarCeiling(scene, x0, x1, y0, y1, h, 0.5, 0.05);
    addWalls(scene, x0, x1, y0, y1, h, tiles(0.7f, 0.45f, 1.0, 0.01));
    scene.addQuad(Vec3d(x0, y0, 0), (x1 - x0) * X, (y1 - y0) * Y, tiles(0.55f, 0.3f, 0.3, 0.008),
                  "floor");
    // A door and a window, just in front of the walls.
    scene.addQuad(Vec3d(1.0, y0 + 0.005, 0), 0.9 * X, 2.05 * Z, plain(0.35f, 0.22f, 0.12f), "door");
    Material window = light();
    window.albedo = Vec3f(1.2f, 1.25f, 1.3f);
    scene.addQuad(Vec3d(x1 - 0.005, -1.0, 1.0), 1.6 * Y, 1.1 * Z, window, "window");
    scene.planes.push_back({"floor", Vec3d(0, 0, 1), Vec3d(0, 0, 0)});
    scene.posePresets = {poseFromVector(Vec3d(0, 0, 0), Vec3d(0.2, -0.1, 1.2)),
                         poseFromVector(Vec3d(0, 0, 35), Vec3d(-1.2, 0.8, 1.5)),
                         poseFromVector(Vec3d(10, 5, 0), Vec3d(1.5, 1.0, 1.0))};
    return scene;
}

/// A target in the plane z = 0, seen by a camera whose axis points down at it: from above,
/// tilted, and from the side (near the rim).
std::vector<Pose> targetPoses()
{
    return {poseFromVector(Vec3d(180, 0, 0), Vec3d(0.03, 0.02, 0.45)),
            poseFromVector(Vec3d(150, 20, 0), Vec3d(0.25, -0.3, 0.4)),
            poseFromVector(Vec3d(0, 90, 0), Vec3d(-1.0, 0.05, 0.3)),
            poseFromVector(Vec3d(120, -60, 30), Vec3d(0.6, 0.6, 0.3))};
}

Scene gridScene()
{
    Scene scene;
    scene.name = "grid";
    scene.background = Vec3f(0.3f, 0.3f, 0.3f);
    const double half = 0.8, step = 0.1, width = 0.01;
    scene.addQuad(Vec3d(-half - 0.05, -half - 0.05, 0), (2 * half + 0.1) * X,
                  (2 * half + 0.1) * Y, plain(0.9f), "board");
    const Material line = plain(0.08f);
    const int n = static_cast<int>(std::lround(2 * half / step));
    for (int i = 0; i <= n; ++i)
    {
        const double c = -half + i * step - width / 2;
        scene.addQuad(Vec3d(-half - width / 2, c, 0.001), (2 * half + width) * X, width * Y,
                      line, "grid");
        scene.addQuad(Vec3d(c, -half - width / 2, 0.002), width * X, (2 * half + width) * Y,
                      line, "grid");
    }
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            scene.corners.push_back(Vec3d(-half + i * step, -half + j * step, 0.002));
    scene.planes.push_back({"grid", Vec3d(0, 0, 1), Vec3d(0, 0, 0)});
    scene.posePresets = targetPoses();
    return scene;
}

Scene checkerboardScene()
{
    Scene scene;
    scene.name = "checkerboard";
    scene.background = Vec3f(0.3f, 0.3f, 0.3f);
    const int columns = 10, rows = 7;
    const double square = 0.08, w = columns * square, h = rows * square, margin = 0.05;
    const Vec3d corner(-w / 2, -h / 2, 0.001);
    scene.addQuad(Vec3d(-w / 2 - margin, -h / 2 - margin, 0), (w + 2 * margin) * X,
                  (h + 2 * margin) * Y, plain(0.9f), "board");
    Material checker;
    checker.type = Material::CHECKER;
    checker.albedo = Vec3f(0.9f, 0.9f, 0.9f);
    checker.albedo2 = Vec3f(0.06f, 0.06f, 0.06f);
    checker.period = square;
    scene.addQuad(corner, w * X, h * Y, checker, "checker");
    // The inner lines of the pattern, and its inner corners.
    for (int i = 1; i < columns; ++i)
        scene.edges.push_back({corner + i * square * X, corner + i * square * X + h * Y, "checker"});
    for (int j = 1; j < rows; ++j)
        scene.edges.push_back({corner + j * square * Y, corner + j * square * Y + w * X, "checker"});
    for (int j = 1; j < rows; ++j)
        for (int i = 1; i < columns; ++i)
            scene.corners.push_back(corner + i * square * X + j * square * Y);
    scene.planes.push_back({"checkerboard", Vec3d(0, 0, 1), Vec3d(0, 0, 0)});
    scene.posePresets = targetPoses();
    return scene;
}

Scene corridorScene()
{
    Scene scene;
    scene.name = "corridor";
    const double x0 = -12, x1 = 12, y0 = -1.2, y1 = 1.2, h = 2.7;
    scene.addQuad(Vec3d(x0, y0, 0), (x1 - x0) * X, (y1 - y0) * Y, tiles(0.75f, 0.35f, 0.4, 0.008),
                  "floor");
    scene.addQuad(Vec3d(x0, y0, h), (x1 - x0) * X, (y1 - y0) * Y, tiles(0.85f, 0.5f, 0.6, 0.015),
                  "ceiling");
    // Walls of 1.2 m panels with thin joints, and dark baseboards along them.
    Material panels = tiles(0.72f, 0.5f, 1.2, 0.006);
    panels.albedo = Vec3f(0.72f, 0.7f, 0.64f);
    addWalls(scene, x0, x1, y0, y1, h, panels);
    scene.addBox(Vec3d(x0, y0, 0), Vec3d(x1, y0 + 0.015, 0.1), plain(0.2f), "baseboard");
    scene.addBox(Vec3d(x0, y1 - 0.015, 0), Vec3d(x1, y1, 0.1), plain(0.2f), "baseboard");
    // Ceiling lights along the middle.
    for (double x = -10.5; x < 11; x += 3)
        scene.addQuad(Vec3d(x, -0.15, h - 0.005), 1.2 * X, 0.3 * Y, light(), "light");
    // Door frames, alternating sides: two jambs and a lintel around a dark door.
    const Material frame = plain(0.25f, 0.22f, 0.2f), door = plain(0.45f, 0.3f, 0.18f);
    int side = 0;
    for (double x = -10; x < 11; x += 4, side = 1 - side)
    {
        const double wall = side ? y1 : y0, in = side ? -0.05 : 0.05;
        const double ya = std::min(wall, wall + in), yb = std::max(wall, wall + in);
        scene.addBox(Vec3d(x - 0.08, ya, 0), Vec3d(x, yb, 2.15), frame, "door frame");
        scene.addBox(Vec3d(x + 0.9, ya, 0), Vec3d(x + 0.98, yb, 2.15), frame, "door frame");
        scene.addBox(Vec3d(x - 0.08, ya, 2.07), Vec3d(x + 0.98, yb, 2.15), frame, "door frame");
        scene.addQuad(Vec3d(x, wall + in * 0.1, 0), 0.9 * X, 2.07 * Z, door, "door");
    }
    // A person-sized occluder: legs, torso, head.
    const Material clothes = plain(0.3f, 0.33f, 0.4f), skin = plain(0.7f, 0.55f, 0.45f);
    const Vec3d at(1.6, 0.35, 0);
    scene.addBox(at + Vec3d(-0.08, -0.2, 0), at + Vec3d(0.08, -0.04, 0.85), clothes, "person");
    scene.addBox(at + Vec3d(-0.08, 0.04, 0), at + Vec3d(0.08, 0.2, 0.85), clothes, "person");
    scene.addBox(at + Vec3d(-0.13, -0.24, 0.85), at + Vec3d(0.13, 0.24, 1.5), clothes, "person");
    scene.addBox(at + Vec3d(-0.1, -0.1, 1.52), at + Vec3d(0.1, 0.1, 1.76), skin, "person");
    scene.planes.push_back({"floor", Vec3d(0, 0, 1), Vec3d(0, 0, 0)});
    scene.planes.push_back({"ceiling", Vec3d(0, 0, -1), Vec3d(0, 0, h)});
    // Preset 0 as in the real pictures: the axis down to the floor, the lens disc on the tiles.
    scene.posePresets = {poseFromVector(Vec3d(180, 0, 0), Vec3d(0, 0, 1.3)),
                         poseFromVector(Vec3d(0, 0, 0), Vec3d(0, 0, 1.0)),
                         poseFromVector(Vec3d(0, 0, 30), Vec3d(-2.0, -0.5, 1.2)),
                         poseFromVector(Vec3d(8, 0, 0), Vec3d(3.0, 0.2, 0.9))};
    return scene;
}

}  // namespace

std::vector<std::string> sceneNames()
{
    return {"ceiling", "room", "grid", "checkerboard", "corridor"};
}

Scene makeScene(const std::string& name)
{
    if (name == "ceiling")
        return ceilingScene();
    if (name == "room")
        return roomScene();
    if (name == "grid")
        return gridScene();
    if (name == "checkerboard")
        return checkerboardScene();
    if (name == "corridor")
        return corridorScene();
    CV_Error(Error::StsBadArg, "unknown scene '" + name +
                               "' (ceiling, room, grid, checkerboard or corridor)");
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
