#!/usr/bin/env bash
# The cost of keeping every finished tick (issue 25, item 2): the run loop's wall time
# (summary.json's wall_time_s) of this checkout against a base revision built in the same run,
# the two binaries alternating, REPEATS runs each; prints the medians and their ratio.
#
#   bench/log_cost/run.sh [BASE_REV]     # default BASE_REV: d987ed1 (the log flushed every 0.25 s)
#
# Cases: scenes/demo/arm_press.toml (300 Hz, 34 physics steps per tick) and
# bench/log_cost/beam_10k.toml (the beam rig at 10 kHz, one physics step per tick).
# The base is checked out with `git worktree` under out/log_cost/base-src and built with its own
# target dir (out/log_cost/base-target; seed it with `cp -a target out/log_cost/base-target`).
# Env: REPEATS (default 9). Not part of CI.
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" log_cost
base_rev="${1:-d987ed1}"
repeats="${REPEATS:-9}"
base_src="$out/base-src"
if [ ! -d "$base_src" ]; then
    git -C "$root" worktree add --detach "$base_src" "$base_rev" >/dev/null
fi
git -C "$base_src" checkout -q --detach "$base_rev"
(cd "$base_src" && CARGO_TARGET_DIR="$out/base-target" cargo build --release -q -p forcelab -p joint_pd)
(cd "$root" && cargo build --release -q -p forcelab -p joint_pd)
new_dir="$target/release"
base_dir="$out/base-target/release"

for case in scenes/demo/arm_press.toml bench/log_cost/beam_10k.toml; do
    for _ in $(seq "$repeats"); do
        for side in base new; do
            dir="$new_dir"
            [ "$side" = base ] && dir="$base_dir"
            run="$out/run_$side"
            FORCELAB_PLUGIN_PATH="$dir" "$dir/forcelab" run "$root/$case" --out "$run" --quiet >/dev/null
            python3 -c "import json, sys; print(sys.argv[1], json.load(open(sys.argv[2]))['wall_time_s'])" \
                "$side" "$run/summary.json"
        done
    done | python3 -c "
import statistics, sys
t = {'base': [], 'new': []}
for line in sys.stdin:
    side, s = line.split()
    t[side].append(float(s))
b, n = statistics.median(t['base']), statistics.median(t['new'])
print(f'{sys.argv[1]}: base {b:.4f} s, new {n:.4f} s (medians of {len(t[\"new\"])}), new/base {n / b:.3f}')
" "$case"
done
