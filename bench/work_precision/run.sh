#!/usr/bin/env bash
# Work-precision benchmark (issue 15, item 1): DD Arm II, 1 s free fall, forcelab vs MuJoCo.
# One command: builds the forcelab side (release), creates the benchmark-only venv with
# mujoco, numpy and matplotlib on first use, runs both sides, prints the table and writes
# out/work_precision/{forcelab.json,results.json,work_precision.png}. Not part of CI.
# Env: REPEATS (best of, default 3), CARGO_TARGET_DIR (default target/).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${OUT_DIR:-$root/out/work_precision}"
repeats="${REPEATS:-3}"
target="${CARGO_TARGET_DIR:-$root/target}"
urdf="$root/robots/dd_arm_ii/dd_arm_ii.urdf"
mkdir -p "$out"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import mujoco, numpy, matplotlib" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q mujoco numpy matplotlib
fi
(cd "$root" && cargo build --release -q -p forcelab-plant --example work_precision)
"$target/release/examples/work_precision" "$urdf" "$out/forcelab.json" "$repeats"
"$venv/bin/python" "$here/mujoco_side.py" "$urdf" "$out/forcelab.json" "$out" "$repeats"
