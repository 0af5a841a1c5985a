#!/usr/bin/env bash
# The main job on bundled data: builds, then calibrates the simulated scene in data/ and
# prints the estimate beside the truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja
cmake --build build
build/bin/omnipara_calibrate --points=data/simulated_lines.yml --output=build/camera.yml
