#!/usr/bin/env bash
# Installs the wheel that scripts/build_python.sh made into a new virtual environment of
# /usr/bin/python3 (numpy and pytest from PyPI, as pip installs them) and runs there, with the
# build folder moved aside so that only what the wheel carries is used, the Python tests
# (modules/omnipara/misc/python/test: cv2.omnipara, and a cv2 that has every name of the
# system's cv2 and reads and writes pictures and videos) and the Python sample on the bundled
# data.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${OMNIPARA_PYTHON:-/usr/bin/python3}
wheel=$(find build-python/dist -name '*.whl' 2>/dev/null | head -n 1)
[ -n "$wheel" ] || { echo "test_python: no wheel in build-python/dist: run scripts/build_python.sh first" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/omnipara-python.XXXXXX")
cleanup() {
  [ -d "$tmp/build-python" ] && mv "$tmp/build-python" build-python
  rm -rf "$tmp"
}
trap cleanup EXIT

# The names of the system's cv2 (Debian's python3-opencv), which this cv2 is to replace.
"$python" - >"$tmp/system_cv2_names.txt" <<'EOF'
import types
import cv2
assert cv2.__file__.startswith("/usr/lib/python3/"), cv2.__file__
seen = set()
def walk(module, prefix):
    for name in dir(module):
        if name.startswith("__"):
            continue
        print(prefix + name)
        value = getattr(module, name)
        if isinstance(value, types.ModuleType) and value.__name__ not in seen:
            seen.add(value.__name__)
            walk(value, prefix + name + ".")
walk(cv2, "cv2.")
EOF

"$python" -m venv "$tmp/venv"
venv_python="$tmp/venv/bin/python"
cp "$wheel" "$tmp/"
"$venv_python" -m pip install --quiet --disable-pip-version-check "$tmp/$(basename "$wheel")" pytest
mv build-python "$tmp/build-python"

cv2_file=$("$venv_python" -c 'import cv2, os; print(os.path.realpath(cv2.__file__))')
case "$cv2_file" in
  "$tmp"/venv/*) echo "test_python: cv2 from $cv2_file" ;;
  *) echo "test_python: imported cv2 from $cv2_file, not from the virtual environment" >&2; exit 1 ;;
esac

# pytest exits non-zero (5) when it collects no test.
OMNIPARA_SYSTEM_CV2_NAMES="$tmp/system_cv2_names.txt" \
  "$venv_python" -m pytest -v -p no:cacheprovider modules/omnipara/misc/python/test "$@"
"$venv_python" samples/python/calibrate.py --output="$tmp/camera.yml" --panorama="$tmp/panorama.pgm"
[ -s "$tmp/panorama.pgm" ] || { echo "test_python: the sample wrote no panorama" >&2; exit 1; }
