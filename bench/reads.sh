#!/usr/bin/env bash
# Where noisevsl's time over libsumo goes (docs/performance.md): reading SUMO's vehicles
# through the libsumo API, or noisevsl's own work on what it read.
#   bench/reads.sh [rounds] [config]
# For S2 (SCENARIOS to change) of the configuration (default configs/paper.toml, 25 h):
# one `noisevsl run` writes the SUMO files and the replay, then `rounds` (default 5)
# rounds of three timed runs, order reversed every other round (L M B, B M L):
#   L = noisevsl_libsumo_floor on replay.sumocfg: libsumo stepping alone,
#   M = the same with the reads noisevsl's metrics need ("reads": E1 ids + speeds every
#       step, E2 ids + positions + speeds every 10 s), nothing done with them,
#   B = `noisevsl run` (S2 with fixed --period-means);
# prints each round, the medians (quartiles) of M/L, B/M and B/L, and the ratios of each
# command's fastest run. Env: NOISEVSL, FLOOR, SEED, WORK, SCENARIOS, PERIOD_MEANS.
set -euo pipefail
rounds=${1:-5}
here=$(cd "$(dirname "$0")/.." && pwd)
config=${2:-$here/configs/paper.toml}
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "reads.sh: rounds must be a positive integer, got '$rounds'" >&2; exit 2; }
[[ -f $config ]] || { echo "reads.sh: no configuration file '$config'" >&2; exit 2; }
seed=${SEED:-1}
scenarios=${SCENARIOS:-S2}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
NOISEVSL=${NOISEVSL:-$here/build/src/noisevsl}
floor=${FLOOR:-$(dirname "$(dirname "$NOISEVSL")")/bench/noisevsl_libsumo_floor}
[[ -x $NOISEVSL && -x $floor ]] || { echo "reads.sh: need '$NOISEVSL' and '$floor' (build with -DNOISEVSL_BUILD_BENCH=ON)" >&2; exit 2; }
work=${WORK:-$(mktemp -d /tmp/noisevsl_reads.XXXXXX)}; mkdir -p "$work"
means=${PERIOD_MEANS:-day=89.54,evening=88.10,night=80.01}
timed() {
  local f; f=$(mktemp)
  /usr/bin/time -o "$f" -f '%e' "$@" >/dev/null 2>&1 || { echo "FAILED: $*" >&2; exit 1; }
  cat "$f"; rm -f "$f"
}
div() { echo "$1 / $2" | bc -l; }
quartiles() {
  sort -g | awk '{a[NR]=$1}
    function q(p,  h, l) { h = 1 + (NR - 1) * p; l = int(h); return l >= NR ? a[NR] : a[l] + (h - l) * (a[l+1] - a[l]) }
    END { printf "%.3f %.3f %.3f\n", q(0.25), q(0.5), q(0.75) }'
}
echo "# noisevsl: reading SUMO vs its own work"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "sumo: $(sumo --version 2>/dev/null | head -1); noisevsl: $NOISEVSL; floor: $floor; rounds $rounds"
for s in $scenarios; do
  extra=(); [[ $s == S2 ]] && extra=(--period-means "$means")
  b_cmd=("$NOISEVSL" run --config "$config" --scenario "$s" --seed "$seed" --out "$work/$s" --quiet "${extra[@]}")
  "${b_cmd[@]}" >/dev/null 2>&1 || { echo "noisevsl run $s failed" >&2; exit 1; }
  rm -rf "$work/$s.sumo"; cp -r "$work/$s/runs/${s}_seed$seed/sumo" "$work/$s.sumo"
  step=$(sed -n 's/.*<step-length value="\([^"]*\)".*/\1/p' "$work/$s.sumo/corridor.sumocfg")
  l_cmd=("$floor" "$work/$s.sumo/replay.sumocfg" "$seed" "${step:-1}")
  m_cmd=("${l_cmd[@]}" reads)
  echo "L: ${l_cmd[*]}"; echo "M: ${m_cmd[*]}"; echo "B: ${b_cmd[*]}"
  for q in ml bm bl lw mw bw; do : > "$work/$s.$q"; done
  for ((i = 1; i <= rounds; i++)); do
    if ((i % 2)); then order=(L M B); else order=(B M L); fi
    for x in "${order[@]}"; do
      case $x in
        L) lw=$(timed "${l_cmd[@]}") ;;
        M) mw=$(timed "${m_cmd[@]}") ;;
        B) bw=$(timed "${b_cmd[@]}") ;;
      esac
    done
    printf '%s round %d (%s): L %.2f s, M %.2f s, B %.2f s; M/L %.3f, B/M %.3f, B/L %.3f\n' "$s" "$i" "${order[*]}" \
      "$lw" "$mw" "$bw" "$(div "$mw" "$lw")" "$(div "$bw" "$mw")" "$(div "$bw" "$lw")"
    div "$mw" "$lw" >> "$work/$s.ml"; div "$bw" "$mw" >> "$work/$s.bm"; div "$bw" "$lw" >> "$work/$s.bl"
    echo "$lw" >> "$work/$s.lw"; echo "$mw" >> "$work/$s.mw"; echo "$bw" >> "$work/$s.bw"
  done
  for q in "ml:M/L (reading SUMO's vehicles)" "bm:B/M (noisevsl's own work)" "bl:B/L (both)"; do
    read -r q1 m q3 < <(quartiles < "$work/$s.${q%%:*}")
    printf '%s median %s: %.3f (quartiles %.3f-%.3f) over %d rounds\n' "$s" "${q#*:}" "$m" "$q1" "$q3" "$rounds"
  done
  lb=$(sort -g "$work/$s.lw" | head -1); mb=$(sort -g "$work/$s.mw" | head -1); bb=$(sort -g "$work/$s.bw" | head -1)
  printf '%s best of %d: L %.2f s, M %.2f s, B %.2f s; M/L %.3f, B/M %.3f, B/L %.3f\n' "$s" "$rounds" "$lb" "$mb" "$bb" \
    "$(div "$mb" "$lb")" "$(div "$bb" "$mb")" "$(div "$bb" "$lb")"
done
