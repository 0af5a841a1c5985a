#!/usr/bin/env bash
# Fetches OpenCV's source at the system's version (Debian 12: 4.6.0+dfsg-12, contrib in
# contrib/) with apt-get source, adding a deb-src line when apt has none, into
# ${OMNIPARA_CACHE:-/var/cache/omnipara}/opencv-<version>/src, once: a later run (a fresh
# clone's included) finds it there. Prints the source's path on its last line.
set -euo pipefail
cache=${OMNIPARA_CACHE:-/var/cache/omnipara}

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"

# The version of the OpenCV the system has, e.g. 4.6.0+dfsg-12.
version=$(dpkg-query -W -f='${source:Version}' libopencv-dev)
[ -n "$version" ] || { echo "fetch_opencv_source: libopencv-dev is not installed" >&2; exit 1; }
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
  [ -f "$unpacked/CMakeLists.txt" ] || { echo "fetch_opencv_source: no source unpacked" >&2; exit 1; }
  rm -rf "$work/src"
  mv "$unpacked" "$work/src"
  rm -rf "$work/download"
fi

echo "$work/src"
