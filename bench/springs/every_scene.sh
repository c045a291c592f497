#!/usr/bin/env bash
# Every bundled scene (scenes/**/*.toml but the sweeps) with [timing] springs = "implicit"
# (before issue 28), "auto" (now) and "auto" at 32 substeps (the reference): their summary
# figures side by side (BENCHMARKS.md, "Springs"). Writes out/springs/every_scene/<scene>.<variant>/
# and prints the table. Needs the release build (cargo build --release --workspace) and the
# FMU of scenes/demo/fmu_pi_force.toml (tests/scripts/golden_logs.sh builds it). Not part of CI.
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" springs/every_scene
bin="$target/release/forcelab"
export FORCELAB_PLUGIN_PATH="$target/release"
cd "$root"
mapfile -t scenes < <(find scenes -name '*.toml' -not -path '*/sweeps/*' | sort)
run() { # scene variant timing-lines (';'-separated)
    local scene=$1 variant=$2 lines=$3 id
    id=$(echo "$scene" | tr '/.' '__')
    # The variant beside its scene, so that the scene's relative paths still resolve.
    local tmp
    tmp="$(dirname "$scene")/.springs_${variant}_$(basename "$scene")"
    awk -v lines="$lines" '{print} /^\[timing\]/{n=split(lines,a,";"); for(i=1;i<=n;i++) print a[i]}' \
        "$scene" >"$tmp"
    "$bin" run --quiet --out "$out/$id.$variant" "$tmp" >"$out/$id.$variant.stdout" 2>&1 || true
    rm -f "$tmp"
}
for scene in "${scenes[@]}"; do
    run "$scene" implicit 'springs = "implicit"'
    run "$scene" auto 'springs = "auto"'
    run "$scene" ref 'springs = "auto";substeps = 32'
done
python3 "$here/every_scene.py" "$out"
