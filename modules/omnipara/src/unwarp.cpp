// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// Unwarping: the maps of initUnwarpMaps, the view helpers, and the two Unwarpers, one applying
// a table made from maps, one computing each row's coordinates on the fly so that its view can
// turn every frame. The row kernels are in unwarp_kernels.simd.hpp.
#include "precomp.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "unwarp_view.hpp"

namespace cv {
namespace omnipara {

using detail::paddedLength;

namespace {

/// The output is unwarped in tiles of kTileRows x kTileColumns pixels (kTileColumns a multiple
/// of kRowPadding): neighbouring output rows read neighbouring source pixels, which a tile keeps
/// in the first-level cache.
const int kTileRows = 16, kTileColumns = 256;
static_assert(kTileRows % detail::GrayWindowTile::kRows == 0 &&
                      kTileColumns % detail::GrayWindowTile::kColumns == 0 &&
                      kTileRows % detail::ColorWindowTile::kRows == 0 &&
                      kTileColumns % detail::ColorWindowTile::kColumns == 0,
              "a tile's bands of windows fill it");

/// Rows of work per stripe of parallel_for_: enough to pay for the buffers of a stripe.
double stripesFor(int rows) { return std::max(1, rows / 16); }

void checkSource(Size srcSize, int srcType, const char* caller)
{
    if (srcType != CV_8UC1 && srcType != CV_8UC3 && srcType != CV_8UC4)
        CV_Error(Error::StsUnsupportedFormat,
                 cv::format("%s: source images must be CV_8UC1, CV_8UC3 or CV_8UC4, got %s",
                            caller, typeToString(srcType).c_str()));
    // Table offsets are 32-bit: rows and columns below 32768, the image below 2 GiB.
    if (srcSize.width < 1 || srcSize.height < 1 || srcSize.width > 32767 ||
        srcSize.height > 32767 ||
        static_cast<double>(srcSize.width) * CV_MAT_CN(srcType) * srcSize.height >= 2147483647.0)
        CV_Error(Error::StsBadSize, cv::format("%s: the source size must have sides in [1, 32767] "
                                               "and fewer than 2^31 bytes, got %dx%d",
                                               caller, srcSize.width, srcSize.height));
}

detail::SourceLayout layoutOf(Size size, int type, size_t step, bool rawIntrinsics)
{
    detail::SourceLayout L;
    L.rawIntrinsics = rawIntrinsics;
    L.width = size.width;
    L.height = size.height;
    L.channels = CV_MAT_CN(type);
    L.step = static_cast<int>(step);
    // The kernels read 8 bytes from x0 (3 or 4 channels) or 4 (1 channel).
    L.lastWholeX = size.width - (L.channels == 1 ? 4 : L.channels == 3 ? 3 : 2);
    return L;
}

/// The source of apply() as a Mat of the expected size and type, and the output allocated; a
/// source that shares memory with the output is copied first.
Mat readSource(InputArray src, Size srcSize, int srcType, OutputArray dst, Size dstSize, Mat& d)
{
    Mat s = src.getMat();
    if (s.size() != srcSize || s.type() != srcType)
        CV_Error(Error::StsBadArg,
                 cv::format("Unwarper::apply: expected a %dx%d %s image, got %dx%d %s",
                            srcSize.width, srcSize.height, typeToString(srcType).c_str(),
                            s.cols, s.rows, typeToString(s.type()).c_str()));
    if (static_cast<double>(s.step[0]) * s.rows >= 2147483647.0)
        CV_Error(Error::StsBadSize, "Unwarper::apply: the source's rows span 2 GiB or more");
    const uchar* begin = s.datastart;
    const uchar* end = s.dataend;
    dst.create(dstSize, srcType);
    d = dst.getMat();
    if (d.datastart < end && begin < d.dataend)
        s = s.clone();
    return s;
}

/// The table entry of integer coordinates and a fraction index (the CV_16SC2 maps).
inline int entryOffset(int x0, int y0, const detail::SourceLayout& L)
{
    if (x0 >= 0 && x0 <= L.lastWholeX && y0 >= 0 && y0 <= L.height - 2)
        return y0 * L.step + x0 * L.channels;
    if (x0 >= -1 && x0 <= L.width - 1 && y0 >= -1 && y0 <= L.height - 1)
        return detail::kPartialBase - ((y0 + 1) * (L.width + 1) + x0 + 1);
    return detail::kOutside;
}

/// The window of a table's tile (see detail::WindowTile) whose entries start at `offsets` and
/// `weights`, rows `stride` entries apart; false where a neighbourhood lies outside the source
/// or outside one window.
template <class Tile>
bool windowOf(const int* offsets, const uint32_t* weights, int stride,
              const detail::SourceLayout& L, Tile& tile)
{
    const int cn = L.channels;
    int left = INT_MAX, right = INT_MIN, top = INT_MAX, bottom = INT_MIN;
    for (int k = 0; k < Tile::kRows; ++k)
        for (int j = 0; j < Tile::kColumns; ++j)
        {
            const int offset = offsets[k * stride + j];
            if (offset < 0)
                return false;
            const int y = offset / L.step, x = offset % L.step / cn;
            left = std::min(left, x), right = std::max(right, x);
            top = std::min(top, y), bottom = std::max(bottom, y);
        }
    // The neighbourhoods reach one row and column further; the window's rows are read whole.
    if ((right - left + 2) * cn > Tile::kRowBytes || bottom - top + 2 > Tile::kWindowRows ||
        left * cn + Tile::kRowBytes > L.width * cn || top + Tile::kWindowRows > L.height)
        return false;
    tile.base = top * L.step + left * cn;
    for (int k = 0; k < Tile::kRows; ++k)
        for (int j = 0; j < Tile::kColumns; ++j)
        {
            const int offset = offsets[k * stride + j] - tile.base;
            const uint32_t word = weights[k * stride + j];
            const int p = k * Tile::kColumns + j;
            tile.index[p] =
                    static_cast<uint8_t>(offset / L.step * Tile::kRowBytes + offset % L.step);
            tile.fraction[p] = static_cast<uint16_t>(((word >> 8) & 0xff) | (word >> 24) << 8);
        }
    return true;
}

/// Applies a table of offsets and weight words stored tile by tile in the order apply() reads
/// them: the tiles of kTileRows rows one after the other, in each its column blocks of
/// kTileColumns, in each block its rows (kTileColumns entries each, the last block's padded).
/// Read row by row instead, each tile's block would read kTileRows short runs of the table far
/// apart, which the hardware prefetchers do not follow. Where useByteWindows, a table also
/// holds the windows of its tiles (detail::WindowTile: detail::GrayWindowTile for gray
/// sources, detail::ColorWindowTile for the others), which apply() reads instead of the
/// entries wherever a tile has one.
class TableUnwarper CV_FINAL : public Unwarper
{
public:
    TableUnwarper(InputArray map1, InputArray map2, Size srcSize, int srcType)
        : srcSize_(srcSize), srcType_(srcType)
    {
        checkSource(srcSize, srcType, "Unwarper::create");
        const Mat m1 = map1.getMat(), m2 = map2.getMat();
        if (m1.empty())
            CV_Error(Error::StsBadArg, "Unwarper::create: map1 is empty");
        if (m1.dims != 2)
            CV_Error(Error::StsBadSize, "Unwarper::create: maps must be 2D");
        detail::checkViewSize(m1.size(), "Unwarper::create", "map1");
        dstSize_ = m1.size();
        const int t1 = m1.type();
        const bool floatPair = t1 == CV_32FC1, floatXY = t1 == CV_32FC2, fixed = t1 == CV_16SC2;
        if (!floatPair && !floatXY && !fixed)
            CV_Error(Error::StsUnsupportedFormat,
                     cv::format("Unwarper::create: map1 must be CV_32FC1, CV_32FC2 or CV_16SC2, "
                                "got %s", typeToString(t1).c_str()));
        if (floatPair && (m2.type() != CV_32FC1 || m2.size() != m1.size()))
            CV_Error(Error::StsBadArg, "Unwarper::create: a CV_32FC1 map1 needs a CV_32FC1 map2 "
                                       "of the same size");
        if (floatXY && !m2.empty())
            CV_Error(Error::StsBadArg, "Unwarper::create: a CV_32FC2 map1 takes an empty map2");
        if (fixed && !m2.empty() &&
            ((m2.type() != CV_16UC1 && m2.type() != CV_16SC1) || m2.size() != m1.size()))
            CV_Error(Error::StsBadArg, "Unwarper::create: a CV_16SC2 map1 takes an empty map2 or "
                                       "a CV_16UC1 one of the same size");

        // Offsets for continuous sources; apply() copies the others.
        const detail::SourceLayout L =
                layoutOf(srcSize, srcType, srcSize.width * CV_MAT_CN(srcType), rawIntrinsics_);
        blocks_ = (dstSize_.width + kTileColumns - 1) / kTileColumns;
        const int tiles = (dstSize_.height + kTileRows - 1) / kTileRows;
        offsets_.assign(static_cast<size_t>(tiles) * blocks_ * kTileRows * kTileColumns,
                        detail::kOutside);
        weights_.assign(offsets_.size(), detail::weightWord(0, 0));
        const int rowLength = paddedLength(dstSize_.width);
        parallel_for_(Range(0, dstSize_.height), [&](const Range& rows) {
            std::vector<float> x(rowLength, -1.f), y(rowLength, -1.f);
            for (int r = rows.start; r < rows.end; ++r)
            {
                if (fixed)
                {
                    const short* xy = m1.ptr<short>(r);
                    const ushort* f = m2.empty() ? nullptr : m2.ptr<ushort>(r);
                    for (int u = 0; u < dstSize_.width; ++u)
                    {
                        const size_t at = entry(r, u);
                        offsets_[at] = entryOffset(xy[2 * u], xy[2 * u + 1], L);
                        const int index = f ? f[u] & (INTER_TAB_SIZE2 - 1) : 0;
                        weights_[at] = detail::weightWord(index & 31, index >> 5);
                    }
                    continue;
                }
                if (floatPair)
                {
                    std::copy_n(m1.ptr<float>(r), dstSize_.width, x.begin());
                    std::copy_n(m2.ptr<float>(r), dstSize_.width, y.begin());
                }
                else
                {
                    const float* xy = m1.ptr<float>(r);
                    for (int u = 0; u < dstSize_.width; ++u)
                        x[u] = xy[2 * u], y[u] = xy[2 * u + 1];
                }
                // Block by block (encodeRow writes whole vectors, within a block's padding).
                for (int u = 0; u < dstSize_.width; u += kTileColumns)
                {
                    const size_t at = entry(r, u);
                    detail::encodeRow(x.data() + u, y.data() + u,
                                      std::min(kTileColumns, dstSize_.width - u), L,
                                      &offsets_[at], &weights_[at]);
                }
            }
        }, stripesFor(dstSize_.height));
        if (detail::useByteWindows())
        {
            if (L.channels == 1)
                buildWindows(L, grayWindows_);
            else
                buildWindows(L, colorWindows_);
        }
    }

    void apply(InputArray src, OutputArray dst) const CV_OVERRIDE
    {
        Mat d;
        Mat s = readSource(src, srcSize_, srcType_, dst, dstSize_, d);
        if (!s.isContinuous())
            s = s.clone();
        detail::SourceLayout L = layoutOf(srcSize_, srcType_, s.step[0], rawIntrinsics_);
        L.byteWindows = !grayWindows_.empty() || !colorWindows_.empty();
        const int tiles = (dstSize_.height + kTileRows - 1) / kTileRows;
        parallel_for_(Range(0, tiles), [&](const Range& range) {
            for (int tile = range.start; tile < range.end; ++tile)
            {
                const int rowEnd = std::min(dstSize_.height, (tile + 1) * kTileRows);
                for (int u = 0; u < dstSize_.width; u += kTileColumns)
                {
                    const int n = std::min(kTileColumns, dstSize_.width - u);
                    int r = tile * kTileRows;
                    if (!grayWindows_.empty())
                        r = applyBands(grayWindows_, s.data, L, r, rowEnd, u, n, d);
                    else if (!colorWindows_.empty())
                        r = applyBands(colorWindows_, s.data, L, r, rowEnd, u, n, d);
                    for (; r < rowEnd; ++r)
                    {
                        const size_t at = entry(r, u);
                        // The same row of the next column block, read after this block.
                        const int nAhead = std::max(0, std::min(kTileColumns, dstSize_.width - u - kTileColumns));
                        detail::remapRow8u(s.data, L, &offsets_[at], &weights_[at], n,
                                           d.ptr(r) + static_cast<size_t>(u) * L.channels,
                                           nAhead > 0 ? &offsets_[at + kTileRows * kTileColumns] : nullptr,
                                           nAhead);
                    }
                }
            }
        });
    }

    void setRotation(InputArray) CV_OVERRIDE
    {
        CV_Error(Error::StsNotImplemented, "Unwarper::setRotation: an Unwarper made from maps has "
                                           "no camera to turn; make it with createView");
    }

    Size dstSize() const CV_OVERRIDE { return dstSize_; }
    Size srcSize() const CV_OVERRIDE { return srcSize_; }
    int srcType() const CV_OVERRIDE { return srcType_; }

private:
    /// Where the entry of output pixel (u, r) is.
    size_t entry(int r, int u) const
    {
        const int tile = r / kTileRows, block = u / kTileColumns;
        return ((static_cast<size_t>(tile) * blocks_ + block) * kTileRows + r % kTileRows) * kTileColumns +
               u % kTileColumns;
    }

    /// Where the window of the tile of output pixels from (u, r) is (r and u multiples of the
    /// Tile's rows and columns): a tile's bands one after the other, in each its windows in
    /// order.
    template <class Tile>
    size_t window(int r, int u) const
    {
        const int tile = r / kTileRows, block = u / kTileColumns;
        const int bands = kTileRows / Tile::kRows, bandWindows = kTileColumns / Tile::kColumns;
        const int band = r % kTileRows / Tile::kRows;
        return ((static_cast<size_t>(tile) * blocks_ + block) * bands + band) * bandWindows +
               u % kTileColumns / Tile::kColumns;
    }

    /// The bands of Tile::kRows rows from r to at most rowEnd of the column block from u, n
    /// columns wide: a band whose every tile has a window by the windows, and the columns
    /// right of its last whole tile by their entries; any other band by its entries, as apply()
    /// takes rows. Returns the first row that they leave.
    template <class Tile>
    int applyBands(const std::vector<Tile>& windows, const uchar* src,
                   const detail::SourceLayout& L, int r, int rowEnd, int u, int n, Mat& d) const
    {
        const int tiles = n / Tile::kColumns, whole = tiles * Tile::kColumns;
        const int next = u + kTileColumns;  // the next column block, read after this one
        const int nAhead = std::max(0, std::min(kTileColumns, dstSize_.width - next));
        for (; r + Tile::kRows <= rowEnd; r += Tile::kRows)
        {
            const size_t at = entry(r, u), first = window<Tile>(r, u);
            int k = 0, rest = 0;  // the rows, and the columns from which they take their entries
            if (bandHasWindows_[first / (kTileColumns / Tile::kColumns)])
            {
                detail::WindowBand<Tile> band;
                band.tiles = &windows[first];
                band.offsets = &offsets_[at];
                band.weights = &weights_[at];
                band.n = tiles;
                band.entryStride = kTileColumns;
                detail::remapWindowBand8u(src, L, band, d.ptr(r) + u * L.channels, d.step[0]);
                rest = whole;
            }
            // Whole rows prefetch the same row of the next column block, as apply()'s.
            const int ahead = rest == 0 ? nAhead : 0;
            for (; rest < n && k < Tile::kRows; ++k)
            {
                const size_t row = at + k * kTileColumns + rest;
                detail::remapRow8u(src, L, &offsets_[row], &weights_[row], n - rest,
                                   d.ptr(r + k) + (u + rest) * L.channels,
                                   ahead > 0 ? &offsets_[entry(r + k, next)] : nullptr, ahead);
            }
        }
        return r;
    }

    /// The windows of every tile of pixels inside the view; kOutside where a tile has none.
    template <class Tile>
    void buildWindows(const detail::SourceLayout& L, std::vector<Tile>& windows)
    {
        const int tiles = (dstSize_.height + kTileRows - 1) / kTileRows;
        windows.resize(static_cast<size_t>(tiles) * blocks_ * (kTileRows / Tile::kRows) *
                       (kTileColumns / Tile::kColumns));
        parallel_for_(Range(0, tiles), [&](const Range& range) {
            const int rowEnd = std::min(range.end * kTileRows, dstSize_.height);
            for (int r = range.start * kTileRows; r < rowEnd; r += Tile::kRows)
                for (int u = 0; u < dstSize_.width; u += Tile::kColumns)
                {
                    Tile& w = windows[window<Tile>(r, u)];
                    const size_t at = entry(r, u);
                    if (r + Tile::kRows > dstSize_.height || u + Tile::kColumns > dstSize_.width ||
                        !windowOf(&offsets_[at], &weights_[at], kTileColumns, L, w))
                        w.base = detail::kOutside;
                }
        });
        // A band whose every tile has a window takes them; one with a tile without takes its
        // entries: windows beside tiles without would leave short runs of entries between
        // them, read besides the windows.
        const int bandWindows = kTileColumns / Tile::kColumns;
        bandHasWindows_.assign(windows.size() / bandWindows, 0);
        for (int r = 0; r + Tile::kRows <= dstSize_.height; r += Tile::kRows)
            for (int u = 0; u < dstSize_.width; u += kTileColumns)
            {
                const int tiles = std::min(kTileColumns, dstSize_.width - u) / Tile::kColumns;
                const size_t first = window<Tile>(r, u);
                bool all = true;
                for (int t = 0; t < tiles; ++t)
                    all = all && windows[first + t].base != detail::kOutside;
                bandHasWindows_[first / bandWindows] = all;
            }
    }

    Size dstSize_, srcSize_;
    int srcType_;
    bool rawIntrinsics_ = detail::useRawIntrinsics();
    int blocks_ = 0;  ///< column blocks of a row
    std::vector<int> offsets_;
    std::vector<uint32_t> weights_;
    /// Where useByteWindows, the windows of a gray table or of another, at window(r, u); the
    /// others empty.
    std::vector<detail::GrayWindowTile> grayWindows_;
    std::vector<detail::ColorWindowTile> colorWindows_;
    /// Per band of those, window(r, u) / (its windows): whether apply() takes its windows.
    std::vector<uint8_t> bandHasWindows_;
};

/// A view whose rows are projected, encoded and interpolated on the fly: no table to read or
/// to rebuild when the view turns.
class ViewUnwarper CV_FINAL : public Unwarper
{
public:
    ViewUnwarper(InputArray K, InputArray D, double xi, int view, InputArray newK, Size size,
                 Size srcSize, int srcType, double fieldOfView)
        : camera_(K, D, xi, newK, size, view, fieldOfView, "Unwarper::createView"),
          srcSize_(srcSize), srcType_(srcType)
    {
        checkSource(srcSize, srcType, "Unwarper::createView");
    }

    void apply(InputArray src, OutputArray dst) const CV_OVERRIDE
    {
        const Size size = camera_.size();
        Mat d;
        const Mat s = readSource(src, srcSize_, srcType_, dst, size, d);
        const detail::ViewGeometry& g = camera_.geometry();
        const detail::SourceLayout L = layoutOf(srcSize_, srcType_, s.step[0], g.rawIntrinsics);
        // Tiles, as TableUnwarper's, each row of a tile projected, encoded and interpolated.
        // The entries of the tile's next column block are computed one block ahead, so that
        // its source can be prefetched while this one is interpolated (as TableUnwarper's).
        const int tiles = (size.height + kTileRows - 1) / kTileRows;
        parallel_for_(Range(0, tiles), [&](const Range& range) {
            const int n = paddedLength(kTileColumns);
            std::vector<float> coordinates(2 * n, -1.f);
            std::vector<int> offsets(2 * kTileRows * n);
            std::vector<uint32_t> weights(offsets.size());
            // Block b's entries of the tile's row k are at slot(b % 2, k).
            auto slot = [&](int parity, int k) { return (parity * kTileRows + k) * n; };
            float *x = coordinates.data(), *y = x + n;  // scratch of the kernels
            for (int tile = range.start; tile < range.end; ++tile)
            {
                const int rowStart = tile * kTileRows;
                const int rowEnd = std::min(size.height, rowStart + kTileRows);
                for (int r = rowStart; r < rowEnd; ++r)
                {
                    const int at = slot(0, r - rowStart);
                    detail::viewEntriesRow(g, r, 0, std::min(kTileColumns, size.width), L, x, y,
                                           &offsets[at], &weights[at]);
                }
                for (int b = 0, u = 0; u < size.width; ++b, u += kTileColumns)
                {
                    const int count = std::min(kTileColumns, size.width - u);
                    const int next = u + kTileColumns;
                    const int nextCount = next < size.width ? std::min(kTileColumns, size.width - next) : 0;
                    for (int r = rowStart; r < rowEnd; ++r)
                    {
                        const int here = slot(b % 2, r - rowStart), ahead = slot((b + 1) % 2, r - rowStart);
                        if (nextCount > 0)
                            detail::viewEntriesRow(g, r, next, nextCount, L, x, y,
                                                   &offsets[ahead], &weights[ahead]);
                        detail::remapRow8u(s.data, L, &offsets[here], &weights[here], count,
                                           d.ptr(r) + static_cast<size_t>(u) * L.channels,
                                           &offsets[ahead], nextCount);
                    }
                }
            }
        });
    }

    void setRotation(InputArray R) CV_OVERRIDE
    {
        camera_.setRotation(detail::readRotation(R, "Unwarper::setRotation"));
    }

    Size dstSize() const CV_OVERRIDE { return camera_.size(); }
    Size srcSize() const CV_OVERRIDE { return srcSize_; }
    int srcType() const CV_OVERRIDE { return srcType_; }

private:
    detail::ViewCamera camera_;
    Size srcSize_;
    int srcType_;
};

}  // namespace

void initUnwarpMaps(InputArray K, InputArray D, double xi, InputArray R, InputArray newK,
                    Size size, int m1type, OutputArray map1, OutputArray map2, int view,
                    double fieldOfView)
{
    const char* caller = "initUnwarpMaps";
    if (m1type != CV_32FC1 && m1type != CV_32FC2 && m1type != CV_16SC2)
        CV_Error(Error::StsUnsupportedFormat,
                 cv::format("%s: m1type must be CV_32FC1, CV_32FC2 or CV_16SC2, got %s", caller,
                            typeToString(m1type).c_str()));
    // The maps are allocated whole: a size that is absurd for them is refused first.
    detail::checkViewSize(size, caller, "the maps' size", detail::kMaxMapPixels);
    detail::ViewCamera camera(K, D, xi, newK, size, view, fieldOfView, caller);
    camera.setRotation(detail::readRotation(R, caller));

    map1.create(size, m1type);
    if (m1type == CV_32FC2)
        map2.release();
    else
        map2.create(size, m1type == CV_32FC1 ? CV_32FC1 : CV_16UC1);
    Mat m1 = map1.getMat(), m2 = m1type == CV_32FC2 ? Mat() : map2.getMat();
    const detail::ViewGeometry& g = camera.geometry();
    parallel_for_(Range(0, size.height), [&](const Range& rows) {
        const int n = paddedLength(size.width);
        // Computed in double precision throughout; CV_32FC1 rows are stored straight into the
        // maps (one pass over their memory), the others through a row buffer.
        AutoBuffer<double> coordinates(m1type == CV_16SC2 ? 2 * n : 0);
        AutoBuffer<float> coordinatesF(m1type == CV_32FC2 ? 2 * n : 0);
        for (int r = rows.start; r < rows.end; ++r)
        {
            if (m1type == CV_32FC1)
            {
                detail::projectViewRow64to32(g, r, 0, size.width, m1.ptr<float>(r), m2.ptr<float>(r));
            }
            else if (m1type == CV_32FC2)
            {
                const float* x = coordinatesF.data();
                const float* y = coordinatesF.data() + n;
                detail::projectViewRow64to32(g, r, 0, size.width, coordinatesF.data(),
                                             coordinatesF.data() + n);
                float* mxy = m1.ptr<float>(r);
                for (int u = 0; u < size.width; ++u)
                    mxy[2 * u] = x[u], mxy[2 * u + 1] = y[u];
            }
            else
            {
                const double* x = coordinates.data();
                const double* y = coordinates.data() + n;
                detail::projectViewRow64(g, r, 0, size.width, coordinates.data(),
                                         coordinates.data() + n);
                detail::fixedPointRow(x, y, size.width, m1.ptr<short>(r), m2.ptr<uint16_t>(r));
            }
        }
    }, stripesFor(size.height));
}

Matx33d perspectiveViewMatrix(Size size, double horizontalFov)
{
    detail::checkViewSize(size, "perspectiveViewMatrix", "the size");
    if (!(horizontalFov > 0 && horizontalFov < 180))
        CV_Error(Error::StsOutOfRange, cv::format("perspectiveViewMatrix: horizontalFov must be "
                                                  "in (0, 180) degrees, got %g", horizontalFov));
    const double f = 0.5 * size.width / std::tan(horizontalFov * CV_PI / 360);
    return Matx33d(f, 0, 0.5 * (size.width - 1), 0, f, 0.5 * (size.height - 1), 0, 0, 1);
}

Matx33d panoramaViewMatrix(Size size, double minElevation, double maxElevation)
{
    detail::checkViewSize(size, "panoramaViewMatrix", "the size");
    if (size.height < 2)
        CV_Error(Error::StsBadSize, cv::format("panoramaViewMatrix: the size must be at least 1x2, "
                                               "got %dx%d", size.width, size.height));
    if (!(minElevation > -90 && maxElevation < 90 && minElevation < maxElevation))
        CV_Error(Error::StsOutOfRange,
                 cv::format("panoramaViewMatrix: need -90 < minElevation < maxElevation < 90 "
                            "degrees, got %g and %g", minElevation, maxElevation));
    const double tanMax = std::tan(maxElevation * CV_PI / 180);
    const double tanMin = std::tan(minElevation * CV_PI / 180);
    // Row v looks at q = (v - cy) / fy = -tan(elevation): elevation is positive towards -z.
    const double fy = (size.height - 1) / (tanMax - tanMin);
    return Matx33d(size.width / (2 * CV_PI), 0, 0.5 * size.width, 0, fy, fy * tanMax, 0, 0, 1);
}

Matx33d longLatViewMatrix(Size size, double minElevation, double maxElevation)
{
    detail::checkViewSize(size, "longLatViewMatrix", "the size");
    if (size.height < 2)
        CV_Error(Error::StsBadSize, cv::format("longLatViewMatrix: the size must be at least 1x2, "
                                               "got %dx%d", size.width, size.height));
    if (!(minElevation >= -90 && maxElevation <= 90 && minElevation < maxElevation))
        CV_Error(Error::StsOutOfRange,
                 cv::format("longLatViewMatrix: need -90 <= minElevation < maxElevation <= 90 "
                            "degrees, got %g and %g", minElevation, maxElevation));
    // newK^-1 (u, v, 1) = (p, q, 1): p = pi/2 - elevation(v) down the rows, q = -azimuth(u)
    // along the columns (the view's axes are swapped against the panorama's).
    const double w = size.width;
    const double radPerRow = (maxElevation - minElevation) * CV_PI / 180 / (size.height - 1);
    const double p0 = CV_PI / 2 - maxElevation * CV_PI / 180;  // p of the top row
    return Matx33d(0, -w / (2 * CV_PI), w / 2, 1 / radPerRow, 0, -p0 / radPerRow, 0, 0, 1);
}

Matx33d longLatViewRotation(double yaw)
{
    if (!std::isfinite(yaw))
        CV_Error(Error::StsOutOfRange, "longLatViewRotation: yaw must be finite");
    // The view's x, y, z axes on the scene frame's +z, -x, -y: VIEW_LONGLAT's ray
    // (-cos p, -sin p cos q, sin p sin q) becomes (sin p cos q, -sin p sin q, -cos p), the
    // direction of elevation pi/2 - p and azimuth -q.
    const Matx33d poleOnTheAxis(0, 0, 1, -1, 0, 0, 0, -1, 0);
    return poleOnTheAxis * viewRotation(yaw, 0, 0);
}

Matx33d viewRotation(double yaw, double pitch, double roll)
{
    auto rz = [](double degrees) {
        const double c = std::cos(degrees * CV_PI / 180), s = std::sin(degrees * CV_PI / 180);
        return Matx33d(c, -s, 0, s, c, 0, 0, 0, 1);
    };
    const double c = std::cos(pitch * CV_PI / 180), s = std::sin(pitch * CV_PI / 180);
    const Matx33d rx(1, 0, 0, 0, c, -s, 0, s, c);
    return (rz(yaw) * rx * rz(roll)).t();
}

Unwarper::~Unwarper() {}

Ptr<Unwarper> Unwarper::create(InputArray map1, InputArray map2, Size srcSize, int srcType)
{
    return makePtr<TableUnwarper>(map1, map2, srcSize, srcType);
}

Ptr<Unwarper> Unwarper::createView(InputArray K, InputArray D, double xi, int view,
                                   InputArray newK, Size size, Size srcSize, int srcType,
                                   double fieldOfView)
{
    return makePtr<ViewUnwarper>(K, D, xi, view, newK, size, srcSize, srcType, fieldOfView);
}

}  // namespace omnipara
}  // namespace cv
