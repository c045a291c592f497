#!/usr/bin/env bash
# The figures of the bundled tasks beyond the papers (scenes/tasks/), as scenes/tasks/README.md
# gives them: each task run once with the release binary, then its [task] metrics and its
# contacts table printed from summary.json.
#
#   cargo build --release --workspace && tests/scripts/task_figures.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/tasks}
export FORCELAB_PLUGIN_PATH="$PWD/target/release${FORCELAB_PLUGIN_PATH:+:$FORCELAB_PLUGIN_PATH}"
for scene in scenes/tasks/*.toml; do
  name=$(basename "$scene" .toml)
  target/release/forcelab run --quiet --out "$out/$name" "$scene" >/dev/null
  python3 - "$out/$name/summary.json" "$name" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
task = {k: v for k, v in s.items() if k in {
    "normal_force_rms_error_n", "normal_force_max_error_n", "path_error_rms_m",
    "path_error_max_m", "contact_fraction", "insertion_depth_m", "insertion_time_s",
    "peak_lateral_force_n", "final_lateral_offset_m", "block_final_x_m", "block_final_y_m",
    "block_final_z_m", "block_final_yaw_rad", "block_travel_m", "push_force_mean_n",
    "push_force_peak_n", "edge_time_s", "edge_force_min_n", "edge_force_max_n",
    "edge_force_dip_n", "edge_settle_time_s"}}
fmt = lambda v: "null" if v is None else f"{v:.4g}"
print(f"{sys.argv[2]}: status {s['status']}, {s['real_time_factor']:.2f}x real time")
print("  " + ", ".join(f"{k} {fmt(v)}" for k, v in sorted(task.items())))
for name, c in sorted(s.get("contacts", {}).items()):
    print(f"  contacts.{name}: peak {c['peak_force_n']:.4g} N, first {fmt(c['first_contact_time_s'])} s, losses {c['contact_losses']}")
PY
done
