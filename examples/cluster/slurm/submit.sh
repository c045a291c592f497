#!/bin/bash
# Submits a forcelab sweep to Slurm: a job array of SHARDS tasks (sweep_array.sbatch), then the
# merge (merge.sbatch) as a job that waits for the whole array. Prints the two job ids
# ("ARRAY MERGE") on stdout, what it did on stderr.
#
#   SWEEP=sweeps/beam_stiffness.toml OUT=/shared/sweeps/stiffness SHARDS=16 CPUS=4 \
#     examples/cluster/slurm/submit.sh [extra sbatch options for both jobs, e.g. -p batch]
#
# Environment (all optional but OUT's directory must be visible from every node):
#   SWEEP       the sweep file                 (default: scenes/jic/sweeps/offset_environment.toml
#               of this checkout, or sweeps/beam_stiffness.toml where that is missing)
#   OUT         output directory, shared       (default: ./out/<sweep name>-slurm)
#   SHARDS      array tasks, one shard each    (default: 2)
#   CPUS        --cpus-per-task, also forcelab --jobs (default: 1)
#   FORCELAB    the forcelab binary            (default: release/forcelab in $CARGO_TARGET_DIR
#               or this checkout's target/, or forcelab on the PATH)
#   TIME        --time of each array task      (default: none, the partition's limit)
#   DEPENDENCY  afterany or afterok            (default: afterany; see README.md)
#   RESUME, TIMEOUT: passed to sweep_array.sbatch (see there)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../../.." && pwd)
if [ -z "${SWEEP:-}" ]; then
  SWEEP=$repo/scenes/jic/sweeps/offset_environment.toml
  [ -f "$SWEEP" ] || SWEEP=$repo/sweeps/beam_stiffness.toml
fi
[ -f "$SWEEP" ] || { echo "error: no sweep file $SWEEP" >&2; exit 2; }
SWEEP=$(realpath "$SWEEP")
name=$(basename "$SWEEP" .toml)
OUT=${OUT:-$PWD/out/$name-slurm}
mkdir -p "$OUT/slurm"
OUT=$(realpath "$OUT")
SHARDS=${SHARDS:-2}
CPUS=${CPUS:-1}
if [ -z "${FORCELAB:-}" ]; then
  if [ -x "${CARGO_TARGET_DIR:-$repo/target}/release/forcelab" ]; then
    FORCELAB=${CARGO_TARGET_DIR:-$repo/target}/release/forcelab
  else
    FORCELAB=$(command -v forcelab) || { echo "error: no forcelab binary: set FORCELAB" >&2; exit 2; }
  fi
fi
FORCELAB=$(realpath "$FORCELAB")
DEPENDENCY=${DEPENDENCY:-afterany}
case "$DEPENDENCY" in afterany | afterok) ;; *)
  echo "error: DEPENDENCY must be afterany or afterok" >&2; exit 2 ;;
esac
case "$SHARDS" in '' | *[!0-9]* | 0) echo "error: SHARDS must be a positive integer" >&2; exit 2 ;; esac

export SWEEP OUT SHARDS FORCELAB
export RESUME=${RESUME:-0} TIMEOUT=${TIMEOUT:-}
time_opt=()
[ -n "${TIME:-}" ] && time_opt=(--time "$TIME")

# --parsable prints "jobid" or "jobid;cluster".
array=$(sbatch --parsable --array="0-$((SHARDS - 1))" --cpus-per-task="$CPUS" "${time_opt[@]}" \
  --output="$OUT/slurm/%x-%A_%a.out" "$@" "$here/sweep_array.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="$DEPENDENCY:$array" --kill-on-invalid-dep=yes \
  --output="$OUT/slurm/%x-%j.out" "$@" "$here/merge.sbatch")
merge=${merge%%;*}
echo "sweep $SWEEP: array job $array ($SHARDS shards, $CPUS CPUs each), merge job $merge ($DEPENDENCY), outputs in $OUT" >&2
echo "$array $merge"
