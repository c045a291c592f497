#!/usr/bin/env bash
# Installs the Python package `forcelab` (./python) into the virtual environment .venv-python/
# at the repository root: made once with $PYTHON (default python3), then reused; git-ignored by
# its own .gitignore. pip fetches maturin as the build backend; cargo builds into
# $CARGO_TARGET_DIR, else the workspace's target/ (reusing `cargo build --release`'s work).
# Afterwards: `.venv-python/bin/python -c "import forcelab"`, or activate it with
# `source .venv-python/bin/activate`.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$repo/.venv-python"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
[ -f "$venv/.gitignore" ] || printf '*\n' > "$venv/.gitignore"
"$venv/bin/python" -m pip install --quiet numpy
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps "$repo/python"
