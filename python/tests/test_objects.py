"""Worlds of objects from Python: a bundled task run with forcelab.run (its per-object columns,
its contacts table and its task figures) and a sweep over an object's keys."""

import numpy as np

import forcelab


def test_a_task_scene_gives_object_columns_and_figures(repo, tmp_path):
    result = forcelab.run(repo / "scenes" / "tasks" / "push_block.toml", out=tmp_path / "run")
    assert result.ok, result.error
    log = result.log
    x = log["true_pose_block_x_m"]
    assert isinstance(x, np.ndarray) and x.dtype == np.float64
    # The block starts 5 mm ahead of the tool and ends against the wall (its face at 0.671 m).
    assert abs(x[0] - 0.601) < 1e-9
    assert abs(x[-1] - 0.651) < 5e-4
    assert abs(result.summary["block_final_x_m"] - 0.651) < 5e-4
    assert sorted(result.summary["contacts"]) == ["block", "table", "wall"]
    assert result.summary["contacts"]["wall"]["peak_force_n"] == 0.0
    assert log["true_in_contact_block"].max() == 1.0


def test_a_sweep_reaches_an_objects_keys(repo, tmp_path):
    sweep = tmp_path / "block.toml"
    base = (repo / "scenes" / "tasks" / "push_block.toml").as_posix()
    sweep.write_text(
        f'base = "{base}"\n\n[[axis]]\nkey = "objects.block.pose.position_m[0]"\n'
        "values = [0.600, 0.601]\n"
    )
    result = forcelab.sweep(sweep, out=tmp_path / "out", jobs=2, progress=False)
    assert result.counts["ok"] == 2, result
    rows = (tmp_path / "out" / "sweep.csv").read_text().splitlines()
    header = rows[0].split(",")
    start = header.index("objects.block.pose.position_m[0]")
    travel = header.index("block_travel_m")
    values = sorted((float(r.split(",")[start]), float(r.split(",")[travel])) for r in rows[1:])
    # Starting 1 mm nearer the tool, the block travels 1 mm farther to the wall.
    assert abs(values[0][0] - 0.600) < 1e-12 and abs(values[1][0] - 0.601) < 1e-12
    assert abs((values[0][1] - values[1][1]) - 0.001) < 2e-4, values
