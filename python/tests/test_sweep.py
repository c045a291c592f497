"""forcelab.sweep: a sweep file's variants, each in its own `python -m forcelab run` process,
with the outputs `forcelab sweep` writes; and `python -m forcelab run`."""

import subprocess
import sys

import numpy as np
import pytest

import forcelab

BASE = """name = "py_sweep_base"
duration_s = 0.1
seed = 2

[timing]
control_rate_hz = 1000.0

[robot]
urdf = "{urdf}"
contact_links = ["tip"]

[robot.initial_q]
beam_joint = -0.2

[environment]
preset = "aluminium"
stiffness_n_m = 2.0e6
surface_point_m = [0.4, 0.0, 0.0]
surface_normal = [0.0, -1.0, 0.0]

[controller]
plugin = "test_faults"

[controller.params]
mode = "ok"
"""

SWEEP = """base = "base.toml"
combine = "zip"

[[axis]]
key = "controller.params.mode"
values = ["ok", "ok", "segfault", "error", "ok", "bogus"]

[[axis]]
key = "environment.stiffness_n_m"
values = [2.0e6, 1.0e6, 2.0e6, 2.0e6, -1.0, 2.0e6]
"""

EXPECTED = {
    "mode-ok__stiffness_n_m-2000000": "ok",
    "mode-ok__stiffness_n_m-1000000": "ok",
    "mode-segfault__stiffness_n_m-2000000": "crashed",
    "mode-error__stiffness_n_m-2000000": "error",
    "mode-ok__stiffness_n_m--1": "invalid",
    "mode-bogus__stiffness_n_m-2000000": "invalid",
}


@pytest.fixture
def sweep_file(repo, tmp_path):
    """The six-variant sweep of the beam rig under test_faults, in tmp_path."""
    urdf = repo / "robots" / "beam_rig" / "beam_rig.urdf"
    (tmp_path / "base.toml").write_text(BASE.format(urdf=urdf))
    path = tmp_path / "faults.toml"
    path.write_text(SWEEP)
    return path


def test_a_sweep_runs_every_variant_in_its_own_process(sweep_file, tmp_path):
    seen = []
    result = forcelab.sweep(sweep_file, jobs=2, out=tmp_path / "out", progress=lambda d, t: seen.append((d, t)))
    assert isinstance(result, forcelab.SweepResult)
    for name in ["sweep.csv", "sweep.parquet", "sweep.json"]:
        assert (result.out_dir / name).is_file(), name
    table = result.table
    statuses = dict(zip(table["id"], table["status"]))
    assert statuses == EXPECTED
    counts = result.counts
    assert (counts["variants"], counts["ok"], counts["invalid"], counts["failed"]) == (6, 2, 2, 2)
    assert not result.ok
    # Numeric columns arrive as float arrays; the two ok runs went to the end.
    assert table["environment.stiffness_n_m"].dtype == np.float64
    ok = table["status"] == "ok"
    np.testing.assert_allclose(table["sim_time_s"][ok], 0.1)
    assert np.all(table["control_ticks"][ok] == 100)
    # The crash ended only its variant, whose outputs the sweep made whole: a summary naming
    # the signal and the last row, every row of log.csv whole (the plugin crashes at tick 100
    # of test_faults' default at_tick).
    runs = result.runs
    crashed = runs["mode-segfault__stiffness_n_m-2000000"]
    assert crashed.status == "crashed"
    assert "SIGSEGV" in crashed.error and "the last row of log.csv" in crashed.error
    assert crashed.summary["control_ticks"] == len(crashed.log["time_s"])
    assert runs["mode-ok__stiffness_n_m-2000000"].ok
    # Five ran (the negative stiffness is refused before it runs), each reported.
    assert seen == [(k, 5) for k in range(1, 6)]


def test_a_sweeps_rows_match_the_cli(sweep_file, tmp_path, cli):
    py = forcelab.sweep(sweep_file, jobs=2, out=tmp_path / "py", progress=False)
    subprocess.run([str(cli), "sweep", str(sweep_file), "--out", str(tmp_path / "cli"), "--quiet"],
                   check=False, capture_output=True)
    cli_result = forcelab.SweepResult(tmp_path / "cli")
    assert list(py.table) == list(cli_result.table)
    assert list(py.table["status"]) == list(cli_result.table["status"])
    for vid in ["mode-ok__stiffness_n_m-2000000", "mode-ok__stiffness_n_m-1000000"]:
        a = (py.out_dir / "runs" / vid / "log.csv").read_bytes()
        b = (cli_result.out_dir / "runs" / vid / "log.csv").read_bytes()
        assert a == b, vid


def test_resume_skips_complete_variants(sweep_file, tmp_path):
    out = tmp_path / "out"
    forcelab.sweep(sweep_file, jobs=2, out=out, progress=False)
    seen = []
    again = forcelab.sweep(sweep_file, jobs=2, out=out, resume=True, progress=lambda d, t: seen.append(d))
    assert dict(zip(again.table["id"], again.table["status"])) == EXPECTED
    # The two ok runs and the error are complete; the crash (no complete outputs) re-runs.
    assert len(seen) < 5


def test_a_sweep_file_that_cannot_be_used_is_a_scene_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "nope.toml"\n[[axis]]\nkey = "duration_s"\nvalues = [1.0]\n')
    with pytest.raises(forcelab.SceneError, match="nope.toml"):
        forcelab.sweep(bad, progress=False)
    with pytest.raises(TypeError):
        forcelab.sweep(3)  # type: ignore[arg-type]


def test_python_m_forcelab_run_exits_with_the_run_status(beam_tap, tmp_path):
    ok = subprocess.run([sys.executable, "-m", "forcelab", "run", str(beam_tap), "--out",
                         str(tmp_path / "ok"), "--quiet"], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert forcelab.Result(tmp_path / "ok").ok
    missing = subprocess.run([sys.executable, "-m", "forcelab", "run", str(tmp_path / "none.toml"),
                              "--quiet"], capture_output=True, text=True)
    assert missing.returncode == 2
    assert "none.toml" in missing.stderr
