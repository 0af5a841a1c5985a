// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// The correction of thin stripes, the end of stage 1 of detectLineImages (detection_edges.cpp).
//
// Across a thin stripe (a bar, a grout line, a wire: an edge of the other polarity within a
// few pixels) the two edges' opposite gradient lobes overlap within the Sobel kernel's 3 px
// and cancel in part on the inner side, so each peak moves away from the other: a dark bar 1 to
// 1.5 px wide looks 0.5 px wider on each side, 2 px still 0.1 px (on the renders, with the true
// edges). The correction: each edge point finds the nearest edge of the other polarity straight
// across on either side, measures the distance w' between the two peaks, and moves towards it by
// the mean shift that a stripe whose peaks lie w' apart has. That shift comes from simulating the
// estimator itself: stripes of known width and direction, drawn as a pixel integrating the light
// over its square sees them, smoothed and differentiated exactly as here, their peaks found as
// here (stripeShiftTable).
#include "detection_edges.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include <opencv2/imgproc.hpp>

namespace cv {
namespace omnipara {
namespace detail {

namespace {

/// Stripes up to this width between the two peaks (px) are corrected; beyond, the lobes of
/// the Sobel kernel, smoothed by a blur of this standard deviation (the picture's and
/// blurSigma together), no longer reach each other.
float maxStripeWidth(double blur) { return static_cast<float>(4 + 3 * blur); }

/// The blur of the picture and of blurSigma together.
double totalBlur(double imageBlur, const LineImageDetectorParams& params)
{
    return std::sqrt(imageBlur * imageBlur + params.blurSigma * params.blurSigma);
}

/// Stripes are corrected up to this total blur (px), the range of the blur's estimate. Beyond
/// it the simulated stripes would outgrow their 64 px picture, and the tables would take
/// seconds to simulate.
const double kMaxCorrectedBlur = 3;

/// The simulated tables are kept once per process for each blur and thresholds; a process that
/// varies them without end keeps this many at most.
const size_t kMaxCachedTables = 32;

/// The distance along the gradient from edge point k to the nearest edge point of the other
/// polarity straight across it on the side `side` (-1: the dark side, +1: the bright side),
/// or 0 when there is none within maxDistance. "Straight across": its gradient within 60
/// degrees of the opposite direction, and at most 1.5 px to the side of k's gradient line.
/// The walk steps 1 px along the gradient and looks at the 3x3 pixels around each step, so
/// that an edge crossing the line between two steps is not missed.
float stripeWidth(const EdgeMap& edges, int k, int side, float maxDistance)
{
    const Eigen::Vector2f u = edges.gradient[k];
    const Eigen::Vector2d p = edges.points[k];
    const int rows = edges.index.rows, cols = edges.index.cols;
    float best = 0;
    for (float t = 1; t <= maxDistance + 1; t += 1)
    {
        const int cx = static_cast<int>(std::lround(p.x() + side * t * u.x()));
        const int cy = static_cast<int>(std::lround(p.y() + side * t * u.y()));
        for (int yy = std::max(0, cy - 1); yy <= std::min(rows - 1, cy + 1); ++yy)
            for (int xx = std::max(0, cx - 1); xx <= std::min(cols - 1, cx + 1); ++xx)
            {
                const int j = edges.index(yy, xx);
                if (j < 0 || j == k || !(edges.gradient[j].dot(u) < -0.5f))
                    continue;
                const Eigen::Vector2d d = edges.points[j] - p;
                const float along = static_cast<float>(side * (d.x() * u.x() + d.y() * u.y()));
                const float across = static_cast<float>(std::abs(d.x() * u.y() - d.y() * u.x()));
                if (along > 0.3f && along <= maxDistance && across <= 1.5f && (best == 0 || along < best))
                    best = along;
            }
        if (best > 0 && best < t - 1.5f)  // nothing nearer can follow
            break;
    }
    return best;
}

/// For every edge point, the distance to the edge of the other polarity across it on its dark
/// side and on its bright side (stripeWidth; 0 for none).
struct Stripes
{
    std::vector<float> dark, bright;
};

/// The mean of `width` over the edge points within 2 px (5x5 pixels) of point k that belong
/// to its edge and stripe: their gradients within 25 degrees of k's, their widths within
/// 0.75 px. It averages out the noise of one point's width along the stripe.
float meanAlongStripe(const EdgeMap& edges, const std::vector<float>& width, int k)
{
    const Point p = edges.pixels[k];
    const Eigen::Vector2f u = edges.gradient[k];
    const int rows = edges.index.rows, cols = edges.index.cols;
    float sum = 0;
    int count = 0;
    for (int y = std::max(0, p.y - 2); y <= std::min(rows - 1, p.y + 2); ++y)
        for (int x = std::max(0, p.x - 2); x <= std::min(cols - 1, p.x + 2); ++x)
        {
            const int j = edges.index(y, x);
            if (j >= 0 && width[j] > 0 && std::abs(width[j] - width[k]) < 0.75f &&
                edges.gradient[j].dot(u) > 0.9f)
            {
                sum += width[j];
                ++count;
            }
        }
    return sum / count;  // count >= 1: k itself
}

Stripes measureStripes(const EdgeMap& edges, float maxDistance)
{
    // Each point on its own: in parallel, as Canny.
    Stripes raw;
    const int n = static_cast<int>(edges.points.size());
    raw.dark.resize(n);
    raw.bright.resize(n);
    parallel_for_(Range(0, n), [&](const Range& r) {
        for (int k = r.start; k < r.end; ++k)
        {
            raw.dark[k] = stripeWidth(edges, k, -1, maxDistance);
            raw.bright[k] = stripeWidth(edges, k, 1, maxDistance);
        }
    });
    Stripes s = raw;
    parallel_for_(Range(0, n), [&](const Range& r) {
        for (int k = r.start; k < r.end; ++k)
        {
            if (raw.dark[k] > 0)
                s.dark[k] = meanAlongStripe(edges, raw.dark, k);
            if (raw.bright[k] > 0)
                s.bright[k] = meanAlongStripe(edges, raw.bright, k);
        }
    });
    return s;
}

/// The mean shift of a peak away from the other edge of a stripe, as a function of the
/// distance between the two peaks, for a few directions of the stripe (angles of the gradient
/// from the nearest pixel axis, 0 to 45 degrees).
struct StripeShiftTable
{
    std::vector<float> angles;  ///< degrees, increasing
    /// For each angle: (distance between the peaks, shift of each peak), by increasing
    /// distance.
    std::vector<std::vector<std::pair<float, float>>> rows;

    /// Interpolated: linear in the distance within a row (the first row entry's shift below
    /// it, 0 above the last) and linear in the angle between rows.
    float shift(float width, float angle) const
    {
        auto inRow = [&](const std::vector<std::pair<float, float>>& row) {
            if (row.empty() || width >= row.back().first)
                return 0.f;
            if (width <= row.front().first)
                return row.front().second;
            const auto hi = std::lower_bound(row.begin(), row.end(), std::make_pair(width, -1e9f));
            const auto lo = hi - 1;
            const float s = (width - lo->first) / (hi->first - lo->first);
            return lo->second + s * (hi->second - lo->second);
        };
        if (angle <= angles.front())
            return inRow(rows.front());
        for (size_t i = 1; i < angles.size(); ++i)
            if (angle <= angles[i])
            {
                const float s = (angle - angles[i - 1]) / (angles[i] - angles[i - 1]);
                return (1 - s) * inRow(rows[i - 1]) + s * inRow(rows[i]);
            }
        return inRow(rows.back());
    }
};

/// P(a U + b V <= t) for U, V uniform on [-1/2, 1/2] and a >= b >= 0, a > 0: the share of a
/// unit pixel square centred at 0 on the side n . x <= t of a line with unit normal n = (a, b).
double squareShare(double t, double a, double b)
{
    const double outer = (a + b) / 2, inner = (a - b) / 2;
    if (t <= -outer)
        return 0;
    if (t >= outer)
        return 1;
    if (t < -inner)
        return (t + outer) * (t + outer) / (2 * a * b);
    if (t > inner)
        return 1 - (outer - t) * (outer - t) / (2 * a * b);
    return 0.5 + t / a;
}

/// A simulated picture: a dark stripe of the given width (0: a step edge, dark on the side
/// n . x < 0) through the centre of a square, its normal n at `angle` degrees from the x axis, as
/// pixels integrating the light over their square record it, blurred by imageBlur (a Gaussian,
/// the picture's own optics), in 8 bits.
Mat_<uchar> simulatePicture(double angle, double width, double imageBlur)
{
    const int size = 64;
    const double centre = size / 2.0, bright = 220, dark = 30;
    const double theta = angle * CV_PI / 180, nx = std::cos(theta), ny = std::sin(theta);
    Mat_<float> light(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
        {
            const double s = (x - centre) * nx + (y - centre) * ny;
            const double covered = width > 0 ? squareShare(width / 2 - s, nx, ny) -
                                                       squareShare(-width / 2 - s, nx, ny)
                                             : squareShare(-s, nx, ny);
            light(y, x) = static_cast<float>(bright - (bright - dark) * covered);
        }
    if (imageBlur > 0)
        GaussianBlur(light, light, Size(), imageBlur, imageBlur, BORDER_REPLICATE);
    Mat_<uchar> picture;
    light.convertTo(picture, CV_8U);
    return picture;
}

/// The first stage of detectEdges on a simulated picture, in its central disc only (the
/// stripe's ends at the border are no stripe).
EdgeMap peaksOfSimulation(const Mat_<uchar>& picture, const LineImageDetectorParams& params,
                          std::vector<float>& spread)
{
    Mat smoothed = picture;
    if (params.blurSigma > 0)
        GaussianBlur(picture, smoothed, Size(), params.blurSigma, params.blurSigma, BORDER_REPLICATE);
    Mat_<short> dx, dy;
    Mat_<uchar> edges;
    gradientAndEdges(smoothed, params, dx, dy, edges);
    Mat_<uchar> valid(picture.size(), uchar(0));
    circle(valid, Point(picture.cols / 2, picture.rows / 2), picture.cols / 2 - 12, Scalar(255), FILLED);
    EdgeMap map;
    peakPoints(dx, dy, edges, valid, 2, map, spread);
    return map;
}

/// The direction of a gradient folded to 0 to 45 degrees from the nearest pixel axis.
float axisAngle(const Eigen::Vector2f& u)
{
    const float ax = std::abs(u.x()), ay = std::abs(u.y());
    return static_cast<float>(std::atan2(std::min(ax, ay), std::max(ax, ay)) * 180 / CV_PI);
}

/// Edges as good as straight along a pixel axis (within this many degrees) measure the
/// picture's blur.
const float kBlurProbeAngle = 12;

/// The median over edge points of (magnitude one pixel before + one pixel after the peak) /
/// (the magnitude at the peak): 1 for a sharp edge along a pixel axis, whatever its position
/// against the pixels, and growing with the blur. Of the isolated edges near a pixel axis only;
/// 0 when fewer than minCount show.
float medianSpread(const EdgeMap& edges, const std::vector<float>& spread, const Stripes& stripes,
                   size_t minCount)
{
    std::vector<float> probes;
    for (size_t k = 0; k < edges.points.size(); ++k)
        if (axisAngle(edges.gradient[k]) < kBlurProbeAngle && stripes.dark[k] == 0 &&
            stripes.bright[k] == 0)
            probes.push_back(spread[k]);
    if (probes.size() < minCount)
        return 0;
    std::nth_element(probes.begin(), probes.begin() + probes.size() / 2, probes.end());
    return probes[probes.size() / 2];
}

/// The picture's blur from its isolated edges: their median spread matched to the same median
/// on simulated step edges blurred by 0 to 3 px. 0 when too few edges show.
double estimateImageBlur(const EdgeMap& edges, const std::vector<float>& spread,
                         const Stripes& stripes, const LineImageDetectorParams& params)
{
    const float observed = medianSpread(edges, spread, stripes, 50);
    if (observed == 0)
        return 0;
    // The simulated medians by blur, once per process for each smoothing.
    static std::mutex mutex;
    static std::map<double, std::vector<std::pair<float, float>>> tables;
    std::vector<std::pair<float, float>> table;  // (blur, median spread), by increasing blur
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = tables.find(params.blurSigma);
        if (it == tables.end())
        {
            if (tables.size() >= kMaxCachedTables)
                tables.clear();
            std::vector<std::pair<float, float>> t;
            const float maxWidth = maxStripeWidth(totalBlur(1, params));
            for (double blur = 0; blur <= 3.001; blur += 0.1)
            {
                // Edges at every direction that measures (the spread grows with it).
                std::vector<float> all;
                for (double angle = 0.5; angle < kBlurProbeAngle; angle += 1.5)
                {
                    std::vector<float> s;
                    const EdgeMap map = peaksOfSimulation(simulatePicture(angle, 0, blur), params, s);
                    const Stripes stripes = measureStripes(map, maxWidth);
                    for (size_t k = 0; k < map.points.size(); ++k)
                        if (stripes.dark[k] == 0 && stripes.bright[k] == 0)
                            all.push_back(s[k]);
                }
                if (all.empty())
                    continue;
                std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
                const float median = all[all.size() / 2];
                if (t.empty() || median > t.back().second)
                    t.emplace_back(static_cast<float>(blur), median);
            }
            it = tables.emplace(params.blurSigma, t).first;
        }
        table = it->second;
    }
    if (table.empty() || observed <= table.front().second)
        return 0;
    for (size_t i = 1; i < table.size(); ++i)
        if (observed <= table[i].second)
        {
            const float s = (observed - table[i - 1].second) / (table[i].second - table[i - 1].second);
            return table[i - 1].first + s * (table[i].first - table[i - 1].first);
        }
    return table.back().first;
}

/// Simulates the estimator on dark stripes of known width across a bright ground, at a few
/// directions, and tabulates the mean shift of the peaks against their distance.
StripeShiftTable simulateStripeShifts(double imageBlur, const LineImageDetectorParams& params)
{
    // The directions: off the pixel axes and the diagonal, so that along the stripe the edge
    // passes every phase against the pixels.
    const float angles[] = {3, 16, 30, 42};
    const float maxWidth = maxStripeWidth(totalBlur(imageBlur, params));
    StripeShiftTable table;
    for (const float angle : angles)
    {
        const double theta = angle * CV_PI / 180, nx = std::cos(theta), ny = std::sin(theta);
        std::vector<std::pair<float, float>> row;
        for (double width = 0.4; width <= maxWidth - 0.5; width += 0.1)
        {
            std::vector<float> spread;
            const EdgeMap map = peaksOfSimulation(simulatePicture(angle, width, imageBlur), params, spread);
            const double centre = 32, hi = width / 2;
            const Stripes stripes = measureStripes(map, maxWidth);
            double sumWidth = 0, sumShift = 0;
            int count = 0;
            for (size_t k = 0; k < map.points.size(); ++k)
            {
                const Eigen::Vector2d p = map.points[k];
                const Eigen::Vector2f u = map.gradient[k];
                // The edge the point belongs to: its gradient points away from the stripe.
                const double side = u.x() * nx + u.y() * ny;
                if (std::abs(side) < 0.9)
                    continue;
                const float measured = stripes.dark[k];
                if (measured == 0)
                    continue;
                const double s = (p.x() - centre) * nx + (p.y() - centre) * ny;
                sumShift += (side > 0 ? s : -s) - hi;
                sumWidth += measured;
                ++count;
            }
            if (count > 10)
                row.emplace_back(static_cast<float>(sumWidth / count), static_cast<float>(sumShift / count));
        }
        // Keep the part where the peaks' distance grows with the width: below it the peaks of
        // a stripe narrower than the kernel stay where the kernel puts them, whatever its width.
        std::vector<std::pair<float, float>> monotone;
        for (auto it = row.rbegin(); it != row.rend(); ++it)
            if (monotone.empty() || it->first < monotone.back().first - 1e-3f)
                monotone.push_back(*it);
        std::reverse(monotone.begin(), monotone.end());
        table.angles.push_back(angle);
        table.rows.push_back(monotone);
    }
    return table;
}

/// The table for this blur of the picture (to 0.05 px) and these parameters, simulated once
/// per process.
const StripeShiftTable& stripeShiftTable(double imageBlur, const LineImageDetectorParams& params)
{
    static std::mutex mutex;
    static std::map<std::vector<double>, StripeShiftTable> tables;
    const double blur = 0.05 * std::round(imageBlur / 0.05);
    const std::vector<double> key = {blur, params.blurSigma, params.lowThreshold, params.highThreshold};
    std::lock_guard<std::mutex> lock(mutex);
    auto it = tables.find(key);
    if (it == tables.end())
    {
        if (tables.size() >= kMaxCachedTables)
            tables.clear();
        it = tables.emplace(key, simulateStripeShifts(blur, params)).first;
    }
    return it->second;
}

/// A point moves by at most half a pixel towards each partner, as the peak itself moves by at
/// most half a pixel from its pixel. Larger shifts come from the steep front of the table, where
/// the stripe is narrower than the kernel and the peaks' distance hardly tells its width: there
/// a small error of the distance (noise, a real lens's blur that is no Gaussian) would move the
/// point by a pixel, and on real pictures the estimate then changes with every small change of
/// the parameters.
const float kMaxStripeShift = 0.5f;

/// Moves every edge point towards the edges of the other polarity straight across it by the
/// shift their overlapping lobes caused (see the file's comment).
void correctStripes(EdgeMap& edges, const Stripes& stripes, float maxWidth, double imageBlur,
                    const LineImageDetectorParams& params)
{
    const StripeShiftTable& table = stripeShiftTable(imageBlur, params);
    // Every stripe was measured between uncorrected peaks, as simulated.
    parallel_for_(Range(0, static_cast<int>(edges.points.size())), [&](const Range& r) {
        for (int k = r.start; k < r.end; ++k)
        {
            const float angle = axisAngle(edges.gradient[k]);
            float move = 0;  // along the gradient, towards the bright side
            if (stripes.dark[k] > 0 && stripes.dark[k] <= maxWidth)
                move -= std::min(kMaxStripeShift, table.shift(stripes.dark[k], angle));
            if (stripes.bright[k] > 0 && stripes.bright[k] <= maxWidth)
                move += std::min(kMaxStripeShift, table.shift(stripes.bright[k], angle));
            edges.points[k] += static_cast<double>(move) * edges.gradient[k].cast<double>();
        }
    });
}

}  // namespace

void correctThinStripes(EdgeMap& edges, const std::vector<float>& spread,
                        const LineImageDetectorParams& params)
{
    if (params.blurSigma > kMaxCorrectedBlur)
        return;
    // Isolated edges (for the blur's estimate) have no partner as far as a blur of 1 px
    // reaches; a blurrier picture needs a wider search.
    const float reach = maxStripeWidth(totalBlur(1, params));
    Stripes stripes = measureStripes(edges, reach);
    const double imageBlur = params.imageBlurSigma >= 0
                                     ? params.imageBlurSigma
                                     : estimateImageBlur(edges, spread, stripes, params);
    if (totalBlur(imageBlur, params) <= kMaxCorrectedBlur)
    {
        const float maxWidth = maxStripeWidth(totalBlur(imageBlur, params));
        if (maxWidth > reach)
            stripes = measureStripes(edges, maxWidth);
        correctStripes(edges, stripes, maxWidth, imageBlur, params);
    }
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
