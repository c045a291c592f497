#!/usr/bin/env python3
"""Work-precision, the arm press (issue 15, item 1): force after impact against cost.

Usage: press.py OUT_DIR SWEEP_DIR [SWEEP_DIR ...]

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
log-log, one curve per substep count).
"""
import csv
import json
import math
import sys
from pathlib import Path

HOLD_FROM_S = 2.0


def held_force(log_csv):
    """Mean true contact force over t >= HOLD_FROM_S, N."""
    total, count = 0.0, 0
    with open(log_csv, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        t_col, f_col = header.index("time_s"), header.index("true_contact_force_n")
        for row in reader:
            if float(row[t_col]) >= HOLD_FROM_S:
                total += float(row[f_col])
                count += 1
    return total / count if count else math.nan


def variants(sweep_dir):
    sweep = json.loads((sweep_dir / "sweep.json").read_text())
    dts, subs = (axis["values"] for axis in sweep["axes"])
    out = []
    for row in sweep["rows"]:
        if row["status"] != "ok":
            raise SystemExit(f"variant {row['id']} ended {row['status']}: {row['error']}")
        s = row["summary"]
        i, j = row["positions"]
        out.append({
            "id": row["id"],
            "dt_s": dts[i],
            "substeps": subs[j],
            "held_force_n": held_force(sweep_dir / "runs" / row["id"] / "log.csv"),
            "peak_contact_force_n": s["peak_contact_force_n"],
            "first_contact_time_s": s["first_contact_time_s"],
            "wall_s_per_sim_s": s["wall_time_s"] / s["sim_time_s"],
            "steps_per_s": s["physics_steps"] / s["wall_time_s"],
        })
    return out


def main():
    out_dir, sweep_dirs = Path(sys.argv[1]), [Path(a) for a in sys.argv[2:]]
    rows = variants(sweep_dirs[0])
    for again in sweep_dirs[1:]:
        # The physics is deterministic: the rounds differ in their wall times only.
        for row, other in zip(rows, variants(again)):
            if (row["id"], row["held_force_n"]) != (other["id"], other["held_force_n"]):
                raise SystemExit(f"{again}: variant {other['id']} differs from the first round")
            if other["wall_s_per_sim_s"] < row["wall_s_per_sim_s"]:
                row["wall_s_per_sim_s"] = other["wall_s_per_sim_s"]
                row["steps_per_s"] = other["steps_per_s"]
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
    (out_dir / "press.json").write_text(json.dumps({"reference_id": ref["id"], "rows": rows},
                                                   indent=1) + "\n")
    plot(rows, ref, out_dir / "press.png")


def plot(rows, ref, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for n in sorted({r["substeps"] for r in rows}):
        pts = sorted((r for r in rows if r["substeps"] == n and r is not ref),
                     key=lambda r: -r["dt_s"])
        pts = [r for r in pts if r["held_err_n"] > 0]
        ax.loglog([r["wall_s_per_sim_s"] for r in pts], [r["held_err_n"] for r in pts],
                  "o-", label=f"{n} substep{'s' if n > 1 else ''}")
    ax.set_xlabel("wall time per simulated second (s), whole run, one core")
    ax.set_ylabel("held-force error against the finest run (N)")
    ax.set_title("arm_press: force after impact, forcelab (dt 196 / 98 / 49 / 24.5 us)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
