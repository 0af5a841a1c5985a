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
/// the next call will read, or none) are prefetched on the way.
void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint32_t* weights, int n, uint8_t* dst, const int* ahead, int nAhead);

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

/// 1 / sqrt(q) and 1 / a, from the AVX-512 estimates (14 bits) and one Newton step: a relative
/// error near 2^-27, below half a unit in the last place of the float maps, and the division
/// and square root of a vector of doubles cost a dozen cycles or more each, these a few. (The
/// other instruction sets divide.) q = 0 gives NaN, a = 0 infinity or NaN: the callers select
/// those lanes away.
inline v_float64 inverseSqrt(const v_float64& q)
{
#if CV_AVX512_SKX
    const v_float64 half = vx_setall_f64(0.5) * q, threeHalves = vx_setall_f64(1.5);
    const v_float64 y(_mm512_rsqrt14_pd(q.val));
    return y * v_fma(vx_setzero_f64() - half, y * y, threeHalves);
#else
    return vx_setall_f64(1.) / v_sqrt(q);
#endif
}
inline v_float32 inverseSqrt(const v_float32& q)
{
#if CV_AVX512_SKX
    const v_float32 y(_mm512_rsqrt14_ps(q.val));
    return y * v_fma(vx_setall_f32(-0.5f) * q, y * y, vx_setall_f32(1.5f));
#else
    return vx_setall_f32(1.f) / v_sqrt(q);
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

/// The unified projection of cv::omnidir of the camera-frame rays (X[k], Y[k], Z[k]), k < K,
/// see unwarp.hpp, stored at xOut + k lanes. K vectors at once give the processor independent
/// work to overlap the latencies of the reciprocal and square root estimates.
template <int K, typename T, typename V, typename Out>
inline void projectRays(const CameraConstants<T>& c, const V* X, const V* Y, const V* Z, Out* xOut,
                        Out* yOut)
{
    V r2[K], rho[K], num[K], inv[K], valid[K];  // inv: 1 / (z + xi rho)
    bool front = true;
    for (int k = 0; k < K; ++k)
    {
        r2[k] = v_fma(X[k], X[k], Y[k] * Y[k]);
        const V q = v_fma(Z[k], Z[k], r2[k]);
        rho[k] = q * inverseSqrt(q);  // NaN for the zero ray, which the comparisons reject
        front = front && v_check_all(Z[k] >= c.zero);
    }
    if (front)  // the common case, every ray in front of the mirror's horizon
    {
        for (int k = 0; k < K; ++k)
        {
            num[k] = v_fma(c.xi, rho[k], Z[k]);
            valid[k] = (Z[k] >= rho[k] * c.cosHalfFov) & (num[k] > rho[k] * c.tiny);
            inv[k] = reciprocal(v_select(valid[k], num[k], c.one));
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
            num[k] = v_select(behind, v_fma(c.xi2, r2[k], (c.xi2 - c.one) * Z[k] * Z[k]),
                              v_fma(c.xi, rho[k], Z[k]));
            const V d = v_select(behind, c.xi * rho[k] - Z[k], c.one);
            valid[k] = (Z[k] >= rho[k] * c.cosHalfFov) & (num[k] > rho[k] * c.tiny * d);
            inv[k] = d * reciprocal(v_select(valid[k], num[k], c.one));
        }
    }
    for (int k = 0; k < K; ++k)
    {
        V mx = X[k] * inv[k], my = Y[k] * inv[k];
        if (c.distorted)
        {
            const V m2 = v_fma(mx, mx, my * my);
            const V radial = v_fma(v_fma(c.k2, m2, c.k1), m2, c.one);
            const V mxy = mx * my;
            const V xd = v_fma(mx, radial, v_fma(c.two * c.p1, mxy, c.p2 * v_fma(c.two * mx, mx, m2)));
            const V yd = v_fma(my, radial, v_fma(c.two * c.p2, mxy, c.p1 * v_fma(c.two * my, my, m2)));
            mx = xd, my = yd;
        }
        storeAs(xOut + k * V::nlanes, v_select(valid[k], v_fma(c.fx, mx, v_fma(c.s, my, c.cx)), c.minusOne));
        storeAs(yOut + k * V::nlanes, v_select(valid[k], v_fma(c.fy, my, c.cy), c.minusOne));
    }
}

/// Projects the rays ray(k, X, Y, Z) of the vectors k = 0, lanes, 2 lanes, ... < n, two at once.
template <typename T, typename Ray, typename Out>
inline void projectRaysOf(const CameraConstants<T>& camera, const Ray& ray, int n, Out* xOut,
                          Out* yOut)
{
    using V = typename Wide<T>::V;
    const int lanes = V::nlanes;
    int k = 0;
    for (; k + 2 * lanes <= n; k += 2 * lanes)
    {
        V X[2], Y[2], Z[2];
        ray(k, X[0], Y[0], Z[0]);
        ray(k + lanes, X[1], Y[1], Z[1]);
        projectRays<2>(camera, X, Y, Z, xOut + k, yOut + k);
    }
    for (; k < n; k += lanes)
    {
        V X, Y, Z;
        ray(k, X, Y, Z);
        projectRays<1>(camera, &X, &Y, &Z, xOut + k, yOut + k);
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
        auto ray = [&](int k, V& X, V& Y, V& Z) {
            const V vu = laneOffsets + W::all(u0 + k);
            X = v_fma(vu, perU[0], at0[0]), Y = v_fma(vu, perU[1], at0[1]);
            Z = v_fma(vu, perU[2], at0[2]);
        };
        projectRaysOf(camera, ray, n, xOut, yOut);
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
    auto ray = [&](int k, V& X, V& Y, V& Z) {
        const int u = u0 + k;
        const V vu = laneOffsets + W::all(u);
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
    };
    projectRaysOf(camera, ray, n, xOut, yOut);
}

#if CV_AVX512_SKX
/// VIEW_PERSPECTIVE without distortion, AVX-512, stored as float (the CV_32F maps): the
/// projection of projectRays with its constants folded into the row. Along a row the ray
/// (X, Y, Z) is affine in u, and so are X' = fx X + s Y and Y' = fy Y, and |ray|^2 is a
/// quadratic in u: per pixel x = X' / (Z + xi rho) + cx, y = Y' / (Z + xi rho) + cy, with
/// rho = sqrt(q) and the division from the 14-bit estimates and one Newton step each (as
/// inverseSqrt and reciprocal), masks in mask registers, and no select where every lane is
/// valid. All in double precision; the estimates after their Newton step (below 2^-27
/// relative each, and xi rho <= Z + xi rho in front of the mirror) move a coordinate by less
/// than 1.5e-8 |x - cx|, 3e-5 px where |x - cx| < 2000. A vector with a ray behind the mirror's horizon (z < 0) or an
/// invalid one goes through projectRays. Writes exactly n values of x and y.
void perspectiveMapRowAvx512(const ViewGeometry& g, int row, int u0, int n, float* xOut,
                             float* yOut)
{
    double at0[3], perU[3];
    perspectiveRowRay(g, row, at0, perU);
    const CameraConstants<double> camera(g);
    const __m512d x0 = _mm512_set1_pd(at0[0]), xu = _mm512_set1_pd(perU[0]);
    const __m512d y0 = _mm512_set1_pd(at0[1]), yu = _mm512_set1_pd(perU[1]);
    const __m512d z0 = _mm512_set1_pd(at0[2]), zu = _mm512_set1_pd(perU[2]);
    const __m512d a0 = _mm512_set1_pd(g.fx * at0[0] + g.s * at0[1]);
    const __m512d au = _mm512_set1_pd(g.fx * perU[0] + g.s * perU[1]);
    const __m512d b0 = _mm512_set1_pd(g.fy * at0[1]), bu = _mm512_set1_pd(g.fy * perU[1]);
    const __m512d cx = _mm512_set1_pd(g.cx), cy = _mm512_set1_pd(g.cy), xi = _mm512_set1_pd(g.xi);
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.);
    const __m512d minusHalf = _mm512_set1_pd(-0.5), threeHalves = _mm512_set1_pd(1.5);
    const __m512d cosHalfFov = _mm512_set1_pd(g.cosHalfFov), tiny = _mm512_set1_pd(1e-12);
    // In front (z >= 0) a ray is valid when it projects (rho > 0) if the field of view is at
    // least a hemisphere and xi > 0: then z >= rho cosHalfFov and z + xi rho > tiny rho hold.
    const bool frontValid = g.cosHalfFov <= 0 && g.xi > 1e-12;
    const __m512d lanes = _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7);
    // 32 pixels a step, stage by stage over four vectors: the chain of a vector is long (two
    // estimates and their Newton steps), and four of them side by side keep both vector ports
    // busy where one after the other would wait on it.
    constexpr int H = 4;
    auto store = [&](int k, const __m256* xs, const __m256* ys) {
        for (int j = 0; j < H / 2 && k + 16 * j < n; ++j)
        {
            const int at = k + 16 * j;
            if (at + 16 <= n)  // two 256-bit stores each: no shuffle to join them
            {
                _mm256_storeu_ps(xOut + at, xs[2 * j]);
                _mm256_storeu_ps(xOut + at + 8, xs[2 * j + 1]);
                _mm256_storeu_ps(yOut + at, ys[2 * j]);
                _mm256_storeu_ps(yOut + at + 8, ys[2 * j + 1]);
            }
            else
            {
                const __m512 xv = _mm512_insertf32x8(_mm512_castps256_ps512(xs[2 * j]), xs[2 * j + 1], 1);
                const __m512 yv = _mm512_insertf32x8(_mm512_castps256_ps512(ys[2 * j]), ys[2 * j + 1], 1);
                const __mmask16 m = static_cast<__mmask16>((1u << (n - at)) - 1);
                _mm512_mask_storeu_ps(xOut + at, m, xv);
                _mm512_mask_storeu_ps(yOut + at, m, yv);
            }
        }
    };
    // The first stage of a vector: u, z, the denominator z + xi rho, and whether every lane
    // is in front and valid.
    // q > 0 along the whole row unless its least value, qc - qb^2 / (4 qa) at u = -qb / (2 qa),
    // is not clearly above the rounding of the quadratic's terms (1e-15 of their sizes): then
    // rho > 0 needs no test per vector.
    const double qA = perU[0] * perU[0] + perU[1] * perU[1] + perU[2] * perU[2];
    const double qB = 2 * (at0[0] * perU[0] + at0[1] * perU[1] + at0[2] * perU[2]);
    const double qC = at0[0] * at0[0] + at0[1] * at0[1] + at0[2] * at0[2];
    const double uMax = std::max(std::abs(double(u0)), std::abs(double(u0) + n + 32));
    const bool positive = qA > 0 && qC - qB * qB / (4 * qA) > 1e-8 * (qA * uMax * uMax + std::abs(qB) * uMax + qC);
    const __m512d qa = _mm512_set1_pd(qA), qb = _mm512_set1_pd(qB), qc = _mm512_set1_pd(qC);
    // rho = q / sqrt(q) and the denominator z + xi rho: t = q y0 and
    // y0 (1.5 - 0.5 q y0^2) = y0 (1.5 - 0.5 t y0).
    auto denominator = [&](const __m512d& vu, const __m512d& Z, __m512d& q, __m512d& rho) {
        q = _mm512_fmadd_pd(_mm512_fmadd_pd(vu, qa, qb), vu, qc);
        const __m512d y = _mm512_rsqrt14_pd(q);
        const __m512d t = _mm512_mul_pd(q, y);
        rho = _mm512_mul_pd(t, _mm512_fmadd_pd(_mm512_mul_pd(t, y), minusHalf, threeHalves));
        return _mm512_fmadd_pd(xi, rho, Z);
    };
    // The same for xi = 1 (the paracatadioptric camera): z + t (1.5 - 0.5 t y0), one product less.
    auto unitDenominator = [&](const __m512d& vu, const __m512d& Z) {
        const __m512d q = _mm512_fmadd_pd(_mm512_fmadd_pd(vu, qa, qb), vu, qc);
        const __m512d y = _mm512_rsqrt14_pd(q);
        const __m512d t = _mm512_mul_pd(q, y);
        return _mm512_fmadd_pd(t, _mm512_fmadd_pd(_mm512_mul_pd(t, y), minusHalf, threeHalves), Z);
    };
    const bool unitXi = g.xi == 1;
    auto front = [&](const __m512d& vu, __m512d& Z, __m512d& num) {
        Z = _mm512_fmadd_pd(vu, zu, z0);
        __m512d q, rho;
        num = denominator(vu, Z, q, rho);
        // q > 0: rho > 0 (and not NaN).
        (void)rho;
        __mmask8 ok = _mm512_cmp_pd_mask(Z, zero, _CMP_GE_OQ);
        if (!positive)
            ok &= _mm512_cmp_pd_mask(q, zero, _CMP_GT_OQ);
        if (!frontValid)
            ok &= _mm512_cmp_pd_mask(Z, _mm512_mul_pd(rho, cosHalfFov), _CMP_GE_OQ) &
                  _mm512_cmp_pd_mask(num, _mm512_mul_pd(rho, tiny), _CMP_GT_OQ);
        return ok;
    };
    auto finish = [&](const __m512d& vu, const __m512d& num, __m256& xs, __m256& ys) {
        const __m512d r = _mm512_rcp14_pd(num);
        const __m512d inv = _mm512_fmadd_pd(r, _mm512_fnmadd_pd(num, r, one), r);
        xs = _mm512_cvtpd_ps(_mm512_fmadd_pd(_mm512_fmadd_pd(vu, au, a0), inv, cx));
        ys = _mm512_cvtpd_ps(_mm512_fmadd_pd(_mm512_fmadd_pd(vu, bu, b0), inv, cy));
    };
    // The columns u of the step's first vector, and what the others add (integers: exact).
    __m512d vu0 = _mm512_add_pd(lanes, _mm512_set1_pd(u0));
    const __m512d eight = _mm512_set1_pd(8), sixteen = _mm512_set1_pd(16);
    const __m512d twentyFour = _mm512_set1_pd(24), thirtyTwo = _mm512_set1_pd(32);
    for (int k = 0; k < n; k += 8 * H, vu0 = _mm512_add_pd(vu0, thirtyTwo))
    {
        const __m512d vu1 = _mm512_add_pd(vu0, eight), vu2 = _mm512_add_pd(vu0, sixteen);
        const __m512d vu3 = _mm512_add_pd(vu0, twentyFour);
        // z is affine in u and its rounding monotonic: z >= 0 at the step's first and last
        // columns is z >= 0 in all its lanes. Then if every ray in front is valid there is
        // nothing to test.
        if (frontValid && positive && std::fma(double(u0 + k), perU[2], at0[2]) >= 0 &&
            std::fma(double(u0 + k + 8 * H - 1), perU[2], at0[2]) >= 0)
        {
            __m512d n0, n1, n2, n3;
            if (unitXi)
            {
                n0 = unitDenominator(vu0, _mm512_fmadd_pd(vu0, zu, z0));
                n1 = unitDenominator(vu1, _mm512_fmadd_pd(vu1, zu, z0));
                n2 = unitDenominator(vu2, _mm512_fmadd_pd(vu2, zu, z0));
                n3 = unitDenominator(vu3, _mm512_fmadd_pd(vu3, zu, z0));
            }
            else
            {
                __m512d q, rho;
                n0 = denominator(vu0, _mm512_fmadd_pd(vu0, zu, z0), q, rho);
                n1 = denominator(vu1, _mm512_fmadd_pd(vu1, zu, z0), q, rho);
                n2 = denominator(vu2, _mm512_fmadd_pd(vu2, zu, z0), q, rho);
                n3 = denominator(vu3, _mm512_fmadd_pd(vu3, zu, z0), q, rho);
            }
            __m256 xs[H], ys[H];
            finish(vu0, n0, xs[0], ys[0]);
            finish(vu1, n1, xs[1], ys[1]);
            finish(vu2, n2, xs[2], ys[2]);
            finish(vu3, n3, xs[3], ys[3]);
            store(k, xs, ys);
            continue;
        }
        __m512d Z0, Z1, Z2, Z3, num0, num1, num2, num3;
        const __mmask8 ok0 = front(vu0, Z0, num0), ok1 = front(vu1, Z1, num1);
        const __mmask8 ok2 = front(vu2, Z2, num2), ok3 = front(vu3, Z3, num3);
        __m256 xs[H], ys[H];
        if ((ok0 & ok1 & ok2 & ok3) == 0xff)  // the common case
        {
            finish(vu0, num0, xs[0], ys[0]);
            finish(vu1, num1, xs[1], ys[1]);
            finish(vu2, num2, xs[2], ys[2]);
            finish(vu3, num3, xs[3], ys[3]);
            store(k, xs, ys);
            continue;
        }
        // A ray behind the horizon or an invalid one: those vectors through projectRays.
        for (int h = 0; h < H; ++h)
        {
            const __m512d vu = _mm512_add_pd(vu0, _mm512_set1_pd(8. * h));
            __m512d Z, num;
            if (front(vu, Z, num) == 0xff)
            {
                finish(vu, num, xs[h], ys[h]);
                continue;
            }
            alignas(32) float bx[8], by[8];
            const v_float64 X(_mm512_fmadd_pd(vu, xu, x0)), Y(_mm512_fmadd_pd(vu, yu, y0));
            const v_float64 Zv(Z);
            projectRays<1>(camera, &X, &Y, &Zv, bx, by);
            xs[h] = _mm256_load_ps(bx), ys[h] = _mm256_load_ps(by);
        }
        store(k, xs, ys);
    }
}

/// The rows of a VIEW_PERSPECTIVE view without distortion in single precision, AVX-512, for
/// the views computed on the fly (createView): projectRays' projection, 16 pixels a vector,
/// with the estimates and their Newton steps as above. Along a row, the ray (X, Y, Z), X' =
/// fx X + s Y and Y' = fy Y are affine in the column u, and |ray|^2 = qMin + qA t^2 with t = u -
/// uMin, where uMin is the column of the row's shortest ray: every term positive, so no
/// cancellation in single precision, and t rounded once (each step's first t from double
/// precision). (Summed from the components, |ray|^2 takes two more instructions a vector.) Steps of 32 columns wholly in
/// front, where every ray in front is valid, need no test; the others go through projectRays.
/// The constants are kept as scalars and broadcast where they are used, by the loads
/// themselves: a row is set up once per block of columns, and its set-up stays short.
class PerspectiveRowF
{
public:
    /// The row's constants; `scale`, a power of two, multiplies the fast path's coordinates
    /// (32: in 1/32 pixel) exactly, folded into its constants.
    PerspectiveRowF(const ViewGeometry& g, int row, int u0, int n, float scale)
        : g_(g), u0_(u0), n_(n), unscale_(1.f / scale)
    {
        double at0[3], perU[3];
        perspectiveRowRay(g, row, at0, perU);
        const double qA = perU[0] * perU[0] + perU[1] * perU[1] + perU[2] * perU[2];
        const double qB = 2 * (at0[0] * perU[0] + at0[1] * perU[1] + at0[2] * perU[2]);
        const double qC = at0[0] * at0[0] + at0[1] * at0[1] + at0[2] * at0[2];
        // The row's shortest ray, at uMin, and the functions re-based there. A degenerate row
        // (no direction along u) keeps uMin = 0 and takes the slow path.
        uMin_ = qA > 0 ? -qB / (2 * qA) : 0;
        const double qMin = qC + qB * uMin_ / 2;
        double atMin[3];
        for (int i = 0; i < 3; ++i)
        {
            atMin[i] = at0[i] + uMin_ * perU[i];
            atMin_[i] = static_cast<float>(atMin[i]), perU_[i] = static_cast<float>(perU[i]);
        }
        qA_ = static_cast<float>(qA), qMin_ = static_cast<float>(qMin);
        a0_ = scale * static_cast<float>(g.fx * atMin[0] + g.s * atMin[1]);
        au_ = scale * static_cast<float>(g.fx * perU[0] + g.s * perU[1]);
        b0_ = scale * static_cast<float>(g.fy * atMin[1]);
        bu_ = scale * static_cast<float>(g.fy * perU[1]);
        cx_ = scale * static_cast<float>(g.cx), cy_ = scale * static_cast<float>(g.cy);
        xi_ = static_cast<float>(g.xi);
        // |ray|^2 > 0 needs no test where its least value is far from the rounding of the
        // largest (1e-3 of it, as in perspectiveMapRowAvx512) and t stays within a range where
        // it is exact to a few units in its last place.
        const double tMax = std::max(std::abs(u0 - uMin_), std::abs(u0 + n + 32 - uMin_));
        const bool positive = qA > 0 && qMin > 1e-3 * (qMin + qA * tMax * tMax) && tMax < 1e7;
        frontValid_ = g.cosHalfFov <= 0 && g.xi > 1e-6 && positive;
    }

    /// t = u - uMin of the columns u0 + k + lane + 16 h of a step, k a multiple of 32.
    CV_ALWAYS_INLINE __m512 columns(int k, int h) const
    {
        const __m512 lanes = h ? _mm512_setr_ps(16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31)
                               : _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        return _mm512_add_ps(lanes, _mm512_set1_ps(stepStart(k)));
    }

    /// Whether the fast path holds for the 32 columns from u0 + k: z >= 0 at the step's first
    /// and last columns (the same single-precision operations as the lanes', monotonic in u),
    /// so in every lane.
    CV_ALWAYS_INLINE bool inFront(int k) const
    {
        const float t = stepStart(k);
        return frontValid_ && std::fma(t, perU_[2], atMin_[2]) >= 0 &&
               std::fma(t + 31.f, perU_[2], atMin_[2]) >= 0;
    }

    /// The fast path: the scaled coordinates of the columns t, all in front.
    CV_ALWAYS_INLINE void project(const __m512& t, __m512& xs, __m512& ys) const
    {
        const __m512 Z = affine(t, 2);
        const __m512 q = _mm512_fmadd_ps(_mm512_mul_ps(t, _mm512_set1_ps(qA_)), t,
                                         _mm512_set1_ps(qMin_));
        const __m512 y = _mm512_rsqrt14_ps(q);
        const __m512 rho = _mm512_mul_ps(q, y);
        // xi rho after the Newton step, rho (1.5 xi - 0.5 xi rho y): xi in its constants.
        const __m512 c = _mm512_fmadd_ps(_mm512_mul_ps(rho, y), _mm512_set1_ps(-0.5f * xi_),
                                         _mm512_set1_ps(1.5f * xi_));
        const __m512 num = _mm512_fmadd_ps(rho, c, Z);
        const __m512 r = _mm512_rcp14_ps(num);
        const __m512 inv = _mm512_fmadd_ps(r, _mm512_fnmadd_ps(num, r, _mm512_set1_ps(1.f)), r);
        const __m512 a = _mm512_fmadd_ps(t, _mm512_set1_ps(au_), _mm512_set1_ps(a0_));
        const __m512 b = _mm512_fmadd_ps(t, _mm512_set1_ps(bu_), _mm512_set1_ps(b0_));
        xs = _mm512_fmadd_ps(a, inv, _mm512_set1_ps(cx_));
        ys = _mm512_fmadd_ps(b, inv, _mm512_set1_ps(cy_));
    }

    /// The coordinates (unscaled, exactly) of the step's columns k to min(k + 32, n), through
    /// the fast path when it holds or projectRays.
    void projectStep(int k, float* xOut, float* yOut) const
    {
        const bool fast = inFront(k);
        const CameraConstants<float> camera(g_);
        for (int h = 0; h < 2 && k + 16 * h < n_; ++h)
        {
            const __m512 t = columns(k, h);
            __m512 xs, ys;
            if (fast)
            {
                project(t, xs, ys);
                xs = _mm512_mul_ps(xs, _mm512_set1_ps(unscale_));
                ys = _mm512_mul_ps(ys, _mm512_set1_ps(unscale_));
            }
            else
            {
                const v_float32 X(affine(t, 0)), Y(affine(t, 1)), Z(affine(t, 2));
                alignas(64) float bx[16], by[16];
                projectRays<1>(camera, &X, &Y, &Z, bx, by);
                xs = _mm512_load_ps(bx), ys = _mm512_load_ps(by);
            }
            const int at = k + 16 * h;
            const __mmask16 m = at + 16 <= n_ ? __mmask16(0xffff)
                                              : static_cast<__mmask16>((1u << (n_ - at)) - 1);
            _mm512_mask_storeu_ps(xOut + at, m, xs);
            _mm512_mask_storeu_ps(yOut + at, m, ys);
        }
    }

    // The interface of EntriesAvx512.
    CV_ALWAYS_INLINE bool fast(int k) const { return inFront(k); }
    CV_ALWAYS_INLINE void project(int k, int h, __m512& xs, __m512& ys) const
    {
        project(columns(k, h), xs, ys);
    }
    int size() const { return n_; }

private:
    /// t of the step's first column, rounded once.
    CV_ALWAYS_INLINE float stepStart(int k) const { return static_cast<float>(u0_ + k - uMin_); }

    /// Component i of the rays of the columns t.
    CV_ALWAYS_INLINE __m512 affine(const __m512& t, int i) const
    {
        return _mm512_fmadd_ps(t, _mm512_set1_ps(perU_[i]), _mm512_set1_ps(atMin_[i]));
    }

    const ViewGeometry& g_;
    int u0_, n_;
    float unscale_;  ///< 1 / scale
    double uMin_;
    float atMin_[3], perU_[3];  ///< the ray atMin + t perU
    float qA_, qMin_;           ///< |ray|^2 = qMin + qA t^2
    float a0_, au_, b0_, bu_, cx_, cy_;  ///< scaled: a0 + t au is fx X + s Y, b0 + t bu fy Y
    float xi_;
    bool frontValid_;
};

/// A row of a panorama turned about the mirror axis (panoramaAboutTheAxis), AVX-512, as
/// panoramaRow computes it in single precision, with EntriesAvx512's interface: the fast path
/// holds along a row whose rays project.
class PanoramaRowF
{
public:
    /// The row's constants, scaled by `scale` (a power of two) exactly.
    PanoramaRowF(const ViewGeometry& g, int row, int u0, int n, float scale)
        : cosPu_(g.cosPuF + u0), sinPu_(g.sinPuF + u0), n_(n), unscale_(1.f / scale)
    {
        const PanoramaRow r = panoramaRowOf(g, row);
        valid_ = r.valid;
        xc_ = scale * static_cast<float>(r.xc), xs_ = scale * static_cast<float>(r.xs);
        yc_ = scale * static_cast<float>(r.yc), ys_ = scale * static_cast<float>(r.ys);
        cx_ = scale * static_cast<float>(g.cx), cy_ = scale * static_cast<float>(g.cy);
    }

    CV_ALWAYS_INLINE bool fast(int) const { return valid_; }

    /// The scaled coordinates of the columns k + 16 h to k + 16 h + 15 of a step.
    CV_ALWAYS_INLINE void project(int k, int h, __m512& x, __m512& y) const
    {
        const __m512 cu = _mm512_loadu_ps(cosPu_ + k + 16 * h);
        const __m512 su = _mm512_loadu_ps(sinPu_ + k + 16 * h);
        x = _mm512_fmadd_ps(cu, _mm512_set1_ps(xc_), _mm512_fmadd_ps(su, _mm512_set1_ps(xs_), _mm512_set1_ps(cx_)));
        y = _mm512_fmadd_ps(cu, _mm512_set1_ps(yc_), _mm512_fmadd_ps(su, _mm512_set1_ps(ys_), _mm512_set1_ps(cy_)));
    }

    /// The coordinates (unscaled, exactly) of the step's columns k to min(k + 32, n), or
    /// (-1, -1) where the row's rays do not project.
    void projectStep(int k, float* xOut, float* yOut) const
    {
        for (int h = 0; h < 2 && k + 16 * h < n_; ++h)
        {
            __m512 x = _mm512_set1_ps(-1.f), y = x;
            if (valid_)
            {
                project(k, h, x, y);
                x = _mm512_mul_ps(x, _mm512_set1_ps(unscale_));
                y = _mm512_mul_ps(y, _mm512_set1_ps(unscale_));
            }
            const int at = k + 16 * h;
            const __mmask16 m = at + 16 <= n_ ? __mmask16(0xffff)
                                              : static_cast<__mmask16>((1u << (n_ - at)) - 1);
            _mm512_mask_storeu_ps(xOut + at, m, x);
            _mm512_mask_storeu_ps(yOut + at, m, y);
        }
    }

    int size() const { return n_; }

private:
    const float *cosPu_, *sinPu_;  ///< from the row's first column u0
    int n_;
    float unscale_;  ///< 1 / scale
    bool valid_;
    float xc_, xs_, yc_, ys_, cx_, cy_;  ///< scaled
};

/// The table entries of a row's coordinates (Rays: PerspectiveRowF or PanoramaRowF), exactly
/// as encodeRow makes them, in one pass with the coordinates in registers, a step of 32
/// columns at a time: in 1/32 pixel from the projection's scaled constants, rounded, and where
/// all 32 entries of a step are whole inside, their offsets (x0 cn + y0 step, by one 16-bit
/// multiply-add of the pairs (x0, y0) and (cn, step)) and weight words (0x00200020 + 255 (fx |
/// fy << 16), see weightWord). A step off the rays' fast path or with an entry not whole
/// inside goes through Rays::projectStep and encodeRow, with x and y (paddedLength(n) each)
/// as scratch. The arrays hold paddedLength(n) values.
template <class Rays>
class EntriesAvx512
{
public:
    EntriesAvx512(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& L, float* x,
                  float* y, int* offsets, uint32_t* weights)
        : rays_(g, row, u0, n, 32.f), L_(L), x_(x), y_(y), offsets_(offsets), weights_(weights),
          // The unsigned comparisons need a source of at least two whole neighbourhoods' rows
          // and columns, and the multiply-add a row step below 2^15 bytes.
          encodeFast_(L.lastWholeX >= 0 && L.height >= 2 && L.step <= 32767)
    {
    }

    /// The entries of the columns k to min(k + 32, n), k a multiple of 32.
    CV_ALWAYS_INLINE void step(int k) const
    {
        if (encodeFast_ && rays_.fast(k))
        {
            const __m512i fractionBits = _mm512_set1_epi32(0x001f001f);
            const __m512i weightBase = _mm512_set1_epi32(0x00200020);
            const __mmask32 highWords = 0xaaaaaaaau;
            const __m512i lastX = _mm512_set1_epi32(L_.lastWholeX);
            const __m512i lastY = _mm512_set1_epi32(L_.height - 2);
            const __m512i channelsAndStep = _mm512_set1_epi32(L_.channels | (L_.step << 16));
            __m512i code[2], word[2];
            __mmask16 whole = 0xffff;
            for (int h = 0; h < 2; ++h)
            {
                __m512 xs, ys;
                rays_.project(k, h, xs, ys);
                // Out of range or NaN converts to INT_MIN, which is not whole inside.
                const __m512i ix = _mm512_cvtps_epi32(xs), iy = _mm512_cvtps_epi32(ys);
                const __m512i x0 = _mm512_srai_epi32(ix, 5), y0 = _mm512_srai_epi32(iy, 5);
                whole &= _mm512_cmple_epu32_mask(x0, lastX) & _mm512_cmple_epu32_mask(y0, lastY);
                code[h] = _mm512_madd_epi16(
                        _mm512_mask_blend_epi16(highWords, x0, _mm512_slli_epi32(y0, 16)),
                        channelsAndStep);
                const __m512i f = _mm512_and_si512(
                        _mm512_mask_blend_epi16(highWords, ix, _mm512_slli_epi32(iy, 16)),
                        fractionBits);
                word[h] = _mm512_add_epi16(_mm512_mullo_epi16(f, _mm512_set1_epi16(255)), weightBase);
            }
            if (whole == 0xffff)
            {
                for (int h = 0; h < 2; ++h)
                {
                    _mm512_storeu_si512(offsets_ + k + 16 * h, code[h]);
                    _mm512_storeu_si512(weights_ + k + 16 * h, word[h]);
                }
                return;
            }
        }
        rays_.projectStep(k, x_, y_);
        CV_CPU_OPTIMIZATION_NAMESPACE::encodeRow(x_ + k, y_ + k, std::min(32, rays_.size() - k), L_,
                                                 offsets_ + k, weights_ + k);
    }

private:
    Rays rays_;
    const SourceLayout& L_;
    float *x_, *y_;
    int* offsets_;
    uint32_t* weights_;
    bool encodeFast_;
};

/// The entries of n columns of a row from u0, as viewEntriesRow.
template <class Rays>
void entriesRowAvx512(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& L,
                      float* x, float* y, int* offsets, uint32_t* weights)
{
    const EntriesAvx512<Rays> entries(g, row, u0, n, L, x, y, offsets, weights);
    for (int k = 0; k < n; k += 32)
        entries.step(k);
}
#endif  // CV_AVX512_SKX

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

/// The weighted sums, scaled by 1024, of the channels of one pixel whose offset is >= 0.
/// Vertical pairs first: the two rows' bytes zipped put (top, bottom) of every channel and
/// column side by side for a dot product; then the columns x0 and x0 + 1 of each channel, cn
/// lanes apart, are paired for the second.
template <int cn>
inline v_int32x4 bilinearSum(const uint8_t* p, int step, uint32_t weights)
{
    const v_uint8x16 top = v_reinterpret_as_u8(v_uint64x2(load64(p), 0));
    const v_uint8x16 bottom = v_reinterpret_as_u8(v_uint64x2(load64(p + step), 0));
    v_uint8x16 pairs, unused;
    v_zip(top, bottom, pairs, unused);
    const int fy = weightFy(weights), fx = weightFx(weights);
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
void remapRowColor(const uint8_t* src, const SourceLayout& L, const int* ofs, const uint32_t* fr,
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

void remapRowGray(const uint8_t* src, const SourceLayout& L, const int* ofs, const uint32_t* fr,
                  int n, uint8_t* dst)
{
    const v_uint16x8 thirtyTwo = v_setall_u16(32);
    const v_uint16x8 lowByte = v_setall_u16(0xff);
    const v_uint32x4 byteMask = v_setall_u32(0xff);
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
        const v_uint32x4 words0 = v_load(fr + i), words1 = v_load(fr + i + 4);
        const v_uint16x8 fx = v_pack((words0 >> 8) & byteMask, (words1 >> 8) & byteMask);
        const v_uint16x8 fy = v_pack(words0 >> 24, words1 >> 24);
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

#if CV_AVX512_SKX
// AVX-512: gathers fetch the neighbourhoods of 8 or 16 pixels at once (two rows, each pixel's
// left and right neighbours in one 64- or 32-bit element), and each pixel's weights are
// spread over its lanes by byte shuffles. Same sums as the kernels above, bit for bit: the
// horizontal pairs first, t_l (32 - fx) + t_r fx, then the vertical pair with (32 - fy, fy).

/// Asks for the two source rows of a table entry ahead of their use: the gathers wait on every
/// first touch of a source line otherwise.
inline void prefetchNeighbourhood(const uint8_t* src, int step, int offset)
{
    const char* p = reinterpret_cast<const char*>(src) + std::max(offset, 0);
    _mm_prefetch(p, _MM_HINT_T0);
    _mm_prefetch(p + step, _MM_HINT_T0);
}

/// The pixels' left and right bytes of each channel side by side, per 64-bit element: 4
/// channels (l0 r0 l1 r1 l2 r2 l3 r3) or 3 and two spare bytes.
template <int cn>
inline __m512i pairChannels(const __m512i& v)
{
    const __m512i order = cn == 4 ? _mm512_set4_epi32(0x0f0b0e0a, 0x0d090c08, 0x07030602, 0x05010400)
                                  : _mm512_set4_epi32(0x0f0e0d0a, 0x0c090b08, 0x07060502, 0x04010300);
    return _mm512_shuffle_epi8(v, order);
}

/// 8 pixels whose entries are all whole inside, as 8 x 4 bytes (3 channels: the 4th is spare).
template <int cn>
inline __m256i bilinear8(const uint8_t* src, int step, const int* ofs, const uint32_t* fr)
{
    const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ofs));
    const __m512i top = _mm512_i32gather_epi64(index, src, 1);
    const __m512i bottom = _mm512_i32gather_epi64(index, src + step, 1);
    // One 64-bit element per pixel, its weight word in bytes 0-3: (32 - fx, fx, 32 - fy, fy).
    const __m512i w = _mm512_cvtepu32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(fr)));
    const __m512i wxLanes = _mm512_shuffle_epi8(w, _mm512_set4_epi32(0x09080908, 0x09080908,
                                                                      0x01000100, 0x01000100));
    // The 16-bit (32 - fy, fy) of pixel 2k (bytes 2, 3 of the lane) and of pixel 2k + 1 (10, 11).
    const __m512i wyEven = _mm512_shuffle_epi8(w, _mm512_set1_epi32(int(0x80038002u)));
    const __m512i wyOdd = _mm512_shuffle_epi8(w, _mm512_set1_epi32(int(0x800b800au)));
    // Per channel t_l (32 - fx) + t_r fx, and the same of the bottom row (at most 8160).
    const __m512i ht = _mm512_maddubs_epi16(pairChannels<cn>(top), wxLanes);
    const __m512i hb = _mm512_maddubs_epi16(pairChannels<cn>(bottom), wxLanes);
    // Each 128-bit lane holds pixels 2k and 2k + 1: (top, bottom) pairs of each, then
    // top (32 - fy) + bottom fy.
    const __m512i half = _mm512_set1_epi32(512);
    const __m512i even = _mm512_srai_epi32(
            _mm512_add_epi32(_mm512_madd_epi16(_mm512_unpacklo_epi16(ht, hb), wyEven), half), 10);
    const __m512i odd = _mm512_srai_epi32(
            _mm512_add_epi32(_mm512_madd_epi16(_mm512_unpackhi_epi16(ht, hb), wyOdd), half), 10);
    // packus keeps each lane's pixels 2k, 2k + 1 in order.
    return _mm512_cvtepi16_epi8(_mm512_packus_epi32(even, odd));
}

template <int cn>
void remapRowColorAvx512(const uint8_t* src, const SourceLayout& L, const int* ofs,
                         const uint32_t* fr, int n, uint8_t* dst, const int* ahead, int nAhead)
{
    int i = 0;
    for (; i + 8 <= n; i += 8)
    {
        if (i < nAhead)
            prefetchNeighbourhood(src, L.step, ahead[i]);
        const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ofs + i));
        if (_mm256_movemask_ps(_mm256_castsi256_ps(index)))  // an entry not whole inside
        {
            for (int k = 0; k < 8; ++k)
                remapPixelScalar(src, L, ofs[i + k], fr[i + k], dst + (i + k) * cn);
            continue;
        }
        const __m256i pixels = bilinear8<cn>(src, L.step, ofs + i, fr + i);
        if (cn == 4)
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + i * cn), pixels);
        else
        {
            // Drop the spare bytes: 12 per 128-bit lane, then the lanes joined, 24 bytes stored.
            const __m256i packed = _mm256_shuffle_epi8(
                    pixels, _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,
                                             0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1));
            const __m256i joined =
                    _mm256_permutevar8x32_epi32(packed, _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 7, 7));
            _mm256_mask_storeu_epi8(dst + i * cn, 0x00ffffff, joined);
        }
    }
    for (; i < n; ++i)
        remapPixelScalar(src, L, ofs[i], fr[i], dst + i * cn);
}

/// One channel, 16 pixels at a time: a 32-bit gather per row reads the left and right
/// neighbours (and two bytes more, which lastWholeX leaves room for).
void remapRowGrayAvx512(const uint8_t* src, const SourceLayout& L, const int* ofs,
                        const uint32_t* fr, int n, uint8_t* dst, const int* ahead, int nAhead)
{
    const __m512i half = _mm512_set1_epi32(512), lowWord = _mm512_set1_epi32(0xffff);
    // The 16-bit (32 - fy, fy) of each weight word (its bytes 2 and 3).
    const __m512i verticalOrder = _mm512_set4_epi32(int(0x800f800eu), int(0x800b800au),
                                                    int(0x80078006u), int(0x80038002u));
    int i = 0;
    for (; i + 16 <= n; i += 16)
    {
        if (i < nAhead)
            prefetchNeighbourhood(src, L.step, ahead[i]);
        const __m512i index = _mm512_loadu_si512(ofs + i);
        if (_mm512_movepi32_mask(index))
        {
            for (int k = 0; k < 16; ++k)
                remapPixelScalar(src, L, ofs[i + k], fr[i + k], dst + i + k);
            continue;
        }
        const __m512i top = _mm512_i32gather_epi32(index, src, 1);
        const __m512i bottom = _mm512_i32gather_epi32(index, src + L.step, 1);
        const __m512i w = _mm512_loadu_si512(fr + i);
        // (32 - fx, fx, 0, 0): the two spare bytes of each element weigh nothing.
        const __m512i wx = _mm512_and_si512(w, lowWord);
        const __m512i wy = _mm512_shuffle_epi8(w, verticalOrder);
        const __m512i ht = _mm512_maddubs_epi16(top, wx), hb = _mm512_maddubs_epi16(bottom, wx);
        const __m512i pairs = _mm512_or_si512(ht, _mm512_slli_epi32(hb, 16));
        const __m512i sums =
                _mm512_srai_epi32(_mm512_add_epi32(_mm512_madd_epi16(pairs, wy), half), 10);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + i), _mm512_cvtepi32_epi8(sums));
    }
    for (; i < n; ++i)
        remapPixelScalar(src, L, ofs[i], fr[i], dst + i);
}
#endif  // CV_AVX512_SKX

}  // namespace

void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y)
{
    projectViewRowWhole<double>(g, row, u0, n, x, y);
}

void viewEntriesRow(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& src,
                    float* x, float* y, int* offsets, uint32_t* weights)
{
#if CV_AVX512_SKX
    if (g.view == kPerspective && !g.distorted)
    {
        entriesRowAvx512<PerspectiveRowF>(g, row, u0, n, src, x, y, offsets, weights);
        return;
    }
    if (g.view == kCylindrical && panoramaAboutTheAxis(g))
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
    if (g.view == kPerspective && !g.distorted)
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
    switch (layout.channels)
    {
    case 1: remapRowGrayAvx512(src, layout, offsets, weights, n, dst, ahead, nAhead); break;
    case 3: remapRowColorAvx512<3>(src, layout, offsets, weights, n, dst, ahead, nAhead); break;
    default: remapRowColorAvx512<4>(src, layout, offsets, weights, n, dst, ahead, nAhead); break;
    }
    return;
#else
    (void)ahead, (void)nAhead;
#endif
    switch (layout.channels)
    {
    case 1: remapRowGray(src, layout, offsets, weights, n, dst); break;
    case 3: remapRowColor<3>(src, layout, offsets, weights, n, dst); break;
    default: remapRowColor<4>(src, layout, offsets, weights, n, dst); break;
    }
}

#endif  // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
}  // namespace detail
}  // namespace omnipara
}  // namespace cv
