#!/usr/bin/env bash
# Work-precision benchmark (issue 15, item 1): DD Arm II, 1 s free fall, forcelab vs MuJoCo;
# then the arm press (force after impact), forcelab at 4 steps x 6 substep counts against its
# finest run, and MuJoCo on the same scene against its own finest run; then the beam rig's
# impact (issue 28: scenes/jic/rate_tap.toml, forcelab at 6 substep counts x 2 treatments of
# the velocity-product forces, MuJoCo at 6 steps x 2 contact settings). One command: builds the
# forcelab side (release), creates the benchmark-only venv with mujoco, numpy and matplotlib on
# first use, runs both cases, prints the tables and writes
# out/work_precision/{forcelab.json,results.json,work_precision.png,press.json,press.png,
# mujoco_press.json,beam.json,beam.png,mujoco_beam.json} (the sweeps' variants under
# out/work_precision/{press,beam}/; the MuJoCo sides by mujoco_press.py and mujoco_beam.py).
# Set ONLY=beam to run the beam part alone. Not part of CI.
# Env: REPEATS (best of, default 3), PRESS_REPEATS (rounds of the press sweep, default 2),
# PRESS_CORE (the cores mujoco_press.py and mujoco_beam.py are pinned to, default 1), CPU (the
# core of the beam's forcelab sweeps, default 0), CARGO_TARGET_DIR (default target/).
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" work_precision
out="${OUT_DIR:-$out}"
mkdir -p "$out"
repeats="${REPEATS:-3}"
urdf="$root/robots/dd_arm_ii/dd_arm_ii.urdf"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import mujoco, numpy, matplotlib" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q mujoco numpy matplotlib
fi
(cd "$root" && cargo build --release -q --workspace &&
    cargo build --release -q -p forcelab-plant --example work_precision)
beam() { # the beam rig: 12 whole runs per round, then MuJoCo (about 5 minutes), one core each
    local dirs=()
    for round in $(seq "${PRESS_REPEATS:-2}"); do
        pinned_sweep "$here/beam.toml" "$out/beam/round$round"
        dirs+=("$out/beam/round$round")
    done
    taskset -c "${PRESS_CORE:-$(($(nproc) > 1 ? 1 : 0))}" "$venv/bin/python" \
        "$here/mujoco_beam.py" "$root/scenes/jic/rate_tap.toml" "$out" "$repeats"
    "$venv/bin/python" "$here/beam.py" "$out" "${dirs[@]}"
}
if [ "${ONLY:-}" = beam ]; then
    beam
    exit 0
fi
"$target/release/examples/work_precision" "$urdf" "$out/forcelab.json" "$repeats"
"$venv/bin/python" "$here/mujoco_side.py" "$urdf" "$out/forcelab.json" "$out" "$repeats"
# The arm press: 24 whole runs of scenes/demo/arm_press.toml, one at a time (their wall times
# are the cost), in PRESS_REPEATS rounds (default 2; the best wall time of each variant).
press_dirs=()
for round in $(seq "${PRESS_REPEATS:-2}"); do
    "$target/release/forcelab" sweep "$here/press.toml" --jobs 1 --out "$out/press/round$round"
    press_dirs+=("$out/press/round$round")
done
# forcelab's third setting, the solver's iterations per substep (10 runs, one round).
"$target/release/forcelab" sweep "$here/press_iterations.toml" --jobs 1 --out "$out/press/iterations"
# The press in MuJoCo (mujoco_press.py: the same scene rebuilt, Euler / RK4 / implicitfast at 8
# steps, about 10 minutes), pinned to one core; press.py overlays it on press.png.
taskset -c "${PRESS_CORE:-$(($(nproc) > 1 ? 1 : 0))}" "$venv/bin/python" "$here/mujoco_press.py" \
    "$root/scenes/demo/arm_press.toml" "$out" "$repeats" --contact-check
"$venv/bin/python" "$here/press.py" "$out" "${press_dirs[@]}" --iterations "$out/press/iterations"
beam
