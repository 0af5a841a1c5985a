// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_UNWARP_KERNELS_HPP
#define OPENCV_OMNIPARA_UNWARP_KERNELS_HPP

// Plain data shared by the unwarping code and its SIMD row kernels (unwarp_kernels.simd.hpp).
// No OpenCV types here: the kernels are compiled once per instruction set, and nothing inline
// that the other files use may be compiled with instructions that the CPU may lack.

#include <cstdint>

namespace cv {
namespace omnipara {
namespace detail {

/// The public UnwarpViews without their header (unwarp_view.cpp checks that they agree).
enum ViewKind
{
    kPerspective = 1,
    kCylindrical = 2,
    kLongLat = 3,
    kStereographic = 4
};

/// A view of the camera as the projection kernels take it (see unwarp.hpp for the formulas).
struct ViewGeometry
{
    int view = kPerspective;  ///< a ViewKind
    int width = 0;            ///< of the view
    /// The kernels in raw AVX-512 intrinsics may run where the CPU has them; false, only those
    /// in universal intrinsics (see useRawIntrinsics).
    bool rawIntrinsics = true;

    // The camera: K, the distortion (k1, k2, p1, p2) and xi of the unified model.
    double fx = 1, fy = 1, s = 0, cx = 0, cy = 0;
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0;
    bool distorted = false;
    double xi = 1;
    /// A ray whose angle to +z exceeds half the field of view, z < rho cosHalfFov, maps outside.
    double cosHalfFov = -1;

    /// Row-major newK^-1: VIEW_PERSPECTIVE's ray is newK^-1 (u, v, 1); the other views' angles
    /// (p, q) are its first two rows.
    double newKInv[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    /// Row-major R^-1: it takes the view's ray from the view frame to the camera frame. (R^T
    /// for an exact rotation; the inverse, as cv::omnidir takes it, for one rounded to single
    /// precision, where the two differ enough to move pixels near the mirror's back.)
    double Rinv[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

    /// VIEW_CYLINDRICAL and VIEW_LONGLAT take the cosine and sine of p = a u + (b v + c), and of
    /// q likewise, by the angle-addition formulas from these tables of cos(a u), sin(a u) for
    /// each column u (padded to a whole number of vectors), so that rows need no trigonometric
    /// function per pixel.
    const double *cosPu = nullptr, *sinPu = nullptr, *cosQu = nullptr, *sinQu = nullptr;
    const float *cosPuF = nullptr, *sinPuF = nullptr, *cosQuF = nullptr, *sinQuF = nullptr;
    /// The cos and sin of p's row term b v + c for each row v: a panorama turned about the
    /// mirror axis takes them per row and column block (see panoramaRowOf).
    const double *cosPv = nullptr, *sinPv = nullptr;
};

/// The source image as the remap kernels address it.
struct SourceLayout
{
    int width = 0, height = 0, channels = 1;
    bool rawIntrinsics = true;  ///< as ViewGeometry::rawIntrinsics
    /// The windows' kernels in AVX-512 VBMI may run (see useByteWindows); false, the tiles
    /// take their table entries.
    bool byteWindows = false;
    int step = 0;  ///< bytes from one row to the next
    /// The last column x0 whose neighbourhood the kernels load whole: they read 4 bytes
    /// (1 channel: two past the right neighbour) or 8 bytes (3 or 4: two bytes past the right
    /// neighbour for 3) from x0.
    int lastWholeX = -1;
};

/// A remap table entry's offset: >= 0, the byte offset of the top-left neighbour, whose
/// 2x2 neighbourhood lies inside the source (and can be loaded whole); kOutside, no neighbour
/// inside; otherwise some neighbours are inside and the entry is
/// kPartialBase - ((y0 + 1) (width + 1) + x0 + 1), see partialCode.
const int kOutside = -1;
const int kPartialBase = -2;

/// A remap table entry's weights: the fractions fx, fy (0 to 31, in 1/32 pixel, cv::remap's
/// rounding) as the bytes (32 - fx, fx, 32 - fy, fy) from the lowest, the weight pairs that the
/// kernels spread over their lanes as they are.
inline uint32_t weightWord(int fx, int fy)
{
    return static_cast<uint32_t>((32 - fx) | (fx << 8) | ((32 - fy) << 16) | (fy << 24));
}

/// On a CPU with AVX-512 VBMI (see useByteWindows) a table also keeps the view in tiles of
/// kColumns x kRows pixels, each whose 2x2 neighbourhoods all lie in one window of the source,
/// kWindowRows rows of kRowBytes bytes. Such a tile loads its window into two 64-byte registers
/// and picks its pixels' neighbourhoods out of them with byte permutes: it reads 3 bytes of
/// table a pixel (and its offset) where the entries take 8, and one load a window row where
/// the entries take two a pixel.
template <int columns, int rows, int windowRows, int rowBytes>
struct WindowTile
{
    static constexpr int kColumns = columns, kRows = rows, kPixels = columns * rows;
    static constexpr int kWindowRows = windowRows, kRowBytes = rowBytes;
    static_assert(windowRows * rowBytes == 128, "a window fills two 64-byte registers");

    /// Per pixel, row by row, the fractions fx | fy << 8 (0 to 31, as weightWord's).
    uint16_t fraction[kPixels];
    /// Per pixel, row by row, the window byte of its top-left neighbour's first channel:
    /// (y0 - window's top) kRowBytes + (x0 - window's left) channels.
    uint8_t index[kPixels];
    /// The byte offset of the window's top-left pixel (its rows start base + k step,
    /// k < kWindowRows); kOutside: the tile has none, and its band takes its table entries.
    int base;
};

/// Gray tables' windows: 8x8 pixels from 8 rows of 16 bytes.
using GrayWindowTile = WindowTile<8, 8, 8, 16>;
/// Those of 3 and 4 channels: 4x2 pixels from 4 rows of 32 bytes (10 and 8 pixels).
using ColorWindowTile = WindowTile<4, 2, 4, 32>;

/// A band of Tile::kRows rows of a table, n tiles of Tile::kColumns columns wide: their windows,
/// and their entries (offsets, weights), rows entryStride entries apart.
template <class Tile>
struct WindowBand
{
    const Tile* tiles = nullptr;
    const int* offsets = nullptr;
    const uint32_t* weights = nullptr;
    int n = 0;
    int entryStride = 0;
};

/// Every kernel works on rows padded to a multiple of this many elements.
const int kRowPadding = 64;

inline int paddedLength(int n) { return (n + kRowPadding - 1) / kRowPadding * kRowPadding; }

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_UNWARP_KERNELS_HPP
