"""A joint PD controller written in Python drives the Chiu & Lee beam of
scenes/demo/beam_tap.toml, first for a whole run, then tick by tick with a reference change.

    python examples/python/python_pd.py [OUT_DIR]
"""

import sys
from pathlib import Path

import forcelab

REPO = Path(__file__).resolve().parents[2]


class JointPd(forcelab.Controller):
    """tau = kp (ref - q) - kd qd, the velocity by differencing; logs its error."""

    def declare(self):
        return {"channels": [("error", "rad")]}

    def init(self, config):
        self.kp = config["params"]["kp_nm_rad"]
        self.kd = config["params"]["kd_nm_s_rad"]
        self.period_s = config["control_period_s"]
        self.last_q = None

    def step(self, inputs):
        q = inputs.q[0]
        error = inputs.references["q_beam_joint"] - q
        qd = 0.0 if self.last_q is None else (q - self.last_q) / self.period_s
        self.last_q = q
        return [self.kp * error - self.kd * qd], [error]


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "out" / "python_pd"
    scene = REPO / "scenes" / "demo" / "beam_tap.toml"
    result = forcelab.run(scene, out=out / "whole", controller=JointPd())
    print(f"whole run: {result.status}, peak force {result.summary['peak_contact_force_n']:.2f} N")

    sim = forcelab.Simulation(scene, out=out / "stepped", controller=JointPd())
    sim.run_until(1.5)
    print(f"t = {sim.time_s:.3f} s: contact force {sim.channels['true_contact_force_n']:.2f} N")
    sim.set_reference("q_beam_joint", -0.5)
    sim.run_until(2.0)
    released_n = sim.channels["true_contact_force_n"]
    print(f"t = {sim.time_s:.3f} s: contact force {released_n:.2f} N")
    stepped = sim.finish()
    print(f"stepped run: {stepped.status}")
    # The beam pressed the block, then let go once its reference went back.
    pressed = result.summary["peak_contact_force_n"] > 1.0
    if result.ok and stepped.ok and pressed and released_n == 0.0:
        print("ok")
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main())
