#!/usr/bin/env bash
# The emitted Slurm scripts on a real one-node Slurm (docs/cluster.md): installs slurm-wlm and
# munge with apt-get if missing, starts munged, slurmctld and slurmd on localhost (no
# systemd, no cgroups: proctrack/linuxproc, task/none; everything in a temporary folder,
# own ports, nothing in /etc), submits the chain of `noisevsl plan --emit slurm` for
# tests/cluster/cluster.toml and checks the collected results are byte-identical to a local
# `noisevsl experiment`. Then a task cancelled with scancel mid-run, resubmitted, completes
# with the same bytes, and a task requeued mid-run (scontrol requeue) too; a sweep's chain
# (`sweep --plan-only --emit slurm`) gives a local sweep's bytes. Stops the daemons
# at the end. Exit 77 (ctest SKIP_RETURN_CODE) only when the scheduler cannot start.
#   bash tests/cluster/slurm_test.sh NOISEVSL_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"

[ "$(id -u)" -eq 0 ] || skip "needs root to start munged, slurmctld and slurmd (run as root, as CI does)"
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge with apt-get"
  ok=0
  for attempt in 1 2 3 4 5; do
    if DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null 2>&1; then ok=1; break; fi
    [ "$attempt" -eq 1 ] && apt-get update -qq >/dev/null 2>&1 || true
    sleep 10  # the dpkg lock may be held
  done
  [ "$ok" -eq 1 ] || skip "slurm-wlm and munge are not installed and apt-get install failed (no network or package mirror?)"
fi

W=$(mktemp -d /tmp/noisevsl-slurm.XXXXXX)
chmod 755 "$W"
PIDS=()
cleanup() {
  local rc=$?
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$W/slurmctld.pid" ]; then
    squeue -h -o %i 2>/dev/null | xargs -r scancel 2>/dev/null || true
  fi
  for f in "$W/slurmd.pid" "$W/slurmctld.pid" "$W/munge-run/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$rc" -eq 0 ] || [ "$rc" -eq "$SKIP_CODE" ]; then rm -rf "$W"; else say "kept $W for inspection"; fi
  say "daemons stopped; wall time $(elapsed) s"
}
trap cleanup EXIT

# --- munge: its own key, seed and log in $W/munge (owned by munge, mode 700), socket and
# pid in $W/munge-run (mode 755: munged wants the socket's folder searchable by all)
mkdir -p "$W/munge" "$W/munge-run"
chown munge:munge "$W/munge" "$W/munge-run" && chmod 700 "$W/munge" && chmod 755 "$W/munge-run"
runuser -u munge -- mungekey --create --keyfile="$W/munge/munge.key" >/dev/null 2>&1 ||
  runuser -u munge -- dd if=/dev/urandom of="$W/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$W/munge/munge.key"
SOCKET="$W/munge-run/munge.socket"
runuser -u munge -- /usr/sbin/munged --socket="$SOCKET" --key-file="$W/munge/munge.key" \
  --pid-file="$W/munge-run/munged.pid" --log-file="$W/munge/munged.log" \
  --seed-file="$W/munge/munged.seed" ||
  skip "munged does not start: $(tail -3 "$W/munge/munged.log" 2>/dev/null | tr '\n' ' ')"
for _ in $(seq 50); do [ -S "$SOCKET" ] && break; sleep 0.1; done
munge -S "$SOCKET" -n | unmunge -S "$SOCKET" | grep -q 'STATUS: *Success' ||
  skip "munge does not authenticate (munge -n | unmunge fails)"

# --- Slurm: one node, this machine's cores, ports of our own
HOST=$(hostname -s)
CPUS=$(nproc)
MEM_MB=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
PORT=$(( 20000 + ($$ % 10000) * 2 ))
mkdir -p "$W/state" "$W/spool" "$W/log"
cat >"$W/slurm.conf" <<CONF
ClusterName=noisevsltest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCKET
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
MinJobAge=600
KillWait=5
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$W/slurm.conf"
/usr/sbin/slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start: $(tail -3 "$W/log/slurmctld.log" 2>/dev/null | tr '\n' ' ')"
/usr/sbin/slurmd -f "$SLURM_CONF" || skip "slurmd does not start: $(tail -3 "$W/log/slurmd.log" 2>/dev/null | tr '\n' ' ')"
idle=0
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
  [ "$state" = "idle" ] && { idle=1; break; }
  sleep 0.5
done
[ "$idle" -eq 1 ] || skip "the Slurm node does not become idle (state '${state:-none}'): $(tail -3 "$W/log/slurmd.log" | tr '\n' ' ')"
say "Slurm up: node $HOST, $CPUS CPUs, port $PORT ($(elapsed) s)"

# What a failed chain needs to be understood: the controller's verdicts and the tasks' logs.
diagnose() {
  grep -E 'Requeuing|revoked|WEXITSTATUS [1-9]|non-startable|dependency' "$W/log/slurmctld.log" | tail -n 20 >&2 || true
  for f in "$W"/*/logs/slurm-*.out; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 5 "$f" >&2; }; done
}

# Waits until none of the jobs $@ is pending or running (at most 900 s).
wait_jobs() {
  for _ in $(seq 1800); do
    queued=$(squeue -h -j "$(IFS=,; echo "$*")" -o '%i %r' 2>/dev/null || true)
    [ -z "$queued" ] && return 0
    case "$queued" in *DependencyNeverSatisfied*) squeue; diagnose; fail "the chain broke: $(echo "$queued" | tr '\n' ' ')" ;; esac
    sleep 0.5
  done
  squeue
  diagnose
  fail "jobs $* still queued after 900 s"
}
job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1; }
submit_chain() {  # $1 = DIR; prints the four job ids
  sh "$1/slurm/submit.sh" | sed -n 's/.*runs-1=\([0-9]*\) calibrate=\([0-9]*\) runs-2=\([0-9]*\) collect=\([0-9]*\).*/\1 \2 \3 \4/p'
}
plan() {  # $1 = DIR
  "$NOISEVSL" plan --config "$CONFIG" --out "$1" --emit slurm --slurm-mem 500M --slurm-time 10:00 \
    --noisevsl "$NOISEVSL" >/dev/null
}

# --- 0. the local reference
local_experiment "$W/local"
say "local experiment done ($(elapsed) s)"

# --- 1. the whole chain: S1 array -> calibration -> S2/S3 array -> collect
plan "$W/a"
read -r j1 j2 j3 j4 < <(submit_chain "$W/a")
[ -n "${j4:-}" ] || fail "slurm/submit.sh printed no job ids"
say "submitted runs-1=$j1 calibrate=$j2 runs-2=$j3 collect=$j4"
wait_jobs "$j1" "$j2" "$j3" "$j4"
[ "$(job_state "$j4")" = "COMPLETED" ] || { tail -n 20 "$W"/a/logs/slurm-*.out; fail "the collect job ended $(job_state "$j4")"; }
same_results "$W/local" "$W/a"
say "chain done ($(elapsed) s)"

# --- 2. a task cancelled mid-run (scancel), then the chain resubmitted
plan "$W/b"
read -r j1 j2 j3 j4 < <(submit_chain "$W/b")
run="$W/b/runs/S1_seed1"
# A 2 h run of this configuration takes about 1.3 s here and its SUMO files are written
# just before SUMO starts: 0.3 s after they appear it is simulating (a 1 s sleep raced it)
for _ in $(seq 1200); do [ -f "$run/sumo/corridor.sumocfg" ] && break; sleep 0.05; done
[ -f "$run/sumo/corridor.sumocfg" ] || fail "task ${j1}_0 did not start its run"
sleep 0.3
scancel "${j1}_0"
for _ in $(seq 100); do
  case "$(job_state "${j1}_0")" in CANCELLED*|FAILED|COMPLETED) break ;; esac
  sleep 0.2
done
grep -q '"ok": *true' "$run/run.json" 2>/dev/null && fail "the run completed before scancel: not a mid-run cancel"
say "task ${j1}_0 cancelled mid-run (state $(job_state "${j1}_0"); run.json: $(head -c 120 "$run/run.json" 2>/dev/null || echo none))"
scancel "$j2" "$j3" "$j4" 2>/dev/null || true  # the chain cannot go on (afterok); task 1 ends
wait_jobs "$j1" "$j2" "$j3" "$j4"
read -r j1 j2 j3 j4 < <(submit_chain "$W/b")
wait_jobs "$j1" "$j2" "$j3" "$j4"
[ "$(job_state "$j4")" = "COMPLETED" ] || fail "the resubmitted chain's collect job ended $(job_state "$j4")"
grep -q 'complete, skipped' "$W"/b/logs/slurm-runs-1-"$j1"_1.out || fail "the resubmitted task 1 did not skip its complete run"
same_results "$W/local" "$W/b"
say "scancel + resubmit done ($(elapsed) s)"

# --- 3. a task requeued mid-run (scontrol requeue): the chain goes on by itself
plan "$W/c"
read -r j1 j2 j3 j4 < <(submit_chain "$W/c")
run="$W/c/runs/S1_seed2"
for _ in $(seq 1200); do [ -f "$run/sumo/corridor.sumocfg" ] && break; sleep 0.05; done
sleep 0.3
grep -q '"ok": *true' "$run/run.json" 2>/dev/null && fail "the run completed before the requeue"
scontrol requeue "${j1}_1" || fail "scontrol requeue ${j1}_1 failed"
# Slurm holds a requeued job for about two minutes (EligibleTime); release it sooner, but not
# within the second its old credential was revoked: slurmd refuses such a launch ("Killing
# non-startable batch job: Job credential revoked", exit 1) and the afterok chain then waits
# for ever (DependencyNeverSatisfied). StartTime=now did that in 2 of 13 runs (CI and here).
for _ in $(seq 100); do
  [ "$(job_state "${j1}_1")" = "PENDING" ] && scontrol update JobId="${j1}_1" StartTime=now+5 2>/dev/null && break
  sleep 0.2
done
say "task ${j1}_1 requeued mid-run"
wait_jobs "$j1" "$j2" "$j3" "$j4"
[ "$(job_state "$j4")" = "COMPLETED" ] || fail "after the requeue the collect job ended $(job_state "$j4")"
same_results "$W/local" "$W/c"
say "requeue done ($(elapsed) s)"

# --- 4. a sweep (tests/cluster/cluster_sweep.toml): `sweep --plan-only --emit slurm`, the
# chain, and the same bytes as a local `noisevsl sweep`
SWEEP="$SRC/tests/cluster/cluster_sweep.toml"
"$NOISEVSL" sweep --config "$SWEEP" --out "$W/sweep_local" --jobs 2 --no-report >"$W/sweep_local.log" 2>&1 ||
  { cat "$W/sweep_local.log"; fail "local sweep failed"; }
"$NOISEVSL" sweep --config "$SWEEP" --out "$W/s" --plan-only --emit slurm --slurm-mem 500M \
  --slurm-time 10:00 --noisevsl "$NOISEVSL" >"$W/s_plan.log" 2>&1 || { cat "$W/s_plan.log"; fail "sweep --emit slurm failed"; }
read -r j1 j2 j3 j4 < <(submit_chain "$W/s")
[ -n "${j4:-}" ] || fail "the sweep's slurm/submit.sh printed no job ids"
wait_jobs "$j1" "$j2" "$j3" "$j4"
[ "$(job_state "$j4")" = "COMPLETED" ] || { diagnose; fail "the sweep's last job ended $(job_state "$j4")"; }
for f in sweep.csv manifest.tsv points/p00/summary.json points/p01/summary.json \
  points/p00/calibration.json points/p01/calibration.json; do
  cmp "$W/sweep_local/$f" "$W/s/$f" || fail "sweep: $f differs from the local sweep's"
done
say "sweep chain: sweep.csv, manifest and the points' summaries byte-identical to a local sweep ($(elapsed) s)"
say "PASS ($(elapsed) s)"
