# Sourced first by every bench script (not run on its own): strict mode, the paths they all
# use, and one pinned sweep.
#   source "$(dirname "${BASH_SOURCE[0]}")/../common.sh" NAME
# sets `here` (the script's folder), `root` (the checkout), `out` (out/NAME, made), `cpu`
# (env CPU, default 0: the core runs are pinned to) and `target` (env CARGO_TARGET_DIR,
# default target/).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/out/$1"
cpu="${CPU:-0}"
target="${CARGO_TARGET_DIR:-$root/target}"
mkdir -p "$out"

# pinned_sweep SWEEP_TOML OUT_DIR: `forcelab sweep` one variant at a time on core $cpu, into
# OUT_DIR (its earlier contents removed).
pinned_sweep() {
    rm -rf "${2:?}"
    taskset -c "$cpu" "$target/release/forcelab" sweep "$1" --jobs 1 --out "$2" >/dev/null
}
