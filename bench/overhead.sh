#!/usr/bin/env bash
# Overhead of noisevsl over SUMO itself (docs/performance.md).
#   bench/overhead.sh [rounds] [config]
# For S1 and S2 of the configuration (default configs/paper.toml: 25 h, full demand):
#  1. one `noisevsl run` writes the SUMO files into <run>/sumo/, among them replay.sumocfg,
#     the run's lane limits as variable speed signs (limits.csv);
#  2. then `rounds` times (default 3) four timed runs, their order reversed every other
#     round (A R L B, B L R A, ...) so a drift of the machine's speed falls on both sides alike:
#     A = bare `sumo -c corridor.sumocfg`: the same files without any control (the issue's
#         floor; for S2 it simulates S1's uncontrolled, faster traffic),
#     R = bare `sumo -c replay.sumocfg`: the same files with the run's limits replayed, i.e.
#         SUMO's own cost for the traffic noisevsl's controller creates (the fair floor),
#     L = build/bench/noisevsl_libsumo_floor on replay.sumocfg: libsumo stepping the same
#         simulation in-process and nothing else (L/R is libsumo's own price),
#     B = `noisevsl run` of the same scenario and seed (S2 with fixed --period-means),
#     each with exactly the options noisevsl passes to libsumo;
#  3. prints every round and the median (and quartiles) of the wall-time ratios B/A, B/R,
#     B/L and L/R per scenario, CPU-time (user + sys) medians, the ratios of each command's
#     fastest run (best of the rounds), the machine and SUMO version;
#  4. checks the replay: bare sumo on replay.sumocfg with an edgeData output gives E2's mean
#     speed over the evaluated time, printed next to noisevsl's (run.json speed_kmh.all).
# Env: NOISEVSL (binary; default build/src/noisevsl), FLOOR (default: noisevsl_libsumo_floor
#      next to it in <build>/bench/, built with -DNOISEVSL_BUILD_BENCH=ON), SEED (default 1), WORK (scratch folder;
#      default a fresh mktemp -d), SCENARIOS (default "S1 S2"), PERIOD_MEANS.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
bench_setup overhead.sh 3 "$@"
scenarios=${SCENARIOS:-"S1 S2"}
work=${WORK:-$(mktemp -d /tmp/noisevsl_overhead.XXXXXX)}; mkdir -p "$work"

echo "# noisevsl overhead vs bare sumo"
bench_machine
echo "config: $config, seed $seed, rounds $rounds, work $work"
for s in $scenarios; do
  bench_first_run "$s"
  cp "$dir/run.json" "$work/$s.run.json"
  opts=(--seed "$seed" --step-length "$step" --no-step-log true --no-warnings true
        --duration-log.disable true --xml-validation never)
  a_cmd=(sumo -c "$work/$s.sumo/corridor.sumocfg" "${opts[@]}")
  r_cmd=(sumo -c "$work/$s.sumo/replay.sumocfg" "${opts[@]}")
  l_cmd=("$floor" "$work/$s.sumo/replay.sumocfg" "$seed" "$step")
  echo "A: ${a_cmd[*]}"
  echo "R: ${r_cmd[*]}"
  echo "L: ${l_cmd[*]}"
  echo "B: ${run_cmd[*]}"
  for q in ba br bl lr bac brc blc lrc aw rw lw bw; do : > "$work/$s.$q"; done
  for ((i = 1; i <= rounds; i++)); do
    if ((i % 2)); then order=(A R L B); else order=(B L R A); fi
    for x in "${order[@]}"; do
      case $x in
        A) read -r aw ac < <(timed "${a_cmd[@]}") ;;
        R) read -r rw rc < <(timed "${r_cmd[@]}") ;;
        L) read -r lw lc < <(timed "${l_cmd[@]}") ;;
        B) read -r bw bc < <(timed "${run_cmd[@]}") ;;
      esac
    done
    [[ -n ${ac:-} && -n ${rc:-} && -n ${lc:-} && -n ${bc:-} ]] || exit 1
    ba=$(div "$bw" "$aw"); br=$(div "$bw" "$rw"); bl=$(div "$bw" "$lw"); lr=$(div "$lw" "$rw")
    printf '%s round %d (%s): A sumo %.2f s, R replay %.2f s, L libsumo %.2f s, B noisevsl %.2f s; B/A %.3f, B/R %.3f, B/L %.3f, L/R %.3f, load %s\n' \
      "$s" "$i" "${order[*]}" "$aw" "$rw" "$lw" "$bw" "$ba" "$br" "$bl" "$lr" "$(cut -d' ' -f1 /proc/loadavg)"
    echo "$ba" >> "$work/$s.ba"; echo "$br" >> "$work/$s.br"; echo "$bl" >> "$work/$s.bl"; echo "$lr" >> "$work/$s.lr"
    echo "$aw" >> "$work/$s.aw"; echo "$rw" >> "$work/$s.rw"; echo "$lw" >> "$work/$s.lw"; echo "$bw" >> "$work/$s.bw"
    div "$bc" "$ac" >> "$work/$s.bac"; div "$bc" "$rc" >> "$work/$s.brc"
    div "$bc" "$lc" >> "$work/$s.blc"; div "$lc" "$rc" >> "$work/$s.lrc"
  done
  for q in "ba:B/A (noisevsl / bare sumo, no control)" "br:B/R (noisevsl / bare sumo replaying its limits)" \
           "bl:B/L (noisevsl / libsumo stepping alone)" "lr:L/R (libsumo stepping alone / bare sumo)"; do
    read -r q1 m q3 < <(quartiles < "$work/$s.${q%%:*}")
    read -r _ mc _ < <(quartiles < "$work/$s.${q%%:*}c")
    printf '%s median %s: wall %.3f (quartiles %.3f-%.3f), cpu %.3f over %d rounds\n' \
      "$s" "${q#*:}" "$m" "$q1" "$q3" "$mc" "$rounds"
  done
  # Best of the rounds: machine noise only ever adds time, so each command's fastest run is
  # its least disturbed one.
  best() { sort -g "$work/$s.$1" | head -1; }
  ab=$(best aw); rb=$(best rw); lb=$(best lw); bb=$(best bw)
  printf '%s best of %d: A %.2f s, R %.2f s, L %.2f s, B %.2f s; B/A %.3f, B/R %.3f, B/L %.3f, L/R %.3f\n' "$s" "$rounds" \
    "$ab" "$rb" "$lb" "$bb" "$(div "$bb" "$ab")" "$(div "$bb" "$rb")" "$(div "$bb" "$lb")" "$(div "$lb" "$rb")"
  # Replay check: E2's space-mean speed over the evaluated time, bare sumo vs noisevsl.
  begin=$(awk -F, 'NR == 2 {print $1 - 10; exit}' "$dir/receiver_10s.csv")
  printf '<additional><edgeData id="e2" file="%s" begin="%s" excludeEmpty="true"/></additional>\n' \
    "$work/$s.edgedata.xml" "${begin:-0}" > "$work/$s.edgedata.add.xml"
  sumo -c "$work/$s.sumo/replay.sumocfg" "${opts[@]}" \
    --additional-files "$work/$s.sumo/vtypes.add.xml,$work/$s.sumo/replay_vss.add.xml,$work/$s.edgedata.add.xml" >/dev/null 2>&1
  replay_v=$(sed -n 's/.*<edge id="E2" [^>]* speed="\([^"]*\)".*/\1/p' "$work/$s.edgedata.xml" | head -1)
  nvsl_v=$(python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['speed_kmh']['all']['24h'] / 3.6, 2))" "$work/$s.run.json")
  echo "$s replay check: E2 mean speed after warm-up, bare sumo replay ${replay_v:-?} m/s, noisevsl ${nvsl_v} m/s"
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
