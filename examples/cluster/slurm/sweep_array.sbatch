#!/bin/bash
# One task of a forcelab sweep job array: task i runs shard i+1 of N (scenes/SWEEPS.md,
# `--shard K/N`) and writes OUT/sweep.shard-K-of-N.csv, .json and OUT/runs/<id>/.
# Submit it with submit.sh (which also queues the merge); by hand:
#
#   SWEEP=/shared/forcelab/sweeps/beam_stiffness.toml OUT=/shared/sweeps/stiffness \
#     sbatch --array=0-15 --cpus-per-task=4 sweep_array.sbatch
#
# Environment (sbatch exports the submitter's environment by default):
#   SWEEP     the sweep file, on a filesystem every node sees              (required)
#   OUT       the output directory, shared by all tasks and the merge      (required)
#   FORCELAB  the forcelab binary, with its plugins (lib*.so) beside it    (default: forcelab)
#   SHARDS    N, the number of shards                   (default: SLURM_ARRAY_TASK_COUNT)
#   RESUME    1: pass --resume (always done when Slurm requeued the task)   (default: 0)
#   TIMEOUT   seconds: pass --timeout to every variant, for a variant that may hang
#
# The #SBATCH lines below are defaults; the options of sbatch override them.
#SBATCH --job-name=forcelab-sweep
#SBATCH --array=0-1
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --requeue
#SBATCH --output=forcelab-sweep-%A_%a.out
set -euo pipefail

: "${SWEEP:?set SWEEP to the sweep file}"
: "${OUT:?set OUT to the (shared) output directory}"
: "${SLURM_ARRAY_TASK_ID:?run this as a job array: sbatch --array=0-<N-1>}"
FORCELAB=${FORCELAB:-forcelab}
# SHARDS, when set, wins over the array's size, so that a few tasks can be run again
# (`SHARDS=16 sbatch --array=3,7 ...`: SLURM_ARRAY_TASK_COUNT is 2 there, the shards still of 16).
SHARDS=${SHARDS:-$SLURM_ARRAY_TASK_COUNT}
if [ "$SLURM_ARRAY_TASK_ID" -ge "$SHARDS" ]; then
  echo "error: array task $SLURM_ARRAY_TASK_ID is not below SHARDS=$SHARDS" >&2
  exit 2
fi
args=(sweep "$SWEEP" --out "$OUT" --shard "$((SLURM_ARRAY_TASK_ID + 1))/$SHARDS"
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet)
# A requeued task (preemption, node failure, `scontrol requeue`) keeps the variants it finished.
if [ "${RESUME:-0}" = 1 ] || [ "${SLURM_RESTART_COUNT:-0}" -gt 0 ]; then
  args+=(--resume)
fi
if [ -n "${TIMEOUT:-}" ]; then
  args+=(--timeout "$TIMEOUT")
fi
echo "$(date -u +%FT%TZ) $(hostname): $FORCELAB ${args[*]}"
# exec: the sweep gets Slurm's signals itself (scancel, preemption, the time limit) and writes
# its shard CSV with the rows reached; the variants not finished are run again by --resume.
# Exit status 1 (some variant not ok) marks the task FAILED; the merge still runs (afterany).
exec "$FORCELAB" "${args[@]}"
