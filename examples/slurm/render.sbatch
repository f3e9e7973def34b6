#!/usr/bin/env bash
# A sharded irad render on Slurm (docs/cluster.md): a job array renders the K shards of one
# render, one part file each, and a merge job that starts only when every shard succeeded
# (--dependency=afterok) sums them into the image.
#
# Submit from a login node (the variables travel with the jobs, sbatch's --export=ALL):
#
#   IRAD=/shared/irad/bin/irad SCENE=/shared/scenes/room.glb SHARDS=64 \
#   OUT_DIR=/shared/renders/room RENDER_ARGS="--width 3840 --height 2160 --paths 400000" \
#   bash examples/slurm/render.sbatch
#
# It prints the two job ids. A shard that failed leaves no part (parts are written under a
# temporary name and renamed) and the merge job is cancelled with it; re-run just that shard,
# with a new merge behind it, by naming it:
#
#   SHARD_LIST=17 IRAD=... SCENE=... SHARDS=64 OUT_DIR=... RENDER_ARGS=... bash examples/slurm/render.sbatch
#
# Variables: IRAD (the irad binary, default: irad on PATH), SCENE (default builtin:cornell-box),
# SHARDS (K, default 8), OUT_DIR (shared by every node: parts, logs and the image; default
# ./irad-render), RENDER_ARGS (irad render options, the same for every shard; word-split),
# MERGED (default OUT_DIR/merged.exr), PNG (a preview beside it, optional), SHARD_LIST (which
# shards to submit, sbatch --array syntax; default 0-(K-1)), SBATCH_ARGS (more sbatch options
# for both jobs, e.g. "--partition=cpu --time=02:00:00"; word-split).
#
# Each array task renders shard SLURM_ARRAY_TASK_ID of SHARDS; the directives below are the
# defaults of both jobs (one task, two cores: irad's walk and lavapipe use the cores it gets).
#SBATCH --job-name=irad
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
set -euo pipefail

IRAD=${IRAD:-irad}
SCENE=${SCENE:-builtin:cornell-box}
SHARDS=${SHARDS:-8}
OUT_DIR=${OUT_DIR:-$PWD/irad-render}
RENDER_ARGS=${RENDER_ARGS:-}
MERGED=${MERGED:-$OUT_DIR/merged.exr}
PNG=${PNG:-}
SBATCH_ARGS=${SBATCH_ARGS:-}
export IRAD SCENE SHARDS OUT_DIR RENDER_ARGS MERGED PNG

mode=${1:-submit}
case "$mode" in
submit)
    if [ -n "${SLURM_JOB_ID:-}" ]; then
        echo "render.sbatch: run it with bash on a login node; it submits the jobs itself" >&2
        exit 2
    fi
    mkdir -p "$OUT_DIR/logs"
    list=${SHARD_LIST:-0-$((SHARDS - 1))}
    # shellcheck disable=SC2086  # SBATCH_ARGS is a list of options
    array=$(sbatch --parsable $SBATCH_ARGS --array="$list" --job-name=irad-shard \
        --output="$OUT_DIR/logs/shard_%a.log" "$0" shard)
    array=${array%%;*}  # "jobid;cluster" on multi-cluster set-ups
    # shellcheck disable=SC2086
    merge=$(sbatch --parsable $SBATCH_ARGS --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
        --job-name=irad-merge --output="$OUT_DIR/logs/merge.log" "$0" merge)
    merge=${merge%%;*}
    echo "submitted shards $list of $SHARDS as job array $array, merge as job $merge (after all succeed)"
    echo "array $array merge $merge"
    ;;
shard)
    k=${SLURM_ARRAY_TASK_ID:?shard mode runs as a task of the job array}
    echo "shard $k/$SHARDS on $(hostname): $IRAD render $SCENE $RENDER_ARGS --shard $k/$SHARDS"
    # shellcheck disable=SC2086  # RENDER_ARGS is a list of options
    exec "$IRAD" render "$SCENE" $RENDER_ARGS --shard "$k/$SHARDS" -o "$OUT_DIR/part_$k.exr"
    ;;
merge)
    parts=()
    for ((k = 0; k < SHARDS; ++k)); do parts+=("$OUT_DIR/part_$k.exr"); done
    exec "$IRAD" merge "${parts[@]}" -o "$MERGED" ${PNG:+--png "$PNG"}
    ;;
*)
    echo "render.sbatch: unknown mode '$mode' (submit, shard or merge)" >&2
    exit 2
    ;;
esac
