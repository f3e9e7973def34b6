#!/usr/bin/env bash
# docs/error-estimate.md's table: irad render's own error estimate against the true relRMSE_lit
# of the fixed-N render, every built-in scene and tests/scenes/cornell_small_light.gltf,
# N = 64 ... 8192. Makes each scene's reference as two independent path-traced halves (cached by
# irad reference), then runs the disabled table case of test_estimate_table. Not run by CI
# (tens of minutes on 2 cores).
# Usage: tests/extremes/estimate_table.sh [BUILD] [SIZE] [SPP_PER_HALF]
set -euo pipefail
build=${1:-build}
size=${2:-128}
spp=${3:-2048}
root=$(cd "$(dirname "$0")/../.." && pwd)
refs=${IRAD_ESTIMATE_REFS:-$build/tests/output/estimate_refs}
mkdir -p "$refs"
reference() {  # name, then irad reference's scene arguments
    local name=$1
    shift
    for seed in 1 2; do
        [ -f "$refs/${name}_s$seed.exr" ] ||
            "$build/bin/irad" reference "$@" --width "$size" --height "$size" --spp "$spp" --seed "$seed" \
                -o "$refs/${name}_s$seed.exr" >&2
    done
}
reference cornell-box builtin:cornell-box
reference cornell_small_light "$root/tests/scenes/cornell_small_light.gltf"
reference door builtin:door
reference sealed-rooms_cam1 builtin:sealed-rooms --camera 1
IRAD_ESTIMATE_REFS=$refs IRAD_ESTIMATE_SIZE=$size "$build/bin/test_estimate_table" \
    --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_Table*'
cat "$build/tests/output/estimate_table.md"
