#!/usr/bin/env bash
# compare-outputs.sh A B: every CSV of every experiment folder in A byte-identical in B; run.json,
# summary.json without wall times, versions, hashes and seals (issue #24: the moves change no result).
a=$1; b=$2; bad=0
for d in "$a"/*/; do n=$(basename "$d"); [ "$n" = cfg ] && continue
  for f in $(cd "$d" && find . -type f \( -name '*.csv' -o -name '*.json' \) | grep -v "/sumo/" | sort); do
    case $f in *run.json|*summary.json|*manifest*|*plan*) 
      python3 - "$d/$f" "$b/$n/$f" <<'PY' || bad=1
import json,sys
def load(p):
    j=json.load(open(p))
    def strip(x):
        if isinstance(x,dict):
            return {k:strip(v) for k,v in x.items() if k not in ('setup','wall_time_s','sumo_version','noisevsl_version','config_hash','digest','files','created','host','elapsed_s','wall_s')}
        if isinstance(x,list): return [strip(v) for v in x]
        return x
    return strip(j)
try:
    a=load(sys.argv[1]); b=load(sys.argv[2])
except Exception as e:
    print("ERR",sys.argv[2],e); sys.exit(1)
if a!=b: print("DIFF",sys.argv[2]); sys.exit(1)
PY
      ;;
    *) cmp -s "$d/$f" "$b/$n/$f" || { echo "DIFF $n/$f"; bad=1; } ;;
    esac
  done
done
echo "compare: bad=$bad"
