#!/usr/bin/env bash
# Builds and tests the Python package `forcelab`: python/install.sh (the package into
# .venv-python/ at the repository root), then pytest and what the examples of examples/python
# use (polars, scipy, matplotlib) into the same environment, then the tests.
#
# The tests load the plugins and the `forcelab` binary of `cargo build --release --workspace`
# (the tests that need the binary are skipped without it). Extra arguments go to pytest.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$repo/.venv-python"

bash "$repo/python/install.sh"
"$venv/bin/python" -m pip install --quiet pytest pandas polars scipy matplotlib
cd "$repo"
exec "$venv/bin/python" -m pytest "$repo/python/tests" "$@"
