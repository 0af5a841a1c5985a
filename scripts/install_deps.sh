#!/usr/bin/env bash
# Installs what omnipara needs on Debian 12 beyond cmake, ninja, g++ and GoogleTest.
set -euo pipefail
packages=(
  libopencv-dev          # OpenCV 4.6: core, imgproc, imgcodecs
  libopencv-contrib-dev  # cv::omnidir (ccalib), the reference model of the tests
  libeigen3-dev          # Eigen 3.4
  libgtest-dev           # GoogleTest
  libbenchmark-dev       # Google Benchmark, for build/bin/omnipara_perf
  libembree-dev          # Embree 3.13, the renderer's ray tracing (renderer/)
  libopenimageio-dev     # OpenImageIO 2.4, the renderer's image files
  ffmpeg                 # ffmpeg's remap filter, which a test feeds the maps of omnipara_unwarp
  ccache                 # compiler cache (scripts/test.sh, scripts/build_python.sh)
  python3-dev python3-numpy  # cv2 with cv2.omnipara, built for /usr/bin/python3 (scripts/build_python.sh)
  python3-venv           # the virtual environment the wheel is tested in (scripts/test_python.sh)
  python3-opencv         # the system's cv2, whose every name the wheel's cv2 must have
  dpkg-dev               # apt-get source: OpenCV's source for its Python bindings
  pkgconf                # pkg-config, for the install test (scripts/test_install.sh)
  clang-14               # the sanitizer build and the fuzzers (scripts/test_sanitizers.sh)
  libclang-rt-14-dev     # clang's ASan, UBSan and libFuzzer runtimes (-fsanitize=fuzzer)
  cmake ninja-build g++
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: everything is installed"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
