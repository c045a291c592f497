#!/usr/bin/env bash
# Impact substeps (issue 28): `[timing] impact_substeps` (more substeps around each impact of
# the contact links, for `impact_window_s` after each contact onset). One command: builds the
# workspace (release); runs the press, the beam's `rate_tap` and `nominal_sim` without impact
# substeps at 1, 2, 4 and 32 substeps, and at 1 and 2 substeps with 4, 8 and 16 around each
# impact (the default window), then the press at 1 substep with 4 around each impact for five
# windows; one run at a time pinned to one core; prints each figure with its error against the
# case's 32-substep run (BENCHMARKS.md, "Impact substeps"). Not part of CI.
# Env: CPU (the core, default 0).
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" impact_substeps
(cd "$root" && cargo build --release -q --workspace)
for sweep in press_base press press_window rate_tap_base rate_tap nominal_sim_base nominal_sim; do
    pinned_sweep "$here/$sweep.toml" "$out/$sweep"
done
python3 "$here/report.py" "$out"
