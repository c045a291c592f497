#!/usr/bin/env bash
# Second-order free motion (issue 28, item 4): `[timing] coriolis = "midpoint"` (Störmer–Verlet,
# the default) against "explicit" (semi-implicit Euler, the default before). One command:
# builds the workspace and forcelab-plant's work_precision example (release); runs the 1 s
# free fall of the DD Arm II at five steps and 1/2/4/8 substeps against its RK4 reference
# (the forcelab side of bench/work_precision, printed to stderr and written to
# out/second_order/free_fall.json); then the press and the beam at 1–32 substeps with both
# treatments, one run at a time pinned to one core, each against its 32-substep "midpoint"
# run (BENCHMARKS.md, "Second-order free motion"). Not part of CI.
# Env: CPU (the core, default 0), REPEATS (free fall: best of, default 3).
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" second_order
(cd "$root" && cargo build --release -q --workspace &&
    cargo build --release -q -p forcelab-plant --example work_precision)
taskset -c "$cpu" "$target/release/examples/work_precision" \
    "$root/robots/dd_arm_ii/dd_arm_ii.urdf" "$out/free_fall.json" "${REPEATS:-3}"
for case in press rate_tap nominal_sim; do
    pinned_sweep "$here/$case.toml" "$out/$case"
done
python3 "$root/bench/springs/report.py" "$out" timing.coriolis midpoint
