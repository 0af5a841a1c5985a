// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// The unwarping kernels in raw AVX-512 intrinsics: the one place of the module where SIMD code
// is not written in OpenCV's universal intrinsics, which have no gather of 64-bit elements at
// byte offsets (v_lut indexes whole elements), no 14-bit reciprocal estimates with mask
// registers and no byte permute across two registers (AVX-512 VBMI's, for the windows of
// WindowTile). Each kernel has a universal-intrinsics counterpart in unwarp_kernels.simd.hpp,
// which runs instead on other CPUs and where OMNIPARA_UNIVERSAL_INTRINSICS=1 (see
// useRawIntrinsics): the tests run both, and `omnipara_perf_unwarp` times both side by side
// (BM_Frame/universal and BM_Maps/universal against BM_Frame/omnipara and BM_Maps/omnipara;
// docs/performance.md). Included by unwarp_kernels.simd.hpp inside its anonymous namespace
// when it is compiled for AVX512_SKX, after the universal kernels that these fall back on; no
// include guard, as that file has none.

/// A row of a VIEW_PERSPECTIVE view without distortion in double precision, AVX-512, stored
/// as float (the CV_32F maps): the projection of projectRays with its constants folded into
/// the row. Along a row the ray (X, Y, Z) is affine in u, and so are X' = fx X + s Y and
/// Y' = fy Y, and |ray|^2 is a quadratic in u: per pixel x = X' / (Z + xi rho) + cx,
/// y = Y' / (Z + xi rho) + cy, with rho = sqrt(q) and the division from the 14-bit estimates
/// and one Newton step each (as squareRoot and reciprocal), masks in mask registers, and no
/// select where every lane is valid. The estimates after their Newton step (below 2^-27
/// relative each, and xi rho <= Z + xi rho in front of the mirror) move a coordinate by less
/// than 1.5e-8 |x - cx|, 3e-5 px where |x - cx| < 2000. A vector with a ray behind the
/// mirror's horizon (z < 0) or an invalid one goes through projectRays.
class PerspectiveMapRow
{
public:
    /// 32 pixels a step, stage by stage over four vectors: the chain of a vector is long (two
    /// estimates and their Newton steps), and four of them side by side keep both vector ports
    /// busy where one after the other would wait on it.
    static constexpr int H = 4;

    PerspectiveMapRow(const ViewGeometry& g, int row, int u0, int n, float* xOut, float* yOut)
        : camera_(g), u0_(u0), n_(n), xOut_(xOut), yOut_(yOut)
    {
        perspectiveRowRay(g, row, at0_, perU_);
        x0_ = _mm512_set1_pd(at0_[0]), xu_ = _mm512_set1_pd(perU_[0]);
        y0_ = _mm512_set1_pd(at0_[1]), yu_ = _mm512_set1_pd(perU_[1]);
        z0_ = _mm512_set1_pd(at0_[2]), zu_ = _mm512_set1_pd(perU_[2]);
        a0_ = _mm512_set1_pd(g.fx * at0_[0] + g.s * at0_[1]);
        au_ = _mm512_set1_pd(g.fx * perU_[0] + g.s * perU_[1]);
        b0_ = _mm512_set1_pd(g.fy * at0_[1]), bu_ = _mm512_set1_pd(g.fy * perU_[1]);
        cx_ = _mm512_set1_pd(g.cx), cy_ = _mm512_set1_pd(g.cy), xi_ = _mm512_set1_pd(g.xi);
        cosHalfFov_ = _mm512_set1_pd(g.cosHalfFov);
        // In front (z >= 0) a ray is valid when it projects (rho > 0) if the field of view is
        // at least a hemisphere and xi > 0: then z >= rho cosHalfFov and z + xi rho > tiny rho
        // hold.
        frontValid_ = g.cosHalfFov <= 0 && g.xi > 1e-12;
        unitXi_ = g.xi == 1;
        // q > 0 along the whole row unless its least value, qc - qb^2 / (4 qa) at
        // u = -qb / (2 qa), is not clearly above the rounding of the quadratic's terms (1e-15
        // of their sizes): then rho > 0 needs no test per vector.
        const double qA = perU_[0] * perU_[0] + perU_[1] * perU_[1] + perU_[2] * perU_[2];
        const double qB = 2 * (at0_[0] * perU_[0] + at0_[1] * perU_[1] + at0_[2] * perU_[2]);
        const double qC = at0_[0] * at0_[0] + at0_[1] * at0_[1] + at0_[2] * at0_[2];
        const double uMax = std::max(std::abs(double(u0)), std::abs(double(u0) + n + 32));
        positive_ = qA > 0 &&
                    qC - qB * qB / (4 * qA) > 1e-8 * (qA * uMax * uMax + std::abs(qB) * uMax + qC);
        qa_ = _mm512_set1_pd(qA), qb_ = _mm512_set1_pd(qB), qc_ = _mm512_set1_pd(qC);
    }

    /// The coordinates of the columns u0 + k to u0 + min(k + 32, n), k a multiple of 32.
    void step(int k) const
    {
        // The columns u of the step's vectors (integers: exact).
        const __m512d vu0 = _mm512_add_pd(_mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7),
                                          _mm512_set1_pd(u0_ + k));
        const __m512d vu1 = _mm512_add_pd(vu0, _mm512_set1_pd(8));
        const __m512d vu2 = _mm512_add_pd(vu0, _mm512_set1_pd(16));
        const __m512d vu3 = _mm512_add_pd(vu0, _mm512_set1_pd(24));
        __m256 xs[H], ys[H];
        if (wholeStepInFront(k))
        {
            __m512d n0, n1, n2, n3;
            if (unitXi_)
            {
                n0 = unitDenominator(vu0, _mm512_fmadd_pd(vu0, zu_, z0_));
                n1 = unitDenominator(vu1, _mm512_fmadd_pd(vu1, zu_, z0_));
                n2 = unitDenominator(vu2, _mm512_fmadd_pd(vu2, zu_, z0_));
                n3 = unitDenominator(vu3, _mm512_fmadd_pd(vu3, zu_, z0_));
            }
            else
            {
                __m512d q, rho;
                n0 = denominator(vu0, _mm512_fmadd_pd(vu0, zu_, z0_), q, rho);
                n1 = denominator(vu1, _mm512_fmadd_pd(vu1, zu_, z0_), q, rho);
                n2 = denominator(vu2, _mm512_fmadd_pd(vu2, zu_, z0_), q, rho);
                n3 = denominator(vu3, _mm512_fmadd_pd(vu3, zu_, z0_), q, rho);
            }
            finish(vu0, n0, xs[0], ys[0]);
            finish(vu1, n1, xs[1], ys[1]);
            finish(vu2, n2, xs[2], ys[2]);
            finish(vu3, n3, xs[3], ys[3]);
            store(k, xs, ys);
            return;
        }
        __m512d Z0, Z1, Z2, Z3, num0, num1, num2, num3;
        const __mmask8 ok0 = front(vu0, Z0, num0), ok1 = front(vu1, Z1, num1);
        const __mmask8 ok2 = front(vu2, Z2, num2), ok3 = front(vu3, Z3, num3);
        if ((ok0 & ok1 & ok2 & ok3) == 0xff)  // the common case
        {
            finish(vu0, num0, xs[0], ys[0]);
            finish(vu1, num1, xs[1], ys[1]);
            finish(vu2, num2, xs[2], ys[2]);
            finish(vu3, num3, xs[3], ys[3]);
            store(k, xs, ys);
            return;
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
            const v_float64 X(_mm512_fmadd_pd(vu, xu_, x0_)), Y(_mm512_fmadd_pd(vu, yu_, y0_));
            const v_float64 Zv(Z), Q = squaredLength(X, Y, Zv);
            projectRays<1>(camera_, &X, &Y, &Zv, &Q, bx, by);
            xs[h] = _mm256_load_ps(bx), ys[h] = _mm256_load_ps(by);
        }
        store(k, xs, ys);
    }

private:
    /// Whether every ray of the step's 32 columns is in front and valid, so that there is
    /// nothing to test: z is affine in u and its rounding monotonic, so z >= 0 at the step's
    /// first and last columns is z >= 0 in all its lanes.
    bool wholeStepInFront(int k) const
    {
        return frontValid_ && positive_ && std::fma(double(u0_ + k), perU_[2], at0_[2]) >= 0 &&
               std::fma(double(u0_ + k + 8 * H - 1), perU_[2], at0_[2]) >= 0;
    }

    /// The denominator z + xi rho of the columns vu, and q and rho = q / sqrt(q):
    /// t = q y0 and y0 (1.5 - 0.5 q y0^2) = y0 (1.5 - 0.5 t y0).
    CV_ALWAYS_INLINE __m512d denominator(const __m512d& vu, const __m512d& Z, __m512d& q,
                                         __m512d& rho) const
    {
        q = _mm512_fmadd_pd(_mm512_fmadd_pd(vu, qa_, qb_), vu, qc_);
        const __m512d y = _mm512_rsqrt14_pd(q);
        const __m512d t = _mm512_mul_pd(q, y);
        rho = _mm512_mul_pd(t, _mm512_fmadd_pd(_mm512_mul_pd(t, y), _mm512_set1_pd(-0.5),
                                               _mm512_set1_pd(1.5)));
        return _mm512_fmadd_pd(xi_, rho, Z);
    }

    /// The same for xi = 1 (the paracatadioptric camera): z + t (1.5 - 0.5 t y0), one product
    /// less.
    CV_ALWAYS_INLINE __m512d unitDenominator(const __m512d& vu, const __m512d& Z) const
    {
        const __m512d q = _mm512_fmadd_pd(_mm512_fmadd_pd(vu, qa_, qb_), vu, qc_);
        const __m512d y = _mm512_rsqrt14_pd(q);
        const __m512d t = _mm512_mul_pd(q, y);
        return _mm512_fmadd_pd(t, _mm512_fmadd_pd(_mm512_mul_pd(t, y), _mm512_set1_pd(-0.5),
                                                  _mm512_set1_pd(1.5)),
                               Z);
    }

    /// The first stage of a vector: z, the denominator z + xi rho, and the lanes in front and
    /// valid.
    CV_ALWAYS_INLINE __mmask8 front(const __m512d& vu, __m512d& Z, __m512d& num) const
    {
        Z = _mm512_fmadd_pd(vu, zu_, z0_);
        __m512d q, rho;
        num = denominator(vu, Z, q, rho);
        const __m512d zero = _mm512_setzero_pd();
        __mmask8 ok = _mm512_cmp_pd_mask(Z, zero, _CMP_GE_OQ);
        if (!positive_)  // q > 0: rho > 0 (and not NaN)
            ok &= _mm512_cmp_pd_mask(q, zero, _CMP_GT_OQ);
        if (!frontValid_)
            ok &= _mm512_cmp_pd_mask(Z, _mm512_mul_pd(rho, cosHalfFov_), _CMP_GE_OQ) &
                  _mm512_cmp_pd_mask(num, _mm512_mul_pd(rho, _mm512_set1_pd(1e-12)), _CMP_GT_OQ);
        return ok;
    }

    /// The coordinates of the columns vu from their denominator, as floats.
    CV_ALWAYS_INLINE void finish(const __m512d& vu, const __m512d& num, __m256& xs,
                                 __m256& ys) const
    {
        const __m512d r = _mm512_rcp14_pd(num);
        const __m512d inv = _mm512_fmadd_pd(r, _mm512_fnmadd_pd(num, r, _mm512_set1_pd(1.)), r);
        xs = _mm512_cvtpd_ps(_mm512_fmadd_pd(_mm512_fmadd_pd(vu, au_, a0_), inv, cx_));
        ys = _mm512_cvtpd_ps(_mm512_fmadd_pd(_mm512_fmadd_pd(vu, bu_, b0_), inv, cy_));
    }

    /// Stores the step's coordinates, exactly those of columns below n.
    CV_ALWAYS_INLINE void store(int k, const __m256* xs, const __m256* ys) const
    {
        for (int j = 0; j < H / 2 && k + 16 * j < n_; ++j)
        {
            const int at = k + 16 * j;
            if (at + 16 <= n_)  // two 256-bit stores each: no shuffle to join them
            {
                _mm256_storeu_ps(xOut_ + at, xs[2 * j]);
                _mm256_storeu_ps(xOut_ + at + 8, xs[2 * j + 1]);
                _mm256_storeu_ps(yOut_ + at, ys[2 * j]);
                _mm256_storeu_ps(yOut_ + at + 8, ys[2 * j + 1]);
            }
            else
            {
                const __m512 xv = _mm512_insertf32x8(_mm512_castps256_ps512(xs[2 * j]), xs[2 * j + 1], 1);
                const __m512 yv = _mm512_insertf32x8(_mm512_castps256_ps512(ys[2 * j]), ys[2 * j + 1], 1);
                const __mmask16 m = static_cast<__mmask16>((1u << (n_ - at)) - 1);
                _mm512_mask_storeu_ps(xOut_ + at, m, xv);
                _mm512_mask_storeu_ps(yOut_ + at, m, yv);
            }
        }
    }

    const CameraConstants<double> camera_;
    int u0_, n_;
    float *xOut_, *yOut_;
    double at0_[3], perU_[3];  ///< the ray at0 + u perU of column u
    __m512d x0_, xu_, y0_, yu_, z0_, zu_;  ///< its components, broadcast
    __m512d a0_, au_, b0_, bu_;            ///< a0 + u au is fx X + s Y, b0 + u bu fy Y
    __m512d cx_, cy_, xi_, cosHalfFov_;
    __m512d qa_, qb_, qc_;  ///< |ray|^2 = (qa u + qb) u + qc
    bool frontValid_, unitXi_, positive_;
};

/// VIEW_PERSPECTIVE without distortion, AVX-512, stored as float (the CV_32F maps), as
/// PerspectiveMapRow computes it. Writes exactly n values of x and y.
void perspectiveMapRowAvx512(const ViewGeometry& g, int row, int u0, int n, float* xOut,
                             float* yOut)
{
    const PerspectiveMapRow rays(g, row, u0, n, xOut, yOut);
    for (int k = 0; k < n; k += 8 * PerspectiveMapRow::H)
        rays.step(k);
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
                const v_float32 Q = squaredLength(X, Y, Z);
                alignas(64) float bx[16], by[16];
                projectRays<1>(camera, &X, &Y, &Z, &Q, bx, by);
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

// AVX-512, 3 and 4 channels: gathers fetch the neighbourhoods of 8 pixels at once (two rows,
// each pixel's left and right neighbours in one 64-bit element), and each pixel's weights are
// spread over its lanes by byte shuffles. Same sums as the kernels above, bit for bit: the
// horizontal pairs first, t_l (32 - fx) + t_r fx, then the vertical pair with (32 - fy, fy).
// One channel has no gather kernel: gray frames take the windows below where the CPU has
// AVX-512 VBMI, and remapRowGray's scalar loads otherwise.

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

// The windows' kernels (remapWindowBand8u) need AVX-512 VBMI, which the AVX-512 compilation
// does not assume: these functions enable it for themselves, and run only where useByteWindows
// found it (SourceLayout::byteWindows).
#define OMNIPARA_TARGET_VBMI __attribute__((target("avx512vbmi")))

/// The 16-bit fractions fx | fy << 8 of 16 pixels (zero-extended to their 32-bit lanes) as
/// their weight words (weightWord).
OMNIPARA_TARGET_VBMI inline __m512i weightWords(const __m512i& fractions)
{
    // (0, fx, 0, fy), then (32 - fx, 0, 32 - fy, 0) added.
    const __m512i ends = _mm512_shuffle_epi8(
            fractions, _mm512_set4_epi32(0x0d800c80, 0x09800880, 0x05800480, 0x01800080));
    return _mm512_add_epi32(
            ends, _mm512_sub_epi32(_mm512_set1_epi32(32 << 16 | 32), _mm512_srli_epi32(ends, 8)));
}

/// Per 32-bit lane, the bytes (a, b, c, d) of a pixel's neighbourhood (top left, top right,
/// bottom left, bottom right) of one channel interpolated with the lane's weight word, as
/// remapRowGray does (cv::remap's rounding).
OMNIPARA_TARGET_VBMI inline __m512i interpolate(const __m512i& squares, const __m512i& words)
{
    // weightWord's bytes as (32 - fx, fx) twice, and as the 16-bit (32 - fy, fy).
    const __m512i across = _mm512_shuffle_epi8(
            words, _mm512_set4_epi32(0x0d0c0d0c, 0x09080908, 0x05040504, 0x01000100));
    const __m512i down = _mm512_shuffle_epi8(
            words, _mm512_set4_epi32(int(0x800f800eu), int(0x800b800au), int(0x80078006u),
                                     int(0x80038002u)));
    const __m512i sums = _mm512_madd_epi16(_mm512_maddubs_epi16(squares, across), down);
    return _mm512_srli_epi32(_mm512_add_epi32(sums, _mm512_set1_epi32(512)), 10);
}

/// A gray tile with a window. Its rows 0 to 3 go into one register and 4 to 7 into another,
/// one row a 128-bit lane, so that byte 16 r + c of the pair is the window's row r, column c;
/// one permute picks 16 pixels' neighbourhoods (a 32-bit lane each) out of the pair.
OMNIPARA_TARGET_VBMI inline void windowTile(const uint8_t* src, const SourceLayout& L,
                                            const GrayWindowTile& tile, uint8_t* out,
                                            size_t dstStep)
{
    static_assert(GrayWindowTile::kColumns == 8 && GrayWindowTile::kRows == 8 &&
                          GrayWindowTile::kRowBytes == 16,
                  "a window row a 128-bit lane, two tile rows of pixels a register");
    const uint8_t* const w = src + tile.base;
    auto row = [&](int r) {
        return _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + r * L.step));
    };
    auto rows = [&](int r) {  // the window's rows r to r + 3 (the lanes constants)
        const __m512i two = _mm512_inserti32x4(_mm512_zextsi128_si512(row(r)), row(r + 1), 1);
        return _mm512_inserti32x4(_mm512_inserti32x4(two, row(r + 2), 2), row(r + 3), 3);
    };
    const __m512i upper = rows(0), lower = rows(4);
    const __m512i indices = _mm512_loadu_si512(tile.index);
    // Lane j takes index byte j of its 16 pixels in all four bytes, plus (0, 1, 16, 17).
    const __m512i lanes = _mm512_mullo_epi32(
            _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
            _mm512_set1_epi32(0x01010101));
    const __m512i neighbours = _mm512_set1_epi32(17 << 24 | 16 << 16 | 1 << 8);
    for (int q = 0; q < 4; ++q)  // the tile's rows 2q and 2q + 1
    {
        const __m512i ofPixel = _mm512_permutexvar_epi8(
                _mm512_add_epi8(lanes, _mm512_set1_epi8(char(16 * q))), indices);
        const __m512i squares =
                _mm512_permutex2var_epi8(upper, _mm512_add_epi8(ofPixel, neighbours), lower);
        const __m512i words = weightWords(_mm512_cvtepu16_epi32(
                _mm256_loadu_si256(reinterpret_cast<const __m256i*>(tile.fraction + 16 * q))));
        const __m128i pixels = _mm512_cvtepi32_epi8(interpolate(squares, words));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 2 * q * dstStep), pixels);
        _mm_storeh_pd(reinterpret_cast<double*>(out + (2 * q + 1) * dstStep),
                      _mm_castsi128_pd(pixels));
    }
}

/// A tile of 3 or 4 channels with a window. Its rows 0 and 1 go into one register and 2 and 3
/// into another, so that byte 32 r + c of the pair is the window's row r, byte c; one permute
/// picks 4 pixels' neighbourhoods (a 128-bit lane each, a 32-bit lane a channel) out of the
/// pair.
template <int cn>
OMNIPARA_TARGET_VBMI inline void colorWindowTile(const uint8_t* src, const SourceLayout& L,
                                                 const ColorWindowTile& tile, uint8_t* out,
                                                 size_t dstStep)
{
    static_assert(ColorWindowTile::kColumns == 4 && ColorWindowTile::kRowBytes == 32,
                  "a tile row of pixels a register, two window rows a register");
    const uint8_t* const w = src + tile.base;
    auto rows = [&](int r) {  // the window's rows r and r + 1
        const __m256i first = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + r * L.step));
        const __m256i second =
                _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + (r + 1) * L.step));
        return _mm512_inserti64x4(_mm512_zextsi256_si512(first), second, 1);
    };
    const __m512i upper = rows(0), lower = rows(2);
    const __m512i indices =
            _mm512_zextsi128_si512(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(tile.index)));
    // Channel c of a lane's pixel takes the bytes (c, c + cn, 32 + c, 32 + c + cn) from its
    // top-left (the fourth channel of 3 repeats the third, and is dropped).
    auto quad = [](int c) {
        c = std::min(c, cn - 1);
        return (32 + c + cn) << 24 | (32 + c) << 16 | (c + cn) << 8 | c;
    };
    const __m512i neighbours = _mm512_set4_epi32(quad(3), quad(2), quad(1), quad(0));
    // Each 128-bit lane p takes pixel p of a tile row: in each of its bytes (of the indices),
    // and in each of its 32-bit lanes (of the weight words).
    const __m512i byteOfLane = _mm512_setr_epi32(0, 0, 0, 0, 0x01010101, 0x01010101, 0x01010101,
                                                 0x01010101, 0x02020202, 0x02020202, 0x02020202,
                                                 0x02020202, 0x03030303, 0x03030303, 0x03030303,
                                                 0x03030303);
    const __m512i wordOfLane = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    const __m512i words = weightWords(_mm512_zextsi256_si512(_mm256_cvtepu16_epi32(
            _mm_loadu_si128(reinterpret_cast<const __m128i*>(tile.fraction)))));
    for (int k = 0; k < ColorWindowTile::kRows; ++k)
    {
        const int first = k * ColorWindowTile::kColumns;  // the row's first pixel
        const __m512i ofPixel = _mm512_permutexvar_epi8(
                _mm512_add_epi8(byteOfLane, _mm512_set1_epi8(char(first))), indices);
        const __m512i squares =
                _mm512_permutex2var_epi8(upper, _mm512_add_epi8(ofPixel, neighbours), lower);
        const __m512i pixelWords = _mm512_permutexvar_epi32(
                _mm512_add_epi32(wordOfLane, _mm512_set1_epi32(first)), words);
        const __m128i pixels = _mm512_cvtepi32_epi8(interpolate(squares, pixelWords));
        uint8_t* const row = out + k * dstStep;
        if (cn == 4)
            _mm_storeu_si128(reinterpret_cast<__m128i*>(row), pixels);
        else  // the three channels of each pixel, 12 bytes
            _mm_mask_storeu_epi8(row, 0x0fff,
                                 _mm_shuffle_epi8(pixels, _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9,
                                                                        10, 12, 13, 14, -1, -1,
                                                                        -1, -1)));
    }
}

OMNIPARA_TARGET_VBMI inline void windowTile(const uint8_t* src, const SourceLayout& L,
                                            const ColorWindowTile& tile, uint8_t* out,
                                            size_t dstStep)
{
    if (L.channels == 3)
        colorWindowTile<3>(src, L, tile, out, dstStep);
    else
        colorWindowTile<4>(src, L, tile, out, dstStep);
}

/// remapWindowBand8u where the CPU has AVX-512 VBMI, for a band whose every tile has a window.
template <class Tile>
OMNIPARA_TARGET_VBMI void remapWindowBandVbmi(const uint8_t* src, const SourceLayout& L,
                                              const WindowBand<Tile>& band, uint8_t* dst,
                                              size_t dstStep)
{
    for (int t = 0; t < band.n; ++t)
        windowTile(src, L, band.tiles[t], dst + t * Tile::kColumns * L.channels, dstStep);
}

#undef OMNIPARA_TARGET_VBMI
