// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#include "precomp.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "unwarp_view.hpp"

#include "intrinsics.hpp"
#include "unwarp_kernels.simd.hpp"
#include "unwarp_kernels.simd_declarations.hpp"

namespace cv {
namespace omnipara {
namespace detail {

static_assert(int(kPerspective) == int(VIEW_PERSPECTIVE) &&
                      int(kCylindrical) == int(VIEW_CYLINDRICAL) &&
                      int(kLongLat) == int(VIEW_LONGLAT) &&
                      int(kStereographic) == int(VIEW_STEREOGRAPHIC),
              "ViewKind must be UnwarpViews");

namespace {

/// A 3x3 single-channel CV_32F / CV_64F matrix of finite values, as double.
Matx33d readMatrix3x3(InputArray A, const char* caller, const char* name)
{
    const Mat m = A.getMat();
    if (m.rows != 3 || m.cols != 3 || m.channels() != 1 ||
        (m.depth() != CV_32F && m.depth() != CV_64F))
        CV_Error(Error::StsBadArg, cv::format("%s: %s must be 3x3 single-channel CV_32F or "
                                              "CV_64F, got %dx%d with %d channels",
                                              caller, name, m.rows, m.cols, m.channels()));
    Matx33d out;
    m.convertTo(out, CV_64F);
    if (!cv::checkRange(out, true))
        CV_Error(Error::StsBadArg, cv::format("%s: %s contains NaN or Inf", caller, name));
    return out;
}

/// The `count` values of a vector in any layout (row, column, channels, not continuous), as
/// one continuous column of CV_64F.
Mat valuesAsColumn(const Mat& m, int count)
{
    Mat column;
    (m.isContinuous() ? m : m.clone()).reshape(1, count).convertTo(column, CV_64F);
    return column;
}

/// Rodrigues' formula: the rotation by |r| about r.
Matx33d rotationFromVector(const Vec3d& r)
{
    const double theta = cv::norm(r);
    if (theta < 1e-300)
        return Matx33d::eye();
    const Vec3d k = r / theta;
    const Matx33d cross(0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0);
    return Matx33d::eye() * std::cos(theta) + (1 - std::cos(theta)) * (Matx33d(k * k.t())) +
           std::sin(theta) * cross;
}

/// The cosine of the angle to the mirror axis at which rays reach the normalised radius r,
/// -1 when no ray does. The radius of the unified model, sin(theta) / (cos(theta) + xi),
/// increases with theta while 1 + xi cos(theta) > 0, up to its supremum there.
double cosOfAngleAtRadius(double r, double xi)
{
    if (!std::isfinite(r))
        return -1;
    const double thetaMax = xi > 1 ? std::acos(-1 / xi) : CV_PI;
    auto radius = [xi](double theta) {
        const double d = std::cos(theta) + xi;
        return d > 0 ? std::sin(theta) / d : std::numeric_limits<double>::infinity();
    };
    if (radius(thetaMax * (1 - 1e-12)) <= r)
        return -1;
    double lo = 0, hi = thetaMax;
    for (int i = 0; i < 100 && hi - lo > 1e-15; ++i)
    {
        const double mid = (lo + hi) / 2;
        (radius(mid) < r ? lo : hi) = mid;
    }
    return std::cos(lo);
}

}  // namespace

ViewCamera::ViewCamera(InputArray K, InputArray D, double xi, InputArray newK, Size size,
                       int view, double fieldOfView, const char* caller)
    : size_(size)
{
    ViewGeometry& g = geometry_;
    sceneFrame_ = (view & VIEW_CAMERA_FRAME) == 0;
    view &= ~VIEW_CAMERA_FRAME;
    if (view != kPerspective && view != kCylindrical && view != kLongLat && view != kStereographic)
        CV_Error(Error::StsBadArg, cv::format("%s: unknown view %d (VIEW_PERSPECTIVE, "
                                              "VIEW_CYLINDRICAL, VIEW_LONGLAT or "
                                              "VIEW_STEREOGRAPHIC, optionally with "
                                              "VIEW_CAMERA_FRAME)", caller, view));
    g.view = view;
    g.rawIntrinsics = useRawIntrinsics();
    checkViewSize(size, caller, "the view's size");
    g.width = size.width;

    const CameraArrays camera = CameraArrays::read(K, D, xi, caller);
    const Matx33d& k = camera.K;
    g.fx = k(0, 0), g.s = k(0, 1), g.cx = k(0, 2), g.fy = k(1, 1), g.cy = k(1, 2);
    g.k1 = camera.D[0], g.k2 = camera.D[1], g.p1 = camera.D[2], g.p2 = camera.D[3];
    g.distorted = camera.D != Vec4d::all(0);
    g.xi = xi;
    if (!(fieldOfView > 0 && fieldOfView <= 360))
        CV_Error(Error::StsOutOfRange, cv::format("%s: fieldOfView must be in (0, 360] "
                                                  "degrees, got %g", caller, fieldOfView));
    g.cosHalfFov = fieldOfView == 360 ? -1 : std::cos(fieldOfView * CV_PI / 360);
    // Beyond the radius where the radial distortion folds over, a source pixel would show two
    // rays: those rays are cut like the ones outside the field of view.
    g.cosHalfFov = std::max(g.cosHalfFov, cosOfAngleAtRadius(
        distortionMonotonicRadius(Vec4d(g.k1, g.k2, g.p1, g.p2)), xi));

    const Matx33d nk = readMatrix3x3(newK, caller, "newK");
    if (view != kPerspective && (nk(2, 0) != 0 || nk(2, 1) != 0 || nk(2, 2) != 1))
        CV_Error(Error::StsBadArg, cv::format("%s: newK of a cylindrical, longlat or "
                                              "stereographic view must have last row (0, 0, 1)",
                                              caller));
    // Invertible: an inverse that is finite and inverts (a determinant threshold would depend
    // on the scale of the entries, which differ by orders of magnitude here).
    const Matx33d ki = nk.inv(DECOMP_LU);
    if (!cv::checkRange(ki, true) || cv::norm(nk * ki - Matx33d::eye(), NORM_INF) > 1e-9)
        CV_Error(Error::StsBadArg, cv::format("%s: newK must be invertible", caller));
    for (int i = 0; i < 9; ++i)
        g.newKInv[i] = ki.val[i];

    setRotation(Matx33d::eye());

    if (view == kCylindrical || view == kLongLat)
    {
        // cos and sin of the column terms a u of p and q (newK^-1's first column).
        const int n = paddedLength(size.width);
        tables_.resize(4 * static_cast<size_t>(n));
        tablesF_.resize(tables_.size());
        for (int u = 0; u < n; ++u)
        {
            const double pu = ki(0, 0) * u, qu = ki(1, 0) * u;
            const double t[4] = {std::cos(pu), std::sin(pu), std::cos(qu), std::sin(qu)};
            for (int j = 0; j < 4; ++j)
            {
                tables_[j * n + u] = t[j];
                tablesF_[j * n + u] = static_cast<float>(t[j]);
            }
        }
        g.cosPu = &tables_[0], g.sinPu = &tables_[n], g.cosQu = &tables_[2 * n];
        g.sinQu = &tables_[3 * n];
        g.cosPuF = &tablesF_[0], g.sinPuF = &tablesF_[n], g.cosQuF = &tablesF_[2 * n];
        g.sinQuF = &tablesF_[3 * n];
        rowTables_.resize(2 * static_cast<size_t>(size.height));
        for (int v = 0; v < size.height; ++v)
        {
            const double pv = ki(0, 1) * v + ki(0, 2);
            rowTables_[v] = std::cos(pv), rowTables_[size.height + v] = std::sin(pv);
        }
        g.cosPv = &rowTables_[0], g.sinPv = &rowTables_[size.height];
    }
}

bool useRawIntrinsics()
{
    const char* universal = std::getenv("OMNIPARA_UNIVERSAL_INTRINSICS");
    return !(universal && std::string(universal) == "1");
}

bool useByteWindows()
{
    return useRawIntrinsics() && byteWindowKernelCompiled() &&
           checkHardwareSupport(CV_CPU_AVX_512VBMI);
}

void checkViewSize(Size size, const char* caller, const char* what, double maxPixels)
{
    if (size.width < 1 || size.height < 1 || size.width > kMaxViewSide ||
        size.height > kMaxViewSide)
        CV_Error(Error::StsBadSize, cv::format("%s: %s must have sides in [1, %d], got %dx%d",
                                               caller, what, kMaxViewSide, size.width,
                                               size.height));
    if (static_cast<double>(size.width) * size.height > maxPixels)
        CV_Error(Error::StsBadSize, cv::format("%s: %s must have at most %.0f pixels, got %dx%d",
                                               caller, what, maxPixels, size.width, size.height));
}

void ViewCamera::setRotation(const Matx33d& R)
{
    // The scene frame is the camera frame with y reversed: its rays are the camera's ones
    // reflected, X_camera = diag(1, -1, 1) X_scene (see UnwarpViews).
    const Matx33d Rinv = sceneFrame_ ? Matx33d(1, 0, 0, 0, -1, 0, 0, 0, 1) * R.inv() : R.inv();
    for (int i = 0; i < 9; ++i)
        geometry_.Rinv[i] = Rinv.val[i];
}

Matx33d readRotation(InputArray R, const char* caller)
{
    if (R.empty())
        return Matx33d::eye();
    const Mat m = R.getMat();
    if (m.depth() != CV_32F && m.depth() != CV_64F)
        CV_Error(Error::StsBadArg, cv::format("%s: R must be CV_32F or CV_64F", caller));
    Matx33d out;
    if (m.total() * m.channels() == 3)
    {
        const Vec3d rvec(valuesAsColumn(m, 3));
        if (!cv::checkRange(rvec, true))
            CV_Error(Error::StsBadArg, cv::format("%s: R contains NaN or Inf", caller));
        return rotationFromVector(rvec);
    }
    out = readMatrix3x3(R, caller, "R (3x3 or a 3-vector)");
    if (cv::norm(out * out.t() - Matx33d::eye(), NORM_INF) > 1e-6 || cv::determinant(out) < 0)
        CV_Error(Error::StsBadArg, cv::format("%s: R must be a rotation (orthonormal, "
                                              "determinant +1)", caller));
    return out;
}

void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y)
{
    CV_CPU_DISPATCH(projectViewRow64, (g, row, u0, n, x, y), CV_CPU_DISPATCH_MODES_ALL);
}

void projectViewRow64to32(const ViewGeometry& g, int row, int u0, int n, float* x, float* y)
{
    CV_CPU_DISPATCH(projectViewRow64to32, (g, row, u0, n, x, y), CV_CPU_DISPATCH_MODES_ALL);
}

void fixedPointRow(const double* x, const double* y, int n, short* xy, uint16_t* fractions)
{
    CV_CPU_DISPATCH(fixedPointRow, (x, y, n, xy, fractions), CV_CPU_DISPATCH_MODES_ALL);
}

void encodeRow(const float* x, const float* y, int n, const SourceLayout& src, int* offsets,
               uint32_t* weights)
{
    CV_CPU_DISPATCH(encodeRow, (x, y, n, src, offsets, weights), CV_CPU_DISPATCH_MODES_ALL);
}

void viewEntriesRow(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& src,
                    float* x, float* y, int* offsets, uint32_t* weights)
{
    CV_CPU_DISPATCH(viewEntriesRow, (g, row, u0, n, src, x, y, offsets, weights),
                    CV_CPU_DISPATCH_MODES_ALL);
}

void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint32_t* weights, int n, uint8_t* dst, const int* ahead, int nAhead)
{
    CV_CPU_DISPATCH(remapRow8u, (src, layout, offsets, weights, n, dst, ahead, nAhead),
                    CV_CPU_DISPATCH_MODES_ALL);
}

void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<GrayWindowTile>& band, uint8_t* dst, size_t dstStep)
{
    CV_CPU_DISPATCH(remapWindowBand8u, (src, layout, band, dst, dstStep),
                    CV_CPU_DISPATCH_MODES_ALL);
}

void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<ColorWindowTile>& band, uint8_t* dst, size_t dstStep)
{
    CV_CPU_DISPATCH(remapWindowBand8u, (src, layout, band, dst, dstStep),
                    CV_CPU_DISPATCH_MODES_ALL);
}

bool byteWindowKernelCompiled()
{
    CV_CPU_DISPATCH(byteWindowKernelCompiled, (), CV_CPU_DISPATCH_MODES_ALL);
}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv
