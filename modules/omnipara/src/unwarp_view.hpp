// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_UNWARP_VIEW_HPP
#define OPENCV_OMNIPARA_UNWARP_VIEW_HPP

// A view of the camera, checked and ready for the row kernels, and the dispatch of the kernels
// to the widest instruction set that the CPU has.

#include <vector>

#include <opencv2/core.hpp>

#include "unwarp_kernels.hpp"

namespace cv {
namespace omnipara {
namespace detail {

/// Owns a ViewGeometry and its trigonometric tables. Not copyable: the geometry points into
/// the tables.
class ViewCamera
{
public:
    /// Checks and reads the arguments of initUnwarpMaps; `caller` names the function in the
    /// messages. The rotation is the identity until setRotation.
    ViewCamera(InputArray K, InputArray D, double xi, InputArray newK, Size size, int view,
               double fieldOfView, const char* caller);
    ViewCamera(const ViewCamera&) = delete;
    ViewCamera& operator=(const ViewCamera&) = delete;

    void setRotation(const Matx33d& R);
    const ViewGeometry& geometry() const { return geometry_; }
    Size size() const { return size_; }

private:
    ViewGeometry geometry_;
    Size size_;
    bool sceneFrame_ = true;  ///< R is taken from the scene frame (no VIEW_CAMERA_FRAME)
    std::vector<double> tables_, rowTables_;
    std::vector<float> tablesF_;
};

/// The largest views and maps: sides within the range of CV_16SC2 maps (32767), so that an
/// absurd size is refused before anything is allocated; and maps (allocated whole by
/// initUnwarpMaps, where views compute their rows on the fly) of at most 2^27 pixels, 1 GiB
/// of CV_32FC1 maps.
const int kMaxViewSide = 32767;
const double kMaxMapPixels = 134217728;  // 2^27

/// Throws, naming `caller` and `what` (the argument), unless `size` has sides in
/// [1, kMaxViewSide] and at most maxPixels pixels. The one check of the sizes of views and maps:
/// initUnwarpMaps (with kMaxMapPixels), Unwarper::create and createView, perspectiveViewMatrix
/// and panoramaViewMatrix.
void checkViewSize(Size size, const char* caller, const char* what,
                   double maxPixels = static_cast<double>(kMaxViewSide) * kMaxViewSide);

/// Whether the kernels in raw AVX-512 intrinsics may run (where the CPU has them):
/// true unless the environment variable OMNIPARA_UNIVERSAL_INTRINSICS is 1, which leaves the
/// universal-intrinsics kernels only, for their tests and for the benchmark that compares the
/// two. Read by each initUnwarpMaps and at the creation of each Unwarper.
bool useRawIntrinsics();

/// Whether tables take windows (WindowTile) and their kernels in AVX-512 VBMI: where the CPU
/// has it and useRawIntrinsics. Read at the creation of each Unwarper made from maps.
bool useByteWindows();

/// Reads R as initUnwarpMaps takes it: 3x3 or a Rodrigues 3-vector, CV_32F or CV_64F, or empty
/// for the identity. Throws unless it is a rotation (orthonormal to 1e-6, determinant +1).
Matx33d readRotation(InputArray R, const char* caller);

// The kernels of unwarp_kernels.simd.hpp, in the widest instruction set that the CPU has.
void projectViewRow64(const ViewGeometry& g, int row, int u0, int n, double* x, double* y);
void projectViewRow64to32(const ViewGeometry& g, int row, int u0, int n, float* x, float* y);
void fixedPointRow(const double* x, const double* y, int n, short* xy, uint16_t* fractions);
void encodeRow(const float* x, const float* y, int n, const SourceLayout& src, int* offsets,
               uint32_t* weights);
void viewEntriesRow(const ViewGeometry& g, int row, int u0, int n, const SourceLayout& src,
                    float* x, float* y, int* offsets, uint32_t* weights);
void remapRow8u(const uint8_t* src, const SourceLayout& layout, const int* offsets,
                const uint32_t* weights, int n, uint8_t* dst, const int* ahead, int nAhead);
void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<GrayWindowTile>& band, uint8_t* dst, size_t dstStep);
void remapWindowBand8u(const uint8_t* src, const SourceLayout& layout,
                       const WindowBand<ColorWindowTile>& band, uint8_t* dst, size_t dstStep);
bool byteWindowKernelCompiled();

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_UNWARP_VIEW_HPP
