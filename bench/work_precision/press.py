#!/usr/bin/env python3
"""Work-precision, the arm press (issue 15, item 1): force after impact against cost.

Usage: press.py OUT_DIR SWEEP_DIR [SWEEP_DIR ...] [--iterations ITERATIONS_SWEEP_DIR]

Reads the `forcelab sweep`s of bench/work_precision/press.toml (sweep.json and each variant's
log.csv; one sweep per round, the cost the best of the rounds), takes for every variant
(physics step dt, substeps n):
- the held force: the mean ground-truth contact force `true_contact_force_n` over the last
  0.5 s of the run (t >= 2.0 s of 2.5 s), N;
- the peak contact force and the first-contact time of its summary.json;
- the cost: the run's wall time per simulated second (`wall_time_s / sim_time_s`: plant,
  plugin, sensor, log and plot, one core: the sweep runs with --jobs 1).
The reference is the finest variant (the smallest step at the most substeps): a
self-convergence reference, there being no independent one for a contact through a compliant
sensor joint. Prints the table, writes press.json and press.png (held-force error against cost,
log-log, one curve per substep count). With --iterations, also the table of the sweep
bench/work_precision/press_iterations.toml (substeps x the solver's Gauss-Seidel iterations
per substep): held force, its ripple (max - min over the hold) and cost, in press.json too.

If OUT_DIR holds mujoco_press.json (written by mujoco_press.py, the same scene rebuilt in
MuJoCo), its rows are printed after forcelab's and drawn on press.png as one dashed curve per
MuJoCo integrator: each against MuJoCo's own reference (its finest RK4 run), as forcelab's are
against forcelab's; the difference of the two references (the model difference, not an
integration error) is printed.
"""
import csv
import json
import math
import sys
from pathlib import Path

HOLD_FROM_S = 2.0


def held_samples(log_csv):
    """The true contact force at t >= HOLD_FROM_S, N, row by row."""
    with open(log_csv, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        t_col, f_col = header.index("time_s"), header.index("true_contact_force_n")
        return [float(row[f_col]) for row in reader if float(row[t_col]) >= HOLD_FROM_S]


def held_force(log_csv):
    """Mean true contact force over t >= HOLD_FROM_S, N."""
    samples = held_samples(log_csv)
    return sum(samples) / len(samples) if samples else math.nan


def sweep_variants(sweep_dir):
    """(row, first axis's value, second axis's value) of a two-axis sweep whose variants all
    ran; exits on one that did not."""
    sweep = json.loads((sweep_dir / "sweep.json").read_text())
    first, second = (axis["values"] for axis in sweep["axes"])
    for row in sweep["rows"]:
        if row["status"] != "ok":
            raise SystemExit(f"variant {row['id']} ended {row['status']}: {row['error']}")
        i, j = row["positions"]
        yield row, first[i], second[j]


def iterations(sweep_dir):
    """The rows of press_iterations.toml's sweep: substeps, solver iterations, held force, its
    ripple over the hold, cost."""
    out = []
    for row, substeps, iters in sweep_variants(sweep_dir):
        s = row["summary"]
        held = held_samples(sweep_dir / "runs" / row["id"] / "log.csv")
        out.append({"id": row["id"], "substeps": substeps, "solver_iterations": iters,
                    "held_force_n": sum(held) / len(held), "ripple_n": max(held) - min(held),
                    "wall_s_per_sim_s": s["wall_time_s"] / s["sim_time_s"]})
    print(f"\nsolver iterations per substep ({sweep_dir}), default step:")
    print(f"{'substeps':>8} {'iterations':>10} {'wall s/sim s':>12} {'held N':>9} {'ripple N':>9}")
    for r in out:
        print(f"{r['substeps']:8d} {r['solver_iterations']:10d} {r['wall_s_per_sim_s']:12.3f} "
              f"{r['held_force_n']:9.4f} {r['ripple_n']:9.4f}")
    return out


def summary_figures(row):
    """A sweep row's figures from its summary.json: peak, first contact, contact losses, cost."""
    s = row["summary"]
    return {
        "peak_contact_force_n": s["peak_contact_force_n"],
        "first_contact_time_s": s["first_contact_time_s"],
        "contact_losses": s["contact_losses"],
        "wall_s_per_sim_s": s["wall_time_s"] / s["sim_time_s"],
        "steps_per_s": s["physics_steps"] / s["wall_time_s"],
    }


def variants(sweep_dir):
    return [{"id": row["id"], "dt_s": dt_s, "substeps": substeps,
             "held_force_n": held_force(sweep_dir / "runs" / row["id"] / "log.csv"),
             **summary_figures(row)}
            for row, dt_s, substeps in sweep_variants(sweep_dir)]


def best_of(sweep_dirs, read, same):
    """The rows `read` gives for the first round's sweep, each with its best cost over the rounds
    (`sweep_dirs`); exits when a later round's variant differs in a key of `same` (the physics
    is deterministic: the rounds differ in their wall times only)."""
    rows = read(sweep_dirs[0])
    for again in sweep_dirs[1:]:
        for row, other in zip(rows, read(again)):
            if any(row[k] != other[k] for k in same):
                raise SystemExit(f"{again}: variant {other['id']} differs from the first round")
            if other["wall_s_per_sim_s"] < row["wall_s_per_sim_s"]:
                row["wall_s_per_sim_s"] = other["wall_s_per_sim_s"]
                row["steps_per_s"] = other["steps_per_s"]
    return rows


def main():
    args = sys.argv[2:]
    iterations_dir = None
    if "--iterations" in args:
        k = args.index("--iterations")
        iterations_dir = Path(args[k + 1])
        args = args[:k] + args[k + 2:]
    out_dir, sweep_dirs = Path(sys.argv[1]), [Path(a) for a in args]
    rows = best_of(sweep_dirs, variants, ("id", "held_force_n"))
    ref = min(rows, key=lambda r: (r["dt_s"] / r["substeps"], -r["substeps"]))
    for r in rows:
        r["held_err_n"] = abs(r["held_force_n"] - ref["held_force_n"])
        r["peak_err_n"] = abs(r["peak_contact_force_n"] - ref["peak_contact_force_n"])
        r["contact_time_err_s"] = abs(r["first_contact_time_s"] - ref["first_contact_time_s"])
    print(f"rounds: {len(sweep_dirs)} (cost: the best of them)")
    print(f"reference: dt {ref['dt_s'] * 1e6:.2f} us, {ref['substeps']} substeps: held "
          f"{ref['held_force_n']:.4f} N, peak {ref['peak_contact_force_n']:.4f} N, first contact "
          f"{ref['first_contact_time_s']:.4f} s")
    print(f"{'dt_us':>8} {'substeps':>8} {'steps/s':>9} {'wall s/sim s':>12} {'held N':>9} "
          f"{'held err':>9} {'peak N':>9} {'contact s':>9}")
    for r in sorted(rows, key=lambda r: (r["substeps"], -r["dt_s"])):
        print(f"{r['dt_s'] * 1e6:8.2f} {r['substeps']:8d} {r['steps_per_s']:9.0f} "
              f"{r['wall_s_per_sim_s']:12.3f} {r['held_force_n']:9.4f} {r['held_err_n']:9.2e} "
              f"{r['peak_contact_force_n']:9.4f} {r['first_contact_time_s']:9.4f}")
    result = {"reference_id": ref["id"], "rows": rows}
    if iterations_dir:
        result["solver_iterations_rows"] = iterations(iterations_dir)
    (out_dir / "press.json").write_text(json.dumps(result, indent=1) + "\n")
    mujoco = load_mujoco(out_dir, ref)
    plot(rows, ref, out_dir / "press.png", mujoco)


def load_mujoco(out_dir, ref):
    """mujoco_press.json of OUT_DIR if present (printed here), else None."""
    path = out_dir / "mujoco_press.json"
    if not path.exists():
        return None
    mj = json.loads(path.read_text())
    mref = mj["reference"]
    print(f"\nMuJoCo {mj['mujoco']} (mujoco_press.json): reference {mref['integrator']} at dt "
          f"{mref['dt_s'] * 1e6:.2f} us, held {mref['held_force_n']:.4f} N; forcelab's "
          f"{ref['held_force_n']:.4f} N; model difference "
          f"{mref['held_force_n'] - ref['held_force_n']:+.4f} N")
    print(f"{'integrator':>12} {'dt_us':>8} {'wall s/sim s':>12} {'held N':>9} {'held err':>9} "
          f"{'peak N':>9} {'contact s':>9}")
    for r in mj["rows"]:
        if not r["stable"]:
            print(f"{r['integrator']:>12} {r['dt_s'] * 1e6:8.2f} unstable")
            continue
        print(f"{r['integrator']:>12} {r['dt_s'] * 1e6:8.2f} {r['wall_s_per_sim_s']:12.3f} "
              f"{r['held_force_n']:9.4f} {r['held_err_n']:9.2e} "
              f"{r['peak_contact_force_n']:9.4f} {r['first_contact_time_s']:9.4f}")
    return mj


def plot(rows, ref, path, mujoco=None):
    curves = []
    for n in sorted({r["substeps"] for r in rows}):
        pts = sorted((r for r in rows if r["substeps"] == n and r is not ref),
                     key=lambda r: -r["dt_s"])
        curves.append((f"{n} substep{'s' if n > 1 else ''}", "o-",
                       [(r["wall_s_per_sim_s"], r["held_err_n"]) for r in pts]))
    title = "arm_press: force after impact, forcelab (dt 196 / 98 / 49 / 24.5 us)"
    if mujoco:
        mref = mujoco["reference"]
        for name in dict.fromkeys(r["integrator"] for r in mujoco["rows"]):
            pts = sorted((r for r in mujoco["rows"] if r["integrator"] == name and r["stable"]),
                         key=lambda r: -r["dt_s"])
            curves.append((f"MuJoCo {name} (against its finest RK4)", "s--",
                           [(r["wall_s_per_sim_s"], r["held_err_n"]) for r in pts]))
        title += (f"\nand MuJoCo; references: forcelab {ref['held_force_n']:.2f} N, "
                  f"MuJoCo {mref['held_force_n']:.2f} N")
    loglog(path, curves, "held-force error against the finest run (N)", title)


def loglog(path, curves, ylabel, title):
    """A log-log plot of error against cost: `curves` of (label, style, [(cost, error)]),
    points with a zero error left out (the reference itself)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 5.0 + 0.2 * len(curves)))
    for label, style, pts in curves:
        pts = [(x, y) for x, y in pts if y > 0]
        ax.loglog([x for x, _ in pts], [y for _, y in pts], style, label=label)
    ax.set_xlabel("wall time per simulated second (s), whole run, one core")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    # Below the axes: the curves fill every corner of them.
    ax.legend(fontsize=8, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.14))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
