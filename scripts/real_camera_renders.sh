#!/usr/bin/env bash
# Renders the corridor through the geometry of the camera of ../shared/real/img_para_*.png (its
# chessboard calibration, rounded: 1280x1024, f = 148.6 px, center at the middle, cv::omnidir's
# distortion (-0.0637, 0.0042, 0.00076, -0.00047), the rim 100 degrees off the axis), in the
# corridor's four poses, and calibrates each render alone with omnipara_calibrate --image and
# the full and the radial distortion models, held against the render's ground truth
# (--reference). A render is the ideal device of that geometry: none of a real lens's faults,
# so that what the pipeline misses here it misses without them. Writes to
# build/real_camera_renders/; build first (build/bin/omnipara_render, build/bin/omnipara_calibrate).
#   bash scripts/real_camera_renders.sh [CX,CY]    (the mirror center; default 639.5,511.5)
set -euo pipefail
cd "$(dirname "$0")/.."
center=${1:-639.5,511.5}
out=build/real_camera_renders
mkdir -p "$out"
for pose in 0 1 2 3; do
  build/bin/omnipara_render --scene=corridor --pose=$pose --size=1280x1024 -f=148.6 --fov=200 \
      --center=$center --distortion=-0.0637,0.0042,0.00076,-0.00047 --gray --spp=9 \
      --output=$out/corridor_$pose.png --ground-truth=$out/corridor_$pose.yml.gz > /dev/null
  for model in full radial; do
    echo "pose $pose, --distortion=$model:"
    build/bin/omnipara_calibrate --image=$out/corridor_$pose.png --distortion=$model \
        --output=$out/corridor_${pose}_$model.yml --reference=$out/corridor_$pose.yml.gz |
        grep -E "^rays|^against" | sed "s|against $out/|against |"
  done
done
