#!/usr/bin/env python3
"""Work-precision benchmark, MuJoCo side (issue 15, item 1).

Loads the same URDF as the forcelab side (visuals, collisions and <dynamics> stripped: no
contact, no joint limits, no joint damping or friction), the same initial state and duration, runs MuJoCo's
Euler, RK4 and implicitfast integrators at several steps, measures the max abs error of the
final joint positions against the reference in the forcelab JSON (RK4 on forcelab-model) and
the wall time per simulated second, then prints the combined table and draws the plot.

Usage: mujoco_side.py <urdf> <forcelab.json> <out_dir> [repeats]
"""

import json
import re
import sys
import time

import mujoco
import numpy as np

# Steps per simulated second (each divides 1 s exactly; 10 200 = the 98.04 us default).
STEPS = [500, 1000, 2550, 5100, 10200, 20400, 40800, 81600, 163200]
INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}


def urdf_for_mujoco(urdf_path, keep_dynamics=False, fusestatic=True):
    """The URDF's text as MuJoCo is given it: comments, visuals, collisions and materials
    removed, inertias kept exactly as written (no balancing, no inertia from geometry).
    `keep_dynamics`: keep the joints' <dynamics damping friction> (MuJoCo's URDF parser maps
    them to joint damping and frictionloss); `fusestatic`: let MuJoCo fuse the links joined by
    fixed joints (its URDF default) or keep every link a body of its own."""
    text = open(urdf_path, encoding="utf-8").read()
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    for tag in ("visual", "collision"):
        text = re.sub(rf"<{tag}>.*?</{tag}>", "", text, flags=re.S)
    if not keep_dynamics:
        text = re.sub(r"<dynamics[^>]*/>", "", text)
    text = re.sub(r"<material[^>]*>.*?</material>", "", text, flags=re.S)
    text = re.sub(r"<material[^>]*/>", "", text)
    fuse = "" if fusestatic else " fusestatic=\"false\""
    compiler = ("<mujoco><compiler discardvisual=\"true\" balanceinertia=\"false\" "
                f"inertiafromgeom=\"false\"{fuse}/></mujoco>")
    return re.sub(r"<robot name=\"[^\"]*\">", lambda tag: tag.group(0) + compiler, text, count=1)


def load_model(urdf_path):
    """The URDF as MuJoCo compiles it: inertias as written, no geometry, no joint dynamics."""
    m = mujoco.MjModel.from_xml_string(urdf_for_mujoco(urdf_path))
    m.opt.gravity[:] = (0.0, 0.0, -9.81)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    # No joint limits, as on the forcelab side and in the reference.
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    m.jnt_limited[:] = 0
    m.opt.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    m.dof_damping[:] = 0.0
    m.dof_frictionloss[:] = 0.0
    m.dof_armature[:] = 0.0
    return m


def run(m, q0, adr, integrator, steps, repeats):
    """Best wall time of `steps` steps over 1 s; final positions and energy change."""
    m.opt.integrator = integrator
    m.opt.timestep = 1.0 / steps
    best = float("inf")
    d = mujoco.MjData(m)
    for _ in range(repeats):
        mujoco.mj_resetData(m, d)
        d.qpos[adr] = q0
        mujoco.mj_forward(m, d)
        e0 = d.energy[0] + d.energy[1]
        t = time.perf_counter()
        mujoco.mj_step(m, d, nstep=steps)
        best = min(best, time.perf_counter() - t)
    mujoco.mj_forward(m, d)
    e1 = d.energy[0] + d.energy[1]
    return d.qpos[adr].copy(), best, e1 - e0, d.time


def check_model(m, adr, fl):
    """Same model? Max abs difference of MuJoCo's q'' (zero torque) from forcelab-model's, at
    the initial state and at the reference's final state (with its velocities), rad/s^2."""
    ref = fl["reference"]
    d = mujoco.MjData(m)
    worst = 0.0
    for q, qd, qdd in ((fl["q0_rad"], [0.0] * len(adr), ref["qdd_initial"]),
                       (ref["q_final"], ref["qd_final"], ref["qdd_final"])):
        mujoco.mj_resetData(m, d)
        d.qpos[adr] = q
        d.qvel[adr] = qd
        mujoco.mj_forward(m, d)
        worst = max(worst, float(np.max(np.abs(d.qacc[adr] - np.array(qdd)))))
    return worst


def cost_at_error(points, err):
    """Wall time per sim s of a curve at `err`, log-log interpolated (None outside it)."""
    pts = sorted(points, key=lambda p: p[0])
    for (e_a, c_a), (e_b, c_b) in zip(pts, pts[1:]):
        if min(e_a, e_b) <= err <= max(e_a, e_b) and e_a != e_b:
            f = (np.log(err) - np.log(e_a)) / (np.log(e_b) - np.log(e_a))
            return float(np.exp(np.log(c_a) + f * (np.log(c_b) - np.log(c_a))))
    return None


def main():
    urdf, fl_json, out_dir = sys.argv[1:4]
    repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    fl = json.load(open(fl_json, encoding="utf-8"))
    q0 = np.array(fl["q0_rad"])
    q_ref = np.array(fl["reference"]["q_final"])
    e0_abs = abs(fl["energy0_j"])
    m = load_model(urdf)
    adr = [m.joint(name).qposadr[0] for name in fl["joints"]]
    if m.nv != len(adr):
        sys.exit(f"MuJoCo model has {m.nv} dofs, expected {len(adr)}")

    model_check = check_model(m, adr, fl)

    rows = [
        dict(r, engine="forcelab")
        for r in fl["runs"]
    ]
    for name, integ in INTEGRATORS.items():
        for steps in STEPS:
            q, wall, de, t_end = run(m, q0, adr, integ, steps, repeats)
            if abs(t_end - 1.0) > 1e-9:
                sys.exit(f"MuJoCo ended at t = {t_end}, not 1 s")
            rows.append({
                "engine": "MuJoCo", "integrator": name, "dt_s": 1.0 / steps, "steps": steps,
                "max_err_rad": float(np.max(np.abs(q - q_ref))),
                "wall_s_per_sim_s": wall, "energy_drift_rel": de / e0_abs,
            })

    print(f"MuJoCo {mujoco.__version__}; reference: {fl['reference']['method']}, "
          f"{fl['reference']['steps']} steps over 1 s (vs half its step: "
          f"{fl['reference']['half_step_diff_rad']:.1e} rad)")
    print(f"model check: MuJoCo q'' vs forcelab-model q'' (two states): max diff "
          f"{model_check:.1e} rad/s^2")
    print(f"{'engine':9} {'integrator':29} {'dt_us':>8} {'steps/s':>10} {'wall s/sim s':>12} "
          f"{'max err rad':>11} {'dE/|E0|':>9}")
    for r in rows:
        print(f"{r['engine']:9} {r['integrator']:29} {r['dt_s'] * 1e6:8.2f} "
              f"{r['steps'] / r['wall_s_per_sim_s']:10.0f} {r['wall_s_per_sim_s']:12.4f} "
              f"{r['max_err_rad']:11.2e} {r['energy_drift_rel']:9.1e}")

    curves = {}
    for r in rows:
        curves.setdefault(f"{r['engine']} {r['integrator']}", []).append(
            (r["max_err_rad"], r["wall_s_per_sim_s"]))
    euler = curves["MuJoCo Euler"]
    print("\nAt equal error, forcelab vs MuJoCo Euler (cost ratio > 1: forcelab slower):")
    for r in rows:
        if r["engine"] != "forcelab":
            continue
        c = cost_at_error(euler, r["max_err_rad"])
        same_dt = next(x for x in rows if x["integrator"] == "Euler" and x["steps"] == r["steps"]) \
            if r["steps"] in STEPS else None
        txt = f"{r['wall_s_per_sim_s'] / c:.1f}x" if c else "outside MuJoCo Euler's range"
        extra = (f"; same dt: MuJoCo Euler error {same_dt['max_err_rad']:.1e}, "
                 f"{r['wall_s_per_sim_s'] / same_dt['wall_s_per_sim_s']:.1f}x the time") \
            if same_dt else ""
        print(f"  forcelab dt {r['dt_s'] * 1e6:7.2f} us, error {r['max_err_rad']:.1e}: {txt}{extra}")

    json.dump({"rows": rows}, open(f"{out_dir}/results.json", "w", encoding="utf-8"), indent=1)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for label, pts in curves.items():
        pts = sorted(pts, key=lambda p: p[1])
        ax.loglog([p[1] for p in pts], [p[0] for p in pts], "o-", label=label)
    ax.set_xlabel("wall time per simulated second (s), lower is cheaper")
    ax.set_ylabel("max abs joint error after 1 s (rad)")
    ax.set_title("DD Arm II free fall, 1 s: work-precision (reference: RK4 on forcelab-model)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{out_dir}/work_precision.png", dpi=120)
    print(f"\nwrote {out_dir}/work_precision.png and {out_dir}/results.json")


if __name__ == "__main__":
    main()
