#!/usr/bin/env bash
# Runs the Python tests (modules/omnipara/misc/python/test) with pytest against the cv2 that
# scripts/build_python.sh built, never another cv2 on the machine, for /usr/bin/python3.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${OMNIPARA_PYTHON:-/usr/bin/python3}
cache=${OMNIPARA_CACHE:-/var/cache/omnipara}
work="$cache/opencv-$(dpkg-query -W -f='${source:Version}' libopencv-dev)"
[ -f "$work/pythonpath" ] || { echo "test_python: run scripts/build_python.sh first" >&2; exit 1; }
export PYTHONPATH
PYTHONPATH=$(cat "$work/pythonpath")

# The cv2 imported must be the build's.
cv2_file=$("$python" -c 'import cv2, os; print(os.path.realpath(cv2.__file__))')
case "$cv2_file" in
  "$work"/build/*) echo "test_python: cv2 from $cv2_file" ;;
  *) echo "test_python: imported cv2 from $cv2_file, not from $work/build" >&2; exit 1 ;;
esac
"$python" -c 'import cv2; cv2.omnipara.calibrateParacatadioptric'

# pytest exits non-zero (5) when it collects no test.
"$python" -m pytest -v -p no:cacheprovider modules/omnipara/misc/python/test "$@"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/omnipara-python.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
"$python" samples/python/calibrate.py --output="$tmp/camera.yml" --panorama="$tmp/panorama.pgm"
[ -s "$tmp/panorama.pgm" ] || { echo "test_python: the sample wrote no panorama" >&2; exit 1; }
