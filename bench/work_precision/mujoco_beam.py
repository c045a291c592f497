#!/usr/bin/env python3
"""Work-precision, the beam rig's impact, MuJoCo side (issue 28, item 5).

Rebuilds `scenes/jic/rate_tap.toml` (Chiu & Lee's beam under a constant rate command, swung
onto the aluminium block) in MuJoCo as faithfully as the two models allow, runs it with
MuJoCo's Euler, RK4 and implicitfast integrators at several physics steps, and measures what
beam.py measures on the forcelab side: the peak contact force, the first-contact time and the
cost. Prints the table and writes `<out_dir>/mujoco_beam.json`, which beam.py overlays on
beam.png.

Usage: mujoco_beam.py SCENE_TOML OUT_DIR [REPEATS] [--steps-per-window N,N,...]
                      [--integrators Euler,RK4,implicitfast]

THE MODEL (shared with mujoco_press.py where the two scenes share a part; source in brackets)
- The beam: the scene's `robot.urdf` (robots/beam_rig/beam_rig.urdf) through
  `mujoco_side.urdf_for_mujoco` (inertias exactly as written, `fusestatic="false"`: `tip` stays
  a body of its own); gravity (0, 0, -9.81) m/s^2 (the beam swings in the horizontal plane).
  No joint damping or friction (the URDF has no <dynamics>). The joint limits (-2 .. 0.6 rad)
  are not reached.
- The strain-gauge section `robot.sensor.joint = "gauge"`: the same 6-axis spring-damper joint
  as the press's sensor (`mujoco_press.add_sensor_joint`: 3 slides, 3 hinges on the tip body,
  the scene's stiffness and damping, rest 0), k_s = 2.8e4 N/m and b_s = 0.83 N s/m in the
  swing direction (the tip's y).
- The block: the scene's `[environment]` (preset "aluminium", its overrides k 2e6 N/m, c 20
  N s/m, m 0.05 kg, the surface point, normal and size) by `mujoco_press.add_environment`.
- Contact: the tip's collision sphere (r 5 mm) only, against forcelab's rigid contact (a
  velocity constraint with a 1e5 Hz regularisation). MuJoCo's is always soft; two settings
  (`--contacts`), each critically damped with solimp d = 0.9999, elliptic cone, friction 0.3:
  "2dt", the stiffest MuJoCo allows at each step (`mujoco_press.STIFF`: time constant 2 dt, as
  the press port): the contact's stiffness then changes with the step; and "0.2ms", the
  stiffest that is the same at every step of the sweep (time constant 2 x the 0.1 ms window,
  valid at the coarsest step): one contact model, converging in the step.
- The rate servo `[actuators.rate_servo]` (engine/devices/src/actuator.rs `RateServo`), ported
  line by line: on its own clock (instants n T_s from t = 0, T_s = 1 / servo_rate_hz) it samples
  the joint rate, i = K_p e + K_i integral(e) + K_d de/dt with e = omega_c - omega (omega_c
  clipped at max_rate_rad_s), i clipped at current_limit_a (no wind-up while clipped), and holds
  tau = K_t N eta i until the next instant. Here one sample per servo period, then
  `mj_step(nstep = steps per period)`.
- The controller: `torque_playback` with `command = "rate"` replaying the scene's table
  (`rate_table.csv`): the port takes a table whose rates are all equal (a constant command;
  anything else is an error), which is the scene's.
- Initial state: `robot.initial_q` (beam_joint -0.25 rad), at rest, gauge and block undeflected.

MEASURED (as forcelab's TruthTracker [engine/metrics/src/truth.rs] defines them, per step of
the scene's physics step, the "window": 0.1 ms here)
- The window: forcelab's per-step contact force is the contact impulse of the step / dt,
  whatever its substeps; the tip's impact on the block is nearly rigid (a momentum exchange
  within a substep), so a per-step force is an impulse over the step and grows as 1 / dt when
  the step shrinks. Both sides are therefore measured on the same 0.1 ms windows: forcelab
  divides the scene's step into substeps, MuJoCo takes `--steps-per-window` steps of
  0.1 ms / n each and its force is averaged over each window (the window's impulse / 0.1 ms).
- peak contact force: the largest window mean of the normal force of the tip-block contact;
  MuJoCo's `mj_contactForce` after each `mj_step`.
- first-contact time: the end of the first window with a positive contact force; the end of
  the first MuJoCo step with one is reported too (`first_contact_step_time_s`).
- cost: wall time per simulated second of the whole loop (the servo in Python once per
  period), best of REPEATS, one thread (run.sh pins it to a core); the per-step figures come
  from a second run stepped one step at a time (not timed).
- error: against MuJoCo's own finest RK4 run (a self-convergence reference, as forcelab's
  errors are against forcelab's finest run); the two references differ by the model
  difference (soft against rigid contact), printed by beam.py.
"""

import argparse
import csv
import json
import math
import sys
import time
import tomllib
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mujoco_press  # noqa: E402  (the shared parts of the port)
import mujoco_side  # noqa: E402  (the shared URDF loader)

# MuJoCo steps per 0.1 ms window (the scene's physics step): 100 us down to 3.125 us, the
# substep counts of forcelab's side (bench/work_precision/beam.toml).
STEPS_PER_WINDOW = [1, 2, 4, 8, 16, 32]
MAX_DEFAULT_DT_S = 1e-4  # engine/scene/src/timing.rs: the default step, <= 0.1 ms
INTEGRATORS = mujoco_side.INTEGRATORS
# engine/devices/src/actuator.rs `RateServoConfig::default`, K_p there derived for 20 Hz on
# the 0.040 kg m^2 beam.
SERVO_DEFAULTS = {"kp_a_s_rad": 0.040 * 2 * math.pi * 20.0 / (0.06 * 30.0 * 0.75),
                  "ki_a_rad": 0.0, "kd_a_s2_rad": 0.0, "servo_rate_hz": 1000.0,
                  "current_limit_a": 3.0, "torque_constant_nm_a": 0.06, "gear_ratio": 30.0,
                  "efficiency": 0.75, "max_rate_rad_s": 3.0}
CLOCK_EPS = 1e-9  # actuator.rs, in periods
JOINT = "beam_joint"


def constant_rate(table_csv):
    """The rate of a `torque_playback` table whose rows all command the same rate, rad/s."""
    with open(table_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    rates = {float(r[JOINT]) for r in rows}
    if len(rates) != 1:
        raise SystemExit(f"{table_csv}: only a constant rate table is ported")
    return rates.pop()


def read_scene(path):
    """The numbers of the scene the port needs (defaults as forcelab's scene reader has them)."""
    path = Path(path).resolve()
    s = tomllib.loads(path.read_text())
    only = mujoco_press.only_keys
    only(s, ["name", "description", "duration_s", "seed", "timing", "robot", "environment",
             "controller", "actuators"], "scene")
    timing = s["timing"]
    only(timing, ["control_rate_hz", "physics_dt_s", "substeps"], "[timing]")
    period = 1.0 / timing["control_rate_hz"]
    robot = s["robot"]
    only(robot, ["urdf", "contact_links", "initial_q", "sensor", "gravity_m_s2"], "[robot]")
    sensor = robot["sensor"]
    only(sensor, ["joint"] + list(mujoco_press.SENSOR_DEFAULTS), "[robot.sensor]")
    sensor = {k: sensor.get(k, v) for k, v in mujoco_press.SENSOR_DEFAULTS.items()}
    only(s["actuators"], ["rate_servo"], "[actuators]")
    servo = s["actuators"]["rate_servo"]
    only(servo, list(SERVO_DEFAULTS), "[actuators.rate_servo]")
    ctl = s["controller"]
    if ctl["plugin"] != "torque_playback" or ctl.get("command") != "rate":
        raise SystemExit("only torque_playback with rate commands is ported")
    only(ctl["params"], ["table_path"], "[controller.params]")
    return {
        "scene": str(path),
        "duration_s": s["duration_s"],
        "window_s": timing.get("physics_dt_s",
                               period / math.ceil(period / MAX_DEFAULT_DT_S - 1e-9)),
        "urdf": str((path.parent / robot["urdf"]).resolve()),
        "contact_links": robot.get("contact_links", []),
        "initial_q": robot.get("initial_q", {}),
        "gravity": robot.get("gravity_m_s2", [0.0, 0.0, -9.81]),
        "sensor_joint": robot["sensor"]["joint"],
        "sensor_stiffness": sensor["stiffness_n_m"] + sensor["stiffness_nm_rad"],
        "sensor_damping": sensor["damping_n_s_m"] + sensor["damping_nm_s_rad"],
        "env": mujoco_press.read_environment(s["environment"]),
        "servo": {k: servo.get(k, v) for k, v in SERVO_DEFAULTS.items()},
        "rate_command": constant_rate(path.parent / ctl["params"]["table_path"]),
    }


SENSOR_CHILD = {"gauge": "tip"}  # the URDF's gauge joint: beam -> tip
# MuJoCo's contact time constant, s, of each contact setting, from (window, dt).
CONTACTS = {
    "2dt": lambda window_s, dt: mujoco_press.STIFF["timeconst_dt"] * dt,
    "0.2ms": lambda window_s, dt: mujoco_press.STIFF["timeconst_dt"] * window_s,
}


def build_model(p, n_per_window, integrator, contact):
    """The rig as an MjModel at `n_per_window` physics steps per window, with the `contact`
    setting of CONTACTS."""
    dt = p["window_s"] / n_per_window
    spec = mujoco.MjSpec.from_string(mujoco_side.urdf_for_mujoco(p["urdf"], fusestatic=False))
    spec.option.gravity = p["gravity"]
    spec.option.timestep = dt
    spec.option.integrator = integrator
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    dmin = mujoco_press.STIFF["dmin"]
    solref = [CONTACTS[contact](p["window_s"], dt), 1.0]
    solimp = [dmin, dmin, 0.001, 0.5, 2.0]
    mujoco_press.add_sensor_joint(spec.body(SENSOR_CHILD[p["sensor_joint"]]),
                                  p["sensor_stiffness"], p["sensor_damping"])
    mujoco_press.add_contact_geoms(spec, p["urdf"], p["contact_links"], p["env"]["friction"],
                                   solref, solimp)
    mujoco_press.add_environment(spec, p["env"], p["gravity"], solref, solimp)
    return spec.compile()


class RateServo:
    """engine/devices/src/actuator.rs `RateServo::sample`, one call per servo instant."""

    def __init__(self, c):
        self.c, self.period = c, 1.0 / c["servo_rate_hz"]
        self.gain = c["torque_constant_nm_a"] * c["gear_ratio"] * c["efficiency"]
        self.integral, self.last_error = 0.0, None

    def sample(self, command, qd):
        c = self.c
        error = float(np.clip(command, -c["max_rate_rad_s"], c["max_rate_rad_s"])) - qd
        derivative = 0.0 if self.last_error is None else (error - self.last_error) / self.period
        self.last_error = error
        integral = self.integral + error * self.period
        raw = c["kp_a_s_rad"] * error + c["ki_a_rad"] * integral + c["kd_a_s2_rad"] * derivative
        limit = c["current_limit_a"]
        if abs(raw) <= limit:
            self.integral = integral
        return self.gain * float(np.clip(raw, -limit, limit))


def simulate(p, m, per_step):
    """One run. per_step: one physics step at a time, the contact force after each; else nstep
    per servo period (timed). Returns (wall s, per-step forces or None, stable, steps)."""
    d = mujoco.MjData(m)
    dof = int(m.joint(JOINT).dofadr[0])
    d.qpos[int(m.joint(JOINT).qposadr[0])] = p["initial_q"].get(JOINT, 0.0)
    servo = RateServo(p["servo"])
    n = round(servo.period / m.opt.timestep)
    periods = round(p["duration_s"] / servo.period)
    tip_geoms = {m.geom(f"contact_{link}").id for link in p["contact_links"]}
    surface = m.geom("surface").id
    buf = np.zeros(6)
    forces = np.zeros(periods * n) if per_step else None
    stable = True
    t0 = time.perf_counter()
    for k in range(periods):
        d.qfrc_applied[dof] = servo.sample(p["rate_command"], float(d.qvel[dof]))
        if per_step:
            for s in range(n):
                mujoco.mj_step(m, d)
                forces[k * n + s] = mujoco_press.contact_force(m, d, tip_geoms, surface, buf)
        else:
            mujoco.mj_step(m, d, nstep=n)
        if not np.all(np.isfinite(d.qvel)) or \
                d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number > 0:
            stable = False
            break
    return time.perf_counter() - t0, forces, stable, periods * n


def measure(p, m, repeats):
    """Peak, first contact (per-step run) and the cost (best of `repeats`)."""
    dt = m.opt.timestep
    _, forces, stable, steps = simulate(p, m, per_step=True)
    per_window = round(p["window_s"] / dt)
    row = {"dt_s": dt, "steps_per_window": per_window, "stable": stable}
    touching = np.nonzero(forces > 0.0)[0] if stable else []
    if not stable or not len(touching):
        row.update(stable=False, peak_contact_force_n=math.nan, first_contact_time_s=math.nan,
                   first_contact_step_time_s=math.nan, wall_s_per_sim_s=math.nan)
        return row
    windows = forces.reshape(-1, per_window).mean(axis=1)
    walls = []
    for _ in range(repeats):
        wall, _, ok, _ = simulate(p, m, per_step=False)
        if not ok:
            raise SystemExit("the timed run went unstable where the measured one did not")
        walls.append(wall)
    row.update(peak_contact_force_n=float(windows.max()),
               first_contact_time_s=float((np.nonzero(windows > 0.0)[0][0] + 1)
                                          * p["window_s"]),
               first_contact_step_time_s=float((touching[0] + 1) * dt),
               wall_s_per_sim_s=min(walls) / (steps * dt))
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("out_dir")
    ap.add_argument("repeats", nargs="?", type=int, default=3)
    ap.add_argument("--steps-per-window", default=",".join(map(str, STEPS_PER_WINDOW)))
    ap.add_argument("--integrators", default=",".join(INTEGRATORS))
    ap.add_argument("--contacts", default=",".join(CONTACTS))
    args = ap.parse_args()
    p = read_scene(args.scene)
    print(f"MuJoCo {mujoco.__version__}; scene {p['scene']}; rate command "
          f"{p['rate_command']} rad/s")
    rows = []
    for contact in args.contacts.split(","):
        for name in args.integrators.split(","):
            for n in map(int, args.steps_per_window.split(",")):
                m = build_model(p, n, INTEGRATORS[name], contact)
                r = dict(measure(p, m, args.repeats), integrator=name, contact=contact)
                rows.append(r)
                print_row(r)
    references = {}
    for contact in args.contacts.split(","):
        stable = [r for r in rows if r["stable"] and r["contact"] == contact]
        ref = min((r for r in stable if r["integrator"] == "RK4"), default=None,
                  key=lambda r: r["dt_s"]) or min(stable, key=lambda r: r["dt_s"])
        for r in (r for r in rows if r["contact"] == contact):
            r["peak_err_n"] = abs(r["peak_contact_force_n"] - ref["peak_contact_force_n"])
            r["contact_time_err_s"] = abs(r["first_contact_time_s"]
                                          - ref["first_contact_time_s"])
        references[contact] = {k: ref[k] for k in ("integrator", "dt_s", "peak_contact_force_n",
                                                   "first_contact_time_s")}
    out = {"mujoco": mujoco.__version__, "scene": p["scene"], "window_s": p["window_s"],
           "references": references, "rows": rows}
    path = Path(args.out_dir) / "mujoco_beam.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


def print_row(r):
    """One measured row, as it comes."""
    print(f"  {r['contact']:6} {r['integrator']:12} {r['dt_s'] * 1e6:8.2f} us: "
          + (f"peak {r['peak_contact_force_n']:.3f} N, contact {r['first_contact_time_s']:.4f} s "
             f"(step: {r['first_contact_step_time_s']:.6f} s), "
             f"{r['wall_s_per_sim_s']:.4f} s/sim s" if r["stable"] else "unstable"), flush=True)


if __name__ == "__main__":
    main()
