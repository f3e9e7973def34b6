#!/usr/bin/env bash
# The full-size extremes, too long for CI: 10^6 VPLs (float32 accumulation against the
# analytic value), 1.5 10^6 VPLs (past lavapipe's 128 MiB storage-buffer range), and an
# 8192 x 8192 render of the Cornell box (time and peak memory). Prints MEASURED lines.
#
#   tests/extremes/large_renders.sh [BUILD_DIR]     (default build/; build it first)
#
# Takes ~3 minutes on a 2-vCPU lavapipe machine and ~6 GiB of memory at the 8192^2 step.
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
status=0
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
IRAD_LONG_TESTS=1 "$build/bin/test_extremes_long" > "$out/long.log" 2>&1 || status=1
grep -E 'MEASURED|OK \]|FAILED|Failure|Expected|actual' "$out/long.log"

for size in 4096 8192; do
  /usr/bin/time -f "%e %M" -o "$out/time" "$build/bin/irad" render --width $size --height $size --paths 64 \
      --shadow-res 64 -o "$out/cornell_$size.exr" > "$out/log" 2>&1
  rc=$?
  read -r secs kb < "$out/time"
  if [[ $rc -eq 0 ]]; then
    echo "MEASURED irad render ${size}x${size}, N = 64: ${secs} s, peak RSS $((kb / 1024)) MiB, exit 0"
  else
    echo "MEASURED irad render ${size}x${size}: exit $rc after ${secs} s: $(tail -1 "$out/log")"
    status=1
  fi
done
exit $status
