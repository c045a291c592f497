"""Each script of examples/python runs to its end."""

import subprocess
import sys

import pytest


@pytest.mark.parametrize(
    "script",
    ["arm_press.py", "python_pd.py", "jic_sweep.py", "tune_force_gain.py", "integral_force.py"],
)
def test_example_runs(repo, tmp_path, script):
    done = subprocess.run([sys.executable, str(repo / "examples" / "python" / script),
                           str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1] == "ok", done.stdout
