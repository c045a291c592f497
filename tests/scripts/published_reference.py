#!/usr/bin/env python3
"""Reference dynamics of the published arms in tests/fixtures/published/, by Pinocchio.

Run through tests/scripts/published_reference.sh (which makes the virtual environment with the
pinned `pin`). For each robot it loads the fixture URDF as a fixed-base model, draws a dozen
states from a seeded generator and writes tests/fixtures/published/<robot>/reference.json with
every float written by repr (shortest round-trip form, full f64 precision).

Conventions, matched to forcelab's (engine/model/src/dynamics.rs):

- World frame: the URDF root link's frame (forcelab `links[0]`; Pinocchio's universe with a
  fixed base). Gravity (0, 0, -9.81) m/s^2 in both (set here explicitly).
- Joint order: forcelab numbers its moving joints in `moving_joints()` order (topological,
  URDF order among siblings); Pinocchio in its own depth-first tree order. Every vector and
  matrix here is in the order of `joint_names`, written to the file, and the Rust test maps
  them onto forcelab's dof indices by name. Only 1-dof joints (revolute, prismatic) occur, so
  each joint has one q and one v entry in Pinocchio (checked).
- Link poses: forcelab `Dynamics::link_poses` = pose of every URDF link frame in the world,
  Pinocchio `data.oMf` of the BODY frame named after the link (Pinocchio merges links on fixed
  joints into their parent's joint body but keeps a frame per link). Written as translation
  (m) and rotation matrix (row-major).
- Jacobian: forcelab `Dynamics::jacobian(link)` is the geometric Jacobian of the link frame's
  origin with rows [vx vy vz wx wy wz] in world axes; Pinocchio
  `getFrameJacobian(model, data, frame, LOCAL_WORLD_ALIGNED)` is the same (linear rows first,
  velocity of the frame origin, world-aligned axes). Written for every link.
- g(q) = `computeGeneralizedGravity`, M(q) = `crba` (upper triangle filled by symmetry),
  tau = `rnea(q, qd, qdd)`: no joint damping or friction in either.

States: q uniform inside [lower + 5 % span, upper - 5 % span] of every joint (joint limits in
all fixtures), qd uniform in [-1, 1] rad/s (m/s), qdd uniform in [-2, 2] rad/s^2, from
numpy's PCG64 seeded with SEED; state 0 is q = clamp(0), qd = qdd = 0.
"""

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

SEED = 14
STATES = 12
ROOT = Path(__file__).resolve().parents[2]
PUBLISHED = ROOT / "tests" / "fixtures" / "published"

# robot directory -> (URDF file, end link)
ROBOTS = {
    "ur5": ("ur5_robot.urdf", "ee_link"),
    "panda": ("panda.urdf", "panda_grasptarget"),
    "kuka_iiwa": ("model.urdf", "lbr_iiwa_link_7"),
}


def floats(a):
    """A nested list of Python floats (written by json with repr, full precision)."""
    return np.asarray(a, dtype=float).tolist()


def reference(name, urdf, end_link):
    """The reference document of one robot."""
    model = pin.buildModelFromUrdf(str(urdf))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    data = model.createData()
    joints = list(model.names)[1:]
    for j in range(1, model.njoints):
        assert model.nqs[j] == 1 and model.nvs[j] == 1, f"{name}: joint {model.names[j]} is not 1-dof"
    lower = model.lowerPositionLimit
    upper = model.upperPositionLimit
    assert np.all(np.isfinite(lower)) and np.all(np.isfinite(upper)), f"{name}: unlimited joint"
    margin = 0.05 * (upper - lower)
    rng = np.random.Generator(np.random.PCG64(SEED))
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    assert end_link in links, f"{name}: no link {end_link}"
    states = []
    for k in range(STATES):
        if k == 0:
            q = np.clip(np.zeros(model.nq), lower + margin, upper - margin)
            qd = np.zeros(model.nv)
            qdd = np.zeros(model.nv)
        else:
            q = rng.uniform(lower + margin, upper - margin)
            qd = rng.uniform(-1.0, 1.0, model.nv)
            qdd = rng.uniform(-2.0, 2.0, model.nv)
        states.append(evaluate(model, data, links, q, qd, qdd))
    return {
        "robot": name,
        "urdf": urdf.name,
        "generator": f"pinocchio {pin.__version__}, numpy {np.__version__}, PCG64 seed {SEED}",
        "gravity_m_s2": [0.0, 0.0, -9.81],
        "joint_names": joints,
        "end_link": end_link,
        "links": links,
        "states": states,
    }


def evaluate(model, data, links, q, qd, qdd):
    """Every reference quantity at one state."""
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    m = pin.crba(model, data, q).copy()
    m = np.triu(m) + np.triu(m, 1).T
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    poses = {}
    jacobians = {}
    for link in links:
        f = model.getFrameId(link, pin.FrameType.BODY)
        x = data.oMf[f]
        poses[link] = {"translation_m": floats(x.translation), "rotation": floats(x.rotation)}
        jacobians[link] = floats(pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED))
    return {
        "q": floats(q),
        "qd": floats(qd),
        "qdd": floats(qdd),
        "gravity_torques": floats(g),
        "mass_matrix": floats(m),
        "inverse_dynamics": floats(tau),
        "link_poses": poses,
        "jacobians": jacobians,
    }


def main(names):
    for name in names or ROBOTS:
        urdf_file, end_link = ROBOTS[name]
        doc = reference(name, PUBLISHED / name / urdf_file, end_link)
        out = PUBLISHED / name / "reference.json"
        out.write_text(json.dumps(doc, indent=1) + "\n")
        print(f"{out.relative_to(ROOT)}: {len(doc['states'])} states, {len(doc['joint_names'])} joints")


if __name__ == "__main__":
    main(sys.argv[1:])
