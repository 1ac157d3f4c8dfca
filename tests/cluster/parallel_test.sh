#!/usr/bin/env bash
# The emitted GNU parallel script (docs/cluster.md): `noisevsl plan --emit parallel` for
# tests/cluster/cluster.toml, `sh DIR/parallel.sh`, and the results byte-identical to a local
# `noisevsl experiment`. Then a run killed mid-way (SIGTERM to its `noisevsl run`) and the
# script run again: the complete runs are skipped, the killed one redone, the same bytes.
# Also: two tasks of one row at once run it once, and a sweep's emitted script gives the
# bytes of a local `noisevsl sweep`. Exit 77 (ctest SKIP_RETURN_CODE) only when
# GNU parallel is missing and cannot be installed.
#   bash tests/cluster/parallel_test.sh NOISEVSL_BINARY SOURCE_DIR
source "$(dirname "$0")/common.sh" "$@"

if ! parallel --version 2>/dev/null | grep -q 'GNU parallel'; then
  [ "$(id -u)" -eq 0 ] || skip "GNU parallel is not installed (apt-get install parallel; scripts/install-deps.sh)"
  say "installing parallel with apt-get"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends parallel >/dev/null 2>&1 ||
    skip "GNU parallel is not installed and apt-get install parallel failed"
fi

W=$(mktemp -d /tmp/noisevsl-parallel.XXXXXX)
cleanup() {
  local rc=$?
  if [ "$rc" -eq 0 ]; then rm -rf "$W"; else say "kept $W for inspection"; fi
  say "wall time $(elapsed) s"
}
trap cleanup EXIT
plan() { "$NOISEVSL" plan --config "$CONFIG" --out "$1" --emit parallel --parallel-jobs 2 --noisevsl "$NOISEVSL" >/dev/null; }

local_experiment "$W/local"
say "local experiment done ($(elapsed) s)"

# 1. the script as emitted
plan "$W/a"
sh "$W/a/parallel.sh" >"$W/a.log" 2>&1 || { cat "$W/a.log"; fail "parallel.sh failed"; }
same_results "$W/local" "$W/a"

# 2. a run killed mid-way, then the script again
plan "$W/b"
# killed once its progress line says the simulation is under way (not after a fixed sleep:
# a 2 h run takes about a second here, and a sleep raced it to the end)
"$NOISEVSL" run --manifest "$W/b/manifest.tsv" --index 0 >/dev/null 2>"$W/b_run.err" &
pid=$!
for _ in $(seq 3000); do grep -q ' h simulated' "$W/b_run.err" 2>/dev/null && break; sleep 0.02; done
kill -TERM "$pid"
rc=0; wait "$pid" || rc=$?
[ "$rc" -eq 130 ] || fail "a run killed with SIGTERM exited $rc, expected 130"
grep -q '"ok": *true' "$W/b/runs/S1_seed1/run.json" 2>/dev/null && fail "the run completed before the kill"
# S2 refuses to start before the S1 rows and the calibration (exit 75)
rc=0; "$NOISEVSL" run --manifest "$W/b/manifest.tsv" --index 2 --quiet 2>"$W/early.err" || rc=$?
[ "$rc" -eq 75 ] || fail "S2 before its calibration exited $rc, expected 75"
grep -q 'cannot start yet' "$W/early.err" || fail "no 'cannot start yet' message: $(cat "$W/early.err")"
sh "$W/b/parallel.sh" >"$W/b.log" 2>&1 || { cat "$W/b.log"; fail "parallel.sh after the kill failed"; }
same_results "$W/local" "$W/b"
# again: every run is complete and skipped, the same bytes
sh "$W/b/parallel.sh" >"$W/b2.log" 2>&1 || { cat "$W/b2.log"; fail "parallel.sh the third time failed"; }
[ "$(grep -c 'complete, skipped' "$W/b2.log")" -eq 6 ] || fail "a complete run was not skipped: $(cat "$W/b2.log")"
same_results "$W/local" "$W/b"

# 3. two tasks of the same row at once: one runs it, the other waits and skips it
plan "$W/c"
"$NOISEVSL" run --manifest "$W/c/manifest.tsv" --index 4 --quiet >"$W/c1.out" 2>"$W/c1.err" &
p1=$!
"$NOISEVSL" run --manifest "$W/c/manifest.tsv" --index 4 --quiet >"$W/c2.out" 2>"$W/c2.err" &
p2=$!
wait "$p1" || fail "first task of row 4 failed: $(cat "$W/c1.err")"
wait "$p2" || fail "second task of row 4 failed: $(cat "$W/c2.err")"
[ "$(cat "$W/c1.out" "$W/c2.out" | grep -c 'runs/S3_seed1: done')" -eq 1 ] ||
  fail "row 4 was not run exactly once: $(cat "$W/c1.out" "$W/c2.out")"
[ "$(cat "$W/c1.out" "$W/c2.out" | grep -c 'complete, skipped')" -eq 1 ] ||
  fail "the second task of row 4 did not skip: $(cat "$W/c1.out" "$W/c2.out")"

# 4. a sweep (tests/cluster/cluster_sweep.toml): `sweep --plan-only --emit parallel`, the
# script, and the same bytes as a local `noisevsl sweep`, shared S1 rows included
SWEEP="$SRC/tests/cluster/cluster_sweep.toml"
"$NOISEVSL" sweep --config "$SWEEP" --out "$W/sweep_local" --jobs 2 --no-report >"$W/sweep_local.log" 2>&1 ||
  { cat "$W/sweep_local.log"; fail "local sweep failed"; }
"$NOISEVSL" sweep --config "$SWEEP" --out "$W/sweep" --plan-only --emit parallel --parallel-jobs 2 \
  --noisevsl "$NOISEVSL" >"$W/sweep_plan.log" 2>&1 || { cat "$W/sweep_plan.log"; fail "sweep --plan-only --emit parallel failed"; }
grep -q "sweep --config" "$W/sweep/parallel.sh" || fail "the sweep's parallel.sh does not finish with noisevsl sweep"
sh "$W/sweep/parallel.sh" >"$W/sweep.log" 2>&1 || { cat "$W/sweep.log"; fail "the sweep's parallel.sh failed"; }
for f in sweep.csv manifest.tsv points/p00/summary.json points/p01/summary.json \
  points/p00/calibration.json points/p01/calibration.json; do
  cmp "$W/sweep_local/$f" "$W/sweep/$f" || fail "sweep: $f differs from the local sweep's"
done
[ ! -e "$W/sweep/points/p01/runs/S1_seed1" ] || fail "p01 ran its own S1 (shared with p00)"
say "sweep: sweep.csv, manifest and the points' summaries byte-identical to a local sweep ($(elapsed) s)"
say "PASS ($(elapsed) s)"
