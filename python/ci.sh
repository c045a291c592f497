#!/usr/bin/env bash
# Builds and tests the Python package `forcelab`: a virtual environment under .venv-python/ at
# the repository root (made once, then reused; git-ignored by its own .gitignore), ./python
# installed into it (pip fetches maturin as the build backend; cargo builds into
# $CARGO_TARGET_DIR, else the workspace's target/), pytest and numpy, then the tests.
#
# The tests load the plugins and the `forcelab` binary of `cargo build --release --workspace`
# (the tests that need the binary are skipped without it). Extra arguments go to pytest.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$repo/.venv-python"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
[ -f "$venv/.gitignore" ] || printf '*\n' > "$venv/.gitignore"

"$venv/bin/python" -m pip install --quiet pytest numpy
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps "$repo/python"
cd "$repo"
exec "$venv/bin/python" -m pytest "$repo/python/tests" "$@"
