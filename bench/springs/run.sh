#!/usr/bin/env bash
# Springs (issue 28, item 2): the press and the beam at 1–32 substeps, with the compliant
# joints' springs "auto" (explicit where the substep resolves them, the default) and
# "implicit" (Rapier's treatment), each against the run at 32 substeps with "auto". One
# command: builds the workspace (release), runs the three sweeps one run at a time (their wall
# times are the cost) pinned to one core, prints the tables (BENCHMARKS.md, "Springs") and
# writes out/springs/<case>/ (the sweeps) and out/springs/results.json. Not part of CI.
# Env: CPU (the core, default 0).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/out/springs"
cpu="${CPU:-0}"
(cd "$root" && cargo build --release -q --workspace)
bin="${CARGO_TARGET_DIR:-$root/target}/release/forcelab"
for case in press rate_tap nominal_sim; do
    rm -rf "$out/$case"
    taskset -c "$cpu" "$bin" sweep "$here/$case.toml" --jobs 1 --out "$out/$case" >/dev/null
done
python3 "$here/report.py" "$out"
