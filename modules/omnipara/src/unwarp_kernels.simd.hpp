// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// The row kernels of the unwarping, in OpenCV's universal intrinsics, compiled once per
// instruction set (see simd_dispatch.hpp): the projection of a row of view pixels to source
// coordinates, their encoding as remap table entries, and the bilinear interpolation of 8-bit
// images from such entries. The AVX-512 compilation adds the kernels of
// unwarp_kernels_avx512.hpp, in raw intrinsics, and takes 1 / sqrt and 1 / x from AVX-512's
// estimates in squareRoot and reciprocal. No include guard: the dispatcher includes this file
// once per mode with CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY.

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
/// ray does not project or leaves the field of view. x and y hold paddedLength(n) values.
void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y);
/// Computed in double precision as projectViewRow64, stored as float: the CV_32F maps, written
/// straight into their rows (exactly n values).
void projectViewRow64to32(const ViewGeometry& g, int row, int u0, int n, float* x, float* y);

/// The CV_16SC2 and CV_16UC1 maps of the coordinates, as cv::convertMaps makes them: the
/// coordinates rounded to 1/32 pixel, their integer parts (saturated) and the fraction index
/// fy * 32 + fx. x and y hold paddedLength(n) values; xy receives 2n and fractions n.
void fixedPointRow(const double* x, const double* y, int n, short* xy, uint16_t* fractions);

/// The remap table entries (offset, weight word, see weightWord) of the coordinates: cv::remap's
/// rounding to 1/32 pixel. All arrays hold paddedLength(n) values.
void encodeRow(const float* x, const float* y, int n, const SourceLayout& src, int* offsets,
               uint32_t* weights);

/// The remap table entries of the view pixels (u0 + k, row), k < n, computed on the fly (the
/// views of createView): projected in single precision and encoded as encodeRow does. x and y
/// are scratch; all arrays hold paddedLength(n) values.
void viewEntriesRow(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& src,
                    float* x, float* y, int* offsets, uint32_t* weights);

/// Bilinear interpolation of an 8-bit image with src.channels channels (1, 3 or 4) at n table
/// entries, zero outside: dst receives n pixels. The first nAhead entries of `ahead` (those that
/// the next call will read, or none) are prefetched on the way by the kernels of 3 and 4
/// channels in raw AVX-512 intrinsics; the others leave the prefetching to the processor.
void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint32_t* weights, int n, uint8_t* dst, const int* ahead, int nAhead);

/// Bilinear interpolation over a band of a table whose every tile has a window (gray images
/// take GrayWindowTile, the others ColorWindowTile): tile t writes the columns
/// Tile::kColumns t to Tile::kColumns (t + 1) - 1 of the rows dst + k dstStep, k < Tile::kRows,
/// from band.tiles[t] where layout.byteWindows, and otherwise from its entries, as remapRow8u.
void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<GrayWindowTile>& band, uint8_t* dst, size_t dstStep);
void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<ColorWindowTile>& band, uint8_t* dst, size_t dstStep);

/// Whether remapWindowBand8u has its kernel in AVX-512 VBMI here (the AVX-512 compilation).
bool byteWindowKernelCompiled();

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

/// sqrt(q) and 1 / a. With AVX-512, q / sqrt(q) and 1 / a from its estimates (14 bits) and one
/// Newton step: a relative error near 2^-27, below half a unit in the last place of the float
/// maps, where the square root and the division of a vector of doubles cost a dozen cycles or
/// more each and these a few. The other instruction sets take the square root and divide. The
/// zero ray (q = 0) gives NaN or 0, and a = 0 or a < 0 infinity, NaN or a negative value: the
/// callers select those lanes away.
inline v_float64 squareRoot(const v_float64& q)
{
#if CV_AVX512_SKX
    const v_float64 half = vx_setall_f64(0.5) * q, threeHalves = vx_setall_f64(1.5);
    const v_float64 y(_mm512_rsqrt14_pd(q.val));
    return q * (y * v_fma(vx_setzero_f64() - half, y * y, threeHalves));
#else
    return v_sqrt(q);
#endif
}
inline v_float32 squareRoot(const v_float32& q)
{
#if CV_AVX512_SKX
    const v_float32 y(_mm512_rsqrt14_ps(q.val));
    return q * (y * v_fma(vx_setall_f32(-0.5f) * q, y * y, vx_setall_f32(1.5f)));
#else
    return v_sqrt(q);
#endif
}
inline v_float64 reciprocal(const v_float64& a)
{
#if CV_AVX512_SKX
    const v_float64 one = vx_setall_f64(1.);
    const v_float64 r(_mm512_rcp14_pd(a.val));
    return v_fma(r, v_fma(vx_setzero_f64() - a, r, one), r);
#else
    return vx_setall_f64(1.) / a;
#endif
}
inline v_float32 reciprocal(const v_float32& a)
{
#if CV_AVX512_SKX
    const v_float32 r(_mm512_rcp14_ps(a.val));
    return v_fma(r, v_fma(vx_setzero_f32() - a, r, vx_setall_f32(1.f)), r);
#else
    return vx_setall_f32(1.f) / a;
#endif
}

/// Stores a vector of the projection's precision as the output's: as is, or doubles as floats.
inline void storeAs(double* out, const v_float64& v) { v_store(out, v); }
inline void storeAs(float* out, const v_float32& v) { v_store(out, v); }
inline void storeAs(float* out, const v_float64& v) { v_store_low(out, v_cvt_f32(v)); }

/// The squared length X^2 + Y^2 + Z^2 of rays, the Q that projectRays takes.
template <typename V>
inline V squaredLength(const V& X, const V& Y, const V& Z)
{
    return v_fma(X, X, v_fma(Y, Y, Z * Z));
}

/// The unified projection of cv::omnidir of the camera-frame rays (X[k], Y[k], Z[k]), k < K,
/// of squared lengths Q[k], see unwarp.hpp, stored at xOut + k lanes. The chain of dependent
/// instructions from a ray through its square root and reciprocal to its coordinates bounds the
/// time: K vectors at once give the processor independent work to overlap, and the reciprocal
/// is taken of every lane (those not valid, NaN or infinite as they may be, become -1 at the
/// end), so that the validity is not on the chain.
template <int K, typename T, typename V, typename Out>
inline void projectRays(const CameraConstants<T>& c, const V* X, const V* Y, const V* Z,
                        const V* Q, Out* xOut, Out* yOut)
{
    V rho[K], num[K], inv[K], valid[K];  // inv: 1 / (z + xi rho)
    bool front = true;
    for (int k = 0; k < K; ++k)
    {
        rho[k] = squareRoot(Q[k]);  // NaN or 0 for the zero ray, which the comparisons reject
        front = front && v_check_all(Z[k] >= c.zero);
    }
    if (front)  // the common case, every ray in front of the mirror's horizon
    {
        for (int k = 0; k < K; ++k)
        {
            num[k] = v_fma(c.xi, rho[k], Z[k]);
            valid[k] = (Z[k] >= rho[k] * c.cosHalfFov) & (num[k] > rho[k] * c.tiny);
            inv[k] = reciprocal(num[k]);
        }
    }
    else
    {
        for (int k = 0; k < K; ++k)
        {
            // z + xi rho cancels for rays behind the mirror's horizon; there it equals
            // (xi^2 (x^2 + y^2) + (xi^2 - 1) z^2) / (xi rho - z), which does not. The
            // denominator is kept as a fraction num / den so that one reciprocal serves both.
            const V behind = Z[k] < c.zero;
            const V r2 = v_fma(X[k], X[k], Y[k] * Y[k]);
            num[k] = v_select(behind, v_fma(c.xi2, r2, (c.xi2 - c.one) * Z[k] * Z[k]),
                              v_fma(c.xi, rho[k], Z[k]));
            const V d = v_select(behind, c.xi * rho[k] - Z[k], c.one);
            valid[k] = (Z[k] >= rho[k] * c.cosHalfFov) & (num[k] > rho[k] * c.tiny * d);
            inv[k] = d * reciprocal(num[k]);
        }
    }
    for (int k = 0; k < K; ++k)
    {
        V x, y;
        if (c.distorted)
        {
            const V mx = X[k] * inv[k], my = Y[k] * inv[k];
            const V m2 = v_fma(mx, mx, my * my);
            const V radial = v_fma(v_fma(c.k2, m2, c.k1), m2, c.one);
            const V mxy = mx * my;
            const V xd = v_fma(mx, radial, v_fma(c.two * c.p1, mxy, c.p2 * v_fma(c.two * mx, mx, m2)));
            const V yd = v_fma(my, radial, v_fma(c.two * c.p2, mxy, c.p1 * v_fma(c.two * my, my, m2)));
            x = v_fma(c.fx, xd, v_fma(c.s, yd, c.cx)), y = v_fma(c.fy, yd, c.cy);
        }
        else  // (fx X + s Y) inv + cx: one instruction after the reciprocal
        {
            x = v_fma(v_fma(c.fx, X[k], c.s * Y[k]), inv[k], c.cx);
            y = v_fma(c.fy * Y[k], inv[k], c.cy);
        }
        storeAs(xOut + k * V::nlanes, v_select(valid[k], x, c.minusOne));
        storeAs(yOut + k * V::nlanes, v_select(valid[k], y, c.minusOne));
    }
}

/// Projects the rays ray(k, vu, X, Y, Z, Q) of the vectors k = 0, lanes, 2 lanes, ... < n,
/// four at once; vu holds their columns, u0 + k + (0, 1, ...): the first vu0, then counted up
/// (exact integers), not converted from k, which would lengthen each vector's chain.
template <typename T, typename Ray, typename Out>
inline void projectRaysOf(const CameraConstants<T>& camera, const Ray& ray,
                          typename Wide<T>::V vu0, int n, Out* xOut, Out* yOut)
{
    using W = Wide<T>;
    using V = typename W::V;
    const int lanes = V::nlanes;
    const V step = W::all(lanes);
    V vu = vu0;
    int k = 0;
    for (; k + 4 * lanes <= n; k += 4 * lanes)
    {
        V X[4], Y[4], Z[4], Q[4];
        for (int j = 0; j < 4; ++j)
        {
            ray(k + j * lanes, vu, X[j], Y[j], Z[j], Q[j]);
            vu = vu + step;
        }
        projectRays<4>(camera, X, Y, Z, Q, xOut + k, yOut + k);
    }
    for (; k < n; k += lanes, vu = vu + step)
    {
        V X, Y, Z, Q;
        ray(k, vu, X, Y, Z, Q);
        projectRays<1>(camera, &X, &Y, &Z, &Q, xOut + k, yOut + k);
    }
}

template <typename T, typename Out>
void projectViewRowWhole(const ViewGeometry& g, int row, int u0, int n, Out* xOut, Out* yOut);

/// Computes in T, stores in Out: whole vectors straight into x and y, a last partial one
/// through a buffer, so that exactly n values are written.
template <typename T, typename Out>
void projectViewRow(const ViewGeometry& g, int row, int u0, int n, Out* x, Out* y)
{
    using V = typename Wide<T>::V;
    const int whole = n / V::nlanes * V::nlanes;
    if (whole > 0)
        projectViewRowWhole<T>(g, row, u0, whole, x, y);
    if (whole < n)
    {
        Out bx[V::nlanes], by[V::nlanes];
        projectViewRowWhole<T>(g, row, u0 + whole, n - whole, bx, by);
        std::copy(bx, bx + (n - whole), x + whole);
        std::copy(by, by + (n - whole), y + whole);
    }
}

/// A perspective view's ray R^-1 newK^-1 (u, v, 1) along row v: at0 + u * perU.
inline void perspectiveRowRay(const ViewGeometry& g, int row, double at0[3], double perU[3])
{
    const double* Ki = g.newKInv;
    const double* Rinv = g.Rinv;
    const double v = row;
    for (int i = 0; i < 3; ++i)
    {
        double a = 0, b = 0;
        for (int k = 0; k < 3; ++k)
        {
            a += Rinv[3 * i + k] * (Ki[3 * k + 1] * v + Ki[3 * k + 2]);
            b += Rinv[3 * i + k] * Ki[3 * k];
        }
        at0[i] = a, perU[i] = b;
    }
}

/// Whether a VIEW_CYLINDRICAL view is a panorama turned about the mirror axis only (R^-1
/// keeps z: a rotation about it, or one followed by the reflection of the scene frame, and q
/// constant along rows) on a camera without distortion, which panoramaRow projects.
inline bool panoramaAboutTheAxis(const ViewGeometry& g)
{
    const double* R = g.Rinv;
    return !g.distorted && g.newKInv[3] == 0 && R[2] == 0 && R[5] == 0 && R[6] == 0 &&
           R[7] == 0 && R[8] == 1;
}

/// A row of such a panorama: x = cu xc + su xs + cx and y = cu yc + su ys + cy in the
/// column's cu = cos(a u) and su = sin(a u) (the tables of ViewGeometry), where valid. The ray
/// (X, Y, q) = (A (cos p, sin p), q), A the upper-left 2x2 block of R^-1 (orthonormal), has the
/// same length and z along the row, so the projection's divisor z + xi rho, its validity (and
/// its form behind the horizon, as projectRays) are the row's, computed once in double
/// precision; and cos p, sin p, with p = a u + pv, are those of a u by the angle-addition
/// formulas.
struct PanoramaRow
{
    double xc, xs, yc, ys;
    bool valid;  ///< false: the row's rays leave the field of view or do not project
};

inline PanoramaRow panoramaRowOf(const ViewGeometry& g, int row)
{
    const double q = g.newKInv[4] * row + g.newKInv[5];
    const double rho = std::sqrt(1 + q * q);
    double inv = 0;
    PanoramaRow r{0, 0, 0, 0, q >= rho * g.cosHalfFov};
    if (q >= 0)
    {
        const double num = q + g.xi * rho;
        r.valid = r.valid && num > rho * 1e-12;
        inv = 1 / num;
    }
    else
    {
        const double xi2 = g.xi * g.xi, num = xi2 + (xi2 - 1) * q * q, d = g.xi * rho - q;
        r.valid = r.valid && num > rho * 1e-12 * d;
        inv = d / num;
    }
    // cos p = cu cP - su sP and sin p = su cP + cu sP, so X = cu Xc + su Xs, Y = cu Yc + su Ys;
    // then x = (fx X + s Y) inv + cx, y = fy Y inv + cy.
    const double* A = g.Rinv;
    const double cP = g.cosPv[row], sP = g.sinPv[row];
    const double Xc = A[0] * cP + A[1] * sP, Xs = A[1] * cP - A[0] * sP;
    const double Yc = A[3] * cP + A[4] * sP, Ys = A[4] * cP - A[3] * sP;
    r.xc = (g.fx * Xc + g.s * Yc) * inv, r.xs = (g.fx * Xs + g.s * Ys) * inv;
    r.yc = g.fy * Yc * inv, r.ys = g.fy * Ys * inv;
    return r;
}

template <typename T, typename Out>
void panoramaRow(const ViewGeometry& g, int row, int u0, int n, Out* xOut, Out* yOut)
{
    using W = Wide<T>;
    using V = typename W::V;
    const PanoramaRow r = panoramaRowOf(g, row);
    const int lanes = V::nlanes;
    if (!r.valid)
    {
        for (int k = 0; k < n; k += lanes)
        {
            storeAs(xOut + k, W::all(-1));
            storeAs(yOut + k, W::all(-1));
        }
        return;
    }
    const V xc = W::all(r.xc), xs = W::all(r.xs), yc = W::all(r.yc), ys = W::all(r.ys);
    const V cx = W::all(g.cx), cy = W::all(g.cy);
    const T *cosPu, *sinPu, *cosQu, *sinQu;
    trigTables<T>(g, cosPu, sinPu, cosQu, sinQu);
    for (int k = 0; k < n; k += lanes)
    {
        const V cu = vx_load(cosPu + u0 + k), su = vx_load(sinPu + u0 + k);
        storeAs(xOut + k, v_fma(cu, xc, v_fma(su, xs, cx)));
        storeAs(yOut + k, v_fma(cu, yc, v_fma(su, ys, cy)));
    }
}

/// The view's source coordinates of pixels (u0 + k, row) for k < n rounded up to whole
/// vectors, which x and y must hold.
template <typename T, typename Out>
void projectViewRowWhole(const ViewGeometry& g, int row, int u0, int n, Out* xOut, Out* yOut)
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
    if (g.view == kPerspective)  // the ray R^-1 newK^-1 (u, v, 1)
    {
        double a[3], b[3];
        perspectiveRowRay(g, row, a, b);
        const V at0[3] = {W::all(a[0]), W::all(a[1]), W::all(a[2])};
        const V perU[3] = {W::all(b[0]), W::all(b[1]), W::all(b[2])};
        // In double precision the squared length |a + u b|^2 = |a x b|^2 / b.b + b.b t^2 with
        // t = u + a.b / b.b, about the row's shortest ray: three instructions from u, where the
        // components and then their squares take four in a row, and both terms positive (a.a +
        // 2 u a.b + u^2 b.b would cancel in a wide view). In single precision the rounding of t
        // would cost more than the views' coordinates can afford: the squares of the components.
        const double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
        const double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        const double axb[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                               a[0] * b[1] - a[1] * b[0]};
        const V qMin = W::all((axb[0] * axb[0] + axb[1] * axb[1] + axb[2] * axb[2]) / bb);
        const V qPerT = W::all(bb), tAt0 = W::all(ab / bb);
        auto ray = [&](int, const V& vu, V& X, V& Y, V& Z, V& Q) {
            X = v_fma(vu, perU[0], at0[0]), Y = v_fma(vu, perU[1], at0[1]);
            Z = v_fma(vu, perU[2], at0[2]);
            if (sizeof(T) == 8)
            {
                const V t = vu + tAt0;
                Q = v_fma(t, t * qPerT, qMin);
            }
            else
                Q = squaredLength(X, Y, Z);
        };
        projectRaysOf(camera, ray, laneOffsets + W::all(u0), n, xOut, yOut);
        return;
    }

    // The other views: the angles p = Ki[0] u + (Ki[1] v + Ki[2]), q = Ki[3] u + (...).
    const double pRow = Ki[1] * v + Ki[2], qRow = Ki[4] * v + Ki[5];
    if (g.view == kCylindrical && panoramaAboutTheAxis(g))
    {
        panoramaRow<T>(g, row, u0, n, xOut, yOut);
        return;
    }
    const V cosPRow = W::all(std::cos(pRow)), sinPRow = W::all(std::sin(pRow));
    const V cosQRow = W::all(std::cos(qRow)), sinQRow = W::all(std::sin(qRow));
    const T *cosPu, *sinPu, *cosQu, *sinQu;
    trigTables<T>(g, cosPu, sinPu, cosQu, sinQu);
    V R[9];
    for (int k = 0; k < 9; ++k)
        R[k] = W::all(Rinv[k]);
    const V pPerU = W::all(Ki[0]), qPerU = W::all(Ki[3]), pAt0 = W::all(pRow), qAt0 = W::all(qRow);
    const V four = W::all(4);
    auto ray = [&](int k, const V& vu, V& X, V& Y, V& Z, V& Q) {
        const int u = u0 + k;
        V a, b, c;  // the ray in the view frame
        if (g.view == kCylindrical || g.view == kLongLat)
        {
            const V cu = vx_load(cosPu + u), su = vx_load(sinPu + u);
            const V cosP = cu * cosPRow - su * sinPRow, sinP = v_fma(su, cosPRow, cu * sinPRow);
            if (g.view == kCylindrical)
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
        X = v_fma(R[0], a, v_fma(R[1], b, R[2] * c));
        Y = v_fma(R[3], a, v_fma(R[4], b, R[5] * c));
        Z = v_fma(R[6], a, v_fma(R[7], b, R[8] * c));
        Q = squaredLength(X, Y, Z);
    };
    projectRaysOf(camera, ray, laneOffsets + W::all(u0), n, xOut, yOut);
}

/// The 16-bit sums a[2k] w[2k] + a[2k+1] w[2k+1] of unsigned bytes a and weights w of at
/// most 32 (no sum exceeds 8160).
inline v_int16x8 dotprodBytes(const v_uint8x16& a, const v_uint8x16& w)
{
#if CV_SSSE3
    return v_int16x8(_mm_maddubs_epi16(a.val, w.val));
#else
    const v_uint16x8 lowByte = v_setall_u16(0xff);
    const v_uint16x8 a16 = v_reinterpret_as_u16(a), w16 = v_reinterpret_as_u16(w);
    return v_reinterpret_as_s16(v_mul_wrap(a16 & lowByte, w16 & lowByte) +
                                v_mul_wrap(a16 >> 8, w16 >> 8));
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

/// The fractions fx, fy (0 to 31, in 1/32 pixel) of a weight word.
inline int weightFx(uint32_t w) { return static_cast<int>((w >> 8) & 0xff); }
inline int weightFy(uint32_t w) { return static_cast<int>(w >> 24); }

/// One pixel of a table entry, scalar, for every kind of entry: cv::remap's bilinear weights
/// (1024 in all, exactly 1/32 of its 15-bit ones) and its zero border.
inline void remapPixelScalar(const uint8_t* src, const SourceLayout& L, int offset,
                             uint32_t weights, uint8_t* dst)
{
    const int cn = L.channels;
    if (offset == kOutside)
    {
        for (int c = 0; c < cn; ++c)
            dst[c] = 0;
        return;
    }
    const int fx = weightFx(weights), fy = weightFy(weights);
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

/// The bilinear weights of one pixel: (32 - fy, fy) as eight byte pairs and (32 - fx, fx) as
/// four word pairs.
struct PixelWeights
{
    v_uint8x16 down;
    v_int16x8 across;
};

#if CV_SSSE3
/// Byte shuffles that spread the weight word k of four: its bytes (2, 3) eight times, and its
/// bytes 0 and 1 as four word pairs (the high bytes zero).
struct WeightShuffles
{
    alignas(16) signed char down[4][16];
    alignas(16) signed char across[4][16];
    constexpr WeightShuffles() : down{}, across{}
    {
        for (int k = 0; k < 4; ++k)
            for (int b = 0; b < 16; ++b)
            {
                down[k][b] = static_cast<signed char>(4 * k + 2 + b % 2);
                across[k][b] = static_cast<signed char>(b % 2 ? -128 : 4 * k + b / 2 % 2);
            }
    }
};
constexpr WeightShuffles kWeightShuffles{};
#endif

/// The weights of the pixel k of the four whose weight words are `words` (loaded from fr).
template <int k>
inline PixelWeights pixelWeights(const v_uint32x4& words, const uint32_t* fr)
{
#if CV_SSSE3
    (void)fr;
    const auto shuffle = [&](const signed char* mask) {
        return _mm_shuffle_epi8(words.val, _mm_load_si128(reinterpret_cast<const __m128i*>(mask)));
    };
    return {v_uint8x16(shuffle(kWeightShuffles.down[k])),
            v_int16x8(shuffle(kWeightShuffles.across[k]))};
#else
    (void)words;
    const uint32_t w = fr[k];
    return {v_reinterpret_as_u8(v_setall_u16(static_cast<uint16_t>(w >> 16))),
            v_reinterpret_as_s16(v_setall_u32((w & 0xff) | (w & 0xff00) << 8))};
#endif
}

/// The weighted sums, scaled by 1024, of the channels of one pixel whose offset is >= 0.
/// Vertical pairs first: the two rows' bytes zipped put (top, bottom) of every channel and
/// column side by side for a dot product; then the columns x0 and x0 + 1 of each channel, cn
/// lanes apart, are paired for the second.
template <int cn>
inline v_int32x4 bilinearSum(const uint8_t* p, int step, const PixelWeights& w)
{
#if CV_SSSE3
    // The two rows in one register, top then bottom; one byte shuffle pairs (top, bottom) of
    // every channel c and column x in the order (c0 x0, c0 x1, c1 x0, ...) that the two dot
    // products need (3 channels: the last two pairs zero).
    alignas(16) static constexpr signed char pairs3[16] = {0, 8, 3, 11, 1, 9, 4, 12,
                                                           2, 10, 5, 13, -128, -128, -128, -128};
    alignas(16) static constexpr signed char pairs4[16] = {0, 8, 4, 12, 1, 9, 5, 13,
                                                           2, 10, 6, 14, 3, 11, 7, 15};
    const __m128i rows = v_uint64x2(load64(p), load64(p + step)).val;
    const __m128i pairs = _mm_shuffle_epi8(
            rows, _mm_load_si128(reinterpret_cast<const __m128i*>(cn == 4 ? pairs4 : pairs3)));
    return v_dotprod(dotprodBytes(v_uint8x16(pairs), w.down), w.across);
#else
    const v_uint8x16 top = v_reinterpret_as_u8(v_uint64x2(load64(p), 0));
    const v_uint8x16 bottom = v_reinterpret_as_u8(v_uint64x2(load64(p + step), 0));
    v_uint8x16 pairs, unused;
    v_zip(top, bottom, pairs, unused);
    // Lanes: c0 .. c(cn-1) of column x0, then of column x0 + 1.
    const v_int16x8 columns = dotprodBytes(pairs, w.down);
    v_int16x8 sides;
    if (cn == 4)
        sides = v_interleave_quads(columns);
    else
    {
        v_int16x8 upper;
        v_zip(columns, v_rotate_right<3>(columns), sides, upper);
    }
    return v_dotprod(sides, w.across);
#endif
}

/// bilinearSum of the pixel k of a group of four (offsets ofs, weight words fr, loaded in
/// `words`), rounded to an integer.
template <int cn, int k>
inline v_int32x4 groupPixel(const uint8_t* src, int step, const int* ofs, const uint32_t* fr,
                            const v_uint32x4& words)
{
    const v_int32x4 half = v_setall_s32(512);
    return (bilinearSum<cn>(src + ofs[k], step, pixelWeights<k>(words, fr)) + half) >> 10;
}

template <int cn>
void remapRowColor(const uint8_t* src, const SourceLayout& L, const int* ofs, const uint32_t* fr,
                   int n, uint8_t* dst)
{
    const int step = L.step;  // read once: dst could alias L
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
        const v_uint32x4 words = v_load(fr + i);
        const v_int32x4 s0 = groupPixel<cn, 0>(src, step, ofs + i, fr + i, words);
        const v_int32x4 s1 = groupPixel<cn, 1>(src, step, ofs + i, fr + i, words);
        const v_int32x4 s2 = groupPixel<cn, 2>(src, step, ofs + i, fr + i, words);
        const v_int32x4 s3 = groupPixel<cn, 3>(src, step, ofs + i, fr + i, words);
        v_uint8x16 out = v_pack_u(v_pack(s0, s1), v_pack(s2, s3));
        if (cn == 3)
            out = v_pack_triplets(out);
        v_store(dst + i * cn, out);
    }
    for (; i < n; ++i)
        remapPixelScalar(src, L, ofs[i], fr[i], dst + i * cn);
}

/// The weights of four gray pixels from their weight words: (32 - fx, fx) twice per pixel as
/// bytes, and (32 - fy, fy) as words.
struct GrayWeights
{
    v_uint8x16 across;
    v_int16x8 down;
};

inline GrayWeights grayWeights(const v_uint32x4& words)
{
#if CV_SSSE3
    alignas(16) static constexpr signed char across[16] = {0, 1, 0, 1, 4, 5, 4, 5,
                                                           8, 9, 8, 9, 12, 13, 12, 13};
    alignas(16) static constexpr signed char down[16] = {2, -128, 3, -128, 6, -128, 7, -128,
                                                         10, -128, 11, -128, 14, -128, 15, -128};
    const auto shuffle = [&](const signed char* mask) {
        return _mm_shuffle_epi8(words.val, _mm_load_si128(reinterpret_cast<const __m128i*>(mask)));
    };
    return {v_uint8x16(shuffle(across)), v_int16x8(shuffle(down))};
#else
    const v_uint32x4 low = words & v_setall_u32(0xffff);
    const v_uint32x4 fy = words >> 24, ay = (words >> 16) & v_setall_u32(0xff);
    return {v_reinterpret_as_u8(low | (low << 16)), v_reinterpret_as_s16(ay | (fy << 16))};
#endif
}

void remapRowGray(const uint8_t* src, const SourceLayout& L, const int* ofs, const uint32_t* fr,
                  int n, uint8_t* dst)
{
    const v_uint32x4 lowWord = v_setall_u32(0xffff);
    const v_int32x4 half = v_setall_s32(512);
    const uint8_t* const below = src + L.step;  // read once: dst could alias L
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
        v_int32x4 sums[2];
        for (int h = 0; h < 2; ++h)
        {
            // 4 bytes from each neighbourhood's row (SourceLayout::lastWholeX), the left
            // neighbour in the lowest: per pixel the bytes (top left, top right, bottom left,
            // bottom right) once the rows are merged.
            const int* o = ofs + i + 4 * h;
            const v_uint32x4 top(load32(src + o[0]), load32(src + o[1]), load32(src + o[2]),
                                 load32(src + o[3]));
            const v_uint32x4 bottom(load32(below + o[0]), load32(below + o[1]),
                                    load32(below + o[2]), load32(below + o[3]));
            const v_uint8x16 square = v_reinterpret_as_u8((top & lowWord) | (bottom << 16));
            const GrayWeights w = grayWeights(v_load(fr + i + 4 * h));
            sums[h] = (v_dotprod(dotprodBytes(square, w.across), w.down) + half) >> 10;
        }
        v_pack_u_store(dst + i, v_pack(sums[0], sums[1]));
    }
    for (; i < n; ++i)
        remapPixelScalar(src, L, ofs[i], fr[i], dst + i);
}

/// remapRow8u's kernels in universal intrinsics.
void remapRowUniversal(const uint8_t* src, const SourceLayout& L, const int* offsets,
                       const uint32_t* weights, int n, uint8_t* dst)
{
    switch (L.channels)
    {
    case 1: remapRowGray(src, L, offsets, weights, n, dst); break;
    case 3: remapRowColor<3>(src, L, offsets, weights, n, dst); break;
    default: remapRowColor<4>(src, L, offsets, weights, n, dst); break;
    }
}

#if CV_AVX512_SKX
#include "unwarp_kernels_avx512.hpp"
#endif

}  // namespace

void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y)
{
    projectViewRowWhole<double>(g, row, u0, n, x, y);
}

void viewEntriesRow(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& src,
                    float* x, float* y, int* offsets, uint32_t* weights)
{
#if CV_AVX512_SKX
    if (g.rawIntrinsics && g.view == kPerspective && !g.distorted)
    {
        entriesRowAvx512<PerspectiveRowF>(g, row, u0, n, src, x, y, offsets, weights);
        return;
    }
    if (g.rawIntrinsics && g.view == kCylindrical && panoramaAboutTheAxis(g))
    {
        entriesRowAvx512<PanoramaRowF>(g, row, u0, n, src, x, y, offsets, weights);
        return;
    }
#endif
    projectViewRow<float>(g, row, u0, n, x, y);
    // Qualified: the dispatcher's detail::encodeRow has the same signature.
    CV_CPU_OPTIMIZATION_NAMESPACE::encodeRow(x, y, n, src, offsets, weights);
}

void projectViewRow64to32(const ViewGeometry& g, int row, int u0, int n, float* x, float* y)
{
#if CV_AVX512_SKX
    if (g.rawIntrinsics && g.view == kPerspective && !g.distorted)
    {
        perspectiveMapRowAvx512(g, row, u0, n, x, y);
        return;
    }
#endif
    projectViewRow<double>(g, row, u0, n, x, y);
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
               uint32_t* weights)
{
    using V = v_float32;
    using VI = v_int32;
    const int lanes = V::nlanes;
    // Coordinates far outside are clamped first so that rounding them cannot overflow.
    const V scale = vx_setall_f32(32.f), lo = vx_setall_f32(-1e6f), hi = vx_setall_f32(1e6f);
    const VI mask5 = vx_setall_s32(31), minusOne = vx_setall_s32(-1), zero = vx_setall_s32(0);
    const VI thirtyTwo = vx_setall_s32(32);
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
            const VI fx = ix & mask5, fy = iy & mask5;
            frac[h] = (thirtyTwo - fx) | (fx << 8) | ((thirtyTwo - fy) << 16) | (fy << 24);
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
        v_store(weights + i, v_reinterpret_as_u32(frac[0]));
        v_store(weights + i + lanes, v_reinterpret_as_u32(frac[1]));
    }
}

void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint32_t* weights, int n, uint8_t* dst, const int* ahead, int nAhead)
{
#if CV_AVX512_SKX
    if (layout.rawIntrinsics)
    {
        switch (layout.channels)
        {
        case 3: remapRowColorAvx512<3>(src, layout, offsets, weights, n, dst, ahead, nAhead);
                return;
        case 4: remapRowColorAvx512<4>(src, layout, offsets, weights, n, dst, ahead, nAhead);
                return;
        default: break;  // gray: remapRowGray below (see unwarp_kernels_avx512.hpp)
        }
    }
#endif
    (void)ahead, (void)nAhead;  // the universal kernels leave the prefetching to the processor
    remapRowUniversal(src, layout, offsets, weights, n, dst);
}

namespace {

template <class Tile>
void remapWindowBand(const uint8_t* src, const SourceLayout& layout, const WindowBand<Tile>& band,
                     uint8_t* dst, size_t dstStep)
{
#if CV_AVX512_SKX
    if (layout.byteWindows)
    {
        remapWindowBandVbmi(src, layout, band, dst, dstStep);
        return;
    }
#endif
    // Universal intrinsics have no permute of bytes across two registers.
    for (int k = 0; k < Tile::kRows; ++k)
        remapRowUniversal(src, layout, band.offsets + k * band.entryStride,
                          band.weights + k * band.entryStride, band.n * Tile::kColumns,
                          dst + k * dstStep);
}

}  // namespace

void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<GrayWindowTile>& band, uint8_t* dst, size_t dstStep)
{
    remapWindowBand(src, layout, band, dst, dstStep);
}

void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<ColorWindowTile>& band, uint8_t* dst, size_t dstStep)
{
    remapWindowBand(src, layout, band, dst, dstStep);
}

bool byteWindowKernelCompiled()
{
#if CV_AVX512_SKX
    return true;
#else
    return false;
#endif
}

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}  // namespace detail
}  // namespace omnipara
}  // namespace cv
