"""Runs scenes/demo/arm_press.toml from Python, prints its figures and plots its force.

    python examples/python/arm_press.py [OUT_DIR]

The plot (arm_press_force.png in OUT_DIR) needs matplotlib; without it the script only prints.
"""

import sys
from pathlib import Path

import forcelab

REPO = Path(__file__).resolve().parents[2]


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "out" / "arm_press_py"
    scene = forcelab.load_scene(REPO / "scenes" / "demo" / "arm_press.toml")
    result = forcelab.run(scene, out=out)
    print(f"status {result.status}: peak contact force "
          f"{result.summary['peak_contact_force_n']:.2f} N, "
          f"{result.summary['control_ticks']} ticks in {result.summary['wall_time_s']:.2f} s")
    log = result.log
    if not result.ok:
        return 1
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("ok")
        return 0
    fig, ax = plt.subplots()
    ax.plot(log["time_s"], log["force_measured_n"], label="measured")
    ax.plot(log["time_s"], log["true_contact_force_n"], label="true contact")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("force (N)")
    ax.legend()
    fig.savefig(out / "arm_press_force.png")
    print(f"wrote {out / 'arm_press_force.png'}")
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
