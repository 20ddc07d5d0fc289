#!/usr/bin/env bash
# Integration test of `gtforge slurm render` on a real Slurm (issue 14): Debian's slurm-wlm and
# munge, started here as a one-node cluster (this host is controller and node), all state,
# sockets, logs and ports private to a temp folder, so it runs beside a system Slurm and beside
# itself. It submits a 4-task array for a small spec plus the merge job, waits (bounded) with
# squeue and scontrol, and compares the result byte for byte with the unsharded render. The
# daemons it started are stopped at the end. If they cannot start, the test FAILS with their logs
# (a cluster test that skips proves nothing). Needs root (slurmd runs jobs as their users).
#
# usage: slurm_cluster_test.sh GTFORGE_BINARY SOURCE_DIR
set -uo pipefail
gtforge=$1
source_dir=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/gtforge-slurm.XXXXXX")
chmod 755 "$work"
export SLURM_CONF="$work/slurm.conf"
deadline_s=${GTFORGE_SLURM_TEST_TIMEOUT:-240}

show_logs() {
  for log in "$work"/*.log "$work"/out.slurm/logs/*; do
    [ -f "$log" ] || continue
    echo "---- $log (last 40 lines)"
    tail -n 40 "$log"
  done
}
fail() {
  echo "slurm_cluster_test: FAIL: $*"
  show_logs
  exit 1
}
stop_daemon() {  # by the pid in its pid file, only the daemon this script started
  local pidfile=$1 pid
  [ -s "$pidfile" ] || return 0
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.2; done
  kill -9 "$pid" 2>/dev/null
}
cleanup() {
  stop_daemon "$work/slurmd.pid"
  stop_daemon "$work/slurmctld.pid"
  stop_daemon "$work/munged.pid"
  rm -rf "$work"
}
trap cleanup EXIT

for tool in munged munge slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" = 0 ] || fail "needs root: slurmd runs the jobs as their submitting user"

# munge: a private key and socket.
mkdir -p "$work/munge" "$work/state" "$work/spool"
chmod 755 "$work/munge"
head -c 1024 /dev/urandom > "$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
munged --force --socket="$work/munge/socket" --key-file="$work/munge/munge.key" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge/seed" || fail "munged did not start"
munge -S "$work/munge/socket" -n | unmunge -S "$work/munge/socket" >/dev/null || fail "munge credentials do not round-trip"

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
host=$(hostname -s)
mem_mb=$(( $(awk '/MemAvailable/ {print int($2 / 1024)}' /proc/meminfo) * 9 / 10 ))
cat > "$SLURM_CONF" <<CONF
ClusterName=gtforgetest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N "$host" || fail "slurmd did not start"
for _ in $(seq 60); do
  [ "$(sinfo -h -n "$host" -o %t 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -n "$host" -o %t 2>/dev/null)" = idle ] || fail "the node did not become idle: $(sinfo 2>&1)"

# A small spec: 4 scenes x 2 frames, so each task has a scene.
models="$source_dir/samples/models"
cat > "$work/spec.json" <<SPEC
{"seed": 5, "scenes": 4, "frames_per_scene": 2,
 "camera": {"K": [150, 0, 63.5, 0, 150, 47.5, 0, 0, 1], "width": 128, "height": 96},
 "models": [{"obj_id": 1, "path": "$models/torus.ply"}, {"obj_id": 2, "path": "$models/box.obj"},
            {"obj_id": 3, "path": "$models/sphere.ply"}],
 "distractors": [{"path": "$models/cone.ply"}],
 "placement": {"count": 3, "num_distractors": 1, "area": [0.35, 0.35]},
 "cameras": {"type": "hemisphere", "distance": [0.45, 0.7], "elevation_deg": [25, 70]},
 "lights": [{"position": [0.4, -0.3, 1.5], "intensity": 0.8}]}
SPEC
"$gtforge" render "$work/spec.json" -o "$work/whole" -q -j 1 >/dev/null || fail "the unsharded render failed"

submitted=$("$gtforge" slurm render "$work/spec.json" -o "$work/out" --tasks 4 --time 10:00 --cpus-per-task 1 2>&1) ||
  fail "gtforge slurm render failed: $submitted"
echo "$submitted"
render_job=$(sed -n 's/^submitted render array job \([0-9]*\) .*/\1/p' <<<"$submitted")
merge_job=$(sed -n 's/.* and merge job \([0-9]*\) .*/\1/p' <<<"$submitted")
[ -n "$render_job" ] && [ -n "$merge_job" ] || fail "no job ids in: $submitted"

start=$SECONDS
while [ -n "$(squeue -h -j "$render_job,$merge_job" -o %i 2>/dev/null)" ]; do
  (( SECONDS - start < deadline_s )) || fail "jobs still queued or running after ${deadline_s}s: $(squeue 2>&1)"
  sleep 1
done
echo "jobs done after $(( SECONDS - start ))s"
states=$(scontrol -o show job "$render_job" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c)
tasks_completed=$(scontrol -o show job "$render_job" | grep -c 'JobState=COMPLETED')
merge_state=$(scontrol -o show job "$merge_job" | grep -o 'JobState=[A-Z_]*')
echo "render array: $states; merge: $merge_state"
[ "$tasks_completed" = 4 ] || fail "expected 4 completed array tasks, got: $states"
[ "$merge_state" = JobState=COMPLETED ] || fail "merge job: $merge_state"
[ "$(ls "$work/out.slurm/logs" | grep -c '^render-')" = 4 ] || fail "expected 4 task logs in $work/out.slurm/logs"
[ ! -e "$work/out/shards" ] || fail "the merged dataset still holds shards/"
diff -r "$work/whole" "$work/out" || fail "the merged dataset differs from the unsharded render"
files=$(find "$work/out" -type f | wc -l)
[ "$files" -gt 20 ] || fail "only $files files in the merged dataset"
echo "slurm_cluster_test: PASS: 4-task array + merge on Slurm, $files files byte-identical to the unsharded render"
