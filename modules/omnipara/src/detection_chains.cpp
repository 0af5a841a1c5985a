// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// Stage 2 of detectLineImages: edge points linked into chains. Two 8-neighbours link when
// their gradients agree in direction (within 45 degrees: same side dark, same orientation);
// a chain grows from an end point (then from any point, both ways, for closed curves) to the
// neighbour that best continues its direction, so a junction ends the chain and its other
// branches start chains of their own. Chains are then cut where they turn by more than
// cornerAngle over a few pixels, the points of the turn dropped, and joined across short
// gaps where one chain's end faces another's.
#include <algorithm>
#include <cmath>

#include "detection_stages.hpp"

namespace cv {
namespace omnipara {
namespace detail {

namespace {

const int kNeighbourX[8] = {1, 1, 0, -1, -1, -1, 0, 1};
const int kNeighbourY[8] = {0, 1, 1, 1, 0, -1, -1, -1};
const float kLinkCosine = 0.7071f;  // gradients within 45 degrees

class ChainLinker
{
public:
    explicit ChainLinker(const EdgeMap& edges)
        : edges_(edges), visited_(edges.points.size(), 0)
    {
    }

    std::vector<std::vector<int>> link()
    {
        std::vector<std::vector<int>> chains;
        const int n = static_cast<int>(edges_.points.size());
        // End points first, so that open curves are traced from one end to the other.
        for (int pass = 0; pass < 2; ++pass)
            for (int i = 0; i < n; ++i)
            {
                if (visited_[i] || (pass == 0 && countLinks(i) != 1))
                    continue;
                const Eigen::Vector2f tangent(-edges_.gradient[i].y(), edges_.gradient[i].x());
                Eigen::Vector2f firstStep = tangent;
                std::vector<int> forward = trace(i, tangent, false, &firstStep);
                // The other way: away from the first step (any way if there was none).
                std::vector<int> backward =
                        forward.size() > 1 ? trace(i, -firstStep, true, nullptr, false)
                                           : trace(i, tangent, true, nullptr, true);
                std::vector<int> chain(backward.rbegin(), backward.rend());
                chain.insert(chain.end(), forward.begin(), forward.end());
                chains.push_back(std::move(chain));
            }
        return chains;
    }

private:
    bool linked(int i, int j) const
    {
        return edges_.gradient[i].dot(edges_.gradient[j]) > kLinkCosine;
    }

    int countLinks(int i) const
    {
        const Point p = edges_.pixels[i];
        int count = 0;
        for (int k = 0; k < 8; ++k)
        {
            const int j = edges_.index(p.y + kNeighbourY[k], p.x + kNeighbourX[k]);
            if (j >= 0 && linked(i, j))
                ++count;
        }
        return count;
    }

    /// Follows unvisited linked neighbours from `start`, marking them; returns the points in
    /// order, with start first unless skipStart (start already taken by the other direction).
    /// The first step goes closest to `direction` (either way along it if eitherWay) and is
    /// returned in firstStep.
    std::vector<int> trace(int start, Eigen::Vector2f direction, bool skipStart,
                           Eigen::Vector2f* firstStep, bool eitherWay = true)
    {
        std::vector<int> out;
        if (!skipStart)
        {
            visited_[start] = 1;
            out.push_back(start);
        }
        if (!skipStart)
            eitherWay = true;
        int current = start;
        bool first = true;
        for (;;)
        {
            const Point p = edges_.pixels[current];
            int best = -1;
            float bestScore = -2;
            for (int k = 0; k < 8; ++k)
            {
                const int j = edges_.index(p.y + kNeighbourY[k], p.x + kNeighbourX[k]);
                if (j < 0 || visited_[j] || !linked(current, j))
                    continue;
                Eigen::Vector2f step(static_cast<float>(kNeighbourX[k]),
                                     static_cast<float>(kNeighbourY[k]));
                step.normalize();
                float score = step.dot(direction);
                if (first && eitherWay)
                    score = std::abs(score);
                if (score > bestScore)
                {
                    bestScore = score;
                    best = j;
                }
            }
            // Never turn back by more than 90 degrees in one step.
            if (best < 0 || (!first && bestScore < 0))
                break;
            const Point q = edges_.pixels[best];
            Eigen::Vector2f step(static_cast<float>(q.x - p.x), static_cast<float>(q.y - p.y));
            direction = step.normalized();
            if (first && firstStep)
                *firstStep = direction;
            first = false;
            visited_[best] = 1;
            out.push_back(best);
            current = best;
        }
        return out;
    }

    const EdgeMap& edges_;
    std::vector<uchar> visited_;
};

/// Cuts a chain where it turns: the angle between the chords to the points `span` before and
/// `span` after exceeds the threshold. The turning points are dropped.
void splitAtCorners(const EdgeMap& edges, const std::vector<int>& chain, double cornerAngle,
                    int minLength, std::vector<std::vector<int>>& out)
{
    const int span = 4;
    const int n = static_cast<int>(chain.size());
    const double cosLimit = std::cos(cornerAngle * CV_PI / 180);
    std::vector<int> piece;
    auto flush = [&]() {
        if (static_cast<int>(piece.size()) >= minLength)
            out.push_back(piece);
        piece.clear();
    };
    for (int i = 0; i < n; ++i)
    {
        bool corner = false;
        if (i >= span && i + span < n)
        {
            const Eigen::Vector2d a = edges.points[chain[i]] - edges.points[chain[i - span]];
            const Eigen::Vector2d b = edges.points[chain[i + span]] - edges.points[chain[i]];
            const double norms = a.norm() * b.norm();
            corner = norms > 0 && a.dot(b) < cosLimit * norms;
        }
        if (corner)
            flush();
        else
            piece.push_back(chain[i]);
    }
    flush();
}

/// One end of a chain: its point, its outward tangent and its gradient.
struct ChainEnd
{
    Eigen::Vector2d p, t;
    Eigen::Vector2f g;
};

/// A possible bridge between two ends (2c: the start of chain c, 2c + 1: its end), with its
/// cost: lower is better.
using Bridge = std::pair<double, std::pair<int, int>>;

/// The two ends of every chain, 2c the start of chain c and 2c + 1 its end; the outward tangent
/// is taken over the last six points.
std::vector<ChainEnd> chainEnds(const EdgeMap& edges, const std::vector<std::vector<int>>& chains)
{
    const int n = static_cast<int>(chains.size());
    std::vector<ChainEnd> ends(2 * n);
    for (int c = 0; c < n; ++c)
    {
        const std::vector<int>& chain = chains[c];
        const int len = static_cast<int>(chain.size());
        const int k = std::min(6, len - 1);
        for (int side = 0; side < 2; ++side)
        {
            const int tip = side ? chain[len - 1] : chain[0];
            const int inner = side ? chain[len - 1 - k] : chain[k];
            ChainEnd& e = ends[2 * c + side];
            e.p = edges.points[tip];
            e.t = (edges.points[tip] - edges.points[inner]).normalized();
            e.g = edges.gradient[tip];
        }
    }
    return ends;
}

/// The bridges between ends of two chains that face each other across at most maxGap pixels
/// (see bridgeGaps), cheapest first; the ends are looked up in a grid of maxGap-sized cells
/// over the image of `imageSize`.
std::vector<Bridge> facingEnds(const std::vector<ChainEnd>& ends, int maxGap, Size imageSize)
{
    const int count = static_cast<int>(ends.size());
    const int cellsX = imageSize.width / maxGap + 1, cellsY = imageSize.height / maxGap + 1;
    std::vector<std::vector<int>> cells(cellsX * cellsY);
    auto cellOf = [&](const Eigen::Vector2d& p, int& cx, int& cy) {
        cx = std::min(std::max(static_cast<int>(p.x() / maxGap), 0), cellsX - 1);
        cy = std::min(std::max(static_cast<int>(p.y() / maxGap), 0), cellsY - 1);
    };
    for (int e = 0; e < count; ++e)
    {
        int cx, cy;
        cellOf(ends[e].p, cx, cy);
        cells[cy * cellsX + cx].push_back(e);
    }
    const double cosOpposite = std::cos(20 * CV_PI / 180);
    std::vector<Bridge> candidates;
    for (int a = 0; a < count; ++a)
    {
        const ChainEnd& ea = ends[a];
        int cx, cy;
        cellOf(ea.p, cx, cy);
        for (int y = std::max(0, cy - 1); y <= std::min(cellsY - 1, cy + 1); ++y)
            for (int x = std::max(0, cx - 1); x <= std::min(cellsX - 1, cx + 1); ++x)
                for (int b : cells[y * cellsX + x])
                {
                    if (b <= a || b / 2 == a / 2)
                        continue;
                    const ChainEnd& eb = ends[b];
                    const Eigen::Vector2d d = eb.p - ea.p;
                    const double dist = d.norm();
                    if (!(dist > 0) || dist > maxGap || d.dot(ea.t) <= 0 || d.dot(eb.t) >= 0 ||
                        -ea.t.dot(eb.t) < cosOpposite || ea.g.dot(eb.g) < 0.9f)
                        continue;
                    const double lateralA = std::abs(ea.t.x() * d.y() - ea.t.y() * d.x());
                    const double lateralB = std::abs(eb.t.x() * d.y() - eb.t.y() * d.x());
                    const double limit = 1 + 0.15 * dist;
                    if (lateralA > limit || lateralB > limit)
                        continue;
                    candidates.push_back({dist + 3 * (lateralA + lateralB), {a, b}});
                }
    }
    std::sort(candidates.begin(), candidates.end());
    return candidates;
}

/// The bridges taken, cheapest first, while both ends are free and the bridge closes no loop:
/// for each end the end it is linked to, or -1.
std::vector<int> chooseBridges(const std::vector<Bridge>& candidates, int chains)
{
    std::vector<int> link(2 * chains, -1), root(chains);
    for (int c = 0; c < chains; ++c)
        root[c] = c;
    auto find = [&](int c) {
        while (root[c] != c)
            c = root[c] = root[root[c]];
        return c;
    };
    for (const Bridge& candidate : candidates)
    {
        const int a = candidate.second.first, b = candidate.second.second;
        if (link[a] >= 0 || link[b] >= 0 || find(a / 2) == find(b / 2))
            continue;
        link[a] = b;
        link[b] = a;
        root[find(a / 2)] = find(b / 2);
    }
    return link;
}

/// The chains joined along their links, each run traced from a free end.
std::vector<std::vector<int>> joinLinked(const std::vector<std::vector<int>>& chains,
                                         const std::vector<int>& link)
{
    const int n = static_cast<int>(chains.size());
    std::vector<std::vector<int>> joined;
    std::vector<uchar> done(n, 0);
    for (int c = 0; c < n; ++c)
    {
        if (done[c] || (link[2 * c] >= 0 && link[2 * c + 1] >= 0))
            continue;  // start from a chain with a free end
        std::vector<int> out;
        int current = c;
        bool forward = link[2 * c] < 0;  // enter at the free end
        for (;;)
        {
            done[current] = 1;
            const std::vector<int>& chain = chains[current];
            if (forward)
                out.insert(out.end(), chain.begin(), chain.end());
            else
                out.insert(out.end(), chain.rbegin(), chain.rend());
            const int exit = 2 * current + (forward ? 1 : 0);
            const int next = link[exit];
            if (next < 0)
                break;
            current = next / 2;
            forward = next % 2 == 0;
        }
        joined.push_back(std::move(out));
    }
    return joined;
}

/// Joins chains whose ends face each other across at most maxGap pixels: each end's
/// outward tangent (over its last six points) points at the other end, the two tangents are
/// opposite within 20 degrees, the other end lies near the tangent line, and the gradients
/// agree (the same side dark: allowing either side joined the sides of crossing bars).
/// Closest pairs first; no chain is joined into a loop.
void bridgeGaps(const EdgeMap& edges, std::vector<std::vector<int>>& chains, int maxGap)
{
    const int n = static_cast<int>(chains.size());
    if (maxGap <= 0 || n < 2)
        return;
    const std::vector<ChainEnd> ends = chainEnds(edges, chains);
    const std::vector<Bridge> candidates = facingEnds(ends, maxGap, edges.index.size());
    chains = joinLinked(chains, chooseBridges(candidates, n));
}

}  // namespace

std::vector<std::vector<int>> linkChains(const EdgeMap& edges, const LineImageDetectorParams& params)
{
    std::vector<std::vector<int>> raw = ChainLinker(edges).link();
    std::vector<std::vector<int>> chains;
    for (const std::vector<int>& chain : raw)
        if (static_cast<int>(chain.size()) >= kMinPieceLength)
            splitAtCorners(edges, chain, params.cornerAngle, kMinPieceLength, chains);
    bridgeGaps(edges, chains, params.maxGap);
    return chains;
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
