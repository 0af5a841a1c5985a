#!/usr/bin/env bash
# Runs the benchmarks and writes docs/performance.md: the machine, the date, the commit, and
# each benchmark program's output (Google Benchmark's table of the repetitions and the ratios
# that the program computes from their medians). The unwarping runs with one thread and with
# all of them, five times each: the first run's output is shown whole, and each of its ratios
# as the median over the five runs. The video tool is timed beside ffmpeg decoding, encoding
# and remapping the same video. Build first, in Release (build/bin/omnipara_perf*); the run
# takes about half an hour.
#
#   bash scripts/perf_report.sh [BIN_DIR] [OUTPUT]    (defaults: build/bin, docs/performance.md)
#
# The machine is described by lscpu and /proc/meminfo; on a shared machine the absolute times
# move with the load, the ratios of one run much less: read the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin}
out=${2:-docs/performance.md}
for program in omnipara_perf omnipara_perf_detect omnipara_perf_unwarp omnipara_perf_render \
               omnipara_unwarp omnipara_synth_video; do
  if [ ! -x "$bin/$program" ]; then
    echo "perf_report.sh: $bin/$program is missing: build the benchmarks first" >&2
    exit 1
  fi
done

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One program's output as a section of the report; the output is also left in $tmp/last.txt.
section() {
  local title=$1 command=$2
  echo "perf_report.sh: $command" >&2
  # Google Benchmark's lines of when it ran and how loaded the machine was then go: the
  # commit says when, and the ratios, not one moment's load, are what the report is for.
  $command --benchmark_color=false 2>&1 | grep -v -E '^[0-9]{4}-[0-9]{2}-[0-9]{2}T|^Load ' \
      > "$tmp/last.txt"
  {
    echo "## $title"
    echo
    echo "\`$command\`"
    echo
    echo '```'
    cat "$tmp/last.txt"
    echo '```'
    echo
  } >> "$tmp/body.md"
}

# The ratios of the unwarping benchmark (the lines after "Ratios from the runs above") over
# five runs of `command`: the one that section just ran ($tmp/last.txt) and four more. Each
# ratio of the median real times, as the median of the five runs and their range.
ratio_medians() {
  local command=$1 runs=5
  grep -E '^  BM_' "$tmp/last.txt" > "$tmp/ratios.1"
  for i in $(seq 2 "$runs"); do
    echo "perf_report.sh: $command, run $i of $runs" >&2
    $command --benchmark_color=false 2>/dev/null | grep -E '^  BM_' > "$tmp/ratios.$i"
  done
  {
    echo "The ratios above (real time), each the median of $runs runs of \`$command\`, and their"
    echo "range:"
    echo
    echo "| benchmark | against | median | range |"
    echo "|---|---|---|---|"
    # Each line: the benchmark, what it is against (words), the real and the CPU ratio.
    awk -v runs="$runs" '
      { against = $2; for (i = 3; i <= NF - 2; ++i) against = against " " $i
        key = $1 " | " against
        if (!(key in count)) order[++keys] = key
        values[key, ++count[key]] = $(NF - 1) }
      END {
        for (k = 1; k <= keys; ++k) {
          key = order[k]; n = count[key]
          for (i = 1; i <= n; ++i) v[i] = values[key, i]
          for (i = 2; i <= n; ++i)  # insertion sort of the n values
            for (j = i; j > 1 && v[j - 1] + 0 > v[j] + 0; --j) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
          median = n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
          note = n < runs ? sprintf(" (%d runs)", n) : ""
          printf "| %s | %.2f | %.2f to %.2f%s |\n", key, median, v[1], v[n], note
        }
      }' "$tmp"/ratios.*
    echo
  } >> "$tmp/body.md"
}

section "Calibration" "$bin/omnipara_perf"
section "Line-image detection" "$bin/omnipara_perf_detect"
section "Unwarping, one thread" "$bin/omnipara_perf_unwarp --threads=1"
ratio_medians "$bin/omnipara_perf_unwarp --threads=1"
section "Unwarping, all threads" "$bin/omnipara_perf_unwarp"
ratio_medians "$bin/omnipara_perf_unwarp"
section "Rendering" "$bin/omnipara_perf_render"

# The median wall time, in seconds, of three runs of a command (its output discarded).
median_seconds() {
  for _ in 1 2 3; do
    local start end
    start=$(date +%s.%N)
    "$@" > /dev/null 2>&1
    end=$(date +%s.%N)
    awk -v s="$start" -v e="$end" 'BEGIN { printf "%.2f\n", e - s }'
  done | sort -n | sed -n 2p
}

# One row of the video table: what was timed, its median seconds and frames per second.
video_row() {
  local what=$1 frames=$2
  shift 2
  local t
  t=$(median_seconds "$@")
  awk -v w="$what" -v t="$t" -v n="$frames" 'BEGIN { printf "| %s | %.2f | %.1f |\n", w, t, n / t }'
}

# The video tool on one input and one view, beside ffmpeg: decoding the input alone, encoding
# the tool's output frames alone (from raw frames, with the encoder of the extension: libx264
# for .mp4, mjpeg for .avi), and ffmpeg's remap filter fed the tool's --save-ffmpeg-maps,
# decoding and encoding likewise.
video_section() {
  local title=$1 input=$2 camera=$3 view=$4 size=$5 extension=$6 encoder=$7
  local shown_input=${8:-$input} shown_camera=${9:-$camera}
  local out="$tmp/out.$extension" frames
  echo "perf_report.sh: video $title" >&2
  "$bin/omnipara_unwarp" --camera="$camera" --input="$input" --view="$view" --output="$out" \
      --save-ffmpeg-maps="$tmp/maps" > /dev/null
  frames=$(ffprobe -v error -count_frames -select_streams v:0 \
               -show_entries stream=nb_read_frames -of csv=p=0 "$out")
  ffmpeg -v error -y -i "$out" -f rawvideo -pix_fmt bgr24 "$tmp/out.raw"
  {
    echo "### $title"
    echo
    echo "\`$bin/omnipara_unwarp --camera=$shown_camera --input=$shown_input --view=$view" \
         "--output=OUT.$extension\`"
    echo
    echo "| | seconds (median of 3) | frames per second |"
    echo "|---|---|---|"
    video_row "decoding alone (ffmpeg)" "$frames" ffmpeg -v error -i "$input" -f null -
    video_row "encoding alone (ffmpeg, $encoder)" "$frames" ffmpeg -v error -f rawvideo \
        -pix_fmt bgr24 -s "$size" -r 25 -i "$tmp/out.raw" -c:v "$encoder" -f null -
    video_row "omnipara_unwarp" "$frames" "$bin/omnipara_unwarp" --camera="$camera" \
        --input="$input" --view="$view" --output="$out"
    video_row "ffmpeg's remap filter, its maps" "$frames" ffmpeg -v error -y -i "$input" \
        -i "$tmp/maps_xmap.pgm" -i "$tmp/maps_ymap.pgm" -lavfi remap -c:v "$encoder" \
        "$tmp/remap.$extension"
    echo
  } >> "$tmp/body.md"
}

if command -v ffmpeg > /dev/null && command -v ffprobe > /dev/null; then
  {
    echo "## Video tool"
    echo
    echo "Wall times of whole programs (each the median of three runs) on the bundled video and on"
    echo "a 1920 x 1920 one, LARGE.mp4 with its camera LARGE.yml, that \`omnipara_synth_video"
    echo "--size=1920 --focal=320 --seconds=4\` renders. The encoders run with their defaults in both"
    echo "programs."
    echo
  } >> "$tmp/body.md"
  video_section "The bundled video, 512 x 512, a 640 x 480 view, Motion JPEG" data/demo_video.mp4 \
      data/demo_video_camera.yml perspective:pitch=60,fov=90,size=640x480 640x480 avi mjpeg
  "$bin/omnipara_synth_video" --size=1920 --focal=320 --seconds=4 --output="$tmp/large.mp4" \
      --camera="$tmp/large.yml" > /dev/null
  video_section "1920 x 1920, a 1920 x 1080 view, Motion JPEG" "$tmp/large.mp4" "$tmp/large.yml" \
      perspective:pitch=60,fov=90,size=1920x1080 1920x1080 avi mjpeg LARGE.mp4 LARGE.yml
  video_section "1920 x 1920, a 1920 x 1080 view, H.264" "$tmp/large.mp4" "$tmp/large.yml" \
      perspective:pitch=60,fov=90,size=1920x1080 1920x1080 mp4 libx264 LARGE.mp4 LARGE.yml
else
  echo "perf_report.sh: no ffmpeg and ffprobe: the video tool is not timed" >&2
fi

commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet HEAD 2>/dev/null; then
  commit="$commit (with uncommitted changes)"
fi
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
threads=$(nproc)
memory=$(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)
{
  echo "# Performance"
  echo
  echo "Generated by \`bash scripts/perf_report.sh\`; run it again to measure your machine. Each"
  echo "program runs its benchmarks side by side with their references (\`cv::remap\`,"
  echo "\`cv::omnidir\`, \`memcpy\`) and prints their ratios: on a shared machine the times move"
  echo "with the load and the ratios of one run much less."
  echo
  echo "- Machine: $cpu, $threads hardware threads, $memory"
  echo "- Date: $(date -u +%Y-%m-%d)"
  echo "- Commit: $commit"
  echo "- OpenCV $(pkg-config --modversion opencv4 2>/dev/null || echo '(version unknown)')," \
       "$(g++ --version | head -n 1)"
  echo
  cat "$tmp/body.md"
} > "$out"
echo "perf_report.sh: wrote $out" >&2
