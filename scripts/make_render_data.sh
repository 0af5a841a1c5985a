#!/usr/bin/env bash
# Regenerates the bundled renders in data/render/ with build/bin/omnipara_render (build first).
# The ground truth is gzipped YAML (cv::FileStorage reads .yml.gz as it is), its edge points 4 px
# apart to keep the files small.
set -euo pipefail
cd "$(dirname "$0")/.."
render=build/bin/omnipara_render
out=data/render
mkdir -p "$out"
common="--size=256x256 --f=56 --spp=16 --spacing=4"
$render --scene=ceiling $common --output=$out/ceiling.png --ground-truth=$out/ceiling.yml.gz
# The ceiling seen from a tilted camera, for omnipara_rectify (the paper's Fig. 5).
$render --scene=ceiling --pose=2 --size=384x384 --f=84 --spp=16 --spacing=4 \
        --output=$out/ceiling_tilted.png --ground-truth=$out/ceiling_tilted.yml.gz
$render --scene=room $common --fov=210 --f=44 --output=$out/room.png --ground-truth=$out/room.yml.gz
$render --scene=grid --pose=1 $common --output=$out/grid.png --ground-truth=$out/grid.yml.gz
$render --scene=checkerboard --pose=1 $common --output=$out/checkerboard.png \
        --ground-truth=$out/checkerboard.yml.gz
$render --scene=corridor --size=320x256 --f=40 --fov=210 --spp=16 --spacing=4 --gray \
        --output=$out/corridor.png --ground-truth=$out/corridor.yml.gz
# The corridor as a real device shows it: radial distortion, defocus, vignetting, shot and
# read noise, JPEG.
$render --scene=corridor --size=320x256 --f=40 --fov=210 --spp=16 --spacing=4 --gray \
        --distortion=0.03,-0.01,0.001,0 --blur=0.8 --vignetting=0.3 --noise=600,3 --jpeg=85 \
        --output=$out/corridor_degraded.jpg --ground-truth=$out/corridor_degraded.yml.gz
# A short walk along the corridor.
$render --scene=corridor --size=128x96 --f=16 --fov=210 --spp=4 --video=12 --fps=6 \
        --output=$out/corridor_walk.avi --ground-truth=$out/corridor_walk.yml
# The Table 1 analogue (omnipara_table1): the grid target in six poses, 640x480 like the paper's
# S360m, with its f and center (f = 116.1, (317.3, 238.1)), 180 degrees; clean, and with shot
# and read noise, defocus and JPEG.
table1_poses=(0 1 2 3 "160,-25,40,-0.3,0.35,0.4" "-165,15,-30,-0.25,-0.4,0.35")
table1="--scene=grid --size=640x480 --f=116.1 --center=317.3,238.1 --fov=180 --spp=16 --spacing=4 --gray"
mkdir -p $out/table1
for i in "${!table1_poses[@]}"; do
  $render $table1 --pose=${table1_poses[$i]} --output=$out/table1/grid_clean_$i.png \
          --ground-truth=$out/table1/grid_clean_$i.yml.gz
  $render $table1 --pose=${table1_poses[$i]} --seed=$((i + 1)) --noise=600,3 --blur=0.8 --jpeg=85 \
          --output=$out/table1/grid_noisy_$i.jpg --ground-truth=$out/table1/grid_noisy_$i.yml.gz
done
# Larger renders for the tests of line-image extraction (tests/test_detection.cpp): only the
# camera and the edges' normals of their ground truth are used, so its points are 32 px apart.
detect="--spp=4 --spacing=32 --gray"
$render --scene=room --size=1024x1024 --f=180 --fov=210 $detect --output=$out/detect_room.png \
        --ground-truth=$out/detect_room.yml.gz
$render --scene=corridor --size=1024x1024 --f=160 --fov=210 $detect \
        --output=$out/detect_corridor.png --ground-truth=$out/detect_corridor.yml.gz
$render --scene=ceiling --size=1024x1024 --f=200 $detect --output=$out/detect_ceiling.png \
        --ground-truth=$out/detect_ceiling.yml.gz
$render --scene=grid --pose=1 --size=640x480 --f=115 $detect --output=$out/detect_grid.png \
        --ground-truth=$out/detect_grid.yml.gz
# The room through a lens with the distortion of a real device (about that of the first real
# camera in ../shared/real), for the calibration of distortion (tests/test_distortion_pipeline.cpp);
# its edge points 8 px apart, for the straightness of the unwarped edges.
$render --scene=room --size=1024x1024 --f=180 --fov=210 --spp=4 --spacing=8 --gray \
        --distortion=-0.06,0.005,0.001,-0.0005 --output=$out/detect_room_distorted.png \
        --ground-truth=$out/detect_room_distorted.yml.gz
