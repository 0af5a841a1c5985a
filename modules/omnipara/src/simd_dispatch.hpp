// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.

// The standalone build's part of OpenCV's CPU dispatcher, which Debian does not install: inside
// OpenCV's build (OPENCV_EXTRA_MODULES_PATH) ocv_add_dispatched_file and cv_cpu_dispatch.h
// do all of this. Each *.simd.hpp is compiled once per instruction set (CMake's
// omnipara_add_dispatched_file generates the files, with CV_CPU_DISPATCH_MODE and the CV_AVX2,
// CV_AVX512_SKX, ... feature macros that select the universal intrinsics' width); its
// functions land in the namespaces cpu_baseline, opt_AVX2, opt_AVX512_SKX, and
// CV_CPU_DISPATCH calls the widest one that the running CPU supports.
// Included by the *.simd.hpp files without an include guard of its own: the declarations
// header includes them once per mode.
#ifndef __OPENCV_BUILD

#undef CV_CPU_OPTIMIZATION_NAMESPACE
#undef CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN
#undef CV_CPU_OPTIMIZATION_NAMESPACE_END
#ifdef CV_CPU_DISPATCH_MODE
#define CV_CPU_OPTIMIZATION_NAMESPACE __CV_CAT(opt_, CV_CPU_DISPATCH_MODE)
#define CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN namespace __CV_CAT(opt_, CV_CPU_DISPATCH_MODE) {
#else
#define CV_CPU_OPTIMIZATION_NAMESPACE cpu_baseline
#define CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN namespace cpu_baseline {
#endif
#define CV_CPU_OPTIMIZATION_NAMESPACE_END }

#ifndef CV_CPU_DISPATCH
#ifdef OMNIPARA_DISPATCH_AVX512_SKX
#define OMNIPARA_CALL_AVX512_SKX(fn, args) \
    if (cv::checkHardwareSupport(CV_CPU_AVX512_SKX)) return (opt_AVX512_SKX::fn args);
#else
#define OMNIPARA_CALL_AVX512_SKX(fn, args)
#endif
#ifdef OMNIPARA_DISPATCH_AVX2
#define OMNIPARA_CALL_AVX2(fn, args) \
    if (cv::checkHardwareSupport(CV_CPU_AVX2)) return (opt_AVX2::fn args);
#else
#define OMNIPARA_CALL_AVX2(fn, args)
#endif
/// Calls fn in the widest instruction set compiled and supported (the list of modes, OpenCV's
/// third argument, is fixed by the CMake function here).
#define CV_CPU_DISPATCH(fn, args, ...) \
    OMNIPARA_CALL_AVX512_SKX(fn, args) OMNIPARA_CALL_AVX2(fn, args) return (cpu_baseline::fn args)
#endif

#endif  // __OPENCV_BUILD
