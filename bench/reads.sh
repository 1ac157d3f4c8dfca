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
source "$(dirname "$0")/lib.sh"
bench_setup reads.sh 5 "$@"
scenarios=${SCENARIOS:-S2}
work=${WORK:-$(mktemp -d /tmp/noisevsl_reads.XXXXXX)}; mkdir -p "$work"
echo "# noisevsl: reading SUMO vs its own work"
bench_machine
echo "config: $config, seed $seed, rounds $rounds, work $work"
for s in $scenarios; do
  bench_first_run "$s"
  b_cmd=("${run_cmd[@]}")
  l_cmd=("$floor" "$work/$s.sumo/replay.sumocfg" "$seed" "$step")
  m_cmd=("${l_cmd[@]}" reads)
  echo "L: ${l_cmd[*]}"; echo "M: ${m_cmd[*]}"; echo "B: ${b_cmd[*]}"
  for q in ml bm bl lw mw bw; do : > "$work/$s.$q"; done
  for ((i = 1; i <= rounds; i++)); do
    if ((i % 2)); then order=(L M B); else order=(B M L); fi
    for x in "${order[@]}"; do
      case $x in
        L) read -r lw _ < <(timed "${l_cmd[@]}") ;;
        M) read -r mw _ < <(timed "${m_cmd[@]}") ;;
        B) read -r bw _ < <(timed "${b_cmd[@]}") ;;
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
