// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// Stage 1 of detectLineImages: subpixel edge points. Canny (on the Sobel gradient of the
// smoothed image) picks the pixels; each moves along its gradient to the peak of the gradient
// magnitude, the vertex of the parabola through the magnitude at -1, 0 and +1 pixel along the
// gradient (bilinear samples). For an isolated step edge that peak is the edge (exactly, for a
// pixel that integrates the light over its square and an edge along a pixel axis).
//
// Thin stripes move those peaks apart: detection_stripes.cpp corrects them.
#include "detection_edges.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cv {
namespace omnipara {
namespace detail {

namespace {

/// The gradient magnitude at a real position, bilinear between the four pixels around it.
/// The caller keeps (x, y) at least one pixel inside the image.
float magnitudeAt(const Mat_<short>& dx, const Mat_<short>& dy, float x, float y)
{
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float tx = x - x0, ty = y - y0;
    auto mag = [&](int xx, int yy) {
        const float gx = dx(yy, xx), gy = dy(yy, xx);
        return std::sqrt(gx * gx + gy * gy);
    };
    return (1 - ty) * ((1 - tx) * mag(x0, y0) + tx * mag(x0 + 1, y0)) +
           ty * ((1 - tx) * mag(x0, y0 + 1) + tx * mag(x0 + 1, y0 + 1));
}

}  // namespace

void gradientAndEdges(const Mat& smoothed, const LineImageDetectorParams& params, Mat_<short>& dx,
                      Mat_<short>& dy, Mat_<uchar>& edges)
{
    Sobel(smoothed, dx, CV_16S, 1, 0, 3, 1, 0, BORDER_REPLICATE);
    Sobel(smoothed, dy, CV_16S, 0, 1, 3, 1, 0, BORDER_REPLICATE);
    Canny(dx, dy, edges, params.lowThreshold, params.highThreshold, true);
}

void peakPoints(const Mat_<short>& dx, const Mat_<short>& dy, const Mat_<uchar>& edges,
                const Mat_<uchar>& valid, int border, EdgeMap& out, std::vector<float>& spread)
{
    spread.clear();
    out.index = Mat_<int>(edges.size(), -1);
    for (int y = border; y < edges.rows - border; ++y)
    {
        const uchar* e = edges[y];
        const uchar* v = valid.empty() ? nullptr : valid[y];
        for (int x = border; x < edges.cols - border; ++x)
        {
            if (!e[x] || (v && !v[x]))
                continue;
            const float gx = dx(y, x), gy = dy(y, x);
            const float g = std::sqrt(gx * gx + gy * gy);
            if (!(g > 0))
                continue;
            const float ux = gx / g, uy = gy / g;
            const float before = magnitudeAt(dx, dy, x - ux, y - uy);
            const float after = magnitudeAt(dx, dy, x + ux, y + uy);
            const float curvature = before - 2 * g + after;
            float offset = 0;
            if (curvature < 0)
                offset = std::min(0.5f, std::max(-0.5f, 0.5f * (before - after) / curvature));
            out.index(y, x) = static_cast<int>(out.points.size());
            out.points.emplace_back(x + offset * ux, y + offset * uy);
            out.gradient.emplace_back(ux, uy);
            out.pixels.emplace_back(x, y);
            spread.push_back((before + after) / g);
        }
    }
}

EdgeMap detectEdges(const Mat& grey, const Mat& usable, const LineImageDetectorParams& params)
{
    EdgeMap out;
    out.grey = grey;
    // Into a buffer of its own: the grey image may be the caller's.
    Mat smoothed;
    if (params.blurSigma > 0)
        GaussianBlur(grey, smoothed, Size(), params.blurSigma, params.blurSigma,
                     BORDER_REPLICATE);
    else
        smoothed = grey;
    Mat_<short> dx, dy;
    Mat_<uchar> edges;
    gradientAndEdges(smoothed, params, dx, dy, edges);

    // The usable pixels less the margin: the border of the mask (and of the image) is an edge
    // of no line, and the subpixel step needs the neighbours.
    Mat_<uchar> valid;
    if (usable.empty())
        valid = Mat_<uchar>(grey.size(), uchar(255));
    else
        compare(usable, 0, valid, CMP_NE);
    if (params.maskMargin > 0)
        erode(valid, valid, getStructuringElement(MORPH_ELLIPSE,
                                                  Size(2 * params.maskMargin + 1,
                                                       2 * params.maskMargin + 1)),
              Point(-1, -1), 1, BORDER_CONSTANT, Scalar(0));
    const int border = std::max(2, params.maskMargin);
    std::vector<float> spread;
    peakPoints(dx, dy, edges, valid, border, out, spread);
    if (params.stripeCorrection)
        correctThinStripes(out, spread, params);
    return out;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
