"""Integral explicit force control (Volpe & Khosla eq. 2 with feedforward, Fig. 13) written
in Python, run against the bundled `explicit_force` plugin on scenes/volpe/integral_force.toml.

    python examples/python/integral_force.py [OUT_DIR]

The scene runs twice, with its plugin (OUT_DIR/plugin) and with `IntegralForce` below
(OUT_DIR/python), which reproduces the plugin's mode "integral" tick for tick: the approach in
position mode, the hybrid switch to force control (§6.4: on above 2 N, off below 1 N, at 150 Hz),

    f = f_c + K_fi ∫(f_c − f_m) dt − K_v ẋ_m          (eq. 2, with feedforward)

along the force axis, the first-order impedance of eq. 25 on the other five directions, and
τ = Jᵀ w + g(q) (eq. 9). The script prints both final contact forces (mean over the last 0.1 s)
and exits 0 with "ok" when they agree within 2 %.
"""

import math
import sys
from collections import deque
from pathlib import Path

import numpy as np

import forcelab

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "scenes" / "volpe" / "integral_force.toml"
TOLERANCE = 0.02
FINAL_WINDOW_S = 0.1

# The plugin's parameters (controllers/explicit_force/src/config.rs) and their defaults; the
# scene's [controller.params] reaches a Python controller as written, without the defaults.
DEFAULTS = {
    "mode": "integral",
    "force_axis": [0.0, 0.0, -1.0],
    "force_axis_frame": "world",
    "force_n": 10.0,
    "kfp": 0.5,
    "kfi_1_s": 22.5,
    "kfd_s": 0.0,
    "kv_n_s_m": 0.0,
    "feedforward": False,  # the default of mode "integral" (eq. 2 has no f_c term)
    "filter_a_rad_s": 10.0,
    "impact_gain": -0.5,
    "impact_duration_s": 0.15,
    "blend_duration_s": 0.15,
    "kp_pos_n_m": 20000.0,
    "kd_pos_n_s_m": 150.0,
    "kp_rot_nm_rad": 50.0,
    "kd_rot_nm_s_rad": 0.3,
    "approach_velocity_m_s": 0.002,
    "switch_on_n": 2.0,
    "switch_off_n": 1.0,
    "switch_rate_hz": 150.0,
    "bidirectional": True,
    "velocity_window": [5, 5, 5, 3, 3, 3],  # eq. 27's n: 5 for joints 1-3, 3 for the wrist
}

# The plugin's log channels (the paper's legend) with the roles its metrics read.
CHANNELS = [
    ("RefForc", "N", "none"),
    ("MezForc", "N", "axis_force"),
    ("Filter_Forc", "N", "filtered_force"),
    ("Fdot", "N/s", "none"),
    ("MezXVel", "m/s", "axis_velocity"),
    ("MezP", "m", "none"),
    ("SHybrid", "", "regime"),
    ("force_cmd", "N", "none"),
]


def read_params(scene_params):
    """The scene's parameters completed with the plugin's defaults; an unknown name is an
    error, as the plugin's is."""
    unknown = sorted(set(scene_params) - set(DEFAULTS))
    if unknown:
        raise ValueError(f"unknown parameters {unknown}; known: {sorted(DEFAULTS)}")
    p = dict(DEFAULTS, **scene_params)
    if p["mode"] != "integral":
        raise ValueError(f"mode {p['mode']!r}: this controller implements mode 'integral' only")
    if p["force_axis_frame"] != "world":
        raise ValueError("force_axis_frame: this controller implements 'world' only")
    if p["switch_off_n"] > p["switch_on_n"]:
        raise ValueError("switch_off_n must be <= switch_on_n")
    return p


def velocity_windows(value, n_joints):
    """`velocity_window` for `n_joints`: a number for all, or a list extended with its last."""
    values = [value] if isinstance(value, (int, float)) else list(value)
    return [max(1, int(values[min(j, len(values) - 1)])) for j in range(n_joints)]


def switch_ratio(control_rate_hz, switch_rate_hz):
    """Ticks between evaluations of the hybrid switch: the nearest integer, at least 1."""
    r = round(control_rate_hz / switch_rate_hz)
    return r if math.isfinite(r) and r >= 1 else 1


def rotation_vector(r):
    """Axis × angle (rad) of the rotation matrix `r`, as nalgebra's `scaled_axis`: the axis
    from the skew part, the angle from the trace."""
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    norm = np.linalg.norm(axis)
    if norm <= np.finfo(float).eps:
        return np.zeros(3)
    angle = math.acos(max(-1.0, min(1.0, (np.trace(r) - 1.0) / 2.0)))
    return axis / norm * angle


class DifferencingVelocity:
    """Joint velocity by n-cycle differencing, eq. 27: (q(t) − q(t − nT)) / (nT), with the
    samples it has during warm-up and zero at the first."""

    def __init__(self, windows, period_s):
        self.windows = windows
        self.period_s = period_s
        self.history = deque(maxlen=max(windows) + 1)

    def update(self, q):
        """Adds this tick's positions and returns the estimate, rad/s."""
        self.history.append(np.asarray(q, dtype=float))
        qd = np.zeros(len(q))
        for j, n in enumerate(self.windows):
            k = min(n, len(self.history) - 1)
            if k > 0:
                qd[j] = (q[j] - self.history[-1 - k][j]) / (k * self.period_s)
        return qd


class Sensed:
    """The tool pose x_m (eq. 17), Jacobian J (eq. 19), twist ẋ_m = J q̇ (eq. 18) and the
    measured force along the axis at one tick."""

    def __init__(self, position_m, rotation, jacobian, twist, f_m_n):
        self.position_m = position_m
        self.rotation = rotation
        self.jacobian = jacobian
        self.twist = twist
        self.f_m_n = f_m_n


class IntegralForce(forcelab.Controller):
    """Hybrid explicit force control, the `explicit_force` plugin's mode "integral":
    τ = Jᵀ(S a f + (I − S) f_pos) + g(q), S = a aᵀ, with f of eq. 2 along the axis a in force
    control and f_pos the first-order impedance of eq. 25. The measured wrench is in the frame
    of `config["sensor_link"]`, the child link of the scene's `robot.sensor` joint."""

    def declare(self):
        # The plugin's default eq. 27 windows, which the velocity-lag metrics read.
        return {"channels": CHANNELS, "velocity_windows": DEFAULTS["velocity_window"]}

    def init(self, config):
        self.sensor_link = config["sensor_link"]
        p = read_params(config["params"])
        self.p = p
        self.period_s = config["control_period_s"]
        axis = np.asarray(p["force_axis"], dtype=float)
        self.axis = axis / np.linalg.norm(axis)
        self.feedforward = 1.0 if p["feedforward"] else 0.0
        self.every = switch_ratio(1.0 / self.period_s, p["switch_rate_hz"])
        windows = velocity_windows(p["velocity_window"], len(config["joints"]))
        self.velocity = DifferencingVelocity(windows, self.period_s)
        self.hold = None  # the tool pose (position, rotation) measured at tick 0
        self.approach_m = 0.0  # the setpoint's travel along the axis in position mode
        self.in_force = False
        self.integral_n_s = 0.0
        self.last_f_m_n = None
        self.force_world_n = np.zeros(3)  # held while no F/T sample exists

    # -- sensing ---------------------------------------------------------------------------

    def sense(self, inputs):
        """Pose, Jacobian and twist of the tool; f_m = a·(R_s f_sensor), the sensor force
        rotated to the world with the sensor link's pose at the measured q."""
        q, model = inputs.q, inputs.model
        own_qd = self.velocity.update(q)
        qd = own_qd if inputs.qd_est is None else np.asarray(inputs.qd_est)
        pose = model.link_pose(q)
        jacobian = model.jacobian(q)
        if inputs.wrench is not None:
            r_sensor = model.link_pose(q, self.sensor_link)[:3, :3]
            self.force_world_n = r_sensor @ np.asarray(inputs.wrench[:3])
        return Sensed(pose[:3, 3], pose[:3, :3], jacobian, jacobian @ qd,
                      float(self.force_world_n @ self.axis))

    # -- hybrid switch (§6.4) --------------------------------------------------------------

    def base_position_m(self, references):
        """The held tool position, with the `x_m`/`y_m`/`z_m` references where present."""
        position = self.hold[0].copy()
        for i, name in enumerate(("x_m", "y_m", "z_m")):
            if name in references:
                position[i] = references[name]
        return position

    def hybrid(self, tick, sensed, references):
        """§6.4: force control above switch_on_n, back below switch_off_n (bidirectional),
        evaluated every `every` ticks. Entering restarts the integral; leaving resumes the
        approach from where the tool is."""
        if tick % self.every != 0:
            return
        if not self.in_force and sensed.f_m_n > self.p["switch_on_n"]:
            self.in_force = True
            self.integral_n_s = 0.0
        elif self.in_force and self.p["bidirectional"] and sensed.f_m_n < self.p["switch_off_n"]:
            self.in_force = False
            offset = sensed.position_m - self.base_position_m(references)
            self.approach_m = float(offset @ self.axis)

    # -- the laws --------------------------------------------------------------------------

    def impedance_wrench(self, sensed, references):
        """Eq. 25 without the Jacobian: K_p Δx + K_v Δẋ around the held pose moved by the
        approach, Δx = x_c − x_m (orientation error as a rotation vector)."""
        p = self.p
        position_c = self.base_position_m(references) + self.axis * self.approach_m
        velocity_c = np.zeros(3) if self.in_force else self.axis * p["approach_velocity_m_s"]
        error_rot = rotation_vector(self.hold[1] @ sensed.rotation.T)
        force = (p["kp_pos_n_m"] * (position_c - sensed.position_m)
                 + p["kd_pos_n_s_m"] * (velocity_c - sensed.twist[:3]))
        moment = p["kp_rot_nm_rad"] * error_rot - p["kd_rot_nm_s_rad"] * sensed.twist[3:]
        return np.concatenate([force, moment])

    def force_law(self, f_c_n, error_n, xdot_m_s):
        """Eq. 2 with feedforward: f = f_c + K_fi ∫e dt − K_v ẋ_m, the integral by the
        rectangle rule, updated before use."""
        self.integral_n_s += error_n * self.period_s
        return (self.feedforward * f_c_n + self.p["kfi_1_s"] * self.integral_n_s
                - self.p["kv_n_s_m"] * xdot_m_s)

    def wrench(self, sensed, f_c_n, error_n, references):
        """The Cartesian wrench of the tick and the force commanded along the axis: eq. 25
        alone in position mode (its setpoint advancing), eq. 2 on the axis in force mode."""
        w = self.impedance_wrench(sensed, references)
        f_pos = w[:3]
        if not self.in_force:
            self.approach_m += self.p["approach_velocity_m_s"] * self.period_s
            return w, float(f_pos @ self.axis)
        f = self.force_law(f_c_n, error_n, float(sensed.twist[:3] @ self.axis))
        selection = np.outer(self.axis, self.axis)
        w[:3] = (np.eye(3) - selection) @ f_pos + self.axis * f
        return w, f

    # -- the tick --------------------------------------------------------------------------

    def step(self, inputs):
        """One tick, in the plugin's order: sense, hold the tick-0 pose, switch, law, τ."""
        sensed = self.sense(inputs)
        if self.hold is None:
            self.hold = (sensed.position_m, sensed.rotation)
        references = inputs.references
        f_c_n = references.get("force_n", self.p["force_n"])
        self.hybrid(inputs.tick, sensed, references)
        error_n = f_c_n - sensed.f_m_n
        last = sensed.f_m_n if self.last_f_m_n is None else self.last_f_m_n
        self.last_f_m_n = sensed.f_m_n
        w, force_cmd_n = self.wrench(sensed, f_c_n, error_n, references)
        tau = sensed.jacobian.T @ w + inputs.model.gravity(inputs.q)
        channels = [
            f_c_n,
            sensed.f_m_n,
            sensed.f_m_n,  # no filter in mode "integral"
            (sensed.f_m_n - last) / self.period_s,
            float(sensed.twist[:3] @ self.axis),
            float(sensed.position_m @ self.axis),
            1.0 if self.in_force else 0.0,
            force_cmd_n,
        ]
        return tau.tolist(), channels


def final_force_n(result, column):
    """Mean of `column` over the last FINAL_WINDOW_S of the run, N."""
    t = result.log["time_s"]
    last = t >= t[-1] - FINAL_WINDOW_S
    return float(np.mean(result.log[column][last]))


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "out" / "integral_force_py"
    plugin = forcelab.run(SCENE, out=out / "plugin", progress=False)
    python = forcelab.run(SCENE, out=out / "python", controller=IntegralForce(), progress=False)
    for name, r in (("plugin", plugin), ("python", python)):
        if not r.ok:
            print(f"{name} run: status {r.status}: {r.error}")
            sys.exit(1)
    f_plugin = final_force_n(plugin, "true_contact_force_n")
    f_python = final_force_n(python, "true_contact_force_n")
    m_plugin = final_force_n(plugin, "force_measured_n")
    m_python = final_force_n(python, "force_measured_n")
    diff = abs(f_python - f_plugin) / abs(f_plugin)
    step_us = [1e6 * r.summary["controller_step_wall_s"]["mean_s"] for r in (plugin, python)]
    print(f"final contact force: plugin {f_plugin:.4f} N, python {f_python:.4f} N "
          f"(measured {m_plugin:.4f} N, {m_python:.4f} N)")
    print(f"relative difference {diff:.2e}; controller step {step_us[0]:.1f} us (plugin), "
          f"{step_us[1]:.1f} us (python) per tick on average")
    if diff <= TOLERANCE:
        print("ok")
        return
    print(f"the Python controller is {100 * diff:.2f} % off the plugin (> {100 * TOLERANCE:g} %)")
    sys.exit(1)


if __name__ == "__main__":
    main()
