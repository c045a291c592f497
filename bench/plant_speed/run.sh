#!/usr/bin/env bash
# Plant speed, side by side (issue 15, item 3): physics steps per second of whole scene runs
# on this checkout and on a base revision built in the same run, one core each, best of
# REPEATS, the two binaries alternating; then how far the physical results moved.
#
#   bench/plant_speed/run.sh [BASE_REV]     # default BASE_REV: 5758934 (main before issue 15's patch)
#
# The base revision is checked out with `git worktree` under out/plant_speed/base-src and
# built there with the plugins the cases load (its own target dir, out/plant_speed/base-target:
# the first run takes minutes; seed it with `cp -a target out/plant_speed/base-target` to save
# most of that).
# Env: REPEATS (default 3), CPU (the core to pin each run to with taskset, default 0).
# Writes out/plant_speed/results.json and prints the table. Not part of CI.
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" plant_speed
base_rev="${1:-5758934}"
repeats="${REPEATS:-3}"

base_src="$out/base-src"
if [ ! -d "$base_src" ]; then
    git -C "$root" worktree add --detach "$base_src" "$base_rev" >/dev/null
fi
git -C "$base_src" checkout -q --detach "$base_rev"
(cd "$base_src" && CARGO_TARGET_DIR="$out/base-target" cargo build --release -q -p forcelab -p joint_pd -p jic)
(cd "$root" && cargo build --release -q -p forcelab -p joint_pd -p jic)
new_bin="$target/release/forcelab"
base_bin="$out/base-target/release/forcelab"

# case name, scene path (relative to the checkout root: both trees run their own copy of the
# scene, so a scene key added since the base revision is not used here).
cases=(
    "arm_press scenes/demo/arm_press.toml"
    "free_motion bench/plant_speed/free_motion.toml"
    "beam_nominal scenes/jic/nominal_sim.toml"
)

run_case() { # side scene_path out_dir
    local bin="$1" scene="$2" dir="$3"
    FORCELAB_IN_PROCESS=1 taskset -c "$cpu" "$bin" run "$scene" --out "$dir" >/dev/null
}

for entry in "${cases[@]}"; do
    read -r name scene <<<"$entry"
    for side in base new; do rm -rf "$out/$name.$side"; done
    for ((i = 0; i < repeats; i++)); do
        # Both sides run the scene of this checkout (bench/plant_speed/free_motion.toml does
        # not exist at the base revision), each with its own plugins next to its binary.
        run_case "$base_bin" "$root/$scene" "$out/$name.base.$i"
        run_case "$new_bin" "$root/$scene" "$out/$name.new.$i"
    done
done

python3 "$here/report.py" "$out" "$repeats" "$base_rev" "${cases[@]%% *}"
