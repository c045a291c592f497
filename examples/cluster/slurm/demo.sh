#!/bin/bash
# The job-array recipe, checked against a plain run: runs a sweep once unsharded on this
# machine, then as a Slurm array of SHARDS tasks plus the dependent merge (submit.sh), waits
# for both jobs, prints their sacct rows and compares the merged results with the unsharded
# ones (sweep.csv without its wall-time columns, which differ from run to run).
# Needs a running Slurm whose nodes see DEMO (single_node_slurm.sh starts one here).
#
# Environment: SWEEP, FORCELAB, SHARDS (default 2), CPUS (default 1) as for submit.sh;
# DEMO, the demo's directory (default: ./out/slurm-demo; its unsharded/ and sharded/ are
# replaced); WAIT_S, how long to wait for the jobs (default 3600).
# Exit status: 0 when the merge succeeded and the results are the same, 1 otherwise.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../../.." && pwd)
if [ -z "${SWEEP:-}" ]; then
  SWEEP=$repo/scenes/jic/sweeps/offset_environment.toml
  [ -f "$SWEEP" ] || SWEEP=$repo/sweeps/beam_stiffness.toml
fi
FORCELAB=${FORCELAB:-${CARGO_TARGET_DIR:-$repo/target}/release/forcelab}
DEMO=${DEMO:-$PWD/out/slurm-demo}
SHARDS=${SHARDS:-2}
CPUS=${CPUS:-1}
WAIT_S=${WAIT_S:-3600}
mkdir -p "$DEMO"
DEMO=$(realpath "$DEMO")
rm -rf "$DEMO/unsharded" "$DEMO/sharded"

# SHA-256 of a sweep.csv with the wall-time columns removed (the comparison merge's
# results_sha256 is meant for); the same function on both sides.
results_hash() {
  python3 - "$1" <<'PY'
import csv, hashlib, io, sys
wall = {"run_wall_s", "wall_time_s", "real_time_factor"}
with open(sys.argv[1], newline="") as f:
    rows = list(csv.reader(f))
keep = [i for i, name in enumerate(rows[0]) if name not in wall]
out = io.StringIO()
w = csv.writer(out, lineterminator="\n")
for row in rows:
    w.writerow([row[i] for i in keep])
print(hashlib.sha256(out.getvalue().encode()).hexdigest())
PY
}

# The results_sha256 of a sweep.json, or "-".
json_hash() {
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("results_sha256","-"))' "$1" 2>/dev/null || echo -
}

run() { echo "\$ $*"; "$@"; }

echo "== forcelab: $FORCELAB ($("$FORCELAB" --version))"
echo "== sweep: $SWEEP"
echo "== unsharded run"
start=$(date +%s)
set +e
run "$FORCELAB" sweep "$SWEEP" --out "$DEMO/unsharded" --jobs "$(nproc)" --quiet
unsharded_rc=$?
set -e
echo "exit status $unsharded_rc, $(($(date +%s) - start)) s"

echo "== Slurm: $SHARDS-task array + merge"
echo "\$ SWEEP=$SWEEP OUT=$DEMO/sharded SHARDS=$SHARDS CPUS=$CPUS FORCELAB=$FORCELAB $here/submit.sh"
read -r array merge < <(SWEEP=$SWEEP OUT=$DEMO/sharded SHARDS=$SHARDS CPUS=$CPUS FORCELAB=$FORCELAB \
  "$here/submit.sh")
[ -n "${merge:-}" ] || { echo "error: submit.sh did not print the two job ids" >&2; exit 1; }
run squeue -j "$array,$merge"
start=$(date +%s)
while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do
  if [ $(($(date +%s) - start)) -gt "$WAIT_S" ]; then
    echo "error: jobs $array, $merge still queued after $WAIT_S s" >&2
    exit 1
  fi
  sleep 2
done
echo "jobs ended after $(($(date +%s) - start)) s"
# The accounting database gets the jobs' ends a moment after squeue loses them.
for _ in $(seq 30); do
  state=$(sacct -n -X -P -j "$merge" --format=State 2>/dev/null | head -n 1)
  case "$state" in PENDING | RUNNING | "") sleep 1 ;; *) break ;; esac
done
run sacct -j "$array,$merge" --format=JobID%-16,JobName%-16,State,ExitCode,Elapsed,NCPUS
echo "== merge job output ($DEMO/sharded/slurm/forcelab-merge-$merge.out)"
cat "$DEMO/sharded/slurm/forcelab-merge-$merge.out"
echo "== outputs"
run ls "$DEMO/sharded"

echo "== results"
ok=1
u_csv=$DEMO/unsharded/sweep.csv
m_csv=$DEMO/sharded/sweep.csv
[ -f "$m_csv" ] || { echo "error: no merged $m_csv" >&2; exit 1; }
u=$(results_hash "$u_csv")
m=$(results_hash "$m_csv")
echo "rows: unsharded $(($(wc -l <"$u_csv") - 1)), merged $(($(wc -l <"$m_csv") - 1))"
echo "sha256 of sweep.csv without wall-time columns: unsharded $u"
echo "                                               merged    $m"
echo "results_sha256 in sweep.json: unsharded $(json_hash "$DEMO/unsharded/sweep.json"), merged $(json_hash "$DEMO/sharded/sweep.json")"
echo "sha256 of sweep.csv as written (differs by the wall times): unsharded $(sha256sum <"$u_csv" | cut -c1-64)"
echo "                                                            merged    $(sha256sum <"$m_csv" | cut -c1-64)"
if [ "$u" = "$m" ]; then
  echo "SAME RESULTS: the merged shards equal the unsharded run"
else
  echo "DIFFERENT RESULTS" >&2
  ok=0
fi
merge_state=$(sacct -n -X -P -j "$merge" --format=State | head -n 1)
echo "merge job: $merge_state; unsharded sweep exit status $unsharded_rc"
[ "$ok" = 1 ] && [ "$merge_state" = COMPLETED ]
