#!/usr/bin/env bash
# Runs every bundled scene with two forcelab binaries and checks that their `log.csv` hold the
# same header and bit-identical values (a change of number formatting alone is no difference;
# `--bytes` asks for byte-identical files) and their `summary.json` the same values, apart from
# the wall-time keys (`wall_time_s`, `real_time_factor`, `controller_step_wall_s`). Used to show that a change altered no
# behaviour (summary keys the second binary adds are listed, not counted as differences):
#
#   cp target/release/forcelab /tmp/forcelab-before        # on the old commit
#   cargo build --release --workspace                       # on the new one
#   tests/scripts/compare_runs.sh /tmp/forcelab-before target/release/forcelab
#
# Each binary loads the plugins it finds by name (target/release beside the scene search).
# Exits 1 and lists the scenes whose outputs differ. Needs python3 (for the JSON filter).
set -euo pipefail
bytes=no
if [ "${1:-}" = "--bytes" ]; then bytes=yes; shift; fi
before=${1:?usage: compare_runs.sh [--bytes] BEFORE_BINARY AFTER_BINARY [SCENE...]}
after=${2:?usage: compare_runs.sh [--bytes] BEFORE_BINARY AFTER_BINARY [SCENE...]}
shift 2
cd "$(dirname "$0")/../.."
if [ "$#" -gt 0 ]; then scenes=("$@"); else mapfile -t scenes < <(find scenes -name '*.toml' -not -path '*/sweeps/*' | sort); fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
same_summary() { # a.json b.json: the same values, apart from the wall-time keys; keys that
  # only the second has are additions (the schema only ever adds keys) and are named, not failed
  python3 -c 'import json,sys
a,b=(json.load(open(p)) for p in sys.argv[1:3])
for d in (a,b):
    for k in ("wall_time_s","real_time_factor","controller_step_wall_s"): d.pop(k,None)
added=sorted(set(b)-set(a))
for k in added: b.pop(k)
if added: print("  (keys added: "+", ".join(added)+")")
if a!=b:
    for k in sorted(set(a)|set(b)):
        if a.get(k)!=b.get(k): print("  summary key %s: %r -> %r"%(k,a.get(k),b.get(k)))
    sys.exit(1)' "$1" "$2"
}
same_values() { # a.csv b.csv: same header, same number of rows, bit-identical values
  python3 -c 'import struct,sys
def rows(p):
    with open(p) as f:
        return [l.rstrip("\n").split(",") for l in f]
a,b=rows(sys.argv[1]),rows(sys.argv[2])
bits=lambda x: struct.pack("<d", float(x))
ok=len(a)==len(b) and a[:1]==b[:1] and all(len(r)==len(s) and all(bits(x)==bits(y) for x,y in zip(r,s)) for r,s in zip(a[1:],b[1:]))
sys.exit(0 if ok else 1)' "$1" "$2"
}
run_one() { # binary dir scene
  "$1" run --quiet --out "$2" "$3" >"$2.stdout" 2>&1 || true
}
failed=0
for scene in "${scenes[@]}"; do
  id=$(echo "$scene" | tr '/.' '__')
  run_one "$before" "$work/before_$id" "$scene" &
  run_one "$after" "$work/after_$id" "$scene" &
  wait
  a="$work/before_$id" b="$work/after_$id"
  same=yes
  for f in log.csv; do
    if [ -e "$a/$f" ] || [ -e "$b/$f" ]; then
      if [ "$bytes" = yes ]; then cmp -s "$a/$f" "$b/$f" || same=no
      else same_values "$a/$f" "$b/$f" || same=no; fi
    fi
  done
  notes=$(same_summary "$a/summary.json" "$b/summary.json") || same=no
  if [ "$same" = yes ]; then
    echo "same      $scene ($(wc -l <"$a/log.csv" 2>/dev/null || echo 0) rows)${notes:+ $notes}"
  else
    echo "DIFFERENT $scene"; failed=1
    echo "$notes" | head -20
  fi
done
exit "$failed"
