#!/usr/bin/env python3
"""Work-precision, the beam rig's impact (issue 28, item 5): peak and first contact against cost.

Usage: beam.py OUT_DIR SWEEP_DIR [SWEEP_DIR ...]

Reads the `forcelab sweep`s of bench/work_precision/beam.toml (one per round, the cost the best
of the rounds) and takes for every variant (substeps n, `timing.coriolis`) of its summary.json:
- the peak contact force (per 0.1 ms physics step: the step's contact impulse / dt) and the
  first-contact time (the end of the first step with contact);
- the cost: the run's wall time per simulated second (one core: the sweep runs with --jobs 1).
The reference is the finest variant (32 substeps, the explicit treatment: the default), a
self-convergence reference. Prints the table, writes beam.json and beam.png (peak error against
cost, log-log, one curve per treatment).

If OUT_DIR holds mujoco_beam.json (mujoco_beam.py: the same scene rebuilt in MuJoCo, measured on
the same 0.1 ms windows), its rows are printed after forcelab's and drawn as one dashed curve
per MuJoCo integrator and contact setting, each against MuJoCo's own finest RK4 run of that
contact setting.
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from press import best_of, loglog, summary_figures, sweep_variants  # noqa: E402  (shared)

REFERENCE = (32, "explicit")


def variants(sweep_dir):
    return [{"id": row["id"], "substeps": substeps, "coriolis": coriolis, **summary_figures(row)}
            for row, substeps, coriolis in sweep_variants(sweep_dir)]


def main():
    out_dir, sweep_dirs = Path(sys.argv[1]), [Path(a) for a in sys.argv[2:]]
    rows = best_of(sweep_dirs, variants, ("id", "peak_contact_force_n", "first_contact_time_s"))
    ref = next(r for r in rows if (r["substeps"], r["coriolis"]) == REFERENCE)
    for r in rows:
        r["peak_err_n"] = abs(r["peak_contact_force_n"] - ref["peak_contact_force_n"])
        r["peak_err_rel"] = r["peak_err_n"] / ref["peak_contact_force_n"]
        r["contact_time_err_s"] = abs(r["first_contact_time_s"] - ref["first_contact_time_s"])
    print(f"rounds: {len(sweep_dirs)} (cost: the best of them)")
    print(f"reference: {ref['substeps']} substeps, {ref['coriolis']}: peak "
          f"{ref['peak_contact_force_n']:.4f} N, first contact {ref['first_contact_time_s']:.4f} s")
    print(f"{'coriolis':>9} {'substeps':>8} {'steps/s':>9} {'wall s/sim s':>12} {'peak N':>9} "
          f"{'peak err':>9} {'rel':>7} {'contact s':>9} {'losses':>6}")
    for r in sorted(rows, key=lambda r: (r["coriolis"], r["substeps"])):
        print(f"{r['coriolis']:>9} {r['substeps']:8d} {r['steps_per_s']:9.0f} "
              f"{r['wall_s_per_sim_s']:12.3f} {r['peak_contact_force_n']:9.4f} "
              f"{r['peak_err_n']:9.2e} {r['peak_err_rel']:7.2%} {r['first_contact_time_s']:9.4f} "
              f"{r['contact_losses']:6d}")
    (out_dir / "beam.json").write_text(json.dumps({"reference_id": ref["id"], "rows": rows},
                                                  indent=1) + "\n")
    curves = [(f"forcelab, coriolis = {c}, 1-32 substeps", "o-",
               [(r["wall_s_per_sim_s"], r["peak_err_n"])
                for r in sorted(rows, key=lambda r: r["substeps"]) if r["coriolis"] == c])
              for c in dict.fromkeys(r["coriolis"] for r in rows)]
    title = (f"rate_tap: the beam's impact peak, 0.1 ms windows; forcelab reference "
             f"{ref['peak_contact_force_n']:.2f} N")
    curves += mujoco_curves(out_dir)
    loglog(out_dir / "beam.png", curves, "peak contact force error against the finest run (N)",
           title)


def mujoco_curves(out_dir):
    """mujoco_beam.json of OUT_DIR if present, printed here, as plot curves; else none."""
    path = out_dir / "mujoco_beam.json"
    if not path.exists():
        return []
    mj = json.loads(path.read_text())
    print(f"\nMuJoCo {mj['mujoco']} (mujoco_beam.json), on {mj['window_s'] * 1e3:.1f} ms windows:")
    for contact, mref in mj["references"].items():
        print(f"  contact {contact}: reference {mref['integrator']} at "
              f"{mref['dt_s'] * 1e6:.3f} us, peak {mref['peak_contact_force_n']:.4f} N, first "
              f"contact {mref['first_contact_time_s']:.4f} s")
    print(f"{'contact':>7} {'integrator':>12} {'dt_us':>8} {'wall s/sim s':>12} {'peak N':>9} "
          f"{'peak err':>9} {'rel':>7} {'contact s':>9} {'step s':>9}")
    curves = []
    for contact, mref in mj["references"].items():
        for name in dict.fromkeys(r["integrator"] for r in mj["rows"]):
            pts = sorted((r for r in mj["rows"] if r["integrator"] == name
                          and r["contact"] == contact), key=lambda r: -r["dt_s"])
            for r in pts:
                if not r["stable"]:
                    print(f"{contact:>7} {name:>12} {r['dt_s'] * 1e6:8.2f} unstable")
                    continue
                rel = r["peak_err_n"] / mref["peak_contact_force_n"]
                print(f"{contact:>7} {name:>12} {r['dt_s'] * 1e6:8.2f} "
                      f"{r['wall_s_per_sim_s']:12.3f} {r['peak_contact_force_n']:9.4f} "
                      f"{r['peak_err_n']:9.2e} {rel:7.2%} {r['first_contact_time_s']:9.4f} "
                      f"{r['first_contact_step_time_s']:9.6f}")
            curves.append((f"MuJoCo {name}, contact {contact}", "s--",
                           [(r["wall_s_per_sim_s"], r["peak_err_n"]) for r in pts
                            if r["stable"]]))
    return curves


if __name__ == "__main__":
    main()
