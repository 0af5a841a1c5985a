#!/usr/bin/env bash
# Builds cv2 for Python with cv2.omnipara in it and packs it into a wheel: OpenCV's own Python
# bindings (its generator and sources, from OpenCV's source at the system's version, Debian
# 12: 4.6.0) over every module of the system's OpenCV that OpenCV wraps, contrib's included
# (cv2.omnidir), and over omnipara, linked against the system's OpenCV libraries
# (python/CMakeLists.txt). The cv2 it makes can replace the system's.
#
# OpenCV's source is fetched once with apt-get source into a cache outside the repository,
# ${OMNIPARA_CACHE:-/var/cache/omnipara}/opencv-<version>/src; the build is in build-python/
# (ccache is used when present). The last line printed is the path of the wheel, for
# `pip install`.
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

# One fetch at a time into this cache.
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

# --- Configure, build and pack -------------------------------------------------------------
flock -u 9
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
build="$repo/build-python"
cmake -S "$repo" -B "$build" -G Ninja "${launcher[@]}" \
  -DOMNIPARA_BUILD_PYTHON=ON -DOPENCV_SOURCE_DIR="$work/src" -DPython3_EXECUTABLE="$python" \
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
