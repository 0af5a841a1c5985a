#!/usr/bin/env bash
# Calibrates each of the four real pictures of ../shared/real/ (README there) with
# omnipara_calibrate --image, then each camera from both of its pictures, and writes the
# overlays (640 px wide) and two views down the corridor to build/real/ (the pictures are
# third-party: nothing made from them goes into the repository). Build first
# (build/bin/omnipara_calibrate, build/bin/omnipara_unwarp).
set -euo pipefail
cd "$(dirname "$0")/.."
real=${OMNIPARA_REAL_DIR:-../shared/real}
calibrate=build/bin/omnipara_calibrate
out=build/real
mkdir -p "$out"
for name in img_para_002 img_para_005; do
  $calibrate --image=$real/$name.png --output=$out/$name.yml \
      --overlay=$out/$name.png --overlay-width=640
done
# The 1024x768 pictures come with a mask of the mirror's disc: its black pixels (zero when
# read) are the usable ones.
for name in paracat_1024x768_01 paracat_1024x768_02; do
  $calibrate --image=$real/$name.jpg --mask=$real/$name.pbm --invert-mask --output=$out/$name.yml \
      --overlay=$out/$name.png --overlay-width=640
done
# Both pictures of the first camera pooled (one --mask serves every --image, so the masked camera
# is calibrated picture by picture only).
$calibrate --image=$real/img_para_002.png --image=$real/img_para_005.png --output=$out/img_para_both.yml
# Real devices: the first camera's pictures, alone and pooled, with the radial and the
# full distortion model, and a perspective view down the corridor unwarped with the pooled ideal
# and full-distortion cameras.
for d in radial full; do
  for name in img_para_002 img_para_005; do
    $calibrate --image=$real/$name.png --distortion=$d --output=$out/${name}_$d.yml
  done
  $calibrate --image=$real/img_para_002.png --image=$real/img_para_005.png --distortion=$d \
      --output=$out/img_para_both_$d.yml
done
view=perspective:yaw=0,pitch=70,fov=100,size=640x480
build/bin/omnipara_unwarp --camera=$out/img_para_both.yml --input=$real/img_para_002.png \
    --view=$view --output=$out/corridor_ideal.png
build/bin/omnipara_unwarp --camera=$out/img_para_both_full.yml --input=$real/img_para_002.png \
    --view=$view --output=$out/corridor_full.png
