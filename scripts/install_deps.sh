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
  ccache                 # compiler cache for the in-tree OpenCV build (scripts/build_python.sh)
  python3-dev python3-numpy python3-pytest  # cv2.omnipara: built and tested for /usr/bin/python3
  dpkg-dev               # apt-get source (scripts/build_python.sh)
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
