// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// The row kernels of the unwarping, in OpenCV's universal intrinsics, compiled once per
// instruction set (see simd_dispatch.hpp): the projection of a row of view pixels to source
// coordinates, their encoding as remap table entries, and the bilinear interpolation of 8-bit
// images from such entries. No include guard: the dispatcher includes this file once per
// mode with CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "opencv2/core/hal/intrin.hpp"
#include "simd_dispatch.hpp"
#include "unwarp_kernels.hpp"

namespace cv {
namespace omnipara {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/// Source coordinates (x[k], y[k]) of the view pixels (u0 + k, row), k < n; (-1, -1) where the
/// ray does not project or leaves the field of view. u0 is a multiple of kRowPadding, and x and
/// y hold paddedLength(n) values.
void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y);
/// The same in single precision, for the views computed on the fly.
void projectViewRow32(const ViewGeometry& g, int row, int u0, int n, float* x, float* y);

/// The CV_16SC2 and CV_16UC1 maps of the coordinates, as cv::convertMaps makes them: the
/// coordinates rounded to 1/32 pixel, their integer parts (saturated) and the fraction index
/// fy * 32 + fx. x and y hold paddedLength(n) values; xy receives 2n and fractions n.
void fixedPointRow(const double* x, const double* y, int n, short* xy, uint16_t* fractions);

/// The remap table entries (offset, fraction index fy * 32 + fx) of the coordinates: cv::remap's
/// rounding to 1/32 pixel. All arrays hold paddedLength(n) values.
void encodeRow(const float* x, const float* y, int n, const SourceLayout& src, int* offsets,
               uint16_t* fractions);

/// Bilinear interpolation of an 8-bit image with src.channels channels (1, 3 or 4) at n table
/// entries, zero outside: dst receives n pixels.
void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint16_t* fractions, int n, uint8_t* dst);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

namespace {

template <typename T> struct Wide;
template <> struct Wide<float>
{
    using V = v_float32;
    static V all(double x) { return vx_setall_f32(static_cast<float>(x)); }
};
template <> struct Wide<double>
{
    using V = v_float64;
    static V all(double x) { return vx_setall_f64(x); }
};

template <typename T>
inline void trigTables(const ViewGeometry& g, const T*& cosPu, const T*& sinPu, const T*& cosQu,
                       const T*& sinQu);
template <>
inline void trigTables<double>(const ViewGeometry& g, const double*& cosPu, const double*& sinPu,
                               const double*& cosQu, const double*& sinQu)
{
    cosPu = g.cosPu, sinPu = g.sinPu, cosQu = g.cosQu, sinQu = g.sinQu;
}
template <>
inline void trigTables<float>(const ViewGeometry& g, const float*& cosPu, const float*& sinPu,
                              const float*& cosQu, const float*& sinQu)
{
    cosPu = g.cosPuF, sinPu = g.sinPuF, cosQu = g.cosQuF, sinQu = g.sinQuF;
}

/// The camera's constants, broadcast once per row: the stores of the projected rows could
/// alias a ViewGeometry, so the compiler would otherwise load and broadcast them per vector.
template <typename T>
struct CameraConstants
{
    using W = Wide<T>;
    using V = typename W::V;
    V zero, one, two, minusOne, xi, xi2, cosHalfFov, tiny, fx, fy, s, cx, cy, k1, k2, p1, p2;
    bool distorted;

    explicit CameraConstants(const ViewGeometry& g)
        : zero(W::all(0)), one(W::all(1)), two(W::all(2)), minusOne(W::all(-1)), xi(W::all(g.xi)),
          xi2(W::all(g.xi * g.xi)), cosHalfFov(W::all(g.cosHalfFov)),
          tiny(W::all(sizeof(T) == 4 ? 1e-6 : 1e-12)), fx(W::all(g.fx)), fy(W::all(g.fy)),
          s(W::all(g.s)), cx(W::all(g.cx)), cy(W::all(g.cy)), k1(W::all(g.k1)), k2(W::all(g.k2)),
          p1(W::all(g.p1)), p2(W::all(g.p2)), distorted(g.distorted)
    {
    }
};

/// The unified projection of cv::omnidir of the camera-frame rays (X, Y, Z), see unwarp.hpp.
template <typename T, typename V>
inline void projectRays(const CameraConstants<T>& c, const V& X, const V& Y, const V& Z, T* xOut,
                        T* yOut)
{
    const V r2 = v_fma(X, X, Y * Y);
    const V rho = v_sqrt(v_fma(Z, Z, r2));
    // z + xi rho cancels for rays behind the mirror's horizon; there it equals
    // (xi^2 (x^2 + y^2) + (xi^2 - 1) z^2) / (xi rho - z), which does not. The denominator is
    // kept as a fraction num / den so that a single division serves both cases.
    const V behind = Z < c.zero;
    const V num = v_select(behind, v_fma(c.xi2, r2, (c.xi2 - c.one) * Z * Z), v_fma(c.xi, rho, Z));
    const V den = v_select(behind, c.xi * rho - Z, c.one);
    const V valid = (rho > c.zero) & (Z >= rho * c.cosHalfFov) & (num > rho * c.tiny * den);
    const V inv = den / v_select(valid, num, c.one);
    V mx = X * inv, my = Y * inv;
    if (c.distorted)
    {
        const V m2 = v_fma(mx, mx, my * my);
        const V radial = v_fma(v_fma(c.k2, m2, c.k1), m2, c.one);
        const V mxy = mx * my;
        const V xd = v_fma(mx, radial, v_fma(c.two * c.p1, mxy, c.p2 * v_fma(c.two * mx, mx, m2)));
        const V yd = v_fma(my, radial, v_fma(c.two * c.p2, mxy, c.p1 * v_fma(c.two * my, my, m2)));
        mx = xd, my = yd;
    }
    v_store(xOut, v_select(valid, v_fma(c.fx, mx, v_fma(c.s, my, c.cx)), c.minusOne));
    v_store(yOut, v_select(valid, v_fma(c.fy, my, c.cy), c.minusOne));
}

template <typename T>
void projectViewRow(const ViewGeometry& g, int row, int u0, int n, T* xOut, T* yOut)
{
    using W = Wide<T>;
    using V = typename W::V;
    const int lanes = V::nlanes;
    T iota[V::nlanes];
    for (int k = 0; k < lanes; ++k)
        iota[k] = static_cast<T>(k);
    const V laneOffsets = vx_load(iota);
    const double* Ki = g.newKInv;
    const double* Rinv = g.Rinv;
    const double v = row;
    const CameraConstants<T> camera(g);

    // Every view's quantities are affine in u along a row: value = at0 + u * perU.
    if (g.view == 1)  // VIEW_PERSPECTIVE: the ray R^-1 newK^-1 (u, v, 1)
    {
        V at0[3], perU[3];
        for (int i = 0; i < 3; ++i)
        {
            double a = 0, b = 0;
            for (int k = 0; k < 3; ++k)
            {
                a += Rinv[3 * i + k] * (Ki[3 * k + 1] * v + Ki[3 * k + 2]);
                b += Rinv[3 * i + k] * Ki[3 * k];
            }
            at0[i] = W::all(a), perU[i] = W::all(b);
        }
        for (int k = 0; k < n; k += lanes)
        {
            const V vu = laneOffsets + W::all(u0 + k);
            projectRays(camera, v_fma(vu, perU[0], at0[0]), v_fma(vu, perU[1], at0[1]),
                        v_fma(vu, perU[2], at0[2]), xOut + k, yOut + k);
        }
        return;
    }

    // The other views: the angles p = Ki[0] u + (Ki[1] v + Ki[2]), q = Ki[3] u + (...).
    const double pRow = Ki[1] * v + Ki[2], qRow = Ki[4] * v + Ki[5];
    const V cosPRow = W::all(std::cos(pRow)), sinPRow = W::all(std::sin(pRow));
    const V cosQRow = W::all(std::cos(qRow)), sinQRow = W::all(std::sin(qRow));
    const T *cosPu, *sinPu, *cosQu, *sinQu;
    trigTables<T>(g, cosPu, sinPu, cosQu, sinQu);
    V R[9];
    for (int k = 0; k < 9; ++k)
        R[k] = W::all(Rinv[k]);
    const V pPerU = W::all(Ki[0]), qPerU = W::all(Ki[3]), pAt0 = W::all(pRow), qAt0 = W::all(qRow);
    const V four = W::all(4);
    for (int k = 0; k < n; k += lanes)
    {
        const int u = u0 + k;
        const V vu = laneOffsets + W::all(u);
        V a, b, c;  // the ray in the view frame
        if (g.view == 2 || g.view == 3)  // VIEW_CYLINDRICAL, VIEW_LONGLAT
        {
            const V cu = vx_load(cosPu + u), su = vx_load(sinPu + u);
            const V cosP = cu * cosPRow - su * sinPRow, sinP = v_fma(su, cosPRow, cu * sinPRow);
            if (g.view == 2)
            {
                a = cosP, b = sinP, c = v_fma(vu, qPerU, qAt0);
            }
            else
            {
                const V cq = vx_load(cosQu + u), sq = vx_load(sinQu + u);
                const V cosQ = cq * cosQRow - sq * sinQRow, sinQ = v_fma(sq, cosQRow, cq * sinQRow);
                a = camera.zero - cosP, b = camera.zero - sinP * cosQ, c = sinP * sinQ;
            }
        }
        else  // VIEW_STEREOGRAPHIC: the unit ray (4p, s - 4, 4q) / (s + 4), s = p^2 + q^2
        {
            const V p = v_fma(vu, pPerU, pAt0);
            const V q = v_fma(vu, qPerU, qAt0);
            a = four * p, b = v_fma(p, p, q * q) - four, c = four * q;
        }
        projectRays(camera, v_fma(R[0], a, v_fma(R[1], b, R[2] * c)),
                    v_fma(R[3], a, v_fma(R[4], b, R[5] * c)),
                    v_fma(R[6], a, v_fma(R[7], b, R[8] * c)), xOut + k, yOut + k);
    }
}

/// (32 - f, f) repeated, as 16-bit and as 8-bit pairs: the weights of two neighbours at the
/// fraction f / 32.
struct PairWeights
{
    alignas(16) short w[32][8];
    alignas(16) signed char w8[32][16];
    constexpr PairWeights() : w{}, w8{}
    {
        for (int f = 0; f < 32; ++f)
        {
            for (int k = 0; k < 8; ++k)
                w[f][k] = static_cast<short>(k % 2 ? f : 32 - f);
            for (int k = 0; k < 16; ++k)
                w8[f][k] = static_cast<signed char>(k % 2 ? f : 32 - f);
        }
    }
};
constexpr PairWeights kPairWeights{};

/// The 16-bit sums a[2k] w[2k] + a[2k+1] w[2k+1] of unsigned bytes a and small weights w
/// (no sum here exceeds 8160).
inline v_int16x8 dotprodBytes(const v_uint8x16& a, const short* w, const signed char* w8)
{
#if CV_SSSE3
    (void)w;
    return v_int16x8(_mm_maddubs_epi16(a.val, _mm_load_si128(reinterpret_cast<const __m128i*>(w8))));
#else
    (void)w8;
    v_uint16x8 lo, hi;
    v_expand(a, lo, hi);
    const v_int16x8 weights = v_load(w);
    return v_pack(v_dotprod(v_reinterpret_as_s16(lo), weights),
                  v_dotprod(v_reinterpret_as_s16(hi), weights));
#endif
}

inline uint32_t load32(const uint8_t* p)
{
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}
inline uint64_t load64(const uint8_t* p)
{
    uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}
inline uint16_t load16(const uint8_t* p)
{
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
}

/// One pixel of a table entry, scalar, for every kind of entry: cv::remap's bilinear weights
/// (1024 in all, exactly 1/32 of its 15-bit ones) and its zero border.
inline void remapPixelScalar(const uint8_t* src, const SourceLayout& L, int offset, int frac,
                             uint8_t* dst)
{
    const int cn = L.channels;
    if (offset == kOutside)
    {
        for (int c = 0; c < cn; ++c)
            dst[c] = 0;
        return;
    }
    const int fx = frac & 31, fy = frac >> 5;
    const int w[4] = {(32 - fx) * (32 - fy), fx * (32 - fy), (32 - fx) * fy, fx * fy};
    const uint8_t* p[4];
    if (offset >= 0)
    {
        p[0] = src + offset, p[1] = p[0] + cn, p[2] = p[0] + L.step, p[3] = p[2] + cn;
    }
    else
    {
        const int code = kPartialBase - offset;
        const int x0 = code % (L.width + 1) - 1, y0 = code / (L.width + 1) - 1;
        for (int k = 0; k < 4; ++k)
        {
            const int x = x0 + (k & 1), y = y0 + (k >> 1);
            const bool inside = x >= 0 && x < L.width && y >= 0 && y < L.height;
            p[k] = inside ? src + static_cast<size_t>(y) * L.step + static_cast<size_t>(x) * cn
                          : nullptr;
        }
    }
    for (int c = 0; c < cn; ++c)
    {
        int sum = 512;
        for (int k = 0; k < 4; ++k)
            sum += p[k] ? w[k] * p[k][c] : 0;
        dst[c] = static_cast<uint8_t>(sum >> 10);
    }
}

/// The weighted sums, scaled by 1024, of the channels of one pixel whose offset is >= 0.
/// Vertical pairs first: the two rows' bytes zipped put (top, bottom) of every channel and
/// column side by side for a dot product; then the columns x0 and x0 + 1 of each channel, cn
/// lanes apart, are paired for the second.
template <int cn>
inline v_int32x4 bilinearSum(const uint8_t* p, int step, int frac)
{
    const v_uint8x16 top = v_reinterpret_as_u8(v_uint64x2(load64(p), 0));
    const v_uint8x16 bottom = v_reinterpret_as_u8(v_uint64x2(load64(p + step), 0));
    v_uint8x16 pairs, unused;
    v_zip(top, bottom, pairs, unused);
    const int fy = frac >> 5, fx = frac & 31;
    // Lanes: c0 .. c(cn-1) of column x0, then of column x0 + 1.
    const v_int16x8 columns = dotprodBytes(pairs, kPairWeights.w[fy], kPairWeights.w8[fy]);
    v_int16x8 sides;
    if (cn == 4)
        sides = v_interleave_quads(columns);
    else
    {
        v_int16x8 upper;
        v_zip(columns, v_rotate_right<3>(columns), sides, upper);
    }
    return v_dotprod(sides, v_load(kPairWeights.w[fx]));
}

template <int cn>
void remapRowColor(const uint8_t* src, const SourceLayout& L, const int* ofs, const uint16_t* fr,
                   int n, uint8_t* dst)
{
    const v_int32x4 half = v_setall_s32(512);
    int i = 0;
    // Groups of four pixels; a group with an entry that is not whole inside goes scalar. The
    // last group stores 16 bytes only if the row has room for them (3 channels: 12 are used).
    for (; i + 4 <= n && (cn == 4 || i + 6 <= n); i += 4)
    {
        if ((ofs[i] | ofs[i + 1] | ofs[i + 2] | ofs[i + 3]) < 0)
        {
            for (int k = 0; k < 4; ++k)
                remapPixelScalar(src, L, ofs[i + k], fr[i + k], dst + (i + k) * cn);
            continue;
        }
        v_int32x4 sums[4];
        for (int k = 0; k < 4; ++k)
            sums[k] = (bilinearSum<cn>(src + ofs[i + k], L.step, fr[i + k]) + half) >> 10;
        const v_int32x4 &s0 = sums[0], &s1 = sums[1], &s2 = sums[2], &s3 = sums[3];
        v_uint8x16 out = v_pack_u(v_pack(s0, s1), v_pack(s2, s3));
        if (cn == 3)
            out = v_pack_triplets(out);
        v_store(dst + i * cn, out);
    }
    for (; i < n; ++i)
        remapPixelScalar(src, L, ofs[i], fr[i], dst + i * cn);
}

void remapRowGray(const uint8_t* src, const SourceLayout& L, const int* ofs, const uint16_t* fr,
                  int n, uint8_t* dst)
{
    const v_uint16x8 mask5 = v_setall_u16(31), thirtyTwo = v_setall_u16(32);
    const v_uint16x8 lowByte = v_setall_u16(0xff);
    const v_int32x4 half = v_setall_s32(512);
    int i = 0;
    for (; i + 8 <= n; i += 8)
    {
        int any = 0;
        for (int k = 0; k < 8; ++k)
            any |= ofs[i + k];
        if (any < 0)
        {
            for (int k = 0; k < 8; ++k)
                remapPixelScalar(src, L, ofs[i + k], fr[i + k], dst + i + k);
            continue;
        }
        uint16_t top[8], bottom[8];
        for (int k = 0; k < 8; ++k)
        {
            top[k] = load16(src + ofs[i + k]);
            bottom[k] = load16(src + ofs[i + k] + L.step);
        }
        const v_uint16x8 f = v_load(fr + i);
        const v_uint16x8 fx = f & mask5, fy = f >> 5;
        const v_uint16x8 ax = thirtyTwo - fx, ay = thirtyTwo - fy;
        // Little-endian pairs: the left neighbour in the low byte. Sums below 8161 fit 16 bits.
        const v_uint16x8 t = v_load(top), b = v_load(bottom);
        const v_uint16x8 ht = v_mul_wrap(t & lowByte, ax) + v_mul_wrap(t >> 8, fx);
        const v_uint16x8 hb = v_mul_wrap(b & lowByte, ax) + v_mul_wrap(b >> 8, fx);
        v_uint16x8 h0, h1, w0, w1;
        v_zip(ht, hb, h0, h1);
        v_zip(ay, fy, w0, w1);
        const v_int32x4 s0 = (v_dotprod(v_reinterpret_as_s16(h0), v_reinterpret_as_s16(w0)) + half) >> 10;
        const v_int32x4 s1 = (v_dotprod(v_reinterpret_as_s16(h1), v_reinterpret_as_s16(w1)) + half) >> 10;
        const v_int16x8 s = v_pack(s0, s1);
        v_pack_u_store(dst + i, s);
    }
    for (; i < n; ++i)
        remapPixelScalar(src, L, ofs[i], fr[i], dst + i);
}

}  // namespace

void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y)
{
    projectViewRow<double>(g, row, u0, n, x, y);
}

void projectViewRow32(const ViewGeometry& g, int row, int u0, int n, float* x, float* y)
{
    projectViewRow<float>(g, row, u0, n, x, y);
}

void fixedPointRow(const double* x, const double* y, int n, short* xy, uint16_t* fractions)
{
    using V = v_float64;
    using VI = v_int32;
    const int lanes = VI::nlanes, half = V::nlanes;  // one int32 vector from two of doubles
    // Clamped first, as in encodeRow, so that rounding cannot overflow; packing saturates.
    const V scale = vx_setall_f64(32.), lo = vx_setall_f64(-1e6), hi = vx_setall_f64(1e6);
    auto fixedPoint = [&](const double* p) {
        return v_round(v_min(v_max(vx_load(p) * scale, lo), hi),
                       v_min(v_max(vx_load(p + half) * scale, lo), hi));
    };
    const VI mask5 = vx_setall_s32(31);
    int i = 0;
    for (; i + 2 * lanes <= n; i += 2 * lanes)
    {
        const VI ix0 = fixedPoint(x + i), ix1 = fixedPoint(x + i + lanes);
        const VI iy0 = fixedPoint(y + i), iy1 = fixedPoint(y + i + lanes);
        v_store_interleave(xy + 2 * i, v_pack(ix0 >> 5, ix1 >> 5), v_pack(iy0 >> 5, iy1 >> 5));
        v_store(fractions + i, v_pack(v_reinterpret_as_u32(((iy0 & mask5) << 5) | (ix0 & mask5)),
                                      v_reinterpret_as_u32(((iy1 & mask5) << 5) | (ix1 & mask5))));
    }
    for (; i < n; ++i)
    {
        const int ix = cvRound(std::min(std::max(x[i] * 32, -1e6), 1e6));
        const int iy = cvRound(std::min(std::max(y[i] * 32, -1e6), 1e6));
        xy[2 * i] = saturate_cast<short>(ix >> 5);
        xy[2 * i + 1] = saturate_cast<short>(iy >> 5);
        fractions[i] = static_cast<uint16_t>(((iy & 31) << 5) | (ix & 31));
    }
}

void encodeRow(const float* x, const float* y, int n, const SourceLayout& L, int* offsets,
               uint16_t* fractions)
{
    using V = v_float32;
    using VI = v_int32;
    const int lanes = V::nlanes;
    // Coordinates far outside are clamped first so that rounding them cannot overflow.
    const V scale = vx_setall_f32(32.f), lo = vx_setall_f32(-1e6f), hi = vx_setall_f32(1e6f);
    const VI mask5 = vx_setall_s32(31), minusOne = vx_setall_s32(-1), zero = vx_setall_s32(0);
    const VI lastX = vx_setall_s32(L.width - 1), lastY = vx_setall_s32(L.height - 1);
    const VI lastFastX = vx_setall_s32(L.lastWholeX);
    const VI lastFastY = vx_setall_s32(L.height - 2);
    const VI step = vx_setall_s32(L.step), cn = vx_setall_s32(L.channels);
    const VI stride = vx_setall_s32(L.width + 1), partialBase = vx_setall_s32(kPartialBase);
    for (int i = 0; i < n; i += 2 * lanes)
    {
        VI code[2], frac[2];
        for (int h = 0; h < 2; ++h)
        {
            const VI ix = v_round(v_min(v_max(vx_load(x + i + h * lanes) * scale, lo), hi));
            const VI iy = v_round(v_min(v_max(vx_load(y + i + h * lanes) * scale, lo), hi));
            const VI x0 = ix >> 5, y0 = iy >> 5;
            frac[h] = ((iy & mask5) << 5) | (ix & mask5);
            const VI whole = (x0 >= zero) & (x0 <= lastFastX) & (y0 >= zero) & (y0 <= lastFastY);
            code[h] = y0 * step + x0 * cn;
            if (v_check_all(whole))  // the common case: no border to encode
                continue;
            const VI some = (x0 >= minusOne) & (x0 <= lastX) & (y0 >= minusOne) & (y0 <= lastY);
            const VI partial = partialBase - (((y0 - minusOne) * stride) + (x0 - minusOne));
            code[h] = v_select(whole, code[h], v_select(some, partial, minusOne));
        }
        v_store(offsets + i, code[0]);
        v_store(offsets + i + lanes, code[1]);
        v_store(fractions + i, v_pack(v_reinterpret_as_u32(frac[0]), v_reinterpret_as_u32(frac[1])));
    }
}

void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint16_t* fractions, int n, uint8_t* dst)
{
    switch (layout.channels)
    {
    case 1: remapRowGray(src, layout, offsets, fractions, n, dst); break;
    case 3: remapRowColor<3>(src, layout, offsets, fractions, n, dst); break;
    default: remapRowColor<4>(src, layout, offsets, fractions, n, dst); break;
    }
}

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}  // namespace detail
}  // namespace omnipara
}  // namespace cv
