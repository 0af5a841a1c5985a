#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs every test: the standalone build and
# its GoogleTest suite, the same suite under AddressSanitizer and UndefinedBehaviorSanitizer,
# the libFuzzer harnesses for a bounded time, cv2 with cv2.omnipara built as a wheel and its
# Python tests in a new virtual environment, the module compiled inside OpenCV's own build, and
# the installed tree used from another CMake project and from pkg-config.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache finds the objects of another checkout of the same sources (paths below here are
# hashed relative to it).
export CCACHE_BASEDIR="$PWD"
stage() { echo; echo "=== test.sh: $* ==="; }

stage "dependencies"
bash scripts/install_deps.sh

stage "standalone build and C++ tests"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja "${launcher[@]}"
nice -n 10 cmake --build build -j2
ctest --test-dir build --output-on-failure -j2

stage "sanitizer build (clang, AddressSanitizer + UndefinedBehaviorSanitizer) and C++ tests"
bash scripts/test_sanitizers.sh build-sanitize

stage "fuzzing: each libFuzzer harness for a bounded time"
bash scripts/test_fuzz.sh build-sanitize

stage "Python: cv2 with cv2.omnipara as a wheel, tested in a new virtual environment"
bash scripts/build_python.sh
bash scripts/test_python.sh

stage "omnipara inside OpenCV's own build, as a contrib module"
bash scripts/test_opencv_module.sh

stage "install and consumer project"
bash scripts/test_install.sh build

stage "all passed"
