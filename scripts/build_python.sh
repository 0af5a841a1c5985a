#!/usr/bin/env bash
# Builds OpenCV's Python bindings, cv2 with cv2.omnipara in it, from OpenCV's own source at the
# system's version (Debian 12: 4.6.0), with this repository's modules/ as
# OPENCV_EXTRA_MODULES_PATH and a minimal BUILD_LIST, for /usr/bin/python3.
#
# The source and the build live in a cache outside the repository, keyed by the source's
# version: ${OMNIPARA_CACHE:-/var/cache/omnipara}/opencv-<version>/{src,build}. A later run
# (a fresh clone included) reuses them and rebuilds only what changed; ccache is used when
# present. At the end it prints the directory to put on PYTHONPATH, also written to
# <cache>/opencv-<version>/pythonpath.
#
# Environment: OMNIPARA_CACHE (cache directory), OMNIPARA_PYTHON (interpreter, default
# /usr/bin/python3), OMNIPARA_JOBS (parallel jobs, default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

python=${OMNIPARA_PYTHON:-/usr/bin/python3}
jobs=${OMNIPARA_JOBS:-2}
cache=${OMNIPARA_CACHE:-/var/cache/omnipara}

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"

# The version of the OpenCV the system has, e.g. 4.6.0+dfsg-12.
version=$(dpkg-query -W -f='${source:Version}' libopencv-dev)
[ -n "$version" ] || { echo "build_python: libopencv-dev is not installed" >&2; exit 1; }
work="$cache/opencv-$version"
$sudo mkdir -p "$work"
[ -w "$work" ] || $sudo chown "$(id -u):$(id -g)" "$cache" "$work"

# One build at a time in this cache.
exec 9>"$work/lock"
flock 9

# --- OpenCV's source, through apt-get source (needs a deb-src line) ----------------------
if [ ! -f "$work/src/CMakeLists.txt" ]; then
  if [ -z "$(apt-cache showsrc opencv 2>/dev/null)" ]; then
    # Add deb-src for the suites apt already uses: deb822 files and one-line sources alike.
    src_list=/etc/apt/sources.list.d/omnipara-deb-src.sources
    tmp=$(mktemp)
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] && [ "$f" != "$src_list" ] || continue
      sed -E 's/^Types:.*/Types: deb-src/' "$f" >>"$tmp"
      echo >>"$tmp"
    done
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      sed -nE 's/^deb (.*)/deb-src \1/p' "$f" >>"${tmp}.list"
    done
    [ -s "$tmp" ] && $sudo install -m 644 "$tmp" "$src_list"
    [ -s "${tmp}.list" ] && $sudo install -m 644 "${tmp}.list" /etc/apt/sources.list.d/omnipara-deb-src.list
    rm -f "$tmp" "${tmp}.list"
    $sudo apt-get update
  fi
  rm -rf "$work/download"
  mkdir -p "$work/download"
  # apt-get source unpacks with dpkg-source (dpkg-dev), the contrib tarball into contrib/.
  (cd "$work/download" && apt-get source "opencv=$version")
  unpacked=$(find "$work/download" -mindepth 1 -maxdepth 1 -type d -name 'opencv-*' | head -n 1)
  [ -f "$unpacked/CMakeLists.txt" ] || { echo "build_python: no source unpacked" >&2; exit 1; }
  rm -rf "$work/src"
  mv "$unpacked" "$work/src"
  rm -rf "$work/download"
fi

# --- Configure and build -------------------------------------------------------------------
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
numpy_include=$("$python" -c 'import numpy; print(numpy.get_include())')

# Debian's source lacks the bundled third-party folders: everything the minimal list does
# not need is off. OPENCV_EXTRA_MODULES_PATH is passed on every run, so a clone at another
# path reuses the build.
nice -n 10 cmake -S "$work/src" -B "$work/build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release \
  "${launcher[@]}" \
  -DOPENCV_EXTRA_MODULES_PATH="$repo/modules" \
  -DBUILD_LIST=core,imgproc,features2d,flann,calib3d,python3,omnipara \
  -DPYTHON3_EXECUTABLE="$python" \
  -DPYTHON_DEFAULT_EXECUTABLE="$python" \
  -DPYTHON3_NUMPY_INCLUDE_DIRS="$numpy_include" \
  -DBUILD_opencv_python2=OFF \
  -DWITH_EIGEN=ON \
  -DBUILD_TESTS=OFF -DBUILD_PERF_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_DOCS=OFF \
  -DBUILD_JAVA=OFF -DBUILD_opencv_apps=OFF \
  -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF -DWITH_QUIRC=OFF \
  -DWITH_IPP=OFF -DWITH_ITT=OFF -DWITH_OPENCL=OFF -DWITH_CUDA=OFF -DWITH_ADE=OFF \
  -DWITH_PROTOBUF=OFF -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF \
  -DWITH_GTK=OFF -DWITH_QT=OFF -DWITH_VTK=OFF -DWITH_1394=OFF -DWITH_TBB=OFF \
  -DWITH_LAPACK=OFF -DWITH_OPENEXR=OFF -DWITH_WEBP=OFF -DWITH_TIFF=OFF -DWITH_PNG=OFF \
  -DWITH_JPEG=OFF -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF \
  -DWITH_IMGCODEC_PXM=OFF -DWITH_IMGCODEC_PFM=OFF \
  -DOPENCV_ENABLE_NONFREE=OFF \
  -DOPENCV_PYTHON3_INSTALL_PATH="$work/install/python"

# Fail here, not in Python, when the module was not picked up (Eigen missing, for example).
grep -q '^HAVE_opencv_omnipara:INTERNAL=ON' "$work/build/CMakeCache.txt" ||
  { echo "build_python: OpenCV's build disabled omnipara (see $work/build/CMakeCache.txt)" >&2; exit 1; }

nice -n 10 cmake --build "$work/build" --target opencv_python3 -j "$jobs"

# The loader package (python_loader/cv2) finds the extension in lib/python3 of the build.
echo "$work/build/python_loader" >"$work/pythonpath"
PYTHONPATH="$work/build/python_loader" "$python" -c \
  'import cv2; cv2.omnipara.calibrateParacatadioptric; print("build_python: cv2", cv2.__version__, "from", cv2.__file__)'
echo "PYTHONPATH=$work/build/python_loader"
