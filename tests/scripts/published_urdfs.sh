#!/usr/bin/env bash
# Loads every URDF of example-robot-data (PyPI `example-robot-data`, pinned below) with the
# scene defaults: a scene per URDF (robot.urdf, package_paths, joint_pd at zero gains) checked
# by `forcelab check`. Prints each refusal with its message and the count that load.
#   tests/scripts/published_urdfs.sh          # needs `cargo build --release --workspace`
# Downloads the wheel (about 100 MB) into target/example-robot-data the first time. Not CI.
set -euo pipefail
VERSION=6.0.0
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
release="${CARGO_TARGET_DIR:-$root/target}/release"
work="$root/target/example-robot-data"
share="$work/cmeel.prefix/share"
if [ ! -d "$share" ]; then
    mkdir -p "$work"
    python3 -m pip download --quiet --no-deps "example-robot-data==$VERSION" -d "$work"
    (cd "$work" && python3 -m zipfile -e example_robot_data-"$VERSION"-*.whl .)
fi
scenes="$work/scenes"
mkdir -p "$scenes"
ok=0
n=0
while IFS= read -r urdf; do
    n=$((n + 1))
    scene="$scenes/$(basename "$urdf" .urdf).toml"
    printf 'name = "published"\nduration_s = 0.01\n[timing]\ncontrol_rate_hz = 1000.0\n[robot]\nurdf = "%s"\npackage_paths = ["%s"]\n[controller]\nplugin = "joint_pd"\n[controller.params]\nkp_nm_rad = 0.0\nkd_nm_s_rad = 0.0\ngravity_compensation = false\n' \
        "$urdf" "$share" > "$scene"
    if out=$(FORCELAB_PLUGIN_PATH="$release" "$release/forcelab" check "$scene" 2>&1); then
        ok=$((ok + 1))
    else
        echo "refused ${urdf#"$share"/}: $(grep -m1 -i error <<< "$out" | cut -c1-240)"
    fi
done < <(find "$share" -name '*.urdf' | sort)
echo "$ok of $n load with the defaults"
