#!/usr/bin/env bash
# Springs (issue 28, item 2): the press and the beam at 1–32 substeps, with the compliant
# joints' springs "auto" (explicit where the substep resolves them, the default) and
# "implicit" (Rapier's treatment), each against the run at 32 substeps with "auto". One
# command: builds the workspace (release), runs the three sweeps one run at a time (their wall
# times are the cost) pinned to one core, prints the tables (BENCHMARKS.md, "Springs") and
# writes out/springs/<case>/ (the sweeps) and out/springs/results.json. Not part of CI.
# Env: CPU (the core, default 0).
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" springs
(cd "$root" && cargo build --release -q --workspace)
for case in press rate_tap nominal_sim; do
    pinned_sweep "$here/$case.toml" "$out/$case"
done
python3 "$here/report.py" "$out"
