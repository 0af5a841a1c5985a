#!/usr/bin/env bash
# Runs each libFuzzer harness of fuzz/ for a bounded time, from its seed corpus in
# fuzz/corpus/<harness>/, and fails on any crash, sanitizer report, hang (-timeout: 30 s for
# one input), memory blow-up (-rss_limit_mb, and -malloc_limit_mb for one allocation) or leak.
# The harnesses come from the sanitizer build of scripts/test_sanitizers.sh.
#
#   bash scripts/test_fuzz.sh [BUILD_DIR]          (default build-sanitize)
#   OMNIPARA_FUZZ_SECONDS=600 bash scripts/test_fuzz.sh     (longer runs; default 45 s each)
#
# New inputs go to a scratch folder, not to the repository. A crashing input is kept in
# BUILD_DIR/fuzz-artifacts/: fix the library, add the input to fuzz/corpus/<harness>/ and a test
# to tests/test_fuzz_regressions.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${1:-build-sanitize}
seconds=${OMNIPARA_FUZZ_SECONDS:-45}
source scripts/sanitizer_env.sh

harnesses=(fuzz_calibrate fuzz_camera_file fuzz_detect_line_images fuzz_points_file
           fuzz_unwarp_maps fuzz_unwarper)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
artifacts="$root/$build/fuzz-artifacts"
mkdir -p "$artifacts"
failed=()
for harness in "${harnesses[@]}"; do
  program="$root/$build/bin/$harness"
  [ -x "$program" ] || { echo "test_fuzz: $program is missing (run scripts/test_sanitizers.sh)"; exit 1; }
  options=(-max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=512
           -max_len=4096 -print_final_stats=1 -artifact_prefix="$artifacts/$harness-")
  case $harness in
    fuzz_camera_file|fuzz_points_file)
      # OpenCV 4.6's YAML parser loops forever on some malformed files (fuzz/opencv_hangs/):
      # these two harnesses fuzz in a child process (-fork=1) that may time out without
      # failing the run. Crashes, sanitizer reports, leaks and memory blow-ups still fail it,
      # and our own reader code has no loop but over the nodes that the parser made.
      # The parent exits with the code of its last child, so a child that timed out just as
      # the time ran out ends the run with -timeout_exitcode: accepted below like the others.
      options+=(-dict="$root/fuzz/file_storage.dict" -fork=1 -ignore_timeouts=1
                -timeout_exitcode=70) ;;
  esac
  mkdir -p "$scratch/$harness"
  log="$root/$build/$harness.log"
  status=0
  # The harnesses write their scratch files in TMPDIR: this run's own folder.
  TMPDIR="$scratch" "$program" "${options[@]}" "$scratch/$harness" "$root/fuzz/corpus/$harness" \
      >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  if [ -z "$runs" ]; then  # -fork=1 prints progress lines "#RUNS: cov: ..." only
    runs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -1)
    [ -n "$runs" ] && rate=$((runs / seconds))
    timeouts=$(sed -n 's/.*oom\/timeout\/crash: \([0-9]*\/[0-9]*\/[0-9]*\).*/\1/p' "$log" | tail -1)
    [ -n "$timeouts" ] && echo "test_fuzz: $harness: oom/timeout/crash $timeouts (timeouts: OpenCV's parser)"
  fi
  if [ "$status" -eq 70 ] && [[ " ${options[*]} " == *" -ignore_timeouts=1 "* ]] &&
     ! grep -qE "ERROR|runtime error" "$log"; then
    echo "test_fuzz: $harness: its last child timed out (ignored, as above)"
    status=0
  fi
  corpus=$(find "$scratch/$harness" -type f | wc -l)
  echo "test_fuzz: $harness: ${runs:-?} runs in ${seconds} s, ${rate:-?} exec/s, $corpus new corpus inputs, exit $status"
  if [ "$status" -ne 0 ]; then
    grep -E "ERROR|SUMMARY|broken promise|==[0-9]+==" "$log" | head -20 || true
    echo "test_fuzz: $harness FAILED; log $log, input in $artifacts/"
    failed+=("$harness")
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "test_fuzz: failed: ${failed[*]}"
  exit 1
fi
echo "test_fuzz: all ${#harnesses[@]} harnesses ran ${seconds} s each without a finding"
