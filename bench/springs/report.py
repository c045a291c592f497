"""Tables of bench/springs/run.sh (and bench/second_order/run.sh): per case, each substep count
and treatment, the measured figure, its error against the 32-substep run of the reference
treatment, and the wall time per simulated second. Usage: report.py OUT_DIR [AXIS REFERENCE]
(the sweeps' parent; the treatment's sweep axis, default timing.springs, and its reference
value, default auto). Writes OUT_DIR/results.json."""

import csv
import json
import sys
from pathlib import Path


def held_force_n(run: Path) -> float:
    """Mean true contact force over the last 0.5 s of the run's log, N."""
    with open(run / "log.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    end = float(rows[-1]["time_s"])
    held = [float(r["true_contact_force_n"]) for r in rows if float(r["time_s"]) >= end - 0.5]
    return sum(held) / len(held)


def figures(run: Path) -> dict:
    """The figures of one run: held force, peak and first contact, wall time per sim s."""
    summary = json.loads((run / "summary.json").read_text())
    return {
        "held_force_n": held_force_n(run),
        "peak_contact_force_n": summary["peak_contact_force_n"],
        "first_contact_time_s": summary["first_contact_time_s"],
        "contact_losses": summary["contact_losses"],
        "wall_s_per_sim_s": summary["wall_time_s"] / summary["sim_time_s"],
        "steps_per_s": summary["physics_steps"] / summary["wall_time_s"],
    }


def main() -> None:
    out = Path(sys.argv[1])
    axis = sys.argv[2] if len(sys.argv) > 2 else "timing.springs"
    reference = sys.argv[3] if len(sys.argv) > 3 else "auto"
    name = axis.split(".")[-1]
    results = {}
    for case, keys in [
        ("press", ["held_force_n", "peak_contact_force_n"]),
        ("rate_tap", ["peak_contact_force_n", "first_contact_time_s"]),
        ("nominal_sim", ["first_contact_time_s", "peak_contact_force_n"]),
    ]:
        runs = {}
        with open(out / case / "sweep.csv", newline="") as f:
            for row in csv.DictReader(f):
                run = out / case / "runs" / row["id"]
                runs[(int(row["timing.substeps"]), row[axis])] = figures(run)
        ref = runs[(32, reference)]
        print(f"\n{case} (reference: 32 substeps, {reference})\n")
        print(f"| substeps | {name} | " + " | ".join(f"{k} (error)" for k in keys)
              + " | contact losses | wall s / sim s | steps/s |")
        print("|---|---|" + "---:|" * (len(keys) + 3))
        for (n, treatment), fig in sorted(runs.items()):
            cells = [f"{fig[k]:.5g} ({fig[k] - ref[k]:+.3g})" for k in keys]
            print(f"| {n} | {treatment} | " + " | ".join(cells)
                  + f" | {fig['contact_losses']} | {fig['wall_s_per_sim_s']:.3f} | {fig['steps_per_s']:,.0f} |")
        results[case] = {f"{n}/{s}": fig for (n, s), fig in runs.items()}
    (out / "results.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
