#!/usr/bin/env bash
# Paired A/B wall time of two noisevsl binaries on the same 25 h run (default S2 seed 1 with
# the paper's fixed period means): ROUNDS rounds, order reversed every other round (A B, B A),
# then the per-round ratios B/A of wall and CPU (user + sys) time and their medians. For "does this change slow a run?":
#   NOISEVSL_A=/tmp/noisevsl-before NOISEVSL_B=build/src/noisevsl bench/ab.sh [rounds] [config]
# Env SCENARIO (default S2), SEED (1), WORK (scratch folder). docs/performance.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
rounds=${1:-3}
config=${2:-$here/configs/paper.toml}
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "ab.sh: rounds must be a positive integer, got '$rounds'" >&2; exit 2; }
[[ -f $config ]] || { echo "ab.sh: no configuration file '$config'" >&2; exit 2; }
A=${NOISEVSL_A:?set NOISEVSL_A to the binary before the change}
B=${NOISEVSL_B:-$here/build/src/noisevsl}
for bin in "$A" "$B"; do [[ -x $bin ]] || { echo "ab.sh: not an executable: '$bin'" >&2; exit 2; }; done
scenario=${SCENARIO:-S2}
seed=${SEED:-1}
means=${PERIOD_MEANS:-day=89.54,evening=88.10,night=80.01}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
one() {  # wall seconds of one run of binary $1 into a fresh folder
  local out="$work/run.$RANDOM.$RANDOM" f
  f=$(mktemp)
  /usr/bin/time -o "$f" -f '%e %U %S' "$1" run --config "$config" --scenario "$scenario" --seed "$seed" \
    --period-means "$means" --out "$out" --quiet >/dev/null 2>&1 || { echo "ab.sh: run failed: $1" >&2; exit 1; }
  rm -rf "$out"
  awk '{printf "%s %.2f\n", $1, $2 + $3}' "$f"
  rm -f "$f"
}
ratios=()
cpu_ratios=()
for ((r = 1; r <= rounds; r++)); do
  if ((r % 2)); then a=$(one "$A"); b=$(one "$B"); else b=$(one "$B"); a=$(one "$A"); fi
  read -r aw ac <<<"$a"
  read -r bw bc_ <<<"$b"
  ratio=$(echo "$bw / $aw" | bc -l)
  cpu=$(echo "$bc_ / $ac" | bc -l)
  ratios+=("$ratio")
  cpu_ratios+=("$cpu")
  printf 'round %d: A %.2f s (cpu %.2f)  B %.2f s (cpu %.2f)  B/A wall %.3f cpu %.3f\n' "$r" "$aw" "$ac" "$bw" "$bc_" "$ratio" "$cpu"
done
median() { sort -g | awk '{v[NR]=$1} END {printf "%.3f", (NR%2)?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2}'; }
echo "median B/A over $rounds rounds: wall $(printf '%s\n' "${ratios[@]}" | median), cpu $(printf '%s\n' "${cpu_ratios[@]}" | median)"
