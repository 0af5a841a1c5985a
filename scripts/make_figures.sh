#!/usr/bin/env bash
# Makes the figures of docs/figures/ from the project's own bundled renders (data/render/), with
# the project's programs: the corridor render calibrated from its line images (the overlay),
# unwarped with that camera to a perspective view and a panorama, its floor rectified, and the
# horizon step of the paper's Fig. 5 on the tilted ceiling render. No third-party picture is
# used (see NOTICE).
#
#   bash scripts/make_figures.sh [BIN_DIR]     (default: build/bin)
#
# Needs omnipara_calibrate, omnipara_unwarp and omnipara_rectify in BIN_DIR, and ffmpeg to
# downscale the Fig. 5 step. Temporary files go to a directory that is removed at the end.
set -euo pipefail
# BIN_DIR relative to the caller's directory; the default relative to the repository.
if [ $# -ge 1 ]; then bin=$(realpath "$1"); fi
cd "$(dirname "$0")/.."
bin=${bin:-$PWD/build/bin}
out=docs/figures
for program in omnipara_calibrate omnipara_unwarp omnipara_rectify; do
  [ -x "$bin/$program" ] || { echo "make_figures.sh: $bin/$program not found (build it first)" >&2; exit 1; }
done
command -v ffmpeg >/dev/null || { echo "make_figures.sh: ffmpeg not found" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# The main job on a render: the camera from the picture alone, then views of it. The corridor
# camera looks down (its mirror above the lens), so its views are upright.
corridor=data/render/detect_corridor.png
"$bin/omnipara_calibrate" --image=$corridor --output="$tmp/corridor.yml" \
    --overlay=$out/calibrate_overlay.png --overlay-width=512 >/dev/null
# Along the corridor (azimuth 0: yaw = 0 + 90), 15 degrees below the horizon.
"$bin/omnipara_unwarp" --camera="$tmp/corridor.yml" --input=$corridor \
    --view=perspective:yaw=90,pitch=75,fov=90,size=640x360 --output=$out/unwarp_perspective.png >/dev/null
"$bin/omnipara_unwarp" --camera="$tmp/corridor.yml" --input=$corridor \
    --view=panorama:elev=-60..15,size=1024x256 --output=$out/unwarp_panorama.png >/dev/null

# The floor rectified: sets 1 and 2 of the grouping are the floor tiles' two directions (set 0,
# the vertical edges, is the walls').
"$bin/omnipara_rectify" --image=$corridor --camera="$tmp/corridor.yml" --sets=1,2 --fov=140 \
    --size=480x480 --output=$out/rectify_floor.png >/dev/null

# The paper's Fig. 5e on the tilted ceiling render, with its ground-truth camera, downscaled.
"$bin/omnipara_rectify" --image=data/render/ceiling_tilted.png \
    --camera=data/render/ceiling_tilted.yml.gz --output="$tmp/ceiling_rectified.png" \
    --steps="$tmp/fig5" >/dev/null
ffmpeg -nostdin -v error -y -i "$tmp/fig5_e_horizon.png" -vf scale=480:-1 $out/rectify_horizon.png

ls -l $out/calibrate_overlay.png $out/unwarp_perspective.png $out/unwarp_panorama.png \
    $out/rectify_floor.png $out/rectify_horizon.png
