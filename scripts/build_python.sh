#!/usr/bin/env bash
# Builds cv2 for Python with cv2.omnipara in it and packs it into a wheel: OpenCV's own Python
# bindings (its generator and sources, from OpenCV's source at the system's version, Debian
# 12: 4.6.0) over every module of the system's OpenCV that OpenCV wraps, contrib's included
# (cv2.omnidir), and over omnipara, linked against the system's OpenCV libraries
# (python/CMakeLists.txt). The cv2 it makes can replace the system's.
#
# OpenCV's source comes from scripts/fetch_opencv_source.sh (once, into a cache outside the
# repository); the build is in build-python/ (ccache is used when present). The last line
# printed is the path of the wheel, for `pip install`.
#
# Environment: OMNIPARA_PYTHON (interpreter, default /usr/bin/python3), OMNIPARA_JOBS (parallel
# jobs, default 2), OMNIPARA_CACHE (see fetch_opencv_source.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

python=${OMNIPARA_PYTHON:-/usr/bin/python3}
jobs=${OMNIPARA_JOBS:-2}

opencv_source=$(bash scripts/fetch_opencv_source.sh | tail -n 1)

# --- Configure, build and pack -------------------------------------------------------------
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# ccache finds the objects of another clone (paths below here are hashed relative to it).
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$repo}
build="$repo/build-python"
cmake -S "$repo" -B "$build" -G Ninja "${launcher[@]}" \
  -DOMNIPARA_BUILD_PYTHON=ON -DOPENCV_SOURCE_DIR="$opencv_source" -DPython3_EXECUTABLE="$python" \
  -DBUILD_SHARED_LIBS=OFF -DOMNIPARA_BUILD_SAMPLES=OFF -DOMNIPARA_BUILD_TESTS=OFF \
  -DOMNIPARA_BUILD_PERF=OFF -DOMNIPARA_BUILD_RENDERER=OFF >/dev/null
nice -n 10 cmake --build "$build" --target opencv_python3 -j "$jobs"

extension=$(find "$build/python" -maxdepth 1 -name 'cv2.*.so' | head -n 1)
PYTHONPATH="$build/python" "$python" -c 'import cv2; cv2.omnipara.calibrateFromPictures' ||
  { echo "build_python: the cv2 built in $build/python does not import" >&2; exit 1; }
project_version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
rm -rf "$build/dist"
"$python" python/make_wheel.py "$extension" "$build/dist" --version="$project_version" \
  --opencv-version="$(pkg-config --modversion opencv4)" \
  --numpy-version="$("$python" -c 'import numpy; print(numpy.__version__)')"
