#!/usr/bin/env bash
# The main job on bundled data: builds, then calibrates the simulated scene in data/ and
# prints the estimate beside the truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja
cmake --build build
build/bin/omnipara_calibrate --points=data/simulated_lines.yml --output=build/camera.yml
# Unwarp the bundled paracatadioptric video into a perspective and a panorama video
# (build/demo_0_perspective.avi, build/demo_1_panorama.avi).
build/bin/omnipara_unwarp --camera=data/demo_video_camera.yml --input=data/demo_video.mp4 \
    --view=perspective:pitch=60,fov=90,size=640x480 --view=panorama:elev=-60..20,size=1024x256 \
    --output=build/demo.avi
