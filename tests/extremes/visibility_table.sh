#!/usr/bin/env bash
# The shadow maps' error against the visibility oracle (irad render --oracle: the same VPLs with
# ray-traced visibility) and their cost, per shadow resolution, on the scenes docs/visibility.md
# tabulates. Not run by CI (minutes). Usage: tests/extremes/visibility_table.sh [BUILD] [SIZE]
set -euo pipefail
build=${1:-build}
size=${2:-128}
irad="$build/bin/irad"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| scene | shadow-res | visibility relRMSE_lit | lit mean ratio (G) | shadow maps s | render s |\n|---|---|---|---|---|---|\n'
row() {
    local name=$1 res=$2
    shift 2
    local log
    log=$("$irad" render "$@" --width "$size" --height "$size" --shadow-res "$res" -o "$out/r.exr" --oracle "$out/o.exr" 2>&1)
    local vis shadow total
    vis=$(grep '^visibility:' <<<"$log" | sed -E 's/.*relRMSE_lit ([^,]*),.*ratio ([^ ]*) \/ ([^ ]*) \/.*/\1 | \3/')
    shadow=$(grep '^time:' <<<"$log" | sed -E 's/.*shadow maps ([0-9.]*) s.*/\1/')
    total=$(grep '^time:' <<<"$log" | sed -E 's/.*render total ([0-9.]*) s.*/\1/')
    printf '| %s | %s | %s | %s | %s |\n' "$name" "$res" "$vis" "$shadow" "$total"
}
for res in ${RESOLUTIONS:-64 256 1024}; do
    row "Cornell box" "$res" builtin:cornell-box
    row "door, camera 1, view placement, N = 1024" "$res" builtin:door --camera 1 --vpl-placement view --paths 1024
    row "sealed rooms, camera 1 (lit side)" "$res" builtin:sealed-rooms --camera 1
done
