#!/usr/bin/env bash
# The time-to-error figure: the built-in Cornell box at 512², process start to EXR
# (`irad render`, wall clock of the whole process), over a series of path counts, against the
# converged reference (2048 spp, cached by `irad reference`: ~15 min on 2 idle cores the first
# time). Prints one markdown row per N; the first row reaching relRMSE_lit <= 0.10 is the figure.
#
#   tests/extremes/time_to_error.sh [BUILD_DIR] [N ...]     (default build/, N = 256 ... 4096)
#   IRAD_RENDER_FLAGS="--interleave 4 --shadow-res 128" tests/extremes/time_to_error.sh ...
#                                                            (more render flags for every row)
set -euo pipefail
cd "$(dirname "$0")/../.."
irad=${1:-build}/bin/irad
shift || true
counts=("$@")
[[ ${#counts[@]} -gt 0 ]] || counts=(256 512 1024 2048 4096)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$irad" reference --width 512 --height 512 --spp 2048 -o "$out/ref.exr" > /dev/null 2>&1
echo "| N | VPLs | process s | render s | relRMSE | relRMSE_lit | lit mean ratio R G B |"
echo "|---|---|---|---|---|---|---|"
for n in "${counts[@]}"; do
  start=$(date +%s.%N)
  # shellcheck disable=SC2086  # the extra flags are meant to split into words
  log=$("$irad" render --paths "$n" ${IRAD_RENDER_FLAGS:-} -o "$out/image.exr" 2>&1)
  end=$(date +%s.%N)
  "$irad" compare "$out/image.exr" "$out/ref.exr" > "$out/cmp"
  printf '| %s | %s | %.2f | %s | %s | %s | %s |\n' "$n" "$(sed -n 's/^VPLs: \([0-9]*\).*/\1/p' <<<"$log")" \
    "$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')" "$(sed -n 's/.*render total \([0-9.]*\) s.*/\1/p' <<<"$log")" \
    "$(awk '/^relRMSE / {print $2}' "$out/cmp")" "$(awk '/^relRMSE_lit/ {print $2}' "$out/cmp")" \
    "$(awk '/^mean_ratio_lit/ {print $2, $3, $4}' "$out/cmp")"
done
