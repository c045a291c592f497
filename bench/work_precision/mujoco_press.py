#!/usr/bin/env python3
"""Work-precision, the arm press, MuJoCo side (issue 15, item 1).

Rebuilds `scenes/demo/arm_press.toml` in MuJoCo as faithfully as the two models allow, runs
it with MuJoCo's Euler, RK4 and implicitfast integrators at several physics steps, and
measures what press.py measures on the forcelab side: the held force, the peak contact force,
the first-contact time and the cost. Prints the table and writes `<out_dir>/<json name>`
(default `mujoco_press.json`), which press.py overlays on press.png.

Usage: mujoco_press.py SCENE_TOML OUT_DIR [REPEATS] [--json NAME] [--steps-per-tick N,N,...]
                       [--integrators Euler,RK4,implicitfast] [--contact-check]

  SCENE_TOML  scenes/demo/arm_press.toml, or a copy of it (bench/work_precision/run.sh passes
              the original). The scene keys read are listed below; any other key of the
              sections the port relies on is an error, so that a changed scene is not silently
              rebuilt wrong.
  REPEATS     best of, for the cost (default 3).
  --contact-check  also run RK4 at 136 steps per tick (24.51 us) with the contact (and the
              joint friction) made softer, to show how much the held force depends on them.

THE MODEL, item by item (source of each number in brackets)
- The arm: the scene's `robot.urdf` (robots/dd_arm_ii/dd_arm_ii.urdf), compiled by MuJoCo's
  URDF parser through `mujoco_side.urdf_for_mujoco` (visuals, collisions, materials dropped;
  inertias exactly as written, `balanceinertia="false"`, `inertiafromgeom="false"`), here with
  `fusestatic="false"` so that `ft_sensor`, `end_effector` and `tcp` stay bodies of their own
  (welded: the same rigid bodies as forcelab's merged ones [engine/plant/src/assembly.rs]).
  Joint limits kept as in the URDF (forcelab's Rapier joints have them too [plant.rs
  `axis_joint`]; none is reached). Base fixed to the world, gravity (0, 0, -9.81) m/s^2
  [scene `robot.gravity_m_s2`, default in engine/scene/src/sections.rs].
- Joint dynamics (`robot.joint_dynamics = true`): the URDF <dynamics damping friction> of j1..j6
  become MuJoCo `dof_damping` (viscous, N m s/rad) and `dof_frictionloss` (Coulomb, N m), times
  `[actuators] damping_scale` / `friction_scale` (default 1) exactly as forcelab applies them
  [engine/plant/src/plant/build.rs `set_initial_state`: `damping = joint.damping * damping_scale`,
  `frictions = joint.friction * friction_scale`; engine/scene/src/realism.rs]. With
  `joint_dynamics = false` both are zero. Armature 0 (the URDF folds the rotors into the links).
- The 6-axis sensor joint `robot.sensor.joint = "tool_mount"`: forcelab turns that fixed joint
  into a 6-DOF joint (3 translations, then a 3-DOF rotation, in the joint frame = the child
  link's frame at zero deflection: Rapier `local_frame1` = the URDF origin, `local_frame2` =
  identity [plant.rs `free_joint`]) with a spring (rest 0) and a damper on every axis
  [plant.rs `set_initial_state`]. Stiffness and damping: the scene's `robot.sensor` keys, else
  the defaults of engine/scene/src/model.rs `SensorSpec`: 1.8e7, 9.1e6, 9.1e6 N/m,
  1.6e4, 1.1e4, 1.1e4 N m/rad, 130, 90, 90 N s/m, 0.05, 0.075, 0.075 N m s/rad. Here: slide x,
  y, z then hinge x, y, z joints on the `end_effector` body, with `stiffness`, `springref` 0 and
  `damping`. Rapier's rotation coordinates are the integrated angular velocity of a ball joint
  and MuJoCo's are three sequential hinges: the same to first order in the deflection
  (< 1e-3 rad here), where the spring law is linear anyway. Starts undeflected and at rest,
  without gravity preload (forcelab: zero coordinates, zero velocities [plant.rs]).
- The environment, preset "aluminium": k 5e6 N/m, c 100 N s/m, m 0.1 kg
  [engine/scene/src/model.rs `Preset::material`], friction 0.3 [sections.rs
  `read_environment`, the default; the scene sets none], `d0_m` 0, the scene's
  `surface_point_m`, `surface_normal`, `size_m`. As in forcelab [plant.rs
  `insert_environment`, environment.rs]: a body with the preset's mass (inertia 1e-6 kg m^2,
  as in plant.rs) on a slide joint along the normal from a fixed anchor on the surface, its
  box (`size_m`) behind the surface, the spring's rest `m g / k` so that the surface rests
  exactly at its place under its weight [environment.rs `spring_rest_m`], damping c.
- Contact: only the contact links' collision geometry (`robot.contact_links`, here the
  `end_effector` sphere, r 0.012 at 0.029 m along its x, read from the URDF) touches the block
  (contype/conaffinity); the arm's other geometry is not built at all. forcelab makes the
  contact rigid (Rapier contact natural frequency 1e5 Hz, allowed penetration 1e-6 m
  [plant.rs `CONTACT_NATURAL_FREQUENCY_HZ`, `configure_integration`]), so all compliance is in
  the sensor and environment joints. MuJoCo's contact is always soft; it is made as stiff as
  MuJoCo allows: solref (2 dt, 1), MuJoCo's smallest time constant (critically damped), and
  solimp d = 0.9999 (constant over the width), elliptic friction cone, condim 3 (Coulomb
  sliding friction 0.3 in the tangent plane, like Rapier's), restitution none. `--contact-check`
  shows the held force's sensitivity to these (solref 4 dt, solimp 0.99).
- Joint friction softness: Rapier's joint friction is a velocity constraint (target velocity
  0) with the impulse bound friction * dt and the joint's (tiny) regularisation [vendored
  rapier unit_multibody_joint.rs `unit_joint_friction_constraint`]: it sticks. MuJoCo's
  frictionloss is a soft constraint; it is made as hard as MuJoCo allows, like the contact
  (dof solref (2 dt, 1), solimp d = 0.9999). MuJoCo's defaults (solref 0.02 s, solimp
  0.9-0.95) let a joint creep under a load below its friction; `--contact-check` includes a
  run with them.
- The controller: the scene's `controller.plugin = "joint_pd"` (controllers/joint_pd/src/lib.rs)
  at `timing.control_rate_hz` 300, its command held (zero-order hold) over the physics steps
  of the period; tick k at t = k T measures, then the steps of [kT, (k+1)T) follow
  [engine/runtime/src/run.rs]. Per joint tau = Kp (q_ref - q) - Kd qd_est + g(q) with the
  scene's `kp_nm_rad`, `kd_nm_s_rad`. qd_est: eq. 27 of Volpe & Khosla as the SDK computes it
  [controllers/sdk/src/velocity.rs `DifferencingVelocity`]: (q_k - q_{k-n}) / (n T) with
  n = min(velocity_window_j, number of earlier samples), 0 at the first tick. g(q): the
  gravity torques of the controller's nominal model, the whole URDF as one rigid arm (the tool
  beyond the sensor included, the sensor joint fixed; no `[model_error]`) by RNEA
  [engine/host/src/model_services.rs, nominal.rs; engine/model/src/dynamics.rs
  `gravity_torques`]; here MuJoCo's RNEA on `mujoco_side.load_model` (the free-fall model,
  whose q'' matches forcelab-model's to 5e-12 rad/s^2). References: the scene's
  `[references.q_<joint>]` profiles (ramp: `from` up to `start_s`, linear, `to` from `end_s`
  [engine/scene/src/profile.rs]); a joint without one holds the position measured at tick 0
  [joint_pd `hold`]. Commands clipped at the URDF effort limits (the ideal amplifier
  [engine/runtime/src/actuation.rs, engine/devices/src/actuator.rs], no lag, no ripple, no
  latency: the scene has no `[actuators]` amplifier or latency keys). The controller measures
  the exact joint angles (the scene has no `[sensors.resolvers]`: no quantisation, no noise;
  `seed` is unused in this scene) [engine/runtime/src/sensing.rs].
- Initial state: the scene's `robot.initial_q` (j2 0.35, j3 -1.92, others 0), at rest.

MEASURED (as press.py defines them)
- held force: the mean ground-truth normal contact force at the control ticks with
  t >= press.HOLD_FROM_S (2.0 s) of the 2.5 s run, each the force of the physics step that ends
  at that tick (forcelab's `true_contact_force_n` of the tick's log row: the contact after the
  previous step [run.rs `record`]). MuJoCo's contact force is `mj_contactForce`'s normal
  component of the tool-block contacts of the step (forcelab: the contact impulse / dt).
- peak contact force, first-contact time: per physics step (forcelab's TruthTracker
  [engine/metrics/src/truth.rs]), the time at the end of the first step with a positive force.
- cost: wall time per simulated second of the whole loop (the Python controller at 300 Hz and
  `mj_step(m, d, nstep=steps_per_tick)`), best of REPEATS, one thread (run.sh pins it to a
  core). The per-step measurements come from a second, identical run stepped one step at a time
  (not timed; the held force of both runs is checked to be equal). forcelab's cost also
  includes its log and plot.
- chatter: the standard deviation of the per-step contact force over the hold window and the
  number of its steps without contact (`hold_force_std_n`, `hold_steps_without_contact`): a
  step can be stable and still not hold a steady contact.
- stable: no NaN, no MuJoCo bad-qacc reset, every arm joint speed within 50 rad/s (forcelab's
  default `safety.max_joint_speed_rad_s` [engine/scene/src/model.rs]).
- error: `held_err_n` = |held - reference held| with the reference MuJoCo's finest RK4 run (a
  self-convergence reference, as on forcelab's side, where it is forcelab's finest run);
  `held_err_own_finest_n` against the finest stable run of the row's own integrator.

WHAT CANNOT BE MATCHED, AND WHAT IT DOES
- Stiffness is explicit in MuJoCo. Its Euler and implicitfast integrate joint damping
  implicitly but joint springs (`stiffness`) explicitly; the sensor joint's rotation about the
  tool axis (1.6e4 N m/rad on the end effector's 1.6e-4 kg m^2: omega = 1e4 rad/s) then needs
  omega dt < 2, dt < 200 us: at 278 and 417 us both blow up in free flight (t = 5 ms), and at
  196 and 98 us they stay bounded but the contact chatters (hold_force_std_n,
  hold_steps_without_contact). Rapier's joint springs are implicit. RK4 (explicit, 4 stages)
  is stable up to 278 us. implicitfast equals Euler to every digit here (no actuators, and
  implicitfast drops the Coriolis derivatives: both only treat damping implicitly).
- Contact: MuJoCo's is soft (a constraint with a reference acceleration), forcelab's a
  velocity constraint with a 1e5 Hz regularisation. MuJoCo creates a contact only at negative
  distance: with Euler the tool comes off the block for single steps after the impact, and
  the next step's force is doubled; that makes Euler's per-step peak force jitter (175-255 N
  at fine steps) where RK4's converges (118.2 N; forcelab's 118.4 N).
- Joint friction: Rapier's sticks (a velocity constraint bounded by friction * dt); MuJoCo's
  frictionloss is a soft constraint, hardened here as far as MuJoCo allows (above). The held
  force is set by where the Coulomb friction of j2 and j3 stops the arm after the rebound (a
  band of several N). With the joints stuck the hold is statically indeterminate: the force
  is what the stiff sensor and block springs (1.8e7 and 5e6 N/m in series: 3.9e6 N/m) were
  compressed to when the joints stuck, so 0.3 N is 0.08 um of tool travel. The held force is
  thus sensitive to every detail of the transient, and this (the friction model and the
  contact's softness while the arm comes to rest), not the springs or the inertias, is where
  the two models' held forces part (see --contact-check). Without joint friction
  (`[actuators] friction_scale = 0` or `joint_dynamics = false`) the arm does not hold at all:
  it bounces on the block on both sides (contact lost in about 70 % of the hold window), and
  the window's mean force depends on the bounce's phase.
- The rotation coordinates of the sensor joint differ at second order (see above).
- forcelab's reported cost includes logging and the plot; MuJoCo's is the bare loop (with the
  controller in Python, once per tick).
"""

import argparse
import json
import math
import re
import sys
import time
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mujoco_side  # noqa: E402  (the shared URDF loader)
from press import HOLD_FROM_S  # noqa: E402  (the held force's window, as on forcelab's side)

# Physics steps per 300 Hz control tick (the step must divide the period, as in forcelab):
# 17, 34 (the default 98.04 us), 68, 136 are forcelab's press sweep.
STEPS_PER_TICK = [8, 12, 17, 34, 68, 136, 272, 544]
DEFAULT_STEPS_PER_TICK = 34
# The sensitivity checks (--contact-check) run RK4 at 24.51 us, where the held force has
# converged to 0.07 N (Euler at the default step chatters: no steady contact to compare).
CHECK_STEPS_PER_TICK = 136
INTEGRATORS = mujoco_side.INTEGRATORS

# engine/scene/src/model.rs `SensorSpec::DEFAULT_*`.
SENSOR_DEFAULTS = {
    "stiffness_n_m": [1.8e7, 9.1e6, 9.1e6],
    "stiffness_nm_rad": [1.6e4, 1.1e4, 1.1e4],
    "damping_n_s_m": [130.0, 90.0, 90.0],
    "damping_nm_s_rad": [0.05, 0.075, 0.075],
}
# engine/scene/src/model.rs `Preset::material` (stiffness N/m, damping N s/m, mass kg).
PRESETS = {"aluminium": (5e6, 100.0, 0.1), "rubber_pad": (5e4, 50.0, 0.05),
           "soft_spring": (7.5, 0.05, 0.005)}
DEFAULT_ENV_FRICTION = 0.3  # engine/scene/src/sections.rs `read_environment`
SURFACE_INERTIA_KG_M2 = 1e-6  # engine/plant/src/plant/build.rs `insert_environment`
MAX_JOINT_SPEED_RAD_S = 50.0  # engine/scene/src/model.rs, `safety` default
# MuJoCo's stiffest constraint: time constant 2 dt (its minimum), critical damping, d = 0.9999.
STIFF = {"timeconst_dt": 2.0, "dmin": 0.9999}


def profile_fn(spec):
    """A scene reference profile (engine/scene/src/profile.rs) as a function of t, s."""
    kind = spec["profile"]
    if kind == "constant":
        return lambda t: spec["value"]
    if kind == "ramp":
        a, b = (spec["start_s"], spec["from"]), (spec["end_s"], spec["to"])
        return lambda t: a[1] if t <= a[0] else b[1] if t >= b[0] else \
            a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0])
    raise SystemExit(f"reference profile `{kind}` is not ported")


def only_keys(table, allowed, where):
    extra = set(table) - set(allowed)
    if extra:
        raise SystemExit(f"{where}: keys {sorted(extra)} are not ported to the MuJoCo side")


ENVIRONMENT_KEYS = ["preset", "surface_point_m", "surface_normal", "size_m", "friction",
                    "stiffness_n_m", "damping_n_s_m", "mass_kg", "d0_m"]


def read_environment(env):
    """The scene's `[environment]` (a preset and its overrides) as add_environment takes it."""
    only_keys(env, ENVIRONMENT_KEYS, "[environment]")
    k, c, m = PRESETS[env["preset"]]
    normal = np.array(env.get("surface_normal", [0, 0, 1.0]), float)
    return {
        "k": env.get("stiffness_n_m", k), "c": env.get("damping_n_s_m", c),
        "m": env.get("mass_kg", m), "friction": env.get("friction", DEFAULT_ENV_FRICTION),
        "point": np.array(env["surface_point_m"], float) + env.get("d0_m", 0.0) * normal,
        "normal": normal,
        "size": np.array(env.get("size_m", [0.2, 0.2, 0.05]), float),
    }


def read_scene(path):
    """The numbers of the scene the port needs (defaults as forcelab's scene reader has them)."""
    path = Path(path).resolve()
    s = tomllib.loads(path.read_text())
    only_keys(s, ["name", "description", "duration_s", "seed", "timing", "robot",
                  "environment", "controller", "references", "actuators"], "scene")
    only_keys(s["timing"], ["control_rate_hz", "physics_dt_s", "substeps"], "[timing]")
    robot = s["robot"]
    only_keys(robot, ["urdf", "tool_link", "contact_links", "joint_dynamics", "initial_q",
                      "sensor", "gravity_m_s2"], "[robot]")
    only_keys(robot["sensor"], ["joint"] + list(SENSOR_DEFAULTS), "[robot.sensor]")
    env = s["environment"]
    act = s.get("actuators", {})
    only_keys(act, ["friction_scale", "damping_scale"], "[actuators]")
    ctl = s["controller"]
    if ctl["plugin"] != "joint_pd" or ctl.get("command", "torque") != "torque":
        raise SystemExit("only the joint_pd torque controller is ported")
    params = ctl["params"]
    only_keys(params, ["kp_nm_rad", "kd_nm_s_rad", "velocity_window", "gravity_compensation"],
              "[controller.params]")
    sensor = {key: robot["sensor"].get(key, v) for key, v in SENSOR_DEFAULTS.items()}
    return {
        "scene": str(path),
        "duration_s": s["duration_s"],
        "control_period_s": 1.0 / s["timing"]["control_rate_hz"],
        "urdf": str((path.parent / robot["urdf"]).resolve()),
        "contact_links": robot.get("contact_links", []),
        "joint_dynamics": robot.get("joint_dynamics", True),
        "friction_scale": act.get("friction_scale", 1.0),
        "damping_scale": act.get("damping_scale", 1.0),
        "initial_q": robot.get("initial_q", {}),
        "gravity": robot.get("gravity_m_s2", [0.0, 0.0, -9.81]),
        "sensor_joint": robot["sensor"]["joint"],
        "sensor_stiffness": sensor["stiffness_n_m"] + sensor["stiffness_nm_rad"],
        "sensor_damping": sensor["damping_n_s_m"] + sensor["damping_nm_s_rad"],
        "env": read_environment(env),
        "kp": params["kp_nm_rad"], "kd": params["kd_nm_s_rad"],
        "windows": [int(w) for w in params.get("velocity_window", [1] * 6)],
        "gravity_compensation": params.get("gravity_compensation", True),
        "references": {name[2:]: profile_fn(r) for name, r in s.get("references", {}).items()
                       if name.startswith("q_")},
        "reference_specs": s.get("references", {}),
    }


def quat_x_to(n):
    """Unit quaternion (w, x, y, z) rotating +x onto the unit vector n (environment.rs
    `frame_with_x_along`: a half-turn about z for n = -x)."""
    n = n / np.linalg.norm(n)
    x = np.array([1.0, 0.0, 0.0])
    w = 1.0 + x @ n
    if w < 1e-12:
        return np.array([0.0, 0.0, 0.0, 1.0])
    q = np.concatenate([[w], np.cross(x, n)])
    return q / np.linalg.norm(q)


def contact_spheres(urdf, links):
    """The collision spheres of the contact links in the URDF: (link, pos, radius)."""
    out = []
    for link in ET.parse(urdf).getroot().findall("link"):
        if link.get("name") not in links:
            continue
        for col in link.findall("collision"):
            sphere = col.find("geometry/sphere")
            origin = col.find("origin")
            if sphere is None or (origin is not None and
                                  any(float(v) for v in origin.get("rpy", "0 0 0").split())):
                raise SystemExit(f"{link.get('name')}: only unrotated spheres are ported")
            pos = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                      else "0 0 0").split()]
            out.append((link.get("name"), pos, float(sphere.get("radius"))))
    if not out:
        raise SystemExit("no contact geometry")
    return out


def build_model(p, n_per_tick, integrator, contact_tc_dt=STIFF["timeconst_dt"],
                contact_d=STIFF["dmin"], friction_soft=False):
    """The press as an MjModel at `n_per_tick` physics steps per control tick."""
    dt = p["control_period_s"] / n_per_tick
    spec = mujoco.MjSpec.from_string(
        mujoco_side.urdf_for_mujoco(p["urdf"], keep_dynamics=True, fusestatic=False))
    spec.option.gravity = p["gravity"]
    spec.option.timestep = dt
    spec.option.integrator = integrator
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    solref = [contact_tc_dt * dt, 1.0]
    solimp = [contact_d, contact_d, 0.001, 0.5, 2.0]
    add_sensor_joint(spec.body(SENSOR_CHILD[p["sensor_joint"]]), p["sensor_stiffness"],
                     p["sensor_damping"])
    add_contact_geoms(spec, p["urdf"], p["contact_links"], p["env"]["friction"], solref, solimp)
    add_environment(spec, p["env"], p["gravity"], solref, solimp)
    m = spec.compile()
    arm = arm_joints(m)
    dyn = 1.0 if p["joint_dynamics"] else 0.0
    urdf_damping, urdf_friction = m.dof_damping[arm].copy(), m.dof_frictionloss[arm].copy()
    m.dof_damping[arm] = urdf_damping * dyn * p["damping_scale"]
    m.dof_frictionloss[arm] = urdf_friction * dyn * p["friction_scale"]
    if not friction_soft:
        m.dof_solref[arm] = solref
        m.dof_solimp[arm] = solimp
    return m


def add_sensor_joint(body, stiffness, damping):
    """forcelab's compliant sensor joint on `body` (plant.rs `free_joint`): 3 slides, then 3
    hinges, along the child link's axes, each a spring (rest 0) and a damper; `stiffness` and
    `damping` are [x, y, z, rot x, rot y, rot z] in N/m, N m/rad, N s/m, N m s/rad."""
    for i, (kind, axis) in enumerate([(mujoco.mjtJoint.mjJNT_SLIDE, a) for a in np.eye(3)] +
                                     [(mujoco.mjtJoint.mjJNT_HINGE, a) for a in np.eye(3)]):
        body.add_joint(name=f"sensor_{'xyz'[i % 3]}{'_rot' if i >= 3 else ''}", type=kind,
                       axis=axis, stiffness=stiffness[i], springref=0.0, damping=damping[i])


def add_contact_geoms(spec, urdf, links, friction, solref, solimp):
    """The contact links' collision spheres (the only robot geometry that touches)."""
    for link, pos, radius in contact_spheres(urdf, links):
        spec.body(link).add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0],
                                 pos=pos, contype=2, conaffinity=0, condim=3,
                                 friction=[friction, 0, 0], solref=solref,
                                 solimp=solimp, name=f"contact_{link}")


def add_environment(spec, env, gravity, solref, solimp):
    """The compliant environment (plant.rs `insert_environment`, environment.rs): a body of the
    preset's mass on a slide along the normal from a fixed anchor on the surface, its box
    behind the surface, the spring's rest m g / k so the surface rests at its place."""
    g_n = float(np.dot(gravity, env["normal"]))
    block = spec.worldbody.add_body(name="surface", pos=env["point"], quat=quat_x_to(env["normal"]),
                                    mass=env["m"], inertia=[SURFACE_INERTIA_KG_M2] * 3,
                                    explicitinertial=True)
    block.add_joint(name="surface", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0],
                    stiffness=env["k"], damping=env["c"],
                    springref=-env["m"] * g_n / env["k"])
    half = env["size"] / 2
    block.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[half[2], half[0], half[1]],
                   pos=[-half[2], 0, 0], contype=0, conaffinity=2, condim=3,
                   friction=[env["friction"], 0, 0], solref=solref, solimp=solimp,
                   name="surface")


SENSOR_CHILD = {"tool_mount": "end_effector"}  # the URDF's tool_mount: ft_sensor -> end_effector
ARM_JOINTS = ["j1", "j2", "j3", "j4", "j5", "j6"]


def arm_joints(m):
    """Dof (= qpos, hinge joints) addresses of the arm joints j1..j6."""
    return [int(m.joint(j).dofadr[0]) for j in ARM_JOINTS]


class JointPd:
    """joint_pd (controllers/joint_pd/src/lib.rs): tau = Kp (q_ref - q) - Kd qd_est + g(q),
    qd_est by DifferencingVelocity (controllers/sdk/src/velocity.rs), clipped at the effort."""

    def __init__(self, p, effort):
        self.p, self.effort = p, effort
        self.nominal = mujoco_side.load_model(p["urdf"])
        self.nominal.opt.gravity[:] = p["gravity"]
        self.nd = mujoco.MjData(self.nominal)
        self.nadr = [int(self.nominal.joint(j).qposadr[0]) for j in ARM_JOINTS]
        self.kp, self.kd = np.array(p["kp"]), np.array(p["kd"])
        self.win = np.array(p["windows"])
        self.refs = [p["references"].get(j) for j in ARM_JOINTS]
        self.history = []
        self.hold = None
        self.g = np.zeros(6)

    def gravity(self, q):
        """g(q) of the nominal (rigid, whole-URDF) model: RNEA at zero velocity."""
        self.nd.qpos[self.nadr] = q
        mujoco.mj_kinematics(self.nominal, self.nd)
        mujoco.mj_comPos(self.nominal, self.nd)
        out = np.zeros(self.nominal.nv)
        mujoco.mj_rne(self.nominal, self.nd, 0, out)
        return out[self.nadr]

    def step(self, tick, q):
        t = tick * self.p["control_period_s"]
        if self.hold is None:
            self.hold = q.copy()
        self.history.append(q.copy())
        count = len(self.history)
        qd = np.zeros(6)
        for j in range(6):
            k = min(self.win[j], count - 1)
            if k > 0:
                qd[j] = (q[j] - self.history[-1 - k][j]) / (k * self.p["control_period_s"])
        if len(self.history) > self.win.max() + 1:
            self.history.pop(0)
        g = self.gravity(q) if self.p["gravity_compensation"] else np.zeros(6)
        q_ref = np.array([r(t) if r else h for r, h in zip(self.refs, self.hold)])
        tau = self.kp * (q_ref - q) - self.kd * qd + g
        return np.clip(tau, -self.effort, self.effort)


def contact_force(m, d, tool_geoms, surface_geom, buf):
    """Normal force of the tool-surface contacts of the last step, N."""
    total = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        pair = {int(c.geom[0]), int(c.geom[1])}
        if surface_geom in pair and pair & tool_geoms and c.efc_address >= 0:
            mujoco.mj_contactForce(m, d, i, buf)
            total += buf[0]
    return total


def simulate(p, m, per_step):
    """One run of the scene. per_step: step one physics step at a time and record the contact
    force after each (for the peak and the first contact); else nstep per tick (timed).
    Returns (wall s, tick contact forces, per-step forces or None, stable, steps)."""
    d = mujoco.MjData(m)
    arm = arm_joints(m)
    names = list(p["initial_q"])
    for j in names:
        if j not in ARM_JOINTS:
            raise SystemExit(f"initial_q.{j}: not an arm joint")
    q0 = np.array([p["initial_q"].get(j, 0.0) for j in ARM_JOINTS])
    d.qpos[arm] = q0
    effort = m.jnt_actfrcrange[[m.joint(j).id for j in ARM_JOINTS], 1].copy()
    ctl = JointPd(p, effort)
    tool_geoms = {m.geom(f"contact_{link}").id for link in p["contact_links"]}
    surface = m.geom("surface").id
    n = round(p["control_period_s"] / m.opt.timestep)
    ticks = round(p["duration_s"] / p["control_period_s"])
    buf = np.zeros(6)
    tick_force = np.zeros(ticks)
    steps_force = np.zeros(ticks * n) if per_step else None
    stable = True
    t0 = time.perf_counter()
    for k in range(ticks):
        # The tick's log row: the contact of the step that just ended (0 before the first).
        if k and not per_step:
            tick_force[k] = contact_force(m, d, tool_geoms, surface, buf)
        elif k:
            tick_force[k] = steps_force[k * n - 1]
        d.qfrc_applied[arm] = ctl.step(k, d.qpos[arm].copy())
        if per_step:
            for s in range(n):
                mujoco.mj_step(m, d)
                steps_force[k * n + s] = contact_force(m, d, tool_geoms, surface, buf)
        else:
            mujoco.mj_step(m, d, nstep=n)
        if (not np.all(np.isfinite(d.qvel)) or np.max(np.abs(d.qvel[arm])) > MAX_JOINT_SPEED_RAD_S
                or d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number > 0):
            stable = False
            break
    wall = time.perf_counter() - t0
    return wall, tick_force, steps_force, stable, ticks * n


def measure(p, m, repeats):
    """Held force, peak, first contact (per-step run) and the cost (best of `repeats`)."""
    dt = m.opt.timestep
    _, tick_force, steps_force, stable, steps = simulate(p, m, per_step=True)
    row = {"dt_s": dt, "steps_per_tick": round(p["control_period_s"] / dt), "stable": stable}
    if not stable:
        row.update(held_force_n=math.nan, peak_contact_force_n=math.nan,
                   first_contact_time_s=math.nan, wall_s_per_sim_s=math.nan,
                   hold_force_std_n=math.nan, hold_steps_without_contact=-1)
        return row
    hold_from = round(HOLD_FROM_S / p["control_period_s"])
    held = float(np.mean(tick_force[hold_from:]))
    walls = []
    for _ in range(repeats):
        wall, timed_force, _, ok, _ = simulate(p, m, per_step=False)
        if not ok or float(np.mean(timed_force[hold_from:])) != held:
            raise SystemExit("the timed run differs from the measured one")
        walls.append(wall)
    touching = np.nonzero(steps_force > 0.0)[0]
    hold = steps_force[hold_from * row["steps_per_tick"]:]
    row.update(
        # Chatter in the hold: the spread of the per-step force and the steps without contact.
        hold_force_std_n=float(hold.std()),
        hold_steps_without_contact=int(np.count_nonzero(hold <= 0.0)),
        held_force_n=held,
        peak_contact_force_n=float(steps_force.max()),
        first_contact_time_s=float((touching[0] + 1) * dt) if len(touching) else math.nan,
        wall_s_per_sim_s=min(walls) / (steps * dt),
        tick_force_n=tick_force.tolist(),
    )
    return row


def check_model(p):
    """Sanity of the port: gravity compensation of the nominal model equals the press model's
    gravity torques on j1..j6 at the initial pose (undeflected sensor), N m; and the tool tip's
    height above the surface, m."""
    m = build_model(p, DEFAULT_STEPS_PER_TICK, INTEGRATORS["Euler"])
    d = mujoco.MjData(m)
    arm = arm_joints(m)
    q0 = np.array([p["initial_q"].get(j, 0.0) for j in ARM_JOINTS])
    d.qpos[arm] = q0
    mujoco.mj_forward(m, d)
    ctl = JointPd(p, np.full(6, np.inf))
    gap = float(d.xpos[m.body("tcp").id] @ p["env"]["normal"]
                - p["env"]["point"] @ p["env"]["normal"])
    return float(np.max(np.abs(ctl.gravity(q0) - d.qfrc_bias[arm]))), gap, d.qfrc_bias[arm]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("out_dir")
    ap.add_argument("repeats", nargs="?", type=int, default=3)
    ap.add_argument("--json", default="mujoco_press.json")
    ap.add_argument("--steps-per-tick", default=",".join(map(str, STEPS_PER_TICK)))
    ap.add_argument("--integrators", default=",".join(INTEGRATORS))
    ap.add_argument("--contact-check", action="store_true")
    args = ap.parse_args()
    p = read_scene(args.scene)
    g_err, gap, _ = check_model(p)
    print(f"MuJoCo {mujoco.__version__}; scene {p['scene']}")
    print(f"model check: nominal g(q0) vs press model's gravity torques: {g_err:.1e} N m; "
          f"tcp {gap * 1e3:.2f} mm above the surface")
    rows = []
    for name in args.integrators.split(","):
        for n in map(int, args.steps_per_tick.split(",")):
            m = build_model(p, n, INTEGRATORS[name])
            r = dict(measure(p, m, args.repeats), integrator=name)
            rows.append(r)
            print(f"  {name:12} {r['dt_s'] * 1e6:8.2f} us: "
                  + (f"held {r['held_force_n']:.4f} N, peak {r['peak_contact_force_n']:.2f} N, "
                     f"contact {r['first_contact_time_s']:.4f} s, "
                     f"{r['wall_s_per_sim_s']:.4f} s/sim s" if r["stable"] else "unstable"),
                  flush=True)
    stable = [r for r in rows if r["stable"]]
    ref = min((r for r in stable if r["integrator"] == "RK4"), default=None,
              key=lambda r: r["dt_s"]) or min(stable, key=lambda r: r["dt_s"])
    for r in rows:
        own = min((x for x in stable if x["integrator"] == r["integrator"]),
                  key=lambda x: x["dt_s"], default=None)
        r["held_err_n"] = abs(r["held_force_n"] - ref["held_force_n"])
        r["held_err_own_finest_n"] = abs(r["held_force_n"] - own["held_force_n"]) if own \
            else math.nan
    checks = []
    if args.contact_check:
        for label, kw in [("contact solref 4 dt", {"contact_tc_dt": 4.0}),
                          ("contact solimp 0.99", {"contact_d": 0.99}),
                          ("joint friction at MuJoCo's default softness",
                           {"friction_soft": True})]:
            m = build_model(p, CHECK_STEPS_PER_TICK, INTEGRATORS["RK4"], **kw)
            r = dict(measure(p, m, 1), integrator="RK4", variant=label)
            base = next(x for x in rows if x["integrator"] == "RK4"
                        and x["steps_per_tick"] == CHECK_STEPS_PER_TICK)
            r["held_change_n"] = r["held_force_n"] - base["held_force_n"]
            checks.append(r)
    print(f"\nreference: {ref['integrator']} at {ref['dt_s'] * 1e6:.3f} us, held "
          f"{ref['held_force_n']:.4f} N")
    print(f"{'integrator':12} {'dt_us':>8} {'stable':>6} {'held N':>9} {'err N':>9} "
          f"{'err own':>9} {'peak N':>9} {'contact s':>9} {'wall s/sim s':>12} {'hold std N':>10} "
          f"{'no-contact':>10}")
    for r in rows:
        print(f"{r['integrator']:12} {r['dt_s'] * 1e6:8.2f} {str(r['stable']):>6} "
              f"{r['held_force_n']:9.4f} {r['held_err_n']:9.2e} {r['held_err_own_finest_n']:9.2e} "
              f"{r['peak_contact_force_n']:9.3f} {r['first_contact_time_s']:9.4f} "
              f"{r['wall_s_per_sim_s']:12.4f} {r['hold_force_std_n']:10.3f} "
              f"{r['hold_steps_without_contact']:10d}")
    for r in checks:
        print(f"check: {r['variant']}: held {r['held_force_n']:.4f} N "
              f"({r['held_change_n']:+.4f} N against the stiff default), peak "
              f"{r['peak_contact_force_n']:.2f} N")
    for r in rows + checks:
        r.pop("tick_force_n", None)
    out = {"mujoco": mujoco.__version__, "scene": p["scene"], "hold_from_s": HOLD_FROM_S,
           "reference": {k: ref[k] for k in ("integrator", "dt_s", "held_force_n")},
           "model_check": {"gravity_comp_err_nm": g_err, "tcp_gap_m": gap},
           "rows": rows, "checks": checks}
    path = Path(args.out_dir) / args.json
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
