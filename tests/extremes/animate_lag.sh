#!/usr/bin/env bash
# The measurement of `irad animate` on builtin:animated-cornell-box, too long for CI:
# per-frame time, VPLs replaced per frame, each frame's error against a path-traced reference
# of the scene at that frame's time, and the lag after a change.
#
# The frames run at 24 fps from t = 3 s to t = 4.75 s. Until t = 4 s the light swings back from
# 15 cm toward the green wall to its rest position and the short block slides and turns back;
# at t = 4 s everything stops (the last keys), and from then on the reference is the static
# Cornell box. The lag is the number of frames after t = 4 s until relRMSE_lit falls back
# under 1.25 x the floor: the mean error of the last 6 frames (t >= 4.5 s, more than H frames
# after the stop for every H here), i.e. the error the same settings reach on the static scene.
#
#   tests/extremes/animate_lag.sh [BUILD_DIR] [OUT_DIR]   (defaults build/ and a temporary folder)
#
# Env: SIZE (128), REF_SPP (256), RUNS ("8:0 32:0 128:0 32:4", M:H pairs, H = 0: l_max),
# REF_EVERY (2: a reference every 2nd moving frame). References are cached like `irad
# reference` (IRAD_CACHE_DIR), so a second run only renders. Takes ~8 minutes on 2 lavapipe
# cores. Prints a MEASURED line per run and writes OUT_DIR/frames.csv.
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
out=${2:-$(mktemp -d)}
mkdir -p "$out"
irad="$build/bin/irad"
size=${SIZE:-128}
spp=${REF_SPP:-256}
runs=${RUNS:-"8:0 32:0 128:0 32:4"}
every=${REF_EVERY:-2}
fps=24 start=3 frames=42 stop_frame=24  # frame 24 is t = 4 s
common=(--width "$size" --height "$size")

relrmse_lit() { "$irad" compare "$1" "$2" | awk '$1 == "relRMSE_lit" { print $2 }'; }

# References: every $every-th moving frame at its own time, and the rest pose for t >= 4 s.
for ((k = 0; k < stop_frame; k += every)); do
  t=$(awk -v k=$k -v s=$start -v f=$fps 'BEGIN { printf "%.6f", s + k / f }')
  "$irad" reference builtin:animated-cornell-box --time "$t" "${common[@]}" --spp "$spp" \
      -o "$out/ref_$k.exr" > "$out/ref.log" 2>&1 || { tail -1 "$out/ref.log"; exit 1; }
done
"$irad" reference builtin:animated-cornell-box --time 4 "${common[@]}" --spp "$spp" -o "$out/ref_rest.exr" \
    > "$out/ref.log" 2>&1 || { tail -1 "$out/ref.log"; exit 1; }

echo "M,H,frame,time,relRMSE_lit,vpls_replaced,frame_seconds" > "$out/frames.csv"
for run in $runs; do
  m=${run%%:*} h=${run##*:}
  dir="$out/m${m}_h${h}"
  mkdir -p "$dir"
  "$irad" animate builtin:animated-cornell-box "${common[@]}" --paths-per-frame "$m" --history "$h" \
      --frames $frames --fps $fps --start $start -o "$dir/f_%04d.exr" > "$dir/log" 2>&1 || { tail -1 "$dir/log"; exit 1; }
  lmax=$(awk '$1 == "summary:" { for (i = 1; i < NF; ++i) if ($i == "l_max") { v = $(i + 1); sub(",", "", v); print v } }' "$dir/log")
  hist=$(awk '$1 == "summary:" { for (i = 1; i < NF; ++i) if ($i == "H") print $(i + 1) }' "$dir/log")
  for ((k = 0; k < frames; ++k)); do
    f=$(printf "%s/f_%04d.exr" "$dir" $k)
    if ((k >= stop_frame)); then ref="$out/ref_rest.exr"; elif ((k % every == 0)); then ref="$out/ref_$k.exr"; else ref=; fi
    err=${ref:+$(relrmse_lit "$f" "$ref")}
    IFS=, read -r t vpls secs < <(awk -v k=$k -v n=$frames '$1 == "frame" && $2 == k "/" n { print $4 "," $8 "," $19 }' "$dir/log")
    echo "$m,$hist,$k,$t,${err:-},$vpls,$secs" >> "$out/frames.csv"
  done
  # Mean time and VPLs per frame, mean error while moving (frames H .. 23: a full history), the
  # floor after the stop and the lag.
  awk -F, -v m=$m -v h=$hist -v lmax=$lmax -v stop=$stop_frame -v n=$frames '
    $1 == m && $2 == h {
      secs += $7; vpls += $6; ++count
      if ($3 >= h && $3 < stop && $5 != "") { moving += $5; ++nm }
      if ($3 >= n - 6) { floor += $5; ++nf }
      err[$3] = $5
    }
    END {
      floor /= nf; lag = -1
      for (k = stop; k < n; ++k) if (err[k] != "" && err[k] <= 1.25 * floor) { lag = k - stop; break }
      printf "MEASURED M %d H %d (l_max %d): %.3f s per frame, %.1f VPLs replaced per frame, relRMSE_lit while moving %.3f (mean of %d frames), at the stop %.3f, floor %.3f, lag %d frames (%.2f s) to <= 1.25 x floor\n",
        m, h, lmax, secs / count, vpls / count, moving / nm, nm, err[stop], floor, lag, lag / 24.0
    }' "$out/frames.csv"
done
echo "frames: $out/frames.csv"
