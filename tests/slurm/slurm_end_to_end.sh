#!/usr/bin/env bash
# End-to-end test of examples/slurm/render.sbatch on a real single-node Slurm cluster, stood up
# and taken down by this script (docs/testing.md): munged, slurmctld and slurmd from Debian's
# slurm-wlm and munge packages, on localhost, with their own key, socket, ports, state and logs
# under WORK (nothing of a system Slurm or munge is touched). Needs root (slurmd starts the jobs).
#
#   tests/slurm/slurm_end_to_end.sh IRAD_BINARY REPO_ROOT WORK_DIR
#
# It renders a small Cornell box unsharded, then submits the sharded render with the example
# script: 4 shards, one of which fails (its part path is taken by a directory, so its atomic
# rename fails); the merge job, which waits for every shard (afterok), must then be cancelled
# and write nothing. With the obstacle gone, that shard alone is re-submitted with a merge
# behind it (SHARD_LIST), and the merged image must equal the unsharded render (relRMSE <= 1e-5).
set -euo pipefail

IRAD=$(realpath "$1")
ROOT=$(realpath "$2")
WORK=$3
SHARDS=4
RENDER_ARGS="--width 64 --height 48 --paths 128 --shadow-res 32 --batch 8"
start_time=$(date +%s.%N)

# Exit 77 (CTest: skipped, and says so) where a cluster cannot be stood up.
for tool in munged slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
    if ! command -v "$tool" > /dev/null; then
        echo "slurm test: skipped: $tool not found: apt-get install slurm-wlm munge (.ci/packages.txt)" >&2
        exit 77
    fi
done
if [ "$(id -u)" != 0 ]; then
    echo "slurm test: skipped: needs root (slurmd starts the jobs as their user)" >&2
    exit 77
fi

rm -rf "$WORK"
mkdir -p "$WORK"/{munge,state,spool,log,out}
WORK=$(realpath "$WORK")
chmod 0700 "$WORK/munge"

cleanup() {
    set +e
    if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then scancel --quiet --user=root > /dev/null 2>&1; fi
    for pidfile in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munge/munged.pid"; do
        if [ -f "$pidfile" ]; then
            pid=$(cat "$pidfile")
            kill "$pid" 2> /dev/null
            for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2> /dev/null
        fi
    done
}
trap cleanup EXIT

fail() {
    echo "slurm test: FAILED: $*" >&2
    for f in "$WORK"/log/*.log "$WORK"/out/logs/*.log; do
        [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; } >&2
    done
    exit 1
}

# munge: a fresh key and a private socket.
dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$WORK/munge/munge.key"
munged --force --key-file="$WORK/munge/munge.key" --socket="$WORK/munge/socket" \
    --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/log/munged.log" --seed-file="$WORK/munge/seed"
for _ in $(seq 50); do [ -S "$WORK/munge/socket" ] && break; sleep 0.1; done
[ -S "$WORK/munge/socket" ] || fail "munged did not start"

# Slurm: one node (this machine, by the name irad-test-node), one partition; ports from the PID
# so that concurrent runs do not collide.
port=$((20000 + ($$ % 20000) * 2))
host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF="$WORK/slurm.conf"
cat > "$SLURM_CONF" << CONF
ClusterName=irad-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=irad-test-node NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=irad Nodes=irad-test-node Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N irad-test-node || fail "slurmd did not start"
for _ in $(seq 100); do
    state=$(sinfo -h -n irad-test-node -o %t 2> /dev/null || true)
    [ "$state" = "idle" ] && break
    sleep 0.2
done
[ "$state" = "idle" ] || fail "the node did not come up (state '$state')"
up_time=$(date +%s.%N)

# Waits until none of the given jobs is pending or running.
wait_jobs() {
    for _ in $(seq 600); do
        [ -z "$(squeue -h -j "$1" -o %i 2> /dev/null)" ] && return 0
        sleep 0.2
    done
    fail "jobs $1 did not finish"
}
# The state Slurm gives a job (array tasks: JOBID_TASK), from scontrol.
job_state() { scontrol show job "$1" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }

"$IRAD" render builtin:cornell-box $RENDER_ARGS -o "$WORK/out/whole.exr" > "$WORK/log/whole.log" 2>&1 ||
    fail "the unsharded render failed"

# First submission: shard 2's part path is taken by a directory, so that shard fails.
parts="$WORK/out/render"
mkdir -p "$parts/part_2.exr"
submit() {
    IRAD="$IRAD" SCENE=builtin:cornell-box SHARDS=$SHARDS OUT_DIR="$parts" RENDER_ARGS="$RENDER_ARGS" \
        PNG="$parts/merged.png" SBATCH_ARGS="--cpus-per-task=1" "$@" bash "$ROOT/examples/slurm/render.sbatch"
}
out=$(submit env) || fail "submitting failed: $out"
echo "$out"
array=$(echo "$out" | sed -n 's/^array \([0-9]*\) merge \([0-9]*\)$/\1/p')
merge=$(echo "$out" | sed -n 's/^array \([0-9]*\) merge \([0-9]*\)$/\2/p')
[ -n "$array" ] && [ -n "$merge" ] || fail "no job ids in: $out"
wait_jobs "$array,$merge"
for k in 0 1 3; do
    [ "$(job_state "${array}_$k")" = COMPLETED ] || fail "shard $k: $(job_state "${array}_$k"), not COMPLETED"
    [ -f "$parts/part_$k.exr" ] || fail "shard $k wrote no part"
done
[ "$(job_state "${array}_2")" = FAILED ] || fail "shard 2: $(job_state "${array}_2"), not FAILED"
grep -q "cannot be written: it is a directory" "$parts/logs/shard_2.log" || fail "shard 2's log does not say why it failed"
[ "$(job_state "$merge")" = CANCELLED ] || fail "the merge job: $(job_state "$merge"), not CANCELLED"
[ ! -e "$parts/merged.exr" ] || fail "a merged image exists although a shard failed"
ls "$parts" | grep -q tmp- && fail "a temporary file was left behind"

# The obstacle gone, shard 2 alone again, with a merge behind it.
rmdir "$parts/part_2.exr"
out=$(submit env SHARD_LIST=2) || fail "re-submitting failed: $out"
echo "$out"
array=$(echo "$out" | sed -n 's/^array \([0-9]*\) merge \([0-9]*\)$/\1/p')
merge=$(echo "$out" | sed -n 's/^array \([0-9]*\) merge \([0-9]*\)$/\2/p')
wait_jobs "$array,$merge"
[ "$(job_state "${array}_2")" = COMPLETED ] || fail "re-run shard 2: $(job_state "${array}_2")"
[ "$(job_state "$merge")" = COMPLETED ] || fail "the merge job: $(job_state "$merge")"
[ -f "$parts/merged.exr" ] && [ -f "$parts/merged.png" ] || fail "the merge wrote no image"
grep -q "merged $SHARDS parts" "$parts/logs/merge.log" || fail "the merge log does not say what it merged"

rel=$("$IRAD" compare "$parts/merged.exr" "$WORK/out/whole.exr" | sed -n 's/^relRMSE \(.*\)$/\1/p')
awk -v r="$rel" 'BEGIN { exit !(r <= 1e-5) }' || fail "merged vs unsharded relRMSE $rel > 1e-5"
end_time=$(date +%s.%N)
awk -v s="$start_time" -v u="$up_time" -v e="$end_time" -v r="$rel" 'BEGIN {
    printf "slurm test: passed: merged vs unsharded relRMSE %s; cluster up in %.1f s, whole test %.1f s\n", r, u - s, e - s }'
