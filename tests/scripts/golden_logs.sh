#!/usr/bin/env bash
# The bundled scenes' `log.csv`, byte for byte, against the SHA-256s recorded in
# tests/golden/logs.sha256 (one line per scene: `<sha256>  <scene path>`). A refactoring that
# changes no physics must keep every one:
#
#   tests/scripts/golden_logs.sh check [BINARY]     # exit 1 and list the scenes that differ
#   tests/scripts/golden_logs.sh record [BINARY]    # rewrite the list (after a physics change)
#
# BINARY defaults to target/release/forcelab; it loads the plugins it finds by name
# (target/release beside the scene search). The hashes were recorded on x86_64 Linux: another
# libm may differ in the last bit, so this is a script for a change's author, not a CI test.
set -euo pipefail
mode=${1:?usage: golden_logs.sh check|record [BINARY]}
cd "$(dirname "$0")/../.."
bin=${2:-target/release/forcelab}
list=tests/golden/logs.sha256
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# scenes/demo/fmu_pi_force.toml runs an FMU that an example builds.
[ -e out/fmu/pi_force.fmu ] || cargo run --release -q -p forcelab-tests --example fmu_pi_force >/dev/null
export FORCELAB_PLUGIN_PATH="$PWD/target/release${FORCELAB_PLUGIN_PATH:+:$FORCELAB_PLUGIN_PATH}"
mapfile -t scenes < <(find scenes -name '*.toml' -not -path '*/sweeps/*' | sort)
for scene in "${scenes[@]}"; do
  id=$(echo "$scene" | tr '/.' '__')
  "$bin" run --quiet --out "$work/$id" "$scene" >"$work/$id.stdout" 2>&1 || true
  if [ -e "$work/$id/log.csv" ]; then
    echo "$(sha256sum <"$work/$id/log.csv" | cut -d' ' -f1)  $scene"
  else
    echo "no-log  $scene"
  fi
done >"$work/now.sha256"
case "$mode" in
  record) cp "$work/now.sha256" "$list"; echo "recorded ${#scenes[@]} scenes in $list" ;;
  check)
    if diff <(sort -k2 "$list") <(sort -k2 "$work/now.sha256") >"$work/diff"; then
      echo "all ${#scenes[@]} bundled scenes' log.csv byte-identical to $list"
    else
      echo "log.csv differs from $list:"; grep '^[<>]' "$work/diff"; exit 1
    fi ;;
  *) echo "usage: golden_logs.sh check|record [BINARY]" >&2; exit 2 ;;
esac
