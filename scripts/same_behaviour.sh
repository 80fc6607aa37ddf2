#!/usr/bin/env bash
# Shows that a change kept behaviour: runs the dp 0.04 flume to 2 s, the dam break and the still
# tank on the CPU with one thread using the binaries in BIN_DIR, and post on each, into OUT_DIR.
# Run it for two builds, then compare the two OUT_DIRs with `--compare A B`: frames, gauges,
# run logs (without the wall-clock column) and post's CSV and report.json must be identical.
#   scripts/same_behaviour.sh run BIN_DIR OUT_DIR
#   scripts/same_behaviour.sh compare OUT_A OUT_B
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?run or compare}
if [ "$mode" = run ]; then
  bin=$(realpath "${2:?BIN_DIR}"); out=$(realpath -m "${3:?OUT_DIR}")
  mkdir -p "$out"
  run_case() { # name case-file lines-file gencase-args...
    local name=$1 file=$2 lines=$3; shift 3
    "$bin/gencase" -q "$file" --out "$out/$name" "$@"
    "$bin/solver" -q --device cpu --threads 1 "$out/$name"
    "$bin/post" -q "$lines" --case "$out/$name" >/dev/null
  }
  run_case dam_break cases/dam_break.yaml cases/dam_break_lines.yaml
  run_case still_tank cases/still_tank.yaml cases/still_tank_lines.yaml
  run_case flume cases/flume.yaml cases/lines.yaml --dp 0.04 --tmax 2
elif [ "$mode" = compare ]; then
  a=${2:?OUT_A}; b=${3:?OUT_B}; bad=0
  while IFS= read -r f; do
    rel=${f#"$a"/}
    case "$rel" in
      */run.log|*/.openflume-manifest|*/checkpoints/*|*.png|*.pvsm|*.py) continue ;;
    esac
    if [ ! -f "$b/$rel" ]; then echo "only in $a: $rel"; bad=1; continue; fi
    if [[ "$rel" == */run_log.csv ]]; then
      # the wall-clock column differs between runs; compare the rest
      if ! cmp -s <(python3 - "$f" <<'PY'
import csv,sys
r=list(csv.reader(open(sys.argv[1])))
drop=[i for i,h in enumerate(r[0]) if 'wall' in h]
for row in r: print(','.join(v for i,v in enumerate(row) if i not in drop))
PY
) <(python3 - "$b/$rel" <<'PY'
import csv,sys
r=list(csv.reader(open(sys.argv[1])))
drop=[i for i,h in enumerate(r[0]) if 'wall' in h]
for row in r: print(','.join(v for i,v in enumerate(row) if i not in drop))
PY
); then echo "differs: $rel"; bad=1; fi
      continue
    fi
    if [[ "$rel" == */report.json ]]; then
      if ! cmp -s <(python3 -c 'import json,sys;d=json.load(open(sys.argv[1]));[d.pop(k,None) for k in ("generated","wall_s","version")];print(json.dumps(d,sort_keys=True))' "$f") \
                  <(python3 -c 'import json,sys;d=json.load(open(sys.argv[1]));[d.pop(k,None) for k in ("generated","wall_s","version")];print(json.dumps(d,sort_keys=True))' "$b/$rel"); then
        echo "differs: $rel"; bad=1; fi
      continue
    fi
    cmp -s "$f" "$b/$rel" || { echo "differs: $rel"; bad=1; }
  done < <(find "$a" -type f | sort)
  n=$(find "$a" -type f | wc -l)
  [ $bad = 0 ] && echo "identical: $n files compared" || { echo "behaviour changed"; exit 1; }
else
  echo "usage: $0 run BIN_DIR OUT_DIR | compare OUT_A OUT_B" >&2; exit 2
fi
