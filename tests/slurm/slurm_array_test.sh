#!/usr/bin/env bash
# A real single-node Slurm (Debian's slurmctld, slurmd and munge), started
# under a temporary folder with its own munge key and socket and private
# ports, renders a 24-frame sequence with scripts/slurm/render-array.sh as
# an array of 4 tasks and a dependent job; the 24 frames must be the bytes
# of a local `--frames 0-23` run. Exit 77 (ctest's skip) only when the
# daemons cannot be started here, saying why; the daemons are stopped at
# the end whatever happens.
#
#   tests/slurm/slurm_array_test.sh ILLUM_BINARY REPO_DIR
set -euo pipefail
illum=$(realpath "$1")
repo=$(realpath "$2")
skip() { echo "SKIP: $*"; exit 77; }

for program in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$program" >/dev/null || skip "$program is not installed (Debian slurmctld, slurmd, slurm-client, munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd runs jobs as their user only when it runs as root; this is uid $(id -u)"

# Short: a munge socket's path must fit in a sockaddr_un.
tmp=$(mktemp -d /tmp/illum-slurm.XXXXXX)
pids=()
cleanup() {
  status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    for log in "$tmp"/*.log "$tmp"/out/slurm/*.log; do
      [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

# munge, with its own key and socket.
mkdir -m 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
munged --foreground --force --socket="$socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munged.log" \
  --seed-file="$tmp/munge/munged.seed" >"$tmp/munged.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || skip "munged did not start: $(tail -n 3 "$tmp/munged.log" "$tmp/munged.out.log" 2>/dev/null | tr '\n' ' ')"
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null || skip "munge cannot encode and decode a credential"

# Two free TCP ports of our own.
free_port() {
  local port
  while :; do
    port=$((20000 + RANDOM % 30000))
    ss -Htln "sport = :$port" | grep -q . || { echo "$port"; return; }
  done
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$slurmd_port" -ne "$ctld_port" ] || slurmd_port=$((ctld_port + 1))
host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=illumtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
PlugStackConfig=$tmp/plugstack.conf
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
: > "$tmp/plugstack.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$tmp/slurmd.out.log" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 100); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || skip "the Slurm node did not come up (state '$state'): $(tail -n 2 "$tmp/slurmctld.log" "$tmp/slurmd.log" 2>/dev/null | tr '\n' ' ')"
echo "slurm up: node $host, $cpus CPUs, ports $ctld_port and $slurmd_port"

# 24 frames: a light moving over the lecture's sphere, the camera orbiting.
cat > "$tmp/scene.json" <<'SCENE'
{
  "image": {"width": 48, "height": 36},
  "camera": {"position": [0, 1, 4], "target": [0, 0, 0]},
  "lights": [{"type": "point", "position": [2, 2, 2], "shadow": {"resolution": 128}}],
  "materials": {"p": {"model": "phong", "kd": [0.7, 0.2, 0.2], "ks": [0.6, 0.6, 0.6], "shininess": 30}},
  "objects": [{"primitive": "sphere", "material": "p"},
              {"primitive": "plane", "size": 6, "transform": {"translate": [0, -1, 0]}}],
  "animation": {"frames": 24, "fps": 24, "tracks": [
    {"target": "lights[0].position", "interpolation": "smooth",
     "keys": [[0, [2, 2, 2]], [0.5, [-2, 2, 2]], [1, [-2, 2, -2]]]},
    {"target": "camera.position", "keys": [[0, [0, 1, 4]], [1, [4, 1, 0]]]}]}
}
SCENE
mkdir -p "$tmp/local"
"$illum" render "$tmp/scene.json" --frames 0-23 -o "$tmp/local/frame_%05d.png" --threads 1 2>/dev/null

movie_args=()
command -v ffmpeg >/dev/null || movie_args=(--no-movie)
submitted=$("$repo/scripts/slurm/render-array.sh" "$tmp/scene.json" "$tmp/out" --tasks 4 \
  --illum "$illum" ${movie_args[@]+"${movie_args[@]}"})
echo "$submitted"
render_id=$(echo "$submitted" | awk '$1 == "render" { print $2 }')
finish_id=$(echo "$submitted" | awk '$1 == "finish" { print $2 }')
[ -n "$render_id" ] && [ -n "$finish_id" ]

# At most 90 s for 4 tasks of 6 small frames and the finishing job.
finish_state=""
for _ in $(seq 450); do
  finish_state=$(scontrol show job "$finish_id" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case $finish_state in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
  sleep 0.2
done
tasks_done=$(scontrol show job "$render_id" 2>/dev/null | grep -c "JobState=COMPLETED" || true)
echo "render array: $tasks_done of 4 tasks COMPLETED; finish job: $finish_state"
[ "$tasks_done" -eq 4 ] || { echo "FAIL: the array's tasks did not all complete"; exit 1; }
[ "$finish_state" = COMPLETED ] || { echo "FAIL: the finishing job is $finish_state"; exit 1; }
grep -q "all 24 frames present" "$tmp"/out/slurm/finish-*.log

different=0
for ((f = 0; f < 24; f++)); do
  name=$(printf 'frame_%05d.png' "$f")
  cmp -s "$tmp/local/$name" "$tmp/out/$name" || { echo "FAIL: $name differs from the local run's"; different=$((different + 1)); }
done
[ "$different" -eq 0 ] || exit 1
[ ${#movie_args[@]} -gt 0 ] || [ -s "$tmp/out/movie.mp4" ] || { echo "FAIL: no movie"; exit 1; }
echo "PASS: 24 frames from 4 Slurm array tasks are the local run's bytes"
