"""The Python package's costs (issue 27, item 5), measured side by side in one run:

1. A 6-DOF joint PD with gravity compensation (``controllers/c_joint_pd``'s law) written in
   plain Python against the C plugin, on the DD Arm II holding its pose at 1 kHz: the extra
   wall time per control tick, from the run loop's wall time and from the controller's own
   step times (``controller_step_wall_s``; medians of REPEATS alternating runs of each), and
   whether the two logs are byte-identical (same law, same model services, same arithmetic).
2. ``forcelab.run`` of ``scenes/demo/arm_press.toml`` from Python against ``forcelab run`` (the
   CLI, supervised, a process of its own): each call's whole wall time, medians.
3. ``Result.log`` of a 10-minute 1 kHz run (600,000 rows, the beam rig): the time to have the
   columns as numpy arrays (parsed in Rust), against ``numpy.loadtxt`` of the same file.

    .venv-python/bin/python bench/python/bench.py [--repeats N]

Needs the workspace's release build (``cargo build --release --workspace``) and the package
installed (``bash python/ci.sh`` installs it into .venv-python). Not part of CI.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import forcelab

ROOT = Path(__file__).resolve().parents[2]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release"
OUT = ROOT / "out" / "bench_python"


class PythonJointPd(forcelab.Controller):
    """c_joint_pd.c in Python: tau = kp (q_hold - q) - kd qd + g(q), qd by differencing."""

    def init(self, config):
        self.kp = config["params"]["kp"]
        self.kd = config["params"]["kd"]
        self.period_s = config["control_period_s"]
        self.model = config["model"]
        self.q_hold = None
        self.q_prev = None

    def declare(self):
        return {"channels": [("q_err_0", "rad")]}  # as c_joint_pd.c names it

    def step(self, inputs):
        q = inputs.q
        if self.q_hold is None:
            self.q_hold = list(q)
            self.q_prev = list(q)
        g = self.model.gravity(q)
        tau = [0.0] * len(q)
        for j in range(len(q)):
            qd = (q[j] - self.q_prev[j]) / self.period_s
            tau[j] = self.kp * (self.q_hold[j] - q[j]) - self.kd * qd + g[j]
            self.q_prev[j] = q[j]
        return tau, [self.q_hold[0] - q[0]]


def hold_scene() -> forcelab.Scene:
    """arm_press's arm and block under c_joint_pd at 1 kHz for 2 s, holding its start pose."""
    scene = forcelab.load_scene(ROOT / "scenes" / "demo" / "arm_press.toml")
    scene["controller.plugin"] = "c_joint_pd"
    scene["controller.params"] = {"kp": 200.0, "kd": 20.0}
    scene["timing.control_rate_hz"] = 1000.0
    scene["duration_s"] = 2.0
    return scene


def timed(f):
    start = time.perf_counter()
    value = f()
    return time.perf_counter() - start, value


def controller_overhead(repeats: int) -> None:
    scene = hold_scene()
    c_walls, py_walls, c_steps, py_steps = [], [], [], []
    for _ in range(repeats):
        c = forcelab.run(scene, out=OUT / "hold_c", progress=False)
        p = forcelab.run(scene, out=OUT / "hold_py", controller=PythonJointPd(), progress=False)
        assert c.ok and p.ok, (c.error, p.error)
        c_walls.append(c.summary["wall_time_s"])
        py_walls.append(p.summary["wall_time_s"])
        c_steps.append(c.summary["controller_step_wall_s"]["mean_s"])
        py_steps.append(p.summary["controller_step_wall_s"]["mean_s"])
    ticks = c.summary["control_ticks"]
    same = (OUT / "hold_c" / "log.csv").read_bytes() == (OUT / "hold_py" / "log.csv").read_bytes()
    c_med, py_med = statistics.median(c_walls), statistics.median(py_walls)
    c_step, py_step = statistics.median(c_steps), statistics.median(py_steps)
    print(f"1. joint PD + gravity, {ticks} ticks: run loop C plugin {c_med:.3f} s, Python "
          f"{py_med:.3f} s (medians of {repeats}): {(py_med - c_med) / ticks * 1e6:.1f} us more "
          f"per tick; the controller's step (summary controller_step_wall_s.mean_s) "
          f"{c_step * 1e6:.1f} us (C) and {py_step * 1e6:.1f} us (Python): "
          f"{(py_step - c_step) * 1e6:.1f} us more; logs byte-identical: {same}")


def run_vs_cli(repeats: int) -> None:
    scene = ROOT / "scenes" / "demo" / "arm_press.toml"
    cli = TARGET / "forcelab"
    py_walls, cli_walls = [], []
    for _ in range(repeats):
        wall, result = timed(lambda: forcelab.run(scene, out=OUT / "press_py", progress=False))
        assert result.ok
        py_walls.append(wall)
        wall, done = timed(lambda: subprocess.run(
            [str(cli), "run", str(scene), "--out", str(OUT / "press_cli"), "--quiet"],
            capture_output=True))
        assert done.returncode == 0, done.stderr
        cli_walls.append(wall)
    py_med, cli_med = statistics.median(py_walls), statistics.median(cli_walls)
    same = (OUT / "press_py" / "log.csv").read_bytes() == (OUT / "press_cli" / "log.csv").read_bytes()
    print(f"2. arm_press: forcelab.run {py_med:.3f} s, forcelab run (CLI) {cli_med:.3f} s "
          f"(medians of {repeats}): ratio {py_med / cli_med:.3f}; logs byte-identical: {same}")


def long_log() -> None:
    import numpy as np

    scene = forcelab.load_scene(ROOT / "scenes" / "demo" / "beam_tap.toml")
    scene["duration_s"] = 600.0
    scene["timing.control_rate_hz"] = 1000.0
    result = forcelab.run(scene, out=OUT / "long", progress=False)
    assert result.ok, result.error
    path = OUT / "long" / "log.csv"
    wall, log = timed(lambda: forcelab.read_log(path))
    rows = len(next(iter(log.values())))
    size_mb = path.stat().st_size / 1e6
    wall_np, _ = timed(lambda: np.loadtxt(path, delimiter=",", skiprows=1))
    print(f"3. log.csv of {rows} rows x {len(log)} columns ({size_mb:.0f} MB): as arrays in "
          f"{wall:.2f} s (Rust parse); numpy.loadtxt {wall_np:.2f} s ({wall_np / wall:.1f}x)")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--skip-long", action="store_true", help="leave out the 10-minute log")
    args = parser.parse_args()
    os.environ.setdefault("FORCELAB_PLUGIN_PATH", str(TARGET))
    OUT.mkdir(parents=True, exist_ok=True)
    print(f"forcelab {forcelab.__version__}, Python {sys.version.split()[0]}, {os.cpu_count()} cores")
    controller_overhead(args.repeats)
    run_vs_cli(args.repeats)
    if not args.skip_long:
        long_log()


if __name__ == "__main__":
    main()
