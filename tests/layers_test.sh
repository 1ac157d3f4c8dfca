#!/usr/bin/env bash
# Layer rule (docs/conventions.md §Layers): a file of layer L includes noisevsl headers of
# L and of the layers below L only, and only the libsumo adapter includes libsumo.
#   bash tests/layers_test.sh [SOURCE_DIR]     exit 0 clean, 1 with one line per violation
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"

# Layer → the layers it may include (itself and everything below it).
declare -A below=(
  [common]="common"
  [acoustics]="common acoustics"
  [traffic]="common acoustics traffic"
  [control]="common acoustics traffic control"
  [demand]="common acoustics traffic control demand"
  [config]="common acoustics traffic control demand config"
  [live]="common acoustics traffic control demand config live"
  [sim]="common acoustics traffic control demand config sim"
  [results]="common acoustics traffic control demand config results"
  [experiment]="common acoustics traffic control demand config sim results experiment"
  [report]="common acoustics traffic control demand config results report"
  [sumo]="common acoustics traffic control demand config sim sumo"
  [cli]="common acoustics traffic control demand config live sim results experiment report sumo"
)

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
