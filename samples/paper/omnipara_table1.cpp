// omnipara_table1: the paper's Table 1 (section 4.2) on renders whose truth is known.
//
//   omnipara_table1 [--set=PREFIX ...] [--fov=180] [--fov-error=1] [--count=6]
//
// A set is PREFIX_0 ... PREFIX_{count-1}: images (.png or .jpg) of the grid target with their
// ground truth (.yml.gz, omnipara_render). The default sets are the bundled
// data/render/table1/grid_clean and grid_noisy (scripts/make_render_data.sh). Columns:
//   (a) the mirror boundary: detectMirrorBoundary and the field of view, one estimate a picture,
//       their mean and standard deviation; (a1) the same with a nominal field of view --fov-error
//       degrees off the true one (a maker's tolerance: on a render the rim lies exactly at the
//       true fov / 2, which no real device gives);
//   (b) our method: line images detected in the six pictures (detectLineImages), pooled, and
//       calibrated with CALIB_ROBUST, detected again with that K and calibrated again, with the
//       calibration's standard deviations (omnipara_calibrate --image does the same); (b0) the
//       same without the correction of thin stripes (LineImageDetectorParams::stripeCorrection
//       false); (b1) with LineImageDetectorParams::blurSigma = 1 (--edge-blur=1);
//   (c) the paper's evaluation algorithm: the intrinsics and the six poses that minimise the
//       distances of the projected grid corners to their measured pixels;
//   (d) cv::omnidir::calibrate on the same corners with xi fixed at 1, no distortion, no skew;
//   (e) the ground truth.
// The measured corner pixels are the ground truth's visible corners refined in the image by
// cv::cornerSubPix (kept when they land within 1 px of the truth, as a person clicking them
// would). Rows: the center and f with their deviations; the RMS distance of the corners of each
// grid line (rows, columns and both diagonals, at least 3 corners) to the line image fitted to
// them with the column's intrinsics (fitLineImage); the RMS distance of the projected corners
// with the column's intrinsics held fixed and the six poses optimised; the same two rows again
// with the exact corner pixels, free of the measurement's own error.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/omnipara.hpp>

#include "../calibrate_image.hpp"
#include "../sample_utils.hpp"

namespace {

namespace op = cv::omnipara;

const char* const kKeys =
        "{help h usage ? |     | print this message }"
        "{set            |     | PREFIX of a set of renders, repeatable (default: the bundled "
        "data/render/table1/grid_clean and grid_noisy) }"
        "{fov            | 180 | the field of view given to the mirror-boundary method, degrees }"
        "{fov-error      | 1   | column (a1): the mirror-boundary method given fov plus this many "
        "degrees, a maker's tolerance (0: no such column) }"
        "{count          | 6   | pictures in a set }";

int gArgc = 0;
char** gArgv = nullptr;

struct Picture
{
    std::string imagePath;
    cv::Mat image;
    std::vector<cv::Point3d> world;     ///< measured corners on the board (z = 0), mirrored
    std::vector<cv::Point2d> pixels;    ///< their measured pixels
    std::vector<cv::Point2d> exact;     ///< their exact pixels (the ground truth)
    std::vector<cv::Vec2i> lattice;     ///< their (i, j) on the grid
    cv::Matx33d poseR;                  ///< camera from board, from the ground truth
    cv::Vec3d poseT;
};

struct Set
{
    std::string name;
    std::vector<Picture> pictures;
    cv::Matx33d trueK;
    double trueFov = 0;
    std::string device;
};

std::string existing(const std::string& stem)
{
    for (const char* ext : {".png", ".jpg"})
        if (std::ifstream(stem + ext).good())
            return stem + ext;
    throw std::runtime_error(stem + ".png or .jpg: no such image");
}

Set loadSet(const std::string& prefix, int count)
{
    Set set;
    set.name = prefix.substr(prefix.find_last_of('/') + 1);
    for (int i = 0; i < count; ++i)
    {
        const std::string stem = prefix + "_" + std::to_string(i);
        Picture p;
        p.imagePath = existing(stem);
        p.image = cv::imread(p.imagePath, cv::IMREAD_GRAYSCALE);
        if (p.image.empty())
            throw std::runtime_error(p.imagePath + ": cannot read the image");
        cv::FileStorage fs(stem + ".yml.gz", cv::FileStorage::READ);
        if (!fs.isOpened())
            throw std::runtime_error(stem + ".yml.gz: cannot open the ground truth");
        cv::Mat K, corners, pixels, visible, R, t;
        fs["camera_matrix"] >> K;
        fs["corners"] >> corners;
        fs["corner_pixels"] >> pixels;
        fs["corner_visible"] >> visible;
        fs["pose_world_from_camera"]["R"] >> R;
        fs["pose_world_from_camera"]["t"] >> t;
        if (K.empty() || corners.empty() || R.empty())
            throw std::runtime_error(stem + ".yml.gz: no camera, corners or pose (a grid render?)");
        set.trueK = cv::Matx33d(K);
        set.trueFov = static_cast<double>(fs["device"]["fov_degrees"]);
        set.device = cv::format("central %d, tilt %g deg, lens distance %g m",
                                static_cast<int>(fs["device"]["central"]),
                                static_cast<double>(fs["device"]["mirror_tilt_degrees"]),
                                static_cast<double>(fs["device"]["lens_distance_m"]));
        // The pose is the device's (its frame is the module's scene frame); the corners are in
        // the camera frame, the scene frame with y reversed (F). A catadioptric picture is a
        // mirror image, so the corners are paired with the board's coordinates mirrored, F
        // again, as a chessboard detector pairs them by their order in the picture: the board
        // to camera map F Rwc^T F is then a rotation.
        const cv::Matx33d Rwc(R), F(1, 0, 0, 0, -1, 0, 0, 0, 1);
        const cv::Vec3d twc(t.reshape(1, 3));
        p.poseR = F * Rwc.t() * F;
        p.poseT = -(F * Rwc.t() * twc);
        // The corners the render shows, refined in the image.
        std::vector<cv::Point2f> refined;
        std::vector<int> index;
        for (int k = 0; k < corners.rows; ++k)
        {
            const cv::Point2d q(pixels.at<double>(k, 0), pixels.at<double>(k, 1));
            if (!visible.at<uchar>(k) || !(q.x >= 6 && q.y >= 6 && q.x < p.image.cols - 6 &&
                                           q.y < p.image.rows - 6))
                continue;
            refined.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
            index.push_back(k);
        }
        if (!refined.empty())
            cv::cornerSubPix(p.image, refined, cv::Size(3, 3), cv::Size(-1, -1),
                             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 40, 0.001));
        for (size_t m = 0; m < refined.size(); ++m)
        {
            const int k = index[m];
            const cv::Point2d truth(pixels.at<double>(k, 0), pixels.at<double>(k, 1));
            const cv::Point2d got(refined[m].x, refined[m].y);
            if (cv::norm(got - truth) > 1.0)
                continue;
            const cv::Vec3d Xc(corners.at<double>(k, 0), corners.at<double>(k, 1), corners.at<double>(k, 2));
            const cv::Vec3d Xw = Rwc * (F * Xc) + twc;
            // The grid's corners lie 2 mm above the board, on a lattice 0.1 m apart from -0.8.
            p.world.emplace_back(Xw[0], -Xw[1], 0);
            p.pixels.push_back(got);
            p.exact.push_back(truth);
            p.lattice.emplace_back(static_cast<int>(std::lround((Xw[0] + 0.8) / 0.1)),
                                   static_cast<int>(std::lround((Xw[1] + 0.8) / 0.1)));
        }
        // The board frame is moved down by the corners' 2 mm: the poses follow.
        p.poseT = p.poseT + p.poseR * cv::Vec3d(0, 0, 0.002);
        set.pictures.push_back(p);
    }
    return set;
}

// ---------------------------------------------------------------------------------------------
// The evaluation algorithm: Levenberg-Marquardt over the six poses and optionally (f, cx, cy).

struct PoseFit
{
    cv::Matx33d K;
    double rms = 0;
    cv::Vec3d sd = cv::Vec3d(0, 0, 0);  ///< of (f, cx, cy) when they were free
};

void residuals(const std::vector<Picture>& pictures, const cv::Matx33d& K,
               const std::vector<cv::Vec6d>& poses, std::vector<double>& r)
{
    r.clear();
    for (size_t i = 0; i < pictures.size(); ++i)
    {
        const Picture& p = pictures[i];
        if (p.world.empty())
            continue;
        cv::Matx33d R;
        cv::Rodrigues(cv::Vec3d(poses[i][0], poses[i][1], poses[i][2]), R);
        const cv::Vec3d t(poses[i][3], poses[i][4], poses[i][5]);
        std::vector<cv::Vec3d> Xc;
        for (const cv::Point3d& X : p.world)
            Xc.push_back(R * cv::Vec3d(X.x, X.y, X.z) + t);
        std::vector<cv::Point2d> q;
        op::projectPoints(Xc, q, K);
        for (size_t k = 0; k < q.size(); ++k)
        {
            r.push_back(q[k].x - p.pixels[k].x);
            r.push_back(q[k].y - p.pixels[k].y);
        }
    }
}

/// The evaluation algorithm's unknowns: (f, cx, cy) when they are free, then each picture's
/// pose (its Rodrigues vector and translation); the aspect ratio and skew stay startK's.
struct PoseProblem
{
    const std::vector<Picture>& pictures;
    cv::Matx33d startK;
    bool freeIntrinsics;
    int n, ni, m;  ///< pictures, free intrinsics (3 or 0), unknowns
    double f, aspect, skew;
    cv::Point2d c;

    PoseProblem(const std::vector<Picture>& pictures_, const cv::Matx33d& startK_, bool freeIntrinsics_)
        : pictures(pictures_), startK(startK_), freeIntrinsics(freeIntrinsics_),
          n(static_cast<int>(pictures_.size())), ni(freeIntrinsics_ ? 3 : 0), m(ni + 6 * n)
    {
        op::decomposeCameraMatrix(startK, f, c, aspect, skew);
    }

    /// The unknowns at the start: startK's (f, cx, cy) and the poses of the ground truth.
    std::vector<double> start() const
    {
        std::vector<double> x(m);
        if (freeIntrinsics)
        {
            x[0] = f;
            x[1] = c.x;
            x[2] = c.y;
        }
        for (int i = 0; i < n; ++i)
        {
            cv::Vec3d rv;
            cv::Rodrigues(pictures[i].poseR, rv);
            const cv::Vec6d pose(rv[0], rv[1], rv[2], pictures[i].poseT[0], pictures[i].poseT[1],
                                 pictures[i].poseT[2]);
            for (int j = 0; j < 6; ++j)
                x[ni + 6 * i + j] = pose[j];
        }
        return x;
    }

    /// The camera and the poses that the unknowns x hold.
    void unpack(const std::vector<double>& x, cv::Matx33d& K, std::vector<cv::Vec6d>& poses) const
    {
        K = freeIntrinsics ? op::composeCameraMatrix(x[0], cv::Point2d(x[1], x[2]), aspect, skew) : startK;
        poses.resize(n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < 6; ++j)
                poses[i][j] = x[ni + 6 * i + j];
    }

    /// The corners' residuals at the unknowns x.
    void residualsAt(const std::vector<double>& x, std::vector<double>& r) const
    {
        cv::Matx33d K;
        std::vector<cv::Vec6d> poses;
        unpack(x, K, poses);
        residuals(pictures, K, poses, r);
    }
};

double sumOfSquares(const std::vector<double>& r)
{
    double sum = 0;
    for (double e : r)
        sum += e * e;
    return sum;
}

/// The Jacobian of the residuals r at x, by forward differences.
void numericJacobian(const PoseProblem& problem, const std::vector<double>& x,
                     const std::vector<double>& r, cv::Mat& J)
{
    std::vector<double> r2;
    J.create(static_cast<int>(r.size()), problem.m, CV_64F);
    for (int j = 0; j < problem.m; ++j)
    {
        std::vector<double> xp = x;
        const double h = 1e-7 * std::max(1.0, std::abs(x[j]));
        xp[j] += h;
        problem.residualsAt(xp, r2);
        for (size_t k = 0; k < r.size(); ++k)
            J.at<double>(static_cast<int>(k), j) = (r2[k] - r[k]) / h;
    }
}

/// One Levenberg-Marquardt step from x with the Jacobian J: the damping lambda is raised
/// tenfold, ten times at most, until the cost falls. Returns whether it fell; then x, r and
/// cost are the step's, gain the cost's relative fall, and lambda is lowered tenfold (not
/// below 1e-9).
bool dampedStep(const PoseProblem& problem, const cv::Mat& J, std::vector<double>& x,
                std::vector<double>& r, double& cost, double& lambda, double& gain)
{
    const cv::Mat JtJ = J.t() * J, Jtr = J.t() * cv::Mat(r);
    std::vector<double> r2;
    for (int attempt = 0; attempt < 10; ++attempt)
    {
        cv::Mat A = JtJ.clone();
        for (int j = 0; j < problem.m; ++j)
            A.at<double>(j, j) *= 1 + lambda;
        cv::Mat step;
        cv::solve(A, -Jtr, step, cv::DECOMP_CHOLESKY);
        std::vector<double> xn = x;
        for (int j = 0; j < problem.m; ++j)
            xn[j] += step.at<double>(j);
        problem.residualsAt(xn, r2);
        const double newCost = sumOfSquares(r2);
        if (newCost < cost)
        {
            gain = (cost - newCost) / cost;
            x = xn;
            r = r2;
            cost = newCost;
            lambda = std::max(1e-9, lambda / 10);
            return true;
        }
        lambda *= 10;
    }
    return false;
}

/// The standard deviations of (f, cx, cy), the first unknowns, from the Jacobian J of the m
/// unknowns and the cost at the solution.
cv::Vec3d intrinsicDeviations(const cv::Mat& J, double cost, int m)
{
    const double sigma2 = cost / (J.rows - m);
    const cv::Mat covariance = (J.t() * J).inv(cv::DECOMP_SVD) * sigma2;
    cv::Vec3d sd;
    for (int j = 0; j < 3; ++j)
        sd[j] = std::sqrt(covariance.at<double>(j, j));
    return sd;
}

/// The evaluation algorithm: Levenberg-Marquardt over the poses and, when freeIntrinsics,
/// (f, cx, cy), from startK and the poses of the ground truth.
PoseFit fitPoses(const std::vector<Picture>& pictures, const cv::Matx33d& startK, bool freeIntrinsics)
{
    const PoseProblem problem(pictures, startK, freeIntrinsics);
    std::vector<double> x = problem.start(), r;
    problem.residualsAt(x, r);
    double cost = sumOfSquares(r), lambda = 1e-3;
    cv::Mat J;
    for (int iteration = 0; iteration < 100; ++iteration)
    {
        numericJacobian(problem, x, r, J);
        double gain = 0;
        if (!dampedStep(problem, J, x, r, cost, lambda, gain) || gain < 1e-12)
            break;
    }
    PoseFit fit;
    std::vector<cv::Vec6d> poses;
    problem.unpack(x, fit.K, poses);
    fit.rms = std::sqrt(cost / (r.size() / 2));  // per point: the distance in pixels
    if (freeIntrinsics && J.rows > problem.m)
        fit.sd = intrinsicDeviations(J, cost, problem.m);
    return fit;
}

/// RMS distance of the corners of every grid line (rows, columns, diagonals; at least 3
/// corners) to the line image fitted to them with K.
double lineImageRms(const std::vector<Picture>& pictures, const cv::Matx33d& K)
{
    double sum = 0;
    size_t count = 0;
    for (const Picture& p : pictures)
    {
        std::map<std::pair<int, int>, std::vector<cv::Point2d>> lines;
        for (size_t k = 0; k < p.pixels.size(); ++k)
        {
            const int i = p.lattice[k][0], j = p.lattice[k][1];
            lines[{0, i}].push_back(p.pixels[k]);
            lines[{1, j}].push_back(p.pixels[k]);
            lines[{2, i - j}].push_back(p.pixels[k]);
            lines[{3, i + j}].push_back(p.pixels[k]);
        }
        for (const auto& entry : lines)
        {
            if (entry.second.size() < 3)
                continue;
            const cv::Vec3d n = op::fitLineImage(entry.second, K);
            cv::Mat d;
            op::lineImageDistances(entry.second, n, K, cv::noArray(), 1.0, d);
            sum += d.dot(d);
            count += d.total();
        }
    }
    return std::sqrt(sum / count);
}

struct Column
{
    std::string name;
    cv::Matx33d K;
    bool hasSd = false;
    cv::Vec3d sd;  ///< f, cx, cy
    std::string note;
};

/// The pictures with the exact corner pixels in place of the measured ones.
std::vector<Picture> withExactCorners(std::vector<Picture> pictures)
{
    for (Picture& p : pictures)
        p.pixels = p.exact;
    return pictures;
}

void printTable(const Set& set, const std::vector<Column>& columns)
{
    std::printf("\n### %s (%zu pictures; device: %s)\n\n", set.name.c_str(), set.pictures.size(),
                set.device.c_str());
    std::printf("| |");
    for (const Column& c : columns)
        std::printf(" %s |", c.name.c_str());
    std::printf("\n|---|");
    for (size_t i = 0; i < columns.size(); ++i)
        std::printf("---|");
    std::printf("\n");
    double tf, ta, ts;
    cv::Point2d tc;
    op::decomposeCameraMatrix(set.trueK, tf, tc, ta, ts);
    std::vector<double> fs(columns.size());
    std::vector<cv::Point2d> cs(columns.size());
    for (size_t i = 0; i < columns.size(); ++i)
    {
        double a, s;
        op::decomposeCameraMatrix(columns[i].K, fs[i], cs[i], a, s);
    }
    std::printf("| image center ± std |");
    for (size_t i = 0; i < columns.size(); ++i)
        if (columns[i].hasSd)
            std::printf(" (%.2f, %.2f) ± (%.2f, %.2f) |", cs[i].x, cs[i].y, columns[i].sd[1],
                        columns[i].sd[2]);
        else
            std::printf(" (%.2f, %.2f) |", cs[i].x, cs[i].y);
    std::printf("\n| focal length f ± std |");
    for (size_t i = 0; i < columns.size(); ++i)
        if (columns[i].hasSd)
            std::printf(" %.3f ± %.3f |", fs[i], columns[i].sd[0]);
        else
            std::printf(" %.3f |", fs[i]);
    std::printf("\n| center error from the truth |");
    for (size_t i = 0; i < columns.size(); ++i)
        std::printf(" %.3f px |", cv::norm(cs[i] - tc));
    std::printf("\n| f error from the truth |");
    for (size_t i = 0; i < columns.size(); ++i)
        std::printf(" %+.3f %% |", 100 * (fs[i] - tf) / tf);
    const std::vector<Picture> exact = withExactCorners(set.pictures);
    std::printf("\n| RMS geometric distance of points to fitted line images |");
    for (const Column& c : columns)
        std::printf(" %.4f |", lineImageRms(set.pictures, c.K));
    std::printf("\n| RMS of projected point error (intrinsics held) |");
    for (const Column& c : columns)
        std::printf(" %.4f |", fitPoses(set.pictures, c.K, false).rms);
    std::printf("\n| the same, exact corners: line images |");
    for (const Column& c : columns)
        std::printf(" %.4f |", lineImageRms(exact, c.K));
    std::printf("\n| the same, exact corners: projected points |");
    for (const Column& c : columns)
        std::printf(" %.4f |", fitPoses(exact, c.K, false).rms);
    std::printf("\n\n");
    for (const Column& c : columns)
        if (!c.note.empty())
            std::printf("- %s: %s\n", c.name.c_str(), c.note.c_str());
    size_t corners = 0;
    for (const Picture& p : set.pictures)
        corners += p.pixels.size();
    double offset = 0;
    for (const Picture& p : set.pictures)
        for (size_t k = 0; k < p.pixels.size(); ++k)
            offset += std::pow(cv::norm(p.pixels[k] - p.exact[k]), 2);
    std::printf("- %zu measured corners over the %zu pictures (cornerSubPix), %.3f px RMS from their "
                "exact pixels; the last two rows use the exact pixels.\n",
                corners, set.pictures.size(), std::sqrt(offset / corners));
}

/// Columns (a) and (a1): the mirror boundary with the true field of view, and with a nominal
/// one that is off by fovError degrees (none when it is 0): a real mirror's field of view is
/// known only to its maker's tolerance, and its rim is seldom sharp.
void addMirrorBoundaryColumns(const std::vector<std::string>& paths, double fov, double fovError,
                              std::vector<Column>& columns)
{
    std::vector<double> errors = {0.0};
    if (fovError != 0)
        errors.push_back(fovError);
    for (const double error : errors)
    {
        omnipara_samples::ImageCalibrationOptions o;
        o.images = paths;
        o.method = "mirror-boundary";
        o.fov = fov + error;
        const omnipara_samples::ImageCalibrationResult r = omnipara_samples::calibrateImages(o);
        Column c{error == 0 ? "(a) mirror boundary" : cv::format("(a1) rim, fov %+g deg", error), r.K,
                 !r.stdDeviations.empty(), cv::Vec3d(0, 0, 0),
                 cv::format("rim and a field of view of %g degrees, mean and std over the %zu pictures",
                            o.fov, paths.size())};
        if (c.hasSd)
            c.sd = cv::Vec3d(r.stdDeviations.at<double>(0), r.stdDeviations.at<double>(1),
                             r.stdDeviations.at<double>(2));
        columns.push_back(c);
    }
}

/// Columns (b), (b0) and (b1): line images detected in the pictures, with the detector's
/// defaults (no smoothing before the edges, thin stripes corrected); without the correction of
/// thin stripes (LineImageDetectorParams::stripeCorrection = false, the detector before it);
/// with 1 px of smoothing: the grid's thin bars are 1 to 3 px wide and smoothing moves their
/// edges. A variant that fails prints why and has no column.
void addLineImageColumns(const std::vector<std::string>& paths, std::vector<Column>& columns)
{
    struct Variant
    {
        const char* name;
        double blur;
        bool stripeCorrection;
    };
    for (const Variant& v : {Variant{"(b) line images (ours)", 0, true},
                             Variant{"(b0) ours, no stripe correction", 0, false},
                             Variant{"(b1) ours, blurSigma 1", 1, true}})
    try
    {
        omnipara_samples::ImageCalibrationOptions o;
        o.images = paths;
        o.detector.blurSigma = v.blur;
        o.detector.stripeCorrection = v.stripeCorrection;
        const omnipara_samples::ImageCalibrationResult r = omnipara_samples::calibrateImages(o);
        int found = 0, kept = 0;
        for (const omnipara_samples::PictureResult& p : r.pictures)
        {
            found += p.found;
            kept += p.kept;
        }
        columns.push_back({v.name, r.K, true,
                           cv::Vec3d(r.stdDeviations.at<double>(0), r.stdDeviations.at<double>(1),
                                     r.stdDeviations.at<double>(2)),
                           cv::format("%d line images detected in the %zu pictures, %d kept by "
                                      "CALIB_ROBUST; std from the calibration; rms %.4f px",
                                      found, paths.size(), kept, r.rms)});
    }
    catch (const std::exception& e)
    {
        std::printf("%s failed: %s\n", v.name, e.what());
    }
}

/// Column (c): the evaluation algorithm, from the mirror boundary's estimate startK.
Column evaluationColumn(const Set& set, const cv::Matx33d& startK)
{
    const PoseFit evaluation = fitPoses(set.pictures, startK, true);
    return {"(c) evaluation algorithm", evaluation.K, true, evaluation.sd,
            "intrinsics and six poses minimising the corner distances (poses start "
            "from the render's), std from its Jacobian"};
}

/// Column (d): cv::omnidir::calibrate on the pictures with 10 corners or more, xi fixed at 1,
/// no distortion, no skew. When it fails it prints why and has no column.
void addOmnidirColumn(const Set& set, std::vector<Column>& columns)
{
    try
    {
        std::vector<cv::Mat> object, image;
        for (const Picture& p : set.pictures)
        {
            if (p.world.size() < 10)
                continue;
            object.push_back(cv::Mat(p.world, true).reshape(3, 1));
            image.push_back(cv::Mat(p.pixels, true).reshape(2, 1));
        }
        cv::Mat K, xi, D, idx;
        std::vector<cv::Mat> rvecs, tvecs;
        const int flags = cv::omnidir::CALIB_FIX_XI | cv::omnidir::CALIB_FIX_SKEW |
                          cv::omnidir::CALIB_FIX_K1 | cv::omnidir::CALIB_FIX_K2 |
                          cv::omnidir::CALIB_FIX_P1 | cv::omnidir::CALIB_FIX_P2;
        const double rms = cv::omnidir::calibrate(
                object, image, set.pictures.front().image.size(), K, xi, D, rvecs, tvecs, flags,
                cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-10), idx);
        columns.push_back({"(d) cv::omnidir", cv::Matx33d(K), false, cv::Vec3d(0, 0, 0),
                           cv::format("xi = %g, fx/fy = %.5f, %d of %zu pictures used, its rms %.4f px; "
                                      "no deviations", xi.at<double>(0), K.at<double>(0, 0) / K.at<double>(1, 1),
                                      static_cast<int>(idx.total()), object.size(), rms)});
    }
    catch (const cv::Exception& e)
    {
        std::printf("(d) cv::omnidir::calibrate failed: %s\n", e.err.c_str());
    }
}

/// Table 1 of one set of renders: its columns (a) to (e), printed.
void runSet(const std::string& prefix, int count, double fov, double fovError)
{
    const Set set = loadSet(prefix, count);
    std::vector<std::string> paths;
    for (const Picture& p : set.pictures)
        paths.push_back(p.imagePath);
    std::vector<Column> columns;
    addMirrorBoundaryColumns(paths, fov, fovError, columns);
    addLineImageColumns(paths, columns);
    columns.push_back(evaluationColumn(set, columns.front().K));
    addOmnidirColumn(set, columns);
    columns.push_back({"(e) ground truth", set.trueK, false, cv::Vec3d(0, 0, 0), ""});
    printTable(set, columns);
}

int run(const cv::CommandLineParser& parser)
{
    const double fov = parser.get<double>("fov");
    const double fovError = parser.get<double>("fov-error");
    const int count = parser.get<int>("count");
    if (!parser.check() || count < 1)
        throw std::runtime_error("--fov and --count take numbers (see --help)");
    std::vector<std::string> sets;
    for (int i = 1; i < gArgc; ++i)
    {
        std::string arg = gArgv[i];
        arg.erase(0, arg.find_first_not_of('-'));
        if (arg.compare(0, 4, "set=") == 0)
            sets.push_back(arg.substr(4));
    }
    if (sets.empty())
        sets = {std::string(OMNIPARA_DATA_DIR) + "/render/table1/grid_clean",
                std::string(OMNIPARA_DATA_DIR) + "/render/table1/grid_noisy"};
    for (const std::string& s : sets)
        runSet(s, count, fov, fovError);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    gArgc = argc;
    gArgv = argv;
    return omnipara_samples::runMain(argc, argv, "omnipara_table1", kKeys, run);
}
