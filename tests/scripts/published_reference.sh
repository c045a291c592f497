#!/usr/bin/env bash
# Regenerates tests/fixtures/published/<robot>/reference.json with Pinocchio (PyPI `pin`, pinned
# below) in a virtual environment of its own under target/venv-pinocchio. Run from anywhere:
#   tests/scripts/published_reference.sh            # every robot
#   tests/scripts/published_reference.sh ur5 panda  # some
# Needs python3 (>= 3.9) with venv and network access to PyPI the first time.
set -euo pipefail
PIN_VERSION=3.9.0
# pin's wheel metadata accepts newer urdfdom / tinyxml2 wheels than the libraries it was linked
# against (it then fails to import: liburdfdom_sensor.so.4.0, libtinyxml2.so.10), so those are
# pinned too.
PINNED=("pin==$PIN_VERSION" "cmeel-urdfdom==4.0.1" "cmeel-tinyxml2==10.0.0" "numpy==2.3.5")
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="$root/target/venv-pinocchio"
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import pinocchio, sys; sys.exit(pinocchio.__version__ != '$PIN_VERSION')" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/python" -m pip install --quiet --upgrade pip
    "$venv/bin/python" -m pip install --quiet "${PINNED[@]}"
fi
exec "$venv/bin/python" "$root/tests/scripts/published_reference.py" "$@"
