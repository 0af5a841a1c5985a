#!/usr/bin/env bash
# Compiles modules/omnipara inside OpenCV's own build, as a contrib module: OpenCV's source at
# the system's version (scripts/fetch_opencv_source.sh) configured with this repository's
# modules/ as OPENCV_EXTRA_MODULES_PATH, then every object of opencv_omnipara compiled with
# the flags OpenCV's build gives it (ocv_define_module, its CPU dispatch, C++17). The objects
# are compiled from their own commands, without building OpenCV's core and imgproc first, and
# nothing is linked: what this checks is that the module's CMakeLists and sources are right
# for OpenCV's build; the standalone build's tests check what they compute.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
opencv_source=$(bash scripts/fetch_opencv_source.sh | tail -n 1)
build="$repo/build-opencv-module"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

rm -rf "$build"
mkdir -p "$build"
cmake -S "$opencv_source" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
  -DOPENCV_EXTRA_MODULES_PATH="$repo/modules" -DBUILD_LIST=core,imgproc,omnipara \
  -DWITH_EIGEN=ON -DBUILD_TESTS=OFF -DBUILD_PERF_TESTS=OFF -DBUILD_EXAMPLES=OFF \
  -DBUILD_DOCS=OFF -DBUILD_JAVA=OFF -DBUILD_opencv_apps=OFF -DBUILD_opencv_python2=OFF \
  -DBUILD_opencv_python3=OFF -DWITH_IPP=OFF -DWITH_ITT=OFF -DWITH_OPENCL=OFF -DWITH_CUDA=OFF \
  -DWITH_ADE=OFF -DWITH_PROTOBUF=OFF -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF \
  -DWITH_GTK=OFF -DWITH_QT=OFF -DWITH_VTK=OFF -DWITH_1394=OFF -DWITH_TBB=OFF -DWITH_LAPACK=OFF \
  -DWITH_OPENEXR=OFF -DWITH_WEBP=OFF -DWITH_TIFF=OFF -DWITH_PNG=OFF -DWITH_JPEG=OFF \
  -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF -DWITH_QUIRC=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; echo "test_opencv_module: OpenCV's configuration failed" >&2; exit 1; }
# The module disables itself when it cannot be built (Eigen missing, for example).
grep -q '^HAVE_opencv_omnipara:INTERNAL=ON' "$build/CMakeCache.txt" ||
  { echo "test_opencv_module: OpenCV's build disabled omnipara (see $build/configure.log)" >&2; exit 1; }

cd "$build"
objects=$(ninja -t targets all | sed -n 's|^\(modules/omnipara/CMakeFiles/opencv_omnipara\.dir/[^:]*\.o\): .*|\1|p')
sources=$(find "$repo/modules/omnipara/src" -name '*.cpp' | wc -l)
count=$(echo "$objects" | wc -w)
# Each source, and the dispatched kernels once per instruction set beyond the baseline.
[ "$count" -gt "$sources" ] ||
  { echo "test_opencv_module: $count objects for $sources sources" >&2; exit 1; }
# The last of `ninja -t commands OBJECT` is the object's own compile command.
for object in $objects; do ninja -t commands "$object" | tail -n 1; done >commands.txt
nice -n 10 xargs -P 2 -d '\n' -I '{}' sh -c '{}' <commands.txt
for object in $objects; do
  [ -s "$object" ] || { echo "test_opencv_module: $object was not compiled" >&2; exit 1; }
done
echo "test_opencv_module: the $count objects of opencv_omnipara compile in OpenCV's own build"
