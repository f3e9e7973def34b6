#!/usr/bin/env bash
# Measures what the sizing table of docs/cluster.md is computed from, on this machine, and prints
# the table: the fixed cost of one shard's process (device, scene, pipelines), the walk's cost
# (every shard runs the whole walk) for 10^4 .. 10^7 VPLs, the cost per VPL of the passes at the
# image size, and the merge's cost per part and fixed part. Cornell box, default settings
# (shadow maps 256^2, batch 32, clamp 0.1) at WIDTHxHEIGHT (default 512^2).
#
#   tests/extremes/cluster_costs.sh [IRAD] [OUT_DIR] [WIDTH] [HEIGHT]
#
# Validation is off (it is a measurement). Takes a few minutes on 2 idle cores.
set -euo pipefail
IRAD=${1:-build/bin/irad}
OUT=${2:-/tmp/irad-cluster-costs}
W=${3:-512}
H=${4:-512}
unset IRAD_VALIDATION
rm -rf "$OUT"
mkdir -p "$OUT"
now() { date +%s.%N; }
seconds() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
field() { sed -n "s/.*$1 \([0-9.]*\) s.*/\1/p" "$2" | head -n 1; }

echo "machine: $(nproc) cores, $(sed -n 's/model name\s*: //p' /proc/cpuinfo | head -n 1); load average $(cut -d' ' -f1-3 /proc/loadavg)"

# 1. The walk: an empty shard (more shards than passes) runs the whole walk and draws nothing;
#    the render prints the walk's own time.
walks=()
for paths in 5400 54000 540000 5400000; do
    t0=$(now)
    /usr/bin/time -f "max RSS %M kB" -o "$OUT/empty_$paths.rss" "$IRAD" render builtin:cornell-box --width "$W" \
        --height "$H" --paths "$paths" --shard 0/1000000 -o "$OUT/empty_$paths.exr" > "$OUT/empty_$paths.log" 2>&1
    t1=$(now)
    vpls=$(sed -n 's/.* of \([0-9]*\) VPLs, passes.*/\1/p' "$OUT/empty_$paths.log")
    walk=$(field "walk" "$OUT/empty_$paths.log")
    wall=$(seconds "$t0" "$t1")
    echo "empty shard: N $paths, $vpls VPLs: wall $wall s, walk $walk s, $(cat "$OUT/empty_$paths.rss")"
    walks+=("$vpls $walk $wall")
done

# 2. The passes: shard 0 of a 4096-path render split 30 ways draws 8 whole passes of ~30 VPLs.
#    Its wall time less the walk and the passes is a shard's fixed cost (process, device,
#    pipelines, scene upload, reading the part back and writing it).
t0=$(now)
"$IRAD" render builtin:cornell-box --width "$W" --height "$H" --paths 4096 --shard 0/30 -o "$OUT/passes.exr" \
    > "$OUT/passes.log" 2>&1
t1=$(now)
vpls=$(sed -n 's/^part: shard 0\/30, \([0-9]*\) of.*/\1/p' "$OUT/passes.log")
walk=$(field "walk" "$OUT/passes.log")
shadow=$(field "shadow maps" "$OUT/passes.log")
shading=$(field "shading" "$OUT/passes.log")
wall=$(seconds "$t0" "$t1")
per_vpl=$(awk -v a="$shadow" -v b="$shading" -v n="$vpls" 'BEGIN { printf "%.5f", (a + b) / n }')
fixed=$(awk -v w="$wall" -v a="$walk" -v b="$shadow" -v c="$shading" 'BEGIN { printf "%.3f", w - a - b - c }')
echo "passes: $vpls VPLs in 8 passes: shadow maps $shadow s, shading $shading s: $per_vpl s per VPL;" \
    "wall $wall s, so $fixed s fixed"

# 3. The merge: 16 real parts (a 1024-path render, 60 passes) at this size.
for k in $(seq 0 15); do
    "$IRAD" render builtin:cornell-box --width "$W" --height "$H" --paths 1024 --shard "$k/16" \
        -o "$OUT/part_$k.exr" > /dev/null 2>&1
done
t0=$(now)
"$IRAD" merge "$OUT"/part_*.exr -o "$OUT/merged.exr" > "$OUT/merge.log" 2>&1
t1=$(now)
read_sum=$(sed -n 's/.*read and summed in \([0-9.]*\) s.*/\1/p' "$OUT/merge.log")
resolve=$(sed -n 's/.*resolved in \([0-9.]*\) s.*/\1/p' "$OUT/merge.log")
part_bytes=$(du -b "$OUT/part_0.exr" | cut -f1)
echo "merge: 16 parts of $part_bytes bytes: wall $(seconds "$t0" "$t1") s, read+sum $read_sum s, resolve (device included) $resolve s"

# PER_VPL=seconds replaces the measured cost per VPL in the table (e.g. a figure measured on an
# idle machine, where lavapipe's shading is many times faster than under load).
per_vpl=${PER_VPL:-$per_vpl}

# The table: wall time of a K-shard render of V VPLs = fixed + walk(V) + (VPLs of the largest
# shard) x per-VPL cost + merge(K); a shard takes whole passes, so the largest holds
# ceil(P / K) passes of V / P VPLs, P the render's passes (max(16, V / batch), batch raised to keep
# P <= 4096 while 256^2 shadow maps fit: at most 341 a pass, so P = V / 341 beyond 1.4e6 VPLs).
printf '%s\n' "${walks[@]}" > "$OUT/walks.txt"
awk -v per_vpl="$per_vpl" -v fixed_cost="$fixed" -v read_sum="$read_sum" -v resolve="$resolve" '
function passes(v,   b) { b = 32; if (v / b > 4096) b = int((v + 4095) / 4096); if (b > 341) b = 341;
                          p = int((v + b - 1) / b); return p < 16 ? 16 : p }
function ceil(x) { return x == int(x) ? x : int(x) + 1 }
function fmt(s) { if (s < 90) return sprintf("%.0f s", s); if (s < 5400) return sprintf("%.0f min", s / 60);
                  if (s < 172800) return sprintf("%.1f h", s / 3600); return sprintf("%.1f d", s / 86400) }
{ v[NR] = $1; walk[NR] = $2 }
END {
    merge_per_part = read_sum / 16
    printf "\nper VPL %.4f s, fixed per shard %.2f s, merge %.3f s per part + %.2f s\n", per_vpl, fixed_cost, merge_per_part, resolve
    printf "\n| VPLs | passes | walk | 1 shard | 10 shards | 100 shards | 1000 shards |\n|---:|---:|---:|---:|---:|---:|---:|\n"
    for (i = 1; i <= NR; ++i) {
        P = passes(v[i]); line = sprintf("| %d | %d | %.2f s |", v[i], P, walk[i])
        for (K = 1; K <= 1000; K *= 10) {
            largest = ceil(P / K) * v[i] / P
            t = fixed_cost + walk[i] + largest * per_vpl + (K > 1 ? K * merge_per_part + resolve : 0)
            line = line " " fmt(t) (K > P ? " (" P " busy)" : "") " |"
        }
        print line
    }
}' "$OUT/walks.txt"
