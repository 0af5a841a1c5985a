// omnipara_rectify: rectifies a plane that carries two or more sets of parallel lines (the
// paper's section 3.2 and Fig. 5): the plane's orientation from its line images, then the
// picture reprojected onto an image plane parallel to it.
//
//   omnipara_rectify --image=IMAGE --camera=camera.yml --output=RECTIFIED [--steps=PREFIX]
//                    [--points=FILE] [--size=800x800] [--fov=120] [--angle=0]
//                    [--offset=X,Y] [--tolerance=0.5] [--sets=I,J,...] [--closed-form]
//                    [--calibrate]
//
// The line images come from --points (a cv::FileStorage file with a sequence `lines` of
// Nx2 matrices and optionally `groups`, one label per line; or a ground-truth file of
// omnipara_render, whose `edges` carry `points`), or else are detected in the picture. Without
// labels they are grouped into parallel sets automatically; when more than two sets are found,
// --sets must name the plane's (the program refuses, suggesting the two largest across the
// mirror axis), and sets that do not fit one plane are refused. --calibrate first calibrates the camera from the
// picture's own line images and writes it to --camera. With --steps the pictures of
// Fig. 5 b-f are written as PREFIX_b_circles.png ... PREFIX_f_rectified.png.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>
#include <opencv2/omnipara/detail/points_file.hpp>

#include "sample_utils.hpp"

namespace {

namespace op = cv::omnipara;

const char* const kKeys =
        "{help h usage ? |         | print this message }"
        "{image          |         | the picture (any format cv::imread reads) }"
        "{camera         |         | camera file (omnipara_calibrate, or a render's ground truth) }"
        "{output         |         | rectified image to write }"
        "{steps          |         | write the steps of Fig. 5 b-f as PREFIX_b_circles.png ... }"
        "{points         |         | line-image points (`lines` [+ `groups`], or a render's "
        "`edges`) instead of detecting them }"
        "{size           | 800x800 | size of the rectified image }"
        "{fov            | 120     | angle in degrees that the rectified image's width spans, "
        "seen from the viewpoint at the foot of the perpendicular (sets the scale) }"
        "{angle          | 0       | in-plane rotation of the rectified image, degrees }"
        "{offset         | 0,0     | plane point at the image center, in units of the plane's "
        "distance }"
        "{tolerance      | 0.5     | angle in degrees for grouping line images into parallel sets }"
        "{sets           |         | the sets of the automatic grouping to use, e.g. 0,2 (default all): "
        "the plane's, when other planes' lines are in view }"
        "{calibrate      |         | calibrate the camera from the picture's detected line images "
        "first (robustly, aspect 1, no skew) and write it to --camera }"
        "{closed-form    |         | the paper's closed form alone (no maximum-likelihood refinement) }";

/// The RMS distance in pixels of the points to the line images that the plane's vanishing
/// points constrain above which the sets are refused as not one plane's.
const double kMaxPlaneRms = 5.0;

/// The two largest sets whose directions lie within 10 degrees of the plane across the mirror
/// axis (the floor or ceiling of a camera whose axis is vertical), as " (the largest across
/// the mirror axis: --sets=A,B)", or "" when there are not two.
std::string suggestedSets(const cv::Mat& groups, const cv::Mat& directions)
{
    std::vector<std::pair<int, int>> across;  // (count, set)
    for (int s = 0; s < directions.rows; ++s)
        if (std::abs(directions.at<cv::Vec3d>(s)[2]) < std::sin(10 * CV_PI / 180))
            across.emplace_back(cv::countNonZero(groups == s), s);
    if (across.size() < 2)
        return "";
    std::sort(across.rbegin(), across.rend());
    const int a = std::min(across[0].second, across[1].second);
    const int b = std::max(across[0].second, across[1].second);
    return cv::format(" (the largest across the mirror axis: --sets=%d,%d)", a, b);
}

cv::Size parseSize(const std::string& s)
{
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 1 ||
        h < 1 || w > 32767 || h > 32767)
        throw std::runtime_error("--size must be WxH with sides in [1, 32767], got '" + s + "'");
    return cv::Size(w, h);
}

cv::Point2d parsePair(const std::string& s, const char* what)
{
    double a = 0, b = 0;
    char comma = 0, rest = 0;
    if (std::sscanf(s.c_str(), "%lf%c%lf%c", &a, &comma, &b, &rest) != 3 || comma != ',' ||
        !std::isfinite(a) || !std::isfinite(b))
        throw std::runtime_error(std::string(what) + " must be X,Y, got '" + s + "'");
    return cv::Point2d(a, b);
}

/// The line images of --points, and their labels when the file has them.
void readPoints(const std::string& path, std::vector<cv::Mat>& lines, std::vector<int>& groups)
{
    const cv::FileStorage fs = op::detail::openStorage(path, "points file");
    const cv::FileNode lineNode = fs["lines"], edges = fs["edges"];
    if (lineNode.isSeq())
    {
        for (const cv::FileNode& n : lineNode)
        {
            cv::Mat m;
            n >> m;
            lines.push_back(m);
        }
        const cv::FileNode g = fs["groups"];
        if (!g.empty())
            g >> groups;
    }
    else if (edges.isSeq())
    {
        for (const cv::FileNode& e : edges)
        {
            cv::Mat m;
            e["points"] >> m;
            // Edges that show only a few points are not worth a line image.
            if (m.rows >= 5)
                lines.push_back(m);
        }
    }
    else
        throw std::runtime_error(path + ": no sequence `lines` or `edges` of point matrices");
    if (!groups.empty() && groups.size() != lines.size())
        throw std::runtime_error(path + ": `groups` must have one label per line image");
}

/// A drawing surface: the picture enlarged and padded so that vanishing points outside it show.
struct Canvas
{
    cv::Mat image;
    double scale = 1;
    cv::Point2d origin;  ///< canvas pixel of source pixel (0, 0)

    cv::Point toCanvas(const cv::Point2d& p) const
    {
        const cv::Point2d q = origin + scale * p;
        return cv::Point(cvRound(q.x * 16), cvRound(q.y * 16));  // 4 fractional bits
    }
    bool inside(const cv::Point2d& p) const
    {
        const cv::Point2d q = origin + scale * p;
        return std::isfinite(q.x) && std::isfinite(q.y) && q.x > -1000 && q.y > -1000 &&
               q.x < image.cols + 1000 && q.y < image.rows + 1000;
    }
};

Canvas makeCanvas(const cv::Mat& picture, const std::vector<cv::Point2d>& extra)
{
    cv::Rect2d box(0, 0, picture.cols, picture.rows);
    for (const cv::Point2d& p : extra)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) < 4 * picture.cols &&
            std::abs(p.y) < 4 * picture.rows)
            box |= cv::Rect2d(p.x - 10, p.y - 10, 20, 20);
    Canvas c;
    c.scale = std::max(1.0, 900.0 / std::max(box.width, box.height));
    c.scale = std::min(c.scale, 3.0);
    const cv::Size size(cvCeil(box.width * c.scale), cvCeil(box.height * c.scale));
    c.origin = cv::Point2d(-box.x * c.scale, -box.y * c.scale);
    c.image = cv::Mat(size, CV_8UC3, cv::Scalar(40, 40, 40));
    cv::Mat big;
    cv::resize(picture, big, cv::Size(), c.scale, c.scale, cv::INTER_LINEAR);
    cv::Mat dim = big * 0.75;
    const cv::Rect roi(cvRound(c.origin.x), cvRound(c.origin.y), big.cols, big.rows);
    dim.copyTo(c.image(roi & cv::Rect(0, 0, size.width, size.height)));
    return c;
}

cv::Scalar groupColor(int g)
{
    static const cv::Scalar colors[] = {cv::Scalar(60, 60, 255), cv::Scalar(255, 160, 40),
                                        cv::Scalar(60, 220, 60), cv::Scalar(220, 60, 220),
                                        cv::Scalar(40, 220, 220)};
    return g < 0 ? cv::Scalar(150, 150, 150) : colors[g % 5];
}

/// Draws the curve of the great circle with normal n (a line image) through K, D and xi.
void drawLineImage(Canvas& c, const cv::Vec3d& n, const cv::Matx33d& K, const cv::Mat& D,
                   double xi, const cv::Scalar& color, int thickness)
{
    const cv::Vec3d unit = cv::normalize(n);
    cv::Vec3d a = std::abs(unit[2]) < 0.9 ? cv::Vec3d(0, 0, 1) : cv::Vec3d(1, 0, 0);
    a = cv::normalize(a - a.dot(unit) * unit);
    const cv::Vec3d b = unit.cross(a);
    std::vector<cv::Vec3d> rays;
    const int count = 720;
    for (int i = 0; i <= count; ++i)
    {
        const double t = 2 * CV_PI * i / count;
        rays.push_back(std::cos(t) * a + std::sin(t) * b);
    }
    cv::Mat pixels;
    op::projectPoints(rays, pixels, K, D, xi);
    std::vector<cv::Point> run;
    auto flush = [&]() {
        if (run.size() > 1)
            cv::polylines(c.image, run, false, color, thickness, cv::LINE_AA, 4);
        run.clear();
    };
    for (int i = 0; i <= count; ++i)
    {
        const cv::Point2d p(pixels.at<cv::Vec2d>(i)[0], pixels.at<cv::Vec2d>(i)[1]);
        if (!c.inside(p))
        {
            flush();
            continue;
        }
        run.push_back(c.toCanvas(p));
    }
    flush();
}

void drawPoints(Canvas& c, const cv::Mat& points, const cv::Scalar& color)
{
    cv::Mat p;
    points.reshape(2, static_cast<int>(points.total() * points.channels() / 2)).convertTo(p, CV_64FC2);
    for (int i = 0; i < p.rows; ++i)
        cv::circle(c.image, c.toCanvas(cv::Point2d(p.at<cv::Vec2d>(i)[0], p.at<cv::Vec2d>(i)[1])),
                   16 * 1, color, cv::FILLED, cv::LINE_AA, 4);
}

void drawCross(Canvas& c, const cv::Point2d& p, const cv::Scalar& color, int size = 8)
{
    if (!c.inside(p))
        return;
    const cv::Point q = c.toCanvas(p);
    cv::line(c.image, q - cv::Point(16 * size, 16 * size), q + cv::Point(16 * size, 16 * size), color, 2, cv::LINE_AA, 4);
    cv::line(c.image, q - cv::Point(16 * size, -16 * size), q + cv::Point(16 * size, -16 * size), color, 2, cv::LINE_AA, 4);
}

/// The straight line l . (u, v, 1) = 0 clipped to the canvas.
void drawLine(Canvas& c, const cv::Vec3d& l, const cv::Scalar& color)
{
    // In canvas pixels q = origin + scale * p: l . ((q - origin) / scale, 1).
    const cv::Vec3d lc(l[0] / c.scale, l[1] / c.scale,
                       l[2] - (l[0] * c.origin.x + l[1] * c.origin.y) / c.scale);
    const double w = c.image.cols, h = c.image.rows;
    std::vector<cv::Point2d> ends;
    if (std::abs(lc[1]) > 1e-12)
        for (double x : {0.0, w})
        {
            const double y = -(lc[0] * x + lc[2]) / lc[1];
            if (y >= 0 && y <= h)
                ends.emplace_back(x, y);
        }
    if (std::abs(lc[0]) > 1e-12)
        for (double y : {0.0, h})
        {
            const double x = -(lc[1] * y + lc[2]) / lc[0];
            if (x >= 0 && x <= w)
                ends.emplace_back(x, y);
        }
    if (ends.size() >= 2)
        cv::line(c.image, cv::Point(cvRound(ends[0].x * 16), cvRound(ends[0].y * 16)),
                 cv::Point(cvRound(ends[1].x * 16), cvRound(ends[1].y * 16)), color, 1,
                 cv::LINE_AA, 4);
}

void caption(Canvas& c, const std::string& text, int row = 0)
{
    cv::putText(c.image, text, cv::Point(10, 24 + 22 * row), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

void write(const std::string& path, const cv::Mat& image)
{
    if (!cv::imwrite(path, image))
        throw std::runtime_error("cannot write " + path);
}

/// The center of the line image of n in pixels, the image of (n_x, n_y) / n_z (eq. 5).
cv::Point2d lineImageCenter(const cv::Vec3d& n, const cv::Matx33d& K)
{
    if (std::abs(n[2]) < 1e-12)
        return cv::Point2d(NAN, NAN);
    const cv::Vec3d q = K * cv::Vec3d(n[0] / n[2], n[1] / n[2], 1);
    return cv::Point2d(q[0], q[1]);
}

/// The source camera: K, the lens distortion and xi (ideal without them).
struct SourceCamera
{
    cv::Matx33d K;
    cv::Mat D;
    double xi = 1;

    bool ideal() const { return xi == 1 && cv::countNonZero(D) == 0; }
};

/// The camera of --camera, calibrated first from the picture and written there with
/// --calibrate; refused when it is for pictures of another size.
SourceCamera pictureCamera(const cv::CommandLineParser& parser, const cv::Mat& picture,
                           const std::string& imagePath, const std::string& cameraPath)
{
    SourceCamera camera;
    cv::Mat Kmat;
    cv::Size cameraSize;
    if (parser.has("calibrate"))
    {
        // The ideal camera from the picture (cv::omnipara::calibrateFromPictures).
        op::PictureCalibration c;
        try
        {
            c = op::calibrateFromPictures(std::vector<cv::Mat>{picture});
        }
        catch (const cv::Exception& e)
        {
            throw std::runtime_error(e.err);
        }
        double f, aspect, skew;
        cv::Point2d center;
        op::decomposeCameraMatrix(c.K, f, center, aspect, skew);
        int kept = 0;
        for (uchar in : c.inliers)
            kept += in;
        std::printf("calibrated from %d of %zu detected line images: f = %.3f, center = (%.3f, "
                    "%.3f), rms %.3f px; written to %s\n", kept, c.inliers.size(), f, center.x,
                    center.y, c.rms, cameraPath.c_str());
        op::writeCameraFile(cameraPath, c.K, picture.size(), c.rms, c.stdDeviations.rowRange(0, 5));
    }
    op::readCameraFile(cameraPath, Kmat, camera.D, camera.xi, cameraSize);
    camera.K = cv::Matx33d(Kmat);
    if (!cameraSize.empty() && cameraSize != picture.size())
        throw std::runtime_error(cv::format("%s is %dx%d but the camera is for %dx%d images",
                                            imagePath.c_str(), picture.cols, picture.rows,
                                            cameraSize.width, cameraSize.height));
    return camera;
}

/// The set of each line image, -1 for none: the labels of --points, or the sets of parallel
/// line images found, of which --sets keeps some. Refused when fewer than two sets are found,
/// and without --sets when more than two are (more than one plane's).
cv::Mat planeGroups(const cv::CommandLineParser& parser, const std::vector<cv::Mat>& lines,
                    const std::vector<int>& labels, const SourceCamera& camera)
{
    if (!labels.empty())
        return cv::Mat(labels, true);
    cv::Mat groups;
    op::LineGroupingParams params;
    params.angleTolerance = parser.get<double>("tolerance");
    cv::Mat directions;
    const int count = op::groupParallelLineImages(lines, camera.K, camera.D, camera.xi, groups,
                                                  directions, params);
    std::printf("%zu line images, %d sets of parallel lines found\n", lines.size(), count);
    for (int s = 0; s < count; ++s)
    {
        const cv::Vec3d u = directions.at<cv::Vec3d>(s);
        std::printf("  set %d: %d line images, direction (%.4f, %.4f, %.4f)\n", s,
                    cv::countNonZero(groups == s), u[0], u[1], u[2]);
    }
    if (count < 2)
        throw std::runtime_error(cv::format("found %d set(s) of parallel line images; two "
                                            "are needed", count));
    const std::string sets = parser.get<std::string>("sets");
    if (sets.empty() && count > 2)
        throw std::runtime_error(cv::format("found %d sets of parallel line images, more than "
                                            "one plane's: name the plane's two with --sets%s",
                                            count, suggestedSets(groups, directions).c_str()));
    if (!sets.empty())
    {
        std::vector<int> keep;
        std::stringstream list(sets);
        std::string item;
        while (std::getline(list, item, ','))
        {
            char* end = nullptr;
            const long v = std::strtol(item.c_str(), &end, 10);
            if (item.empty() || *end != 0 || v < 0 || v >= count)
                throw std::runtime_error(cv::format("--sets must list set numbers from 0 to "
                                                    "%d, got '%s'", count - 1, sets.c_str()));
            keep.push_back(static_cast<int>(v));
        }
        for (int j = 0; j < static_cast<int>(groups.total()); ++j)
        {
            int& label = groups.at<int>(j);
            if (std::find(keep.begin(), keep.end(), label) == keep.end())
                label = -1;
        }
    }
    return groups;
}

/// Prints the plane's sets measured in it: the angles between their directions (from the
/// vanishing points) and each line's offset across its direction.
void printSetsOnThePlane(const std::vector<cv::Mat>& lines, const cv::Mat& groups,
                         const cv::Mat& vps, const cv::Vec3d& N, const SourceCamera& camera)
{
    const cv::Matx33d& K = camera.K;
    const cv::Mat& D = camera.D;
    const double xi = camera.xi;
    // The sets' directions from the vanishing points, the angles between them, and each line's
    // offset across its direction their directions from the vanishing points, the
    // angles between them, and each line's offset across its direction (in units of the
    // plane's distance, from the foot of the perpendicular): a line in the plane with
    // direction u at offset s along w = N x u has n ~ w + s N, so s = (n . N) / (n . w).
    std::vector<int> labelOrder;
    for (int j = 0; j < static_cast<int>(groups.total()); ++j)
        if (groups.at<int>(j) >= 0 &&
            std::find(labelOrder.begin(), labelOrder.end(), groups.at<int>(j)) == labelOrder.end())
            labelOrder.push_back(groups.at<int>(j));
    std::sort(labelOrder.begin(), labelOrder.end());
    std::vector<cv::Vec3d> dirs;
    for (size_t s = 0; s < labelOrder.size(); ++s)
    {
        cv::Mat ray;
        op::backprojectPoints(cv::Mat(1, 1, CV_64FC2, cv::Scalar(vps.at<cv::Vec2d>(2 * static_cast<int>(s))[0],
                                                                 vps.at<cv::Vec2d>(2 * static_cast<int>(s))[1])), ray, K,
                              D, xi);
        dirs.push_back(ray.at<cv::Vec3d>(0));
    }
    for (size_t a = 0; a < dirs.size(); ++a)
        for (size_t b = a + 1; b < dirs.size(); ++b)
        {
            const double c = std::abs(dirs[a].dot(dirs[b]));
            std::printf("angle between sets %d and %d on the plane: %.3f deg\n", labelOrder[a],
                        labelOrder[b], std::acos(std::min(1.0, c)) * 180 / CV_PI);
        }
    for (size_t s = 0; s < dirs.size(); ++s)
    {
        const cv::Vec3d w = N.cross(dirs[s]);
        std::vector<double> offsets;
        for (int j = 0; j < static_cast<int>(groups.total()); ++j)
            if (groups.at<int>(j) == labelOrder[s])
            {
                const cv::Vec3d n = op::fitLineImage(lines[j], K, D, xi);
                offsets.push_back(n.dot(N) / n.dot(w));
            }
        std::sort(offsets.begin(), offsets.end());
        std::string list;
        for (double o : offsets)
            list += cv::format(" %.4f", o);
        std::printf("set %d offsets across its direction (plane distances):%s\n", labelOrder[s],
                    list.c_str());
    }
}

/// What the steps of Fig. 5 draw: the picture, the camera, the line images with their labels
/// (-1: in no set) and normals, and the vanishing points, two a set in the order of setIds.
struct StepsScene
{
    cv::Mat picture;
    SourceCamera camera;
    std::vector<cv::Mat> lines;
    std::vector<int> labels;
    std::vector<cv::Vec3d> normals;
    std::vector<int> setIds;  ///< labels in increasing order, the order of the vanishing points
    std::vector<cv::Point2d> vanishing;

    /// The colour slot of line j: its set's place in setIds, -1 for a line in no set.
    int slotOf(size_t j) const
    {
        if (labels[j] < 0)
            return -1;
        return static_cast<int>(std::find(setIds.begin(), setIds.end(), labels[j]) - setIds.begin());
    }
};

StepsScene stepsScene(const cv::Mat& picture, const std::vector<cv::Mat>& lines,
                      const cv::Mat& groups, const cv::Mat& vps, const SourceCamera& camera)
{
    StepsScene s{picture, camera, lines, std::vector<int>(groups.begin<int>(), groups.end<int>()),
                 {}, {}, {}};
    for (int label : s.labels)
        if (label >= 0 && std::find(s.setIds.begin(), s.setIds.end(), label) == s.setIds.end())
            s.setIds.push_back(label);
    std::sort(s.setIds.begin(), s.setIds.end());
    for (int i = 0; i < vps.rows; ++i)
        s.vanishing.emplace_back(vps.at<cv::Vec2d>(i)[0], vps.at<cv::Vec2d>(i)[1]);
    for (const cv::Mat& l : lines)
        s.normals.push_back(op::fitLineImage(l, camera.K, camera.D, camera.xi));
    return s;
}

/// Step b: circles fitted to the points of each line image (before the intrinsics are used).
Canvas circlesStep(const StepsScene& s)
{
    Canvas b = makeCanvas(s.picture, s.vanishing);
    for (size_t j = 0; j < s.lines.size(); ++j)
    {
        const cv::Vec4d circle = op::fitCircle(s.lines[j]);
        const cv::Scalar color = groupColor(s.slotOf(j));
        if (circle[0] > 1e-12)
        {
            const cv::Point2d center(-circle[1] / (2 * circle[0]), -circle[2] / (2 * circle[0]));
            const double radius = 1 / (2 * circle[0]);
            if (std::abs(radius) < 1e5)
                cv::circle(b.image, b.toCanvas(center), cvRound(16 * radius * b.scale), color, 1,
                           cv::LINE_AA, 4);
        }
        drawPoints(b, s.lines[j], color);
    }
    caption(b, "(b) circles fitted to the line images' points");
    return b;
}

/// Step c: line images fitted with the intrinsics (eq. 9), their centers and each set's axis.
Canvas lineImagesStep(const StepsScene& s)
{
    const cv::Matx33d& K = s.camera.K;
    const bool idealCamera = s.camera.ideal();
    Canvas c = makeCanvas(s.picture, s.vanishing);
    for (size_t j = 0; j < s.lines.size(); ++j)
    {
        const int slot = s.slotOf(j);
        drawLineImage(c, s.normals[j], K, s.camera.D, s.camera.xi, groupColor(slot), 1);
        // The circles' centers and the lines through them are the ideal camera's construction
        // (through distortion or xi != 1 the line images are no circles).
        const cv::Point2d center = lineImageCenter(s.normals[j], K);
        if (idealCamera && c.inside(center))
            cv::circle(c.image, c.toCanvas(center), 16 * 3, groupColor(slot), cv::FILLED, cv::LINE_AA, 4);
    }
    const cv::Matx33d Kinv = K.inv();
    for (size_t set = 0; set < s.setIds.size() && idealCamera; ++set)
    {
        // The centers of a set's circles lie on the line u . (m, 1) = 0 in normalised
        // coordinates, K^-T u in pixels, with u the set's direction.
        cv::Mat ray;
        op::backprojectPoints(cv::Mat(1, 1, CV_64FC2, cv::Scalar(s.vanishing[2 * set].x,
                                                                 s.vanishing[2 * set].y)), ray, K,
                              s.camera.D, s.camera.xi);
        const cv::Vec3d u = ray.at<cv::Vec3d>(0);
        drawLine(c, Kinv.t() * u, groupColor(static_cast<int>(set)));
    }
    caption(c, "(c) line images fitted with the intrinsics; lines through their centers");
    return c;
}

/// Step d: the vanishing points, where each set's circles meet.
Canvas vanishingPointsStep(const StepsScene& s)
{
    Canvas d = makeCanvas(s.picture, s.vanishing);
    for (size_t j = 0; j < s.lines.size(); ++j)
        if (s.labels[j] >= 0)
            drawLineImage(d, s.normals[j], s.camera.K, s.camera.D, s.camera.xi,
                          groupColor(s.slotOf(j)) * 0.6, 1);
    for (size_t i = 0; i < s.vanishing.size(); ++i)
        drawCross(d, s.vanishing[i], groupColor(static_cast<int>(i / 2)));
    caption(d, "(d) vanishing points");
    return d;
}

/// Step e: the horizon through the vanishing points; its center gives the plane's orientation
/// (the normal N, tilt and azimuth in degrees).
Canvas horizonStep(const StepsScene& s, const cv::Vec3d& N, double tilt, double azimuth)
{
    Canvas e = makeCanvas(s.picture, s.vanishing);
    drawLineImage(e, N, s.camera.K, s.camera.D, s.camera.xi, cv::Scalar(0, 255, 255), 2);
    for (size_t i = 0; i < s.vanishing.size(); ++i)
        drawCross(e, s.vanishing[i], groupColor(static_cast<int>(i / 2)));
    const cv::Point2d h = lineImageCenter(N, s.camera.K);
    if (s.camera.ideal())
        drawCross(e, h, cv::Scalar(0, 255, 255), 5);
    caption(e, "(e) horizon of the plane");
    caption(e, cv::format("normal %.1f deg from the mirror axis, azimuth %.1f deg", tilt, azimuth), 1);
    return e;
}

/// Writes the steps of Fig. 5 to PREFIX_{b_circles,c_line_images,d_vanishing_points,
/// e_horizon,f_rectified}.png.
void writeSteps(const std::string& steps, const cv::Mat& picture, const std::vector<cv::Mat>& lines,
                const cv::Mat& groups, const cv::Mat& vps, const cv::Vec3d& N, double tilt,
                double azimuth, const cv::Mat& rectified, const SourceCamera& camera)
{
    const StepsScene scene = stepsScene(picture, lines, groups, vps, camera);
    write(steps + "_b_circles.png", circlesStep(scene).image);
    write(steps + "_c_line_images.png", lineImagesStep(scene).image);
    write(steps + "_d_vanishing_points.png", vanishingPointsStep(scene).image);
    write(steps + "_e_horizon.png", horizonStep(scene, N, tilt, azimuth).image);
    write(steps + "_f_rectified.png", rectified);
    std::printf("steps written to %s_{b_circles,c_line_images,d_vanishing_points,e_horizon,"
                "f_rectified}.png\n", steps.c_str());
}

int run(const cv::CommandLineParser& parser)
{
    const std::string imagePath = parser.get<std::string>("image");
    const std::string cameraPath = parser.get<std::string>("camera");
    const std::string outputPath = parser.get<std::string>("output");
    const std::string steps = parser.get<std::string>("steps");
    const std::string pointsPath = parser.get<std::string>("points");
    if (imagePath.empty() || cameraPath.empty() || outputPath.empty())
        throw std::runtime_error("--image, --camera and --output are required (see --help)");
    const cv::Size size = parseSize(parser.get<std::string>("size"));
    const double fov = parser.get<double>("fov");
    const double angle = parser.get<double>("angle");
    const cv::Point2d offset = parsePair(parser.get<std::string>("offset"), "--offset");
    if (!(fov > 0 && fov < 180))
        throw std::runtime_error("--fov must be in (0, 180) degrees");
    if (!std::isfinite(angle))
        throw std::runtime_error("--angle must be a number");

    const cv::Mat picture = cv::imread(imagePath, cv::IMREAD_COLOR);
    if (picture.empty())
        throw std::runtime_error(imagePath + ": cannot read the image");
    const SourceCamera camera = pictureCamera(parser, picture, imagePath, cameraPath);

    std::vector<cv::Mat> lines;
    std::vector<int> labels;
    if (!pointsPath.empty())
        readPoints(pointsPath, lines, labels);
    else
    {
        cv::Mat gray;
        cv::cvtColor(picture, gray, cv::COLOR_BGR2GRAY);
        op::detectLineImages(gray, cv::noArray(), lines, camera.K);
        std::printf("%zu line images detected\n", lines.size());
    }
    if (lines.empty())
        throw std::runtime_error("no line images to work with");

    const cv::Mat groups = planeGroups(parser, lines, labels, camera);

    const int flags = parser.has("closed-form") ? op::PLANE_CLOSED_FORM : 0;
    cv::Mat normal, stdDev, vps, horizon;
    const double rms = op::estimatePlaneOrientation(lines, groups, camera.K, camera.D, camera.xi,
                                                    normal, stdDev, vps, horizon, flags);
    const cv::Vec3d N(normal.reshape(1, 3));
    const double tilt = std::acos(std::min(1.0, std::abs(N[2]))) * 180 / CV_PI;
    const double azimuth = std::atan2(N[1], N[0]) * 180 / CV_PI;
    std::printf("plane normal (%.6f, %.6f, %.6f): %.3f deg from the mirror axis, azimuth %.3f deg\n",
                N[0], N[1], N[2], tilt, azimuth);
    if (!stdDev.empty())
        std::printf("standard deviation of the normal: %.4f deg\n",
                    cv::norm(stdDev) * 180 / CV_PI);
    std::printf("rms distance of the points to their line images: %.4f px\n", rms);
    if (!(rms <= kMaxPlaneRms))
        throw std::runtime_error(cv::format("the line images do not fit one plane's two directions "
                                            "(rms %.1f px): choose the plane's sets with --sets",
                                            rms));

    printSetsOnThePlane(lines, groups, vps, N, camera);

    const double scale = (size.width / 2.0) / std::tan(fov / 2 * CV_PI / 180);
    cv::Mat map1, map2, newK, R;
    op::initRectifyMaps(camera.K, camera.D, camera.xi, normal, size, scale, CV_16SC2, map1, map2,
                        angle, offset, 360, newK, R);
    cv::Mat rectified;
    op::Unwarper::create(map1, map2, picture.size(), picture.type())->apply(picture, rectified);
    write(outputPath, rectified);
    std::printf("rectified image written to %s\n", outputPath.c_str());

    if (!steps.empty())
        writeSteps(steps, picture, lines, groups, vps, N, tilt, azimuth, rectified, camera);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    return omnipara_samples::runMain(argc, argv, "omnipara_rectify", kKeys, run);
}
