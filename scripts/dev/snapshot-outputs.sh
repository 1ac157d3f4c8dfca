#!/usr/bin/env bash
# snapshot-outputs.sh BIN CONFIGDIR OUT: the window 07:00-08:00 (first 15 min discarded)
# of every scenario configuration in CONFIGDIR (sweeps skipped), seed 1, no report: the
# before/after evidence that a refactoring changes no result (compare-outputs.sh).
set -uo pipefail
bin=$1; cfgdir=$2; out=$3
mkdir -p "$out/cfg"
for f in "$cfgdir"/*.toml; do
  n=$(basename "$f" .toml)
  case $n in sweep_*) continue;; esac
  c="$out/cfg/$n.toml"
  python3 - "$f" "$c" <<'PY'
import sys,re
src=open(sys.argv[1]).read().splitlines()
out=[];sect=None;seen=False
for line in src:
    m=re.match(r'^\s*\[+([^\]]+)\]+',line)
    if m: sect=m.group(1).strip()
    if sect=='evaluation':
        seen=True
        if re.match(r'^\s*(start_h|duration_h|discard_h)\s*=',line): continue
        if m: out.append(line); out+=['start_h = 7.0','duration_h = 1.0','discard_h = 0.25']; continue
    if sect=='experiment' and re.match(r'^\s*seeds\s*=',line): continue
    out.append(line)
if not seen: out+=['[evaluation]','start_h = 7.0','duration_h = 1.0','discard_h = 0.25']
open(sys.argv[2],'w').write('\n'.join(out)+'\n')
PY
  # base-relative paths (builtin: only in shipped configs)
  "$bin" experiment --config "$c" --out "$out/$n" --seeds 1 --jobs 2 --no-report >"$out/$n.log" 2>&1 || echo "FAIL $n"
done
