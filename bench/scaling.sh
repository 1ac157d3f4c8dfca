#!/usr/bin/env bash
# Parallel scaling of `noisevsl experiment` (docs/performance.md).
#   bench/scaling.sh [--seeds N] [--scenarios S1,S2,S3] [--config FILE] [--jobs2 J]
# Runs the experiment twice into fresh folders, `--jobs 1` then `--jobs J` (default 2),
# with `--no-report`, and prints both wall times and the speed-up. Default: the full
# 15-run experiment of configs/paper.toml (≈ 2 × 15 × 30 s on 2 cores).
# Env: NOISEVSL (binary), WORK (scratch folder).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
args=(); jobs2=2; config=$here/configs/paper.toml
while (($#)); do
  case $1 in
    --seeds|--scenarios) args+=("$1" "$2"); shift 2 ;;
    --config) config=$2; shift 2 ;;
    --jobs2) jobs2=$2; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
if [[ -z "${NOISEVSL:-}" ]]; then
  for c in "$here"/build/src/noisevsl "$here"/build*/src/noisevsl; do [[ -x $c ]] && { NOISEVSL=$c; break; }; done
  NOISEVSL=${NOISEVSL:-$(command -v noisevsl)}
fi
work=${WORK:-$(mktemp -d /tmp/noisevsl_scaling.XXXXXX)}; mkdir -p "$work"
echo "# noisevsl experiment scaling"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "sumo: $(sumo --version 2>/dev/null | head -1)"
declare -A t
for j in 1 "$jobs2"; do
  out=$work/jobs$j; rm -rf "$out"
  cmd=("$NOISEVSL" experiment --config "$config" --out "$out" --jobs "$j" --no-report "${args[@]}")
  echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "run: ${cmd[*]}"
  t0=$(date +%s.%N)
  "${cmd[@]}" >"$work/jobs$j.log" 2>&1 || { echo "experiment --jobs $j failed, see $work/jobs$j.log" >&2; exit 1; }
  t1=$(date +%s.%N)
  t[$j]=$(echo "$t1 - $t0" | bc -l)
  printf 'jobs %s: %.1f s (%s runs)\n' "$j" "${t[$j]}" "$(ls "$out/runs" | wc -l)"
done
if cmp -s "$work/jobs1/summary.json" "$work/jobs$jobs2/summary.json"; then same=identical; else same=DIFFERENT; fi
printf 'speed-up jobs %s vs 1: %.2f x (summary.json %s)\n' "$jobs2" "$(echo "${t[1]} / ${t[$jobs2]}" | bc -l)" "$same"
