// omnipara renderer: a ray tracer of the physical paracatadioptric device (a paraboloid mirror
// seen by an orthographic or perspective lens), for images with exactly known intrinsics.
//
// Frames and conventions are the module's (docs/conventions.md; camera.hpp, "The camera
// frame and the scene frame"). The device frame, in which the device is built and traced, is
// the module's scene frame: right-handed, the viewpoint (the mirror's focus) at the origin, z
// along the mirror axis towards the lens, x along the image's columns and y against its rows,
// so that a render is the mirror image of its scene, as a real device's picture is. The
// module's camera frame (projectPoints') is the device frame with y reversed. Pixels are
// OpenCV's, (0, 0) the center of the top-left pixel. Scenes are in meters, world
// z up. Rendered images are linear in radiance (no gamma), so that the 50 % level of a
// blurred edge stays on the edge.
#ifndef OMNIPARA_RENDERER_HPP
#define OMNIPARA_RENDERER_HPP

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
namespace omnipara {
namespace render {

/// The device: sensor, lens, mirror. The default is the ideal camera of the paper, whose
/// images follow cv::omnipara::projectPoints exactly.
struct Device
{
    Size imageSize = Size(640, 480);
    double f = 150;                   ///< combined focal length in pixels (eq. 2)
    Point2d center = Point2d(319.5, 239.5);  ///< mirror center xi in pixels
    double aspect = 1;                ///< aspect ratio a = alpha^2
    double skew = 0;                  ///< skew beta
    /// Field of view in degrees: the rays within fov/2 of +z are reflected by the mirror, whose
    /// rim is at that angle seen from the focus. 180 is the hemisphere z >= 0; at most 270.
    double fov = 180;
    /// Half-angle in degrees that the camera's own lens, a black disc on the axis, subtends at
    /// the viewpoint: the dark disc at the mirror center. 0 for none.
    double lensDiscAngle = 8;
    /// Lens distortion of cv::omnidir's form, (k1, k2, p1, p2), applied to the normalised
    /// point m = (x, y) / (z + |X|) (xi = 1) before K.
    Vec4d distortion = Vec4d(0, 0, 0, 0);
    /// Focal length f0 of the paraboloid z = f0 - (x^2 + y^2) / (4 f0), in meters. Only
    /// matters for the non-central devices below.
    double mirrorFocal = 0.01;
    double mirrorTilt = 0;            ///< tilt of the mirror's axis about the lens's x axis, degrees
    Vec3d mirrorShift = Vec3d(0, 0, 0);  ///< offset of the mirror's focus from the lens axis, meters
    /// 0 for a telecentric lens; otherwise a perspective lens whose center is this far (meters)
    /// from the focus on the axis, with its scale set so that the plane z = 0 images as for
    /// the telecentric lens.
    double lensDistance = 0;

    /// The camera matrix K = [[2f alpha, 2f beta, cx], [0, 2f/alpha, cy], [0, 0, 1]].
    Matx33d cameraMatrix() const;
    /// True for the ideal single-viewpoint device (no tilt, no shift, telecentric lens).
    bool isCentral() const;
    /// Throws a cv::Exception that names the first bad field.
    void validate() const;
};

/// A ray leaving the device into the scene, in the device frame.
struct DeviceRay
{
    enum Kind
    {
        MIRROR,      ///< reflected by the mirror into the scene
        LENS_DISC,   ///< reflected back onto the camera's own lens (dark)
        OUTSIDE_RIM  ///< the lens ray misses the mirror: the dark housing
    };
    Kind kind = OUTSIDE_RIM;
    Vec3d origin, direction;  ///< direction is a unit vector
};

/// Follows the ray of pixel (u, v) through the lens and the mirror (analytic intersection).
DeviceRay traceDevice(const Device& device, Point2d pixel);

/// The pixel at which the device sees the device-frame point X, or false when X is not seen
/// through the mirror (outside the field of view). Exact for every device: closed form for the
/// central ones, Gauss-Newton on traceDevice for the others.
bool projectThroughDevice(const Device& device, const Vec3d& X, Point2d& pixel);

/// Device pose: X_world = R * X_device + t.
struct Pose
{
    Matx33d R = Matx33d::eye();
    Vec3d t = Vec3d(0, 0, 0);
};

/// A pose from a rotation vector in degrees (device to world) and a position in meters.
Pose poseFromVector(const Vec3d& rotationDegrees, const Vec3d& position);

/// How a face is coloured: a texture in the face's (u, v) coordinates, in meters.
struct Material
{
    enum Type
    {
        PLAIN,     ///< albedo
        TILES,     ///< squares of side `period`, grout lines of width `line` in albedo2
        CHECKER,   ///< squares of side `period` alternating albedo and albedo2
        EMISSIVE   ///< a light: radiance albedo, not shaded
    };
    Type type = PLAIN;
    Vec3f albedo = Vec3f(0.7f, 0.7f, 0.7f), albedo2 = Vec3f(0.1f, 0.1f, 0.1f);
    double period = 1, line = 0;
};

/// A planar face of a mesh with its texture frame (world coordinates).
struct Face
{
    Material material;
    Vec3d origin, u, v;  ///< texture coordinates of a point p: ((p - origin).u, (p - origin).v)
};

/// A straight 3D edge of the scene (world coordinates).
struct Edge
{
    Vec3d a, b;
    std::string object;  ///< what it bounds: "bar", "wall", "grid", "tile", ...
};

/// A named plane of the scene (world coordinates).
struct Plane
{
    std::string name;
    Vec3d normal, point;
};

/// Triangles, their faces, and the geometry that the ground truth lists.
struct Scene
{
    std::string name;
    std::vector<Vec3f> vertices;
    std::vector<Vec3i> triangles;
    std::vector<int> triangleFace;  ///< index into faces, per triangle
    std::vector<Face> faces;
    std::vector<Edge> edges;
    std::vector<Vec3d> corners;     ///< grid intersections, checkerboard inner corners
    std::vector<Plane> planes;
    std::vector<Pose> posePresets;  ///< --pose=N; preset 0 is the default camera pose
    Vec3f background = Vec3f(0.5f, 0.5f, 0.5f);  ///< radiance of rays that hit nothing

    /// Adds a quad p, p + s, p + s + t, p + t as one face (two triangles); its four sides
    /// become edges when `edges` is true.
    void addQuad(const Vec3d& p, const Vec3d& s, const Vec3d& t, const Material& material,
                 const std::string& object, bool edges = true);
    /// Adds an axis-aligned box [lo, hi] (six faces, twelve edges).
    void addBox(const Vec3d& lo, const Vec3d& hi, const Material& material,
                const std::string& object);
};

/// The names makeScene knows.
std::vector<std::string> sceneNames();
/// Builds "ceiling" (two families of bars, the paper's Fig. 5), "room" (that ceiling, walls
/// and floor), "grid" (a planar grid target, Fig. 4), "checkerboard" or "corridor" (tiles,
/// door frames, a person-sized occluder). Throws for other names.
Scene makeScene(const std::string& name);

/// Sampling of the renderer.
struct RenderOptions
{
    int samplesPerPixel = 16;  ///< a square n x n: stratified (jittered) area samples per pixel
    unsigned seed = 0;         ///< of the jitter
    /// Outside the mirror's rim: its black mount, out to ringWidth times the rim's radius (on
    /// the normalised plane), then the grey housing, as in the real pictures.
    Vec3f ring = Vec3f(0.02f, 0.02f, 0.02f);
    double ringWidth = 1.25;
    Vec3f housing = Vec3f(0.1f, 0.1f, 0.1f);
    Vec3f lens = Vec3f(0.01f, 0.01f, 0.01f);     ///< radiance of the camera's own lens
};

/// Ground-truth sampling.
struct GroundTruthOptions
{
    double pointSpacing = 1;  ///< pixels between the sampled points of an edge image
};

/// What the ground-truth file holds besides the camera.
struct GroundTruth
{
    struct EdgeImage
    {
        Edge edge;          ///< endpoints in the camera frame (of projectPoints)
        Vec3d normal;       ///< its plane's unit normal, n_z >= 0, camera frame
        Matx33d conic;      ///< cv::omnipara::lineImageConic(normal, K)
        Mat points;         ///< Nx2 CV_64F pixels of the visible part, through the device
    };
    std::vector<EdgeImage> edges;
    Mat corners;            ///< Nx3 CV_64F, camera frame
    Mat cornerPixels;       ///< Nx2 CV_64F (NaN when not seen)
    Mat cornerVisible;      ///< Nx1 CV_8U, 1 when seen and not occluded
    Matx33d rimConic;       ///< pixel conic of the rim of the ideal device
    Mat rimPoints;          ///< Nx2 CV_64F: the rim through the device
    Matx33d lensDiscConic;  ///< pixel conic of the lens disc's outline (ideal device)
    /// Scene frame (the device frame), as estimatePlaneOrientation reports a plane's normal.
    std::vector<Plane> planes;
};

/// The renderer of one scene: builds the Embree scene once, then renders any device and pose.
class Renderer
{
public:
    explicit Renderer(const Scene& scene);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    const Scene& scene() const;

    /// Renders a CV_32FC3 image of linear radiance (RGB), multi-threaded.
    Mat render(const Device& device, const Pose& pose,
               const RenderOptions& options = RenderOptions()) const;

    /// The ground truth of the image that render() makes for device and pose.
    GroundTruth groundTruth(const Device& device, const Pose& pose,
                            const GroundTruthOptions& options = GroundTruthOptions()) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Image degradations of real devices, applied to a rendered radiance image. All off by default.
struct Degradations
{
    double defocusRadius = 0;  ///< radius in pixels of the defocus disc (pillbox) kernel
    double vignetting = 0;     ///< relative loss at the rim: gain 1 - vignetting (r / r_rim)^2
    double photons = 0;        ///< photons at radiance 1 for Poisson noise; 0 for none
    double readNoise = 0;      ///< standard deviation of the read noise, in photons
    unsigned seed = 0;         ///< of the noise
    bool any() const;
};

/// Applies blur, then vignetting, then sensor noise (the order of the light's path).
Mat degrade(const Mat& radiance, const Device& device, const Degradations& degradations);

/// Writes an image through OpenImageIO; the extension picks the format: .png (bitDepth 8 or
/// 16), .jpg / .jpeg (8 bit, jpegQuality 1 to 100), .exr (32-bit float). Values are clamped
/// to [0, 1] for the integer formats. Throws with OpenImageIO's message on failure.
void writeImage(const std::string& path, const Mat& image, int bitDepth = 8, int jpegQuality = 95);

/// Reads an image through OpenImageIO as CV_32F with its channels, integer formats scaled to
/// [0, 1]. Throws with OpenImageIO's message on failure.
Mat readImage(const std::string& path);

/// Writes the ground truth with cv::FileStorage: the camera in the keys of the camera file
/// that omnipara_calibrate writes (readable by cv::omnipara::readCameraFile), the device, the
/// pose, then edges, corners, rim, lens disc and planes. `notes` adds free key/value strings
/// (the degradations applied, for example).
void writeGroundTruth(const std::string& path, const Device& device, const Pose& pose,
                      const GroundTruth& truth,
                      const std::vector<std::pair<std::string, std::string>>& notes = {});

/// Camera poses along a path through a scene (room: a circle with a turning heading;
/// corridor: a walk along it with a swaying heading), one per frame.
std::vector<Pose> cameraPath(const Scene& scene, int frames);

/// Writes frames (CV_32FC3 radiance) as a Motion-JPEG AVI through OpenCV's videoio, and the
/// per-frame poses beside it with writeVideoGroundTruth.
class VideoWriter
{
public:
    VideoWriter(const std::string& path, Size frameSize, double fps);
    ~VideoWriter();
    void write(const Mat& radiance);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Writes the camera (as writeGroundTruth) and the pose of every frame, frames[i].R and .t.
void writeVideoGroundTruth(const std::string& path, const Device& device,
                           const std::vector<Pose>& poses, double fps);

}  // namespace render
}  // namespace omnipara
}  // namespace cv

#endif  // OMNIPARA_RENDERER_HPP
