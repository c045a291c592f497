#!/usr/bin/env bash
# The cost of objects the robot never touches (issue 26, item 7): scenes/demo/arm_press.toml
# against the same scene with ten fixed boxes 1.5-2.5 m away from the robot (far10), and with
# ten free steel boxes resting on a fixed floor box there instead (free10: ten bodies and ten
# resting contacts for the solver), written here from arm_press.toml; the three alternating,
# REPEATS runs each, with the release binary of this checkout; prints the medians of
# summary.json's wall_time_s and their ratios to the plain scene, and those of the fastest runs
# (less sensitive to a busy machine).
#
#   cargo build --release --workspace && bench/objects_cost/run.sh
#
# Env: REPEATS (default 9). Not part of CI.
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" objects_cost
repeats="${REPEATS:-9}"
write_case() {  # $1: file, $2: fixed | free
    sed 's#"\.\./\.\./robots/#"'"$root"'/robots/#' "$root/scenes/demo/arm_press.toml" >"$1"
    python3 - "$2" >>"$1" <<'PY'
import math, sys
free = sys.argv[1] == "free"
if free:
    print('\n[[objects]]\nname = "floor"\n[objects.pose]\nposition_m = [0.0, 2.0, -0.05]\n'
          '[objects.geometry]\nshape = "box"\nsize_m = [2.0, 0.5, 0.1]\n[objects.mount]\ntype = "fixed"')
for k in range(10):
    a = 2 * math.pi * k / 10
    r = 1.5 + 0.1 * k
    x, y, z = (-0.9 + 0.2 * k, 2.0, 0.05) if free else (r * math.cos(a), r * math.sin(a), 0.1)
    mount = 'type = "free"' if free else 'type = "fixed"'
    mass = 'density_kg_m3 = 7850.0\n' if free else ''
    print(f'\n[[objects]]\nname = "far{k}"\n{mass}[objects.pose]\nposition_m = [{x:.4f}, {y:.4f}, {z}]\n'
          f'[objects.geometry]\nshape = "box"\nsize_m = [0.1, 0.1, 0.1]\n[objects.mount]\n{mount}')
PY
}
write_case "$out/arm_press_far10.toml" fixed
write_case "$out/arm_press_free10.toml" free
bin="${CARGO_TARGET_DIR:-$root/target}/release"
for _ in $(seq "$repeats"); do
    for side in plain far10 free10; do
        scene="$root/scenes/demo/arm_press.toml"
        [ "$side" = plain ] || scene="$out/arm_press_$side.toml"
        FORCELAB_PLUGIN_PATH="$bin" "$bin/forcelab" run "$scene" --out "$out/run_$side" --quiet >/dev/null
        python3 -c "import json, sys; print(sys.argv[1], json.load(open(sys.argv[2]))['wall_time_s'])" \
            "$side" "$out/run_$side/summary.json"
    done
done | python3 -c "
import statistics, sys
t = {'plain': [], 'far10': [], 'free10': []}
for line in sys.stdin:
    side, s = line.split()
    t[side].append(float(s))
m = {k: statistics.median(v) for k, v in t.items()}
lo = {k: min(v) for k, v in t.items()}
print(f'arm_press (medians of {len(t[\"plain\"])}): plain {m[\"plain\"]:.4f} s; '
      f'10 fixed far objects {m[\"far10\"]:.4f} s, ratio {m[\"far10\"] / m[\"plain\"]:.3f}; '
      f'10 free resting boxes {m[\"free10\"]:.4f} s, ratio {m[\"free10\"] / m[\"plain\"]:.3f}')
print(f'fastest runs: plain {lo[\"plain\"]:.4f} s; far10 ratio {lo[\"far10\"] / lo[\"plain\"]:.3f}; '
      f'free10 ratio {lo[\"free10\"] / lo[\"plain\"]:.3f}')
"
