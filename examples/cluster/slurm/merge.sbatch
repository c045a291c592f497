#!/bin/bash
# Joins the shards of one sweep in OUT into OUT/sweep.csv, sweep.parquet, sweep.png and
# sweep.json (`forcelab sweep merge`). submit.sh queues it after the array job.
#
# Environment: OUT (required), FORCELAB (default: forcelab), MERGE_OUT (default: OUT).
# Exit status (forcelab sweep merge): 0 every variant present and ok; 1 some missing or not
# ok (listed in the job's output); 2 the shards are of different sweeps.
#SBATCH --job-name=forcelab-merge
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --output=forcelab-merge-%j.out
set -euo pipefail

: "${OUT:?set OUT to the output directory of the array job}"
FORCELAB=${FORCELAB:-forcelab}
echo "$(date -u +%FT%TZ) $(hostname): $FORCELAB sweep merge $OUT --out ${MERGE_OUT:-$OUT}"
exec "$FORCELAB" sweep merge "$OUT" --out "${MERGE_OUT:-$OUT}"
