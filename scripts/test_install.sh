#!/usr/bin/env bash
# Installs the standalone build (default build/) into a fresh temporary prefix, then builds and
# runs tests/install_consumer against it twice: with CMake (find_package(omnipara),
# omnipara::omnipara) and with pkg-config (omnipara.pc) alone.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/omnipara-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"

cmake --install "$build" --prefix "$prefix"
libdir=$(dirname "$(find "$prefix" -name 'omnipara.pc' -print -quit)")/..
[ -f "$libdir/cmake/omnipara/omniparaConfig.cmake" ] ||
  { echo "test_install: no CMake package under $prefix" >&2; exit 1; }

# CMake consumer, configured with the install prefix only.
cmake -S tests/install_consumer -B "$tmp/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix"
cmake --build "$tmp/consumer"
"$tmp/consumer/consumer"

# pkg-config consumer.
export PKG_CONFIG_PATH="$libdir/pkgconfig"
flags=$(pkg-config --cflags --libs omnipara)
# shellcheck disable=SC2086  # the flags are words
c++ -std=c++17 tests/install_consumer/pkgconfig_consumer.cpp -o "$tmp/pkgconfig_consumer" $flags \
    -Wl,-rpath,"$(pkg-config --variable=libdir omnipara)"
"$tmp/pkgconfig_consumer"
echo "test_install: the installed tree works from CMake and from pkg-config"
