#!/usr/bin/env bash
# The placement measurement: light, view and prune VPL placement against the converged reference,
# for the built-in Cornell box and door scene, over a series of path counts, so that rows of
# equal wall time can be read off. Prints one markdown row per render:
#   | scene | placement | N | VPLs | render s | relRMSE_lit | lit mean ratio (R G B) |
#
#   tests/extremes/placement_table.sh [BUILD_DIR]   (default build/; build it first)
#
# References come from `irad reference` (cached by content hash, see docs/cli.md): the Cornell box
# at 256^2 x 4096 spp and the door scene at 128^2 x 4096 spp; rendering them the first time takes
# ~25 and ~5 minutes on a 2-vCPU lavapipe machine, every render after that seconds.
set -euo pipefail
cd "$(dirname "$0")/../.."
irad=${1:-build}/bin/irad
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

row() {  # scene size placement paths
  local scene=$1 size=$2 placement=$3 paths=$4 log
  log=$("$irad" render "$scene" --width "$size" --height "$size" --paths "$paths" --vpl-placement "$placement" \
        -o "$out/image.exr" 2>&1)
  local secs vpls
  secs=$(sed -n 's/.*render total \([0-9.]*\) s.*/\1/p' <<<"$log")
  vpls=$(sed -n 's/^VPLs: \([0-9]*\).*/\1/p' <<<"$log")
  "$irad" compare "$out/image.exr" "$out/ref_$size.exr" > "$out/cmp"
  printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$scene" "$placement" "$paths" "$vpls" "$secs" \
    "$(awk '/^relRMSE_lit/ {print $2}' "$out/cmp")" "$(awk '/^mean_ratio_lit/ {print $2, $3, $4}' "$out/cmp")"
}

echo "| scene | placement | N | VPLs | render s | relRMSE_lit | lit mean ratio (R G B) |"
echo "|---|---|---|---|---|---|---|"
for spec in "builtin:cornell-box 256" "builtin:door 128"; do
  read -r scene size <<<"$spec"
  "$irad" reference "$scene" --width "$size" --height "$size" --spp 4096 -o "$out/ref_$size.exr" > /dev/null 2>&1
  for placement in light view prune; do
    for paths in 64 128 256 512 1024; do row "$scene" "$size" "$placement" "$paths"; done
  done
done
