#!/usr/bin/env bash
# Runs every bundled scene with two forcelab binaries and checks that their `log.csv` hold the
# same header and bit-identical values (a change of number formatting alone is no difference;
# `--bytes` asks for byte-identical files) and their `summary.json` the same values, apart from
# the wall-time keys (`wall_time_s`, `real_time_factor`). Used to show that a change altered no
# behaviour:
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
if [ "$#" -gt 0 ]; then scenes=("$@"); else mapfile -t scenes < <(find scenes -name '*.toml' | sort); fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
strip_wall() {
  python3 -c 'import json,sys
d=json.load(open(sys.argv[1]))
for k in ("wall_time_s","real_time_factor"): d.pop(k,None)
print(json.dumps(d,indent=1,sort_keys=True))' "$1"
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
  if ! diff -q <(strip_wall "$a/summary.json") <(strip_wall "$b/summary.json") >/dev/null; then same=no; fi
  if [ "$same" = yes ]; then
    echo "same      $scene ($(wc -l <"$a/log.csv" 2>/dev/null || echo 0) rows)"
  else
    echo "DIFFERENT $scene"; failed=1
    diff <(strip_wall "$a/summary.json") <(strip_wall "$b/summary.json") | head -20 || true
  fi
done
exit "$failed"
