#!/usr/bin/env bash
# The paper's Table 1 on renders (docs/accuracy.md, "Table 1 on renders"): the bundled clean and noisy
# sets, then sets of devices that break the ideal model, rendered into build/table1/: a tilted
# mirror, a shifted mirror, a perspective lens at a finite distance (all three non-central)
# and radial distortion. Build first (build/bin/omnipara_render, build/bin/omnipara_table1).
set -euo pipefail
cd "$(dirname "$0")/.."
render=build/bin/omnipara_render
out=build/table1
mkdir -p "$out"
poses=(0 1 2 3 "160,-25,40,-0.3,0.35,0.4" "-165,15,-30,-0.25,-0.4,0.35")
common="--scene=grid --size=640x480 --f=116.1 --center=317.3,238.1 --fov=180 --spp=16 --spacing=4 --gray"
declare -A devices=(
  [tilt1]="--mirror-tilt=1"
  [shift]="--mirror-shift=0.0003,0.0002,0"
  [lens30cm]="--lens-distance=0.3"
  [distorted]="--distortion=0.03,-0.01,0.001,0"
)
sets=()
for name in tilt1 shift lens30cm distorted; do
  for i in "${!poses[@]}"; do
    [ -f "$out/grid_${name}_$i.png" ] || $render $common ${devices[$name]} --pose=${poses[$i]} \
        --output=$out/grid_${name}_$i.png --ground-truth=$out/grid_${name}_$i.yml.gz >/dev/null
  done
  sets+=("--set=$out/grid_$name")
done
build/bin/omnipara_table1 --set=data/render/table1/grid_clean --set=data/render/table1/grid_noisy "${sets[@]}"
