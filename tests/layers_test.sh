#!/usr/bin/env bash
# Layer rule (docs/conventions.md §Layers): a file of layer L includes noisevsl headers of
# L and of the layers L declares it uses (the graph below) only, and only the libsumo
# adapter includes libsumo.
#   bash tests/layers_test.sh [SOURCE_DIR]     exit 0 clean, 1 with one line per violation
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"

# The declared graph: layer → the layers it uses directly (issue #24). A file of a layer
# includes noisevsl headers of its own layer and of these only, so a new use (say, report
# reading the configuration instead of the results layer's types) must be declared here,
# and every declared use must point to a layer earlier in `order` (no cycle).
order=(common network acoustics traffic control demand config live sim results run experiment campaign report sumo cli)
declare -A uses=(
  [common]=""
  [network]="common"
  [acoustics]="common"
  [traffic]="common acoustics"
  [control]="common acoustics traffic"
  [demand]="common acoustics traffic control"
  [config]="common network acoustics traffic control demand"
  [live]="common network acoustics traffic control config"
  [sim]="common network acoustics traffic config"
  [results]="common network control config"
  [run]="common network acoustics traffic control demand config sim results"
  [experiment]="common network control config sim results run"
  [campaign]="common network config results run experiment"
  [report]="common results"
  [sumo]="common network acoustics config sim"
  [cli]="common network acoustics control demand config live sim results run experiment campaign report sumo"
)
declare -A below
for l in "${order[@]}"; do below[$l]="$l ${uses[$l]}"; done
# The graph itself: every use names a layer declared before the user.
for ((i = 0; i < ${#order[@]}; i++)); do
  for u in ${uses[${order[$i]}]}; do
    ok=0
    for ((j = 0; j < i; j++)); do [ "${order[$j]}" = "$u" ] && ok=1; done
    [ $ok = 1 ] || { echo "tests/layers_test.sh: ${order[$i]} uses $u, which is not below it"; exit 1; }
  done
done

# The layer of a header or source file ("" = not layered).
layer_of() {
  local f=$1 base
  base=$(basename "$f")
  case "$f" in
    src/sim/sumo_files.* | include/noisevsl/sim/sumo_files.*) echo sim ;;
    src/sim/sumo_* | include/noisevsl/sim/sumo_*) echo sumo ;;
    src/*/*) f=${f#src/}; echo "${f%%/*}" ;;
    include/noisevsl/*/*) f=${f#include/noisevsl/}; echo "${f%%/*}" ;;
    *) echo "" ;;
  esac
  : "$base"
}

violations=0
while IFS= read -r file; do
  layer=$(layer_of "$file")
  [ -n "$layer" ] || continue
  allowed=${below[$layer]:-}
  if [ -z "$allowed" ]; then
    echo "$file: layer '$layer' is not in tests/layers_test.sh"
    violations=$((violations + 1))
    continue
  fi
  while IFS= read -r line; do
    inc=${line#*\"noisevsl/}
    target_header="include/noisevsl/${inc%%\"*}"
    target=$(layer_of "$target_header")
    if [[ " $allowed " != *" $target "* ]]; then
      echo "$file: layer $layer includes $target (${inc%%\"*})"
      violations=$((violations + 1))
    fi
  done < <(grep -E '^#include "noisevsl/' "$file" || true)
  if [ "$layer" != sumo ] && grep -qE '^#include <libsumo/' "$file"; then
    echo "$file: includes libsumo outside the SUMO adapter (src/sim/sumo_*.cc)"
    violations=$((violations + 1))
  fi
done < <(find src include -name '*.h' -o -name '*.cc' | sort)

if [ "$violations" -gt 0 ]; then
  echo "layers: $violations violation(s)"
  exit 1
fi
echo "layers: clean"
