#!/usr/bin/env bash
# Overhead of noisevsl over SUMO itself (docs/performance.md).
#   bench/overhead.sh [pairs] [config]
# For S1 and S2 of the configuration (default configs/paper.toml: 25 h, full demand):
#  1. one `noisevsl run` writes the SUMO files into <run>/sumo/;
#  2. then, alternating A B A B ... (`pairs` times, default 3):
#     A = bare `sumo -c <run>/sumo/corridor.sumocfg` with the options noisevsl passes to libsumo,
#     B = `noisevsl run` of the same scenario and seed (S2 with fixed --period-means);
#  3. prints the median wall-time ratio B/A per scenario (and the CPU-time ratio, user + sys,
#     less sensitive to other load on the machine), the machine and SUMO version.
# Env: NOISEVSL (binary; default build/src/cli/noisevsl or first on PATH), SEED (default 1),
#      WORK (scratch folder; default a fresh mktemp -d), SCENARIOS (default "S1 S2").
set -euo pipefail
pairs=${1:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
config=${2:-$here/configs/paper.toml}
seed=${SEED:-1}
scenarios=${SCENARIOS:-"S1 S2"}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
if [[ -z "${NOISEVSL:-}" ]]; then
  for c in "$here"/build/src/noisevsl "$here"/build*/src/noisevsl; do [[ -x $c ]] && { NOISEVSL=$c; break; }; done
  NOISEVSL=${NOISEVSL:-$(command -v noisevsl)}
fi
work=${WORK:-$(mktemp -d /tmp/noisevsl_overhead.XXXXXX)}; mkdir -p "$work"
# The paper's period means (configs/paper.toml): fixed so S2 needs no calibration.
means=${PERIOD_MEANS:-day=89.54,evening=88.10,night=80.01}

timed() {  # "wall cpu" seconds of a command (cpu = user + sys), its output discarded
  local f; f=$(mktemp)
  /usr/bin/time -o "$f" -f '%e %U %S' "$@" >/dev/null 2>&1 || { echo "FAILED: $*" >&2; cat "$f" >&2; exit 1; }
  awk '{printf "%s %.2f\n", $1, $2 + $3}' "$f"; rm -f "$f"
}
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

echo "# noisevsl overhead vs bare sumo"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "sumo: $(sumo --version 2>/dev/null | head -1)"
echo "noisevsl: $NOISEVSL"
echo "config: $config, seed $seed, pairs $pairs, work $work"
for s in $scenarios; do
  extra=(); [[ $s == S2 ]] && extra=(--period-means "$means")
  run_cmd=("$NOISEVSL" run --config "$config" --scenario "$s" --seed "$seed" --out "$work/$s" --quiet "${extra[@]}")
  "${run_cmd[@]}" >/dev/null 2>&1 || { echo "noisevsl run $s failed" >&2; exit 1; }
  dir="$work/$s/runs/${s}_seed$seed"
  cp -r "$dir/sumo" "$work/$s.sumo"   # a frozen copy: the runs below rewrite <run>/sumo/
  step=$(sed -n 's/.*<step-length value="\([^"]*\)".*/\1/p' "$work/$s.sumo/corridor.sumocfg")
  sumo_cmd=(sumo -c "$work/$s.sumo/corridor.sumocfg" --seed "$seed" --step-length "${step:-1}" --no-step-log true
            --no-warnings true --duration-log.disable true --xml-validation never)
  echo "A: ${sumo_cmd[*]}"
  echo "B: ${run_cmd[*]}"
  : > "$work/$s.ratios"; : > "$work/$s.cpuratios"
  for ((i = 1; i <= pairs; i++)); do
    read -r aw ac < <(timed "${sumo_cmd[@]}")
    read -r bw bc < <(timed "${run_cmd[@]}")
    [[ -n ${ac:-} && -n ${bc:-} ]] || exit 1
    r=$(echo "$bw / $aw" | bc -l); rc=$(echo "$bc / $ac" | bc -l)
    printf '%s pair %d: sumo %.2f s (cpu %.2f), noisevsl %.2f s (cpu %.2f), wall ratio %.3f, cpu ratio %.3f, load %s\n' \
      "$s" "$i" "$aw" "$ac" "$bw" "$bc" "$r" "$rc" "$(cut -d' ' -f1 /proc/loadavg)"
    echo "$r" >> "$work/$s.ratios"; echo "$rc" >> "$work/$s.cpuratios"
  done
  printf '%s median ratio (noisevsl / sumo): wall %.3f, cpu %.3f over %d pairs\n' "$s" \
    "$(median < "$work/$s.ratios")" "$(median < "$work/$s.cpuratios")" "$pairs"
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
