// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// Stages 3 and 4 of detectLineImages: arcs on the chains, then line images from the arcs.
//
// A curve model says how far a point lies from a curve, makes a curve from a minimal sample,
// and fits one to many points. Without intrinsics the curves are circles (three points, the
// hyper-accurate fit of circle_fit.cpp); with them they are line images (two rays span the
// plane of a line, fitLineImage refits it, eq. 9), so RANSAC samples fewer points and every
// arc obeys the invariant r^2 - d^2 = 4 f^2. On each chain RANSAC finds the longest run of
// consecutive points near one curve, keeps it as an arc and goes on with the rest of the
// chain on either side. Arcs are then merged greedily, longest first, when they lie on one
// curve, with the same side dark (unless an arc's dark side changes along it); with
// intrinsics the line images also collect the short pieces that lie on them, and nothing
// joins a line image across the mirror axis when its plane lies close to the axis.
#include <algorithm>
#include <cmath>
#include <limits>

#include "detection_stages.hpp"
#include "intrinsics.hpp"
#include "line_image_fit.hpp"
#include "paracatadioptric_model.hpp"
#include "ransac.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

using Model = ParacatadioptricModel<double>;

/// A curve: a normalised circle (A, D, E, F), or with intrinsics the unit normal of a line
/// image's plane in the first three entries.
using Curve = Eigen::Vector4d;

class CurveModel
{
public:
    CurveModel(const EdgeMap& edges, const Intrinsics* intrinsics)
        : edges_(edges), intrinsics_(intrinsics)
    {
        if (!intrinsics_)
            return;
        const Model::Params p = intrinsics_->params();
        const int n = static_cast<int>(edges.points.size());
        rays_.resize(n);
        scale_.resize(n);
        for (int i = 0; i < n; ++i)
        {
            const Eigen::Vector2d m = Model::normalize(p, edges.points[i]);
            const double m2 = m.squaredNorm();
            rays_[i] = Model::rayOfNormalized(p, m);
            // The projection is conformal (stereographic) for aspect 1 and skew 0: an angle
            // of one radian spans f (1 + |m|^2) pixels there. With distortion or xi != 1 this
            // is the scale of the ideal camera, close enough for thresholds. A pixel that does
            // not back-project lies on no line image.
            scale_[i] = rays_[i].allFinite() ? intrinsics_->f * (1 + m2)
                                             : std::numeric_limits<double>::infinity();
            if (!rays_[i].allFinite())
                rays_[i] = Eigen::Vector3d::UnitZ();
        }
    }

    bool constrained() const { return intrinsics_ != nullptr; }
    int sampleSize() const { return constrained() ? 2 : 3; }

    /// Unsigned distance in pixels (first order for line images).
    double distance(const Curve& c, int i) const
    {
        if (constrained())
            return std::isfinite(scale_[i]) ? std::abs(c.head<3>().dot(rays_[i])) * scale_[i]
                                            : std::numeric_limits<double>::infinity();
        return std::abs(circleDistance(c, edges_.points[i]));
    }

    /// The signed value whose sign tells the side of the curve, for the polarity.
    double side(const Curve& c, const Eigen::Vector2d& p) const
    {
        if (constrained())
            return c.head<3>().dot(Model::unproject(intrinsics_->params(), p));
        return circleResidual(c, p);
    }

    /// The curve through a minimal sample; false if degenerate.
    bool fromSample(const int* idx, Curve& c) const
    {
        if (constrained())
        {
            const Eigen::Vector3d n = rays_[idx[0]].cross(rays_[idx[1]]);
            const double norm = n.norm();
            if (!(norm > 1e-9))
                return false;
            c << n / norm, 0;
            return true;
        }
        // The circle through three points: the null vector of the 3x4 system, normalised.
        // The centroid shift keeps the system well conditioned.
        const Eigen::Vector2d o = (edges_.points[idx[0]] + edges_.points[idx[1]] +
                                   edges_.points[idx[2]]) / 3;
        Eigen::Matrix<double, 3, 4> Ms;
        for (int k = 0; k < 3; ++k)
        {
            const Eigen::Vector2d p = edges_.points[idx[k]] - o;
            Ms.row(k) << p.squaredNorm(), p.x(), p.y(), 1;
        }
        Eigen::Vector4d v = Ms.fullPivLu().kernel().col(0);
        // Back from the shifted frame: A|p-o|^2 + D(x-ox) + E(y-oy) + F.
        Curve s;
        s << v[0], v[1] - 2 * v[0] * o.x(), v[2] - 2 * v[0] * o.y(),
                v[0] * o.squaredNorm() - v[1] * o.x() - v[2] * o.y() + v[3];
        const double norm2 = s[1] * s[1] + s[2] * s[2] - 4 * s[0] * s[3];
        if (!(norm2 > 0) || !std::isfinite(norm2))
            return false;
        s /= std::sqrt(norm2);
        if (s[0] < 0)
            s = -s;
        c = s;
        return true;
    }

    /// The least-squares curve through the points; false if degenerate.
    bool fit(const std::vector<int>& idx, Curve& c) const
    {
        Points2d pts(idx.size());
        for (size_t k = 0; k < idx.size(); ++k)
            pts[k] = edges_.points[idx[k]];
        try
        {
            if (constrained())
                c << detail::fitLineImage(pts, *intrinsics_), 0;
            else
                c = fitCircle(pts, CIRCLE_FIT_HYPER);
        }
        catch (const cv::Exception&)
        {
            return false;
        }
        return c.allFinite();
    }

    /// True when the plane of the line image `c` lies within `maxAngle` (radians) of the
    /// mirror axis and the points `a` and `b` lie on opposite sides of the axis in that plane
    /// (LineImageDetectorParams::axisMergeAngle). Never for circles.
    bool acrossAxis(const Curve& c, const std::vector<int>& a, const std::vector<int>& b,
                    double maxAngle) const
    {
        if (!constrained())
            return false;
        const Eigen::Vector3d n = c.head<3>().normalized();
        if (!(std::abs(n.z()) < std::sin(maxAngle)))
            return false;
        // In the plane: the direction closest to the axis, and the one across it.
        const Eigen::Vector3d axis = (Eigen::Vector3d::UnitZ() - n.z() * n).normalized();
        const Eigen::Vector3d across = n.cross(axis);
        const auto side = [&](const std::vector<int>& idx) {
            double sum = 0;
            for (int i : idx)
                sum += across.dot(rays_[i]);  // unit rays (the unit sphere of the model)
            return sum;
        };
        return side(a) * side(b) < 0;
    }

    double rms(const Curve& c, const std::vector<int>& idx) const
    {
        double sum = 0;
        for (int i : idx)
        {
            const double d = distance(c, i);
            sum += d * d;
        }
        return idx.empty() ? 0 : std::sqrt(sum / idx.size());
    }

    /// +1 when the points' gradients (dark to bright) point to the positive side of the
    /// curve, -1 when to the negative side, 0 when they disagree.
    int polarity(const Curve& c, const std::vector<int>& idx) const
    {
        int positive = 0, negative = 0;
        const int stride = std::max<int>(1, static_cast<int>(idx.size()) / 16);
        for (size_t k = 0; k < idx.size(); k += stride)
        {
            const int i = idx[k];
            const Eigen::Vector2d g = edges_.gradient[i].cast<double>();
            const double s = side(c, edges_.points[i] + 0.5 * g) - side(c, edges_.points[i] - 0.5 * g);
            (s > 0 ? positive : negative) += 1;
        }
        if (positive >= 4 * negative)
            return 1;
        if (negative >= 4 * positive)
            return -1;
        return 0;
    }

private:
    const EdgeMap& edges_;
    const Intrinsics* intrinsics_;
    std::vector<Eigen::Vector3d> rays_;
    std::vector<double> scale_;
};

struct Arc
{
    std::vector<int> idx;
    Curve curve;
};

/// The longest run of points within `threshold` of the curve, allowing gaps of up to two
/// outlying points; returns [begin, end) of the run in `piece`.
std::pair<int, int> longestRun(const CurveModel& model, const Curve& c,
                               const std::vector<int>& piece, double threshold)
{
    const int kMaxGap = 2;
    int bestBegin = 0, bestEnd = 0;
    int begin = -1, lastInlier = -1;
    const int n = static_cast<int>(piece.size());
    for (int k = 0; k < n; ++k)
    {
        if (model.distance(c, piece[k]) > threshold)
            continue;
        if (begin < 0 || k - lastInlier - 1 > kMaxGap)
            begin = k;
        lastInlier = k;
        if (k + 1 - begin > bestEnd - bestBegin)
        {
            bestBegin = begin;
            bestEnd = k + 1;
        }
    }
    return {bestBegin, bestEnd};
}

class ArcFinder
{
public:
    ArcFinder(const EdgeMap& edges, const CurveModel& model, const LineImageDetectorParams& params)
        : edges_(edges), model_(model), params_(params), rng_(static_cast<uint64>(params.seed) + 1)
    {
    }

    /// Splits a piece of a chain into arcs (kept) and the rest (leftovers).
    void process(const std::vector<int>& piece, std::vector<Arc>& arcs,
                 std::vector<std::vector<int>>& leftovers)
    {
        const int n = static_cast<int>(piece.size());
        if (n < params_.minArcLength)
        {
            if (n > 0)
                leftovers.push_back(piece);
            return;
        }
        Curve curve;
        const std::pair<int, int> run = longestArc(piece, curve);
        if (run.second - run.first < params_.minArcLength)
        {
            leftovers.push_back(piece);
            return;
        }
        Arc arc;
        arc.idx.assign(piece.begin() + run.first, piece.begin() + run.second);
        if (!model_.fit(arc.idx, arc.curve))
            arc.curve = curve;
        arcs.push_back(std::move(arc));
        process(std::vector<int>(piece.begin(), piece.begin() + run.first), arcs, leftovers);
        process(std::vector<int>(piece.begin() + run.second, piece.end()), arcs, leftovers);
    }

private:
    /// The longest run of the piece on one curve, [begin, end), and that curve: the whole
    /// piece when one curve fits it all, else RANSAC's run, refitted on the run twice.
    std::pair<int, int> longestArc(const std::vector<int>& piece, Curve& curve)
    {
        const int n = static_cast<int>(piece.size());
        std::pair<int, int> run(0, 0);
        // The common case first: the whole piece on one curve.
        if (model_.fit(piece, curve))
        {
            run = longestRun(model_, curve, piece, params_.inlierThreshold);
            if (run.second - run.first < n)
                run = std::make_pair(0, 0);
        }
        if (run.second - run.first < n)
            run = ransac(piece, curve);
        // Refit on the run and take the run again, twice.
        for (int pass = 0; pass < 2 && run.second - run.first >= params_.minArcLength; ++pass)
        {
            std::vector<int> inliers(piece.begin() + run.first, piece.begin() + run.second);
            Curve refined;
            if (!model_.fit(inliers, refined))
                break;
            const std::pair<int, int> next =
                    longestRun(model_, refined, piece, params_.inlierThreshold);
            if (next.second - next.first < run.second - run.first)
                break;
            curve = refined;
            run = next;
        }
        return run;
    }

    /// RANSAC over minimal samples spread along the piece: the longest run found, [begin,
    /// end), and its curve in `bestCurve`.
    std::pair<int, int> ransac(const std::vector<int>& piece, Curve& bestCurve)
    {
        const int n = static_cast<int>(piece.size());
        const int k = model_.sampleSize();
        std::pair<int, int> best(0, 0);
        int iterations = params_.ransacIterations;
        for (int it = 0; it < iterations; ++it)
        {
            // Samples spread along a random stretch of the chain: points of one arc are
            // consecutive, and spread points pin the curve better than close ones.
            const int span = std::max(k, params_.minArcLength / 2 +
                                                 rng_.uniform(0, std::max(1, n - params_.minArcLength / 2)));
            const int start = rng_.uniform(0, std::max(1, n - span + 1));
            const int last = std::min(n - 1, start + span - 1);
            int sample[3];
            sample[0] = piece[start];
            sample[k - 1] = piece[last];
            if (k == 3)
                sample[1] = piece[(start + last) / 2 + rng_.uniform(-span / 8, span / 8 + 1)];
            Curve c;
            if (!model_.fromSample(sample, c))
                continue;
            const std::pair<int, int> run = longestRun(model_, c, piece, params_.inlierThreshold);
            if (run.second - run.first > best.second - best.first)
            {
                best = run;
                bestCurve = c;
                if (best.second - best.first == n)
                    break;
                // The usual adaptive bound: enough samples to draw one within the best run
                // with probability 0.99.
                const double w = static_cast<double>(best.second - best.first) / n;
                iterations = ransacDraws(std::pow(w, k), 0.01, iterations);
            }
        }
        return best;
    }

    const EdgeMap& edges_;
    const CurveModel& model_;
    const LineImageDetectorParams& params_;
    RNG rng_;
};

/// The mirror's rim, the black mount beyond it and the camera's own lens disc are edges of
/// no line, and each has a uniformly dark side: the arcs whose points see a grey level below
/// darkLevel both 3 and 6 px off the edge on their dark side (against the gradient), for four
/// points in five, are taken for them.
bool hasDarkSide(const EdgeMap& edges, const std::vector<int>& idx, double darkLevel)
{
    if (darkLevel < 0 || idx.empty())
        return false;
    auto greyAt = [&](const Eigen::Vector2d& q) {
        const int x = std::min(std::max(cvRound(q.x()), 0), edges.grey.cols - 1);
        const int y = std::min(std::max(cvRound(q.y()), 0), edges.grey.rows - 1);
        return static_cast<double>(edges.grey(y, x));
    };
    int dark = 0;
    for (int i : idx)
    {
        const Eigen::Vector2d g = edges.gradient[i].cast<double>();
        if (greyAt(edges.points[i] - 3 * g) < darkLevel && greyAt(edges.points[i] - 6 * g) < darkLevel)
            ++dark;
    }
    return 5 * dark >= 4 * static_cast<int>(idx.size());
}

/// Orders the points of one line image along it: by angle about the circle's center (by
/// position along a line), starting after the widest gap.
Points2d orderAlongCurve(const EdgeMap& edges, const std::vector<int>& idx)
{
    Points2d pts(idx.size());
    for (size_t k = 0; k < idx.size(); ++k)
        pts[k] = edges.points[idx[k]];
    Circle c;
    try
    {
        c = fitCircle(pts, CIRCLE_FIT_HYPER);
    }
    catch (const cv::Exception&)
    {
        return pts;
    }
    std::vector<std::pair<double, int>> key(pts.size());
    const bool line = !(c[0] * 1e6 > 1);  // radius above 500000 px
    const Eigen::Vector2d center = line ? Eigen::Vector2d::Zero()
                                        : Eigen::Vector2d(-c[1] / (2 * c[0]), -c[2] / (2 * c[0]));
    for (size_t k = 0; k < pts.size(); ++k)
    {
        const Eigen::Vector2d d = pts[k] - center;
        key[k].first = line ? -c[2] * pts[k].x() + c[1] * pts[k].y() : std::atan2(d.y(), d.x());
        key[k].second = static_cast<int>(k);
    }
    std::sort(key.begin(), key.end());
    size_t startAt = 0;
    if (!line && key.size() > 1)
    {
        double widest = key.front().first + 2 * CV_PI - key.back().first;
        for (size_t k = 1; k < key.size(); ++k)
            if (key[k].first - key[k - 1].first > widest)
            {
                widest = key[k].first - key[k - 1].first;
                startAt = k;
            }
    }
    Points2d out;
    out.reserve(pts.size());
    for (size_t k = 0; k < key.size(); ++k)
    {
        const Eigen::Vector2d& p = pts[key[(startAt + k) % key.size()].second];
        if (out.empty() || p != out.back())  // a point found twice counts once
            out.push_back(p);
    }
    return out;
}

/// Stage 3: the arcs of every chain of at least params.minChainLength points; the shorter
/// chains and the pieces of chains on no arc go to `leftovers`.
std::vector<Arc> findArcs(const EdgeMap& edges, const std::vector<std::vector<int>>& chains,
                          const CurveModel& model, const LineImageDetectorParams& params,
                          std::vector<std::vector<int>>& leftovers)
{
    ArcFinder finder(edges, model, params);
    std::vector<Arc> arcs;
    for (const std::vector<int>& chain : chains)
    {
        if (static_cast<int>(chain.size()) >= params.minChainLength)
            finder.process(chain, arcs, leftovers);
        else
            leftovers.push_back(chain);
    }
    return arcs;
}

/// The arcs that can be pieces of line images, longest first: not too wiggly, not on too small
/// a circle, not the rim or the lens disc.
std::vector<Arc> lineArcs(const EdgeMap& edges, const CurveModel& model, std::vector<Arc> arcs,
                          const Intrinsics* intrinsics, const LineImageDetectorParams& params)
{
    const int minSide = std::min(edges.grey.cols, edges.grey.rows);
    const double minRadius = params.minRadius > 0 ? params.minRadius
                             : intrinsics          ? intrinsics->f
                                                   : 0.1 * minSide;
    std::vector<Arc> kept;
    for (Arc& arc : arcs)
    {
        if (model.rms(arc.curve, arc.idx) > params.maxArcRms)
            continue;
        Circle circle;
        if (intrinsics)
        {
            Points2d pts(arc.idx.size());
            for (size_t k = 0; k < arc.idx.size(); ++k)
                pts[k] = edges.points[arc.idx[k]];
            circle = fitCircle(pts, CIRCLE_FIT_HYPER);
        }
        else
        {
            circle = arc.curve;
        }
        if (circle[0] > 0 && 0.5 / circle[0] < minRadius)
            continue;
        if (hasDarkSide(edges, arc.idx, params.darkLevel))
            continue;
        kept.push_back(std::move(arc));
    }
    std::stable_sort(kept.begin(), kept.end(),
                     [](const Arc& a, const Arc& b) { return a.idx.size() > b.idx.size(); });
    return kept;
}

/// A line image grown from one arc: the points of the arcs and pieces that joined it, and the
/// curve fitted to them.
class GrowingLineImage
{
public:
    /// `axisAngle` in radians: LineImageDetectorParams::axisMergeAngle.
    GrowingLineImage(const CurveModel& model, const Arc& seed, double axisAngle)
        : model_(model), group_(seed.idx), curve_(seed.curve),
          polarity_(model.polarity(curve_, group_)), fittedSize_(group_.size()),
          axisAngle_(axisAngle)
    {
    }

    /// Adds the points `idx` when they lie on the curve (their RMS distance within rmsLimit),
    /// with the same side dark, not across the axis close to it, and the joint fit's RMS stays
    /// within jointLimit.
    bool tryJoin(const std::vector<int>& idx, double rmsLimit, double jointLimit)
    {
        // Cheap rejection on three points first.
        const int probes[3] = {idx.front(), idx[idx.size() / 2], idx.back()};
        for (int i : probes)
            if (model_.distance(curve_, i) > 3 * rmsLimit)
                return false;
        if (model_.acrossAxis(curve_, group_, idx, axisAngle_))
            return false;
        // The two sides of a bar lie close: they must not merge. Arcs whose dark side
        // changes (a checkerboard's line across its corners) merge with either.
        const int other = model_.polarity(curve_, idx);
        if (polarity_ != 0 && other != 0 && other != polarity_)
            return false;
        const double rms = model_.rms(curve_, idx);
        if (rms > rmsLimit)
            return false;
        // A short piece already on the curve joins without a refit; the curve is refitted
        // when the group has grown by half since its last fit.
        if (rms <= 0.7 * jointLimit && 4 * idx.size() <= group_.size())
        {
            group_.insert(group_.end(), idx.begin(), idx.end());
            Curve refitted;
            if (2 * group_.size() > 3 * fittedSize_ && model_.fit(group_, refitted))
            {
                curve_ = refitted;
                fittedSize_ = group_.size();
            }
            return true;
        }
        std::vector<int> joint = group_;
        joint.insert(joint.end(), idx.begin(), idx.end());
        Curve jointCurve;
        if (!model_.fit(joint, jointCurve) || model_.rms(jointCurve, joint) > jointLimit)
            return false;
        group_ = std::move(joint);
        curve_ = jointCurve;
        fittedSize_ = group_.size();
        polarity_ = model_.polarity(curve_, group_);
        return true;
    }

    /// The points, to be moved out when the line image is complete.
    std::vector<int>& points() { return group_; }

private:
    const CurveModel& model_;
    std::vector<int> group_;
    Curve curve_;
    int polarity_;
    size_t fittedSize_;  ///< the size of the group when the curve was last fitted
    double axisAngle_;
};

/// Stage 4: the arcs merged, longest first, into line images: an arc joins a line image when
/// it lies on its curve with the same side dark, not across the axis close to it, and the
/// joint fit stays good. With intrinsics the leftover pieces that lie on a line image join it
/// too, and are cleared.
std::vector<std::vector<int>> mergeArcs(const CurveModel& model, const std::vector<Arc>& kept,
                                        std::vector<std::vector<int>>& leftovers,
                                        const LineImageDetectorParams& params)
{
    std::vector<std::vector<int>> groups;
    std::vector<uchar> used(kept.size(), 0);
    for (size_t a = 0; a < kept.size(); ++a)
    {
        if (used[a])
            continue;
        used[a] = 1;
        GrowingLineImage group(model, kept[a], params.axisMergeAngle * CV_PI / 180);
        for (size_t b = a + 1; b < kept.size(); ++b)
            if (!used[b] && group.tryJoin(kept[b].idx, params.mergeThreshold, params.maxArcRms))
                used[b] = 1;
        // With intrinsics a line image is pinned by few points: short pieces that lie on it
        // join it.
        if (model.constrained())
            for (std::vector<int>& piece : leftovers)
                if (piece.size() >= 5 &&
                    group.tryJoin(piece, 0.5 * params.inlierThreshold + 0.5 * params.maxArcRms,
                                  params.maxArcRms))
                    piece.clear();
        groups.push_back(std::move(group.points()));
    }
    return groups;
}

}  // namespace

std::vector<Points2d> findLineImages(const EdgeMap& edges,
                                     const std::vector<std::vector<int>>& chains,
                                     const Intrinsics* intrinsics,
                                     const LineImageDetectorParams& params)
{
    const CurveModel model(edges, intrinsics);
    std::vector<std::vector<int>> leftovers;
    std::vector<Arc> arcs = findArcs(edges, chains, model, params, leftovers);
    const std::vector<Arc> kept = lineArcs(edges, model, std::move(arcs), intrinsics, params);
    std::vector<std::vector<int>> groups = mergeArcs(model, kept, leftovers, params);

    std::stable_sort(groups.begin(), groups.end(),
                     [](const std::vector<int>& a, const std::vector<int>& b) {
                         return a.size() > b.size();
                     });
    if (params.maxLineImages > 0 && static_cast<int>(groups.size()) > params.maxLineImages)
        groups.resize(params.maxLineImages);
    std::vector<Points2d> out;
    out.reserve(groups.size());
    for (const std::vector<int>& group : groups)
        out.push_back(orderAlongCurve(edges, group));
    return out;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
