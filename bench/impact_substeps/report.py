"""Tables of bench/impact_substeps/run.sh: per case, each setting (substeps, impact substeps,
window), the measured figures with their errors against the case's 32-substep run without
impact substeps, the steps run with the impact substeps, and the cost. Usage: report.py
OUT_DIR (the sweeps' parent). Writes OUT_DIR/results.json."""

import csv
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "springs"))
from report import figures  # noqa: E402  (the figures of one run, as bench/springs reads them)

CASES = [
    ("press", ["held_force_n", "peak_contact_force_n"]),
    ("rate_tap", ["peak_contact_force_n", "first_contact_time_s"]),
    ("nominal_sim", ["first_contact_time_s", "peak_contact_force_n"]),
]


def runs(sweep: Path):
    """(substeps, impact substeps or None, window or None, figures) of each run of a sweep."""
    with open(sweep / "sweep.csv", newline="") as f:
        for row in csv.DictReader(f):
            run = sweep / "runs" / row["id"]
            fig = figures(run)
            summary = json.loads((run / "summary.json").read_text())
            fig["impact_refined_steps"] = summary["impact_refined_steps"]
            fig["physics_steps"] = summary["physics_steps"]
            impact = row.get("timing.impact_substeps")
            window = row.get("timing.impact_window_s")
            yield (int(row["timing.substeps"]), int(impact) if impact else None,
                   float(window) if window else None, fig)


def main() -> None:
    out = Path(sys.argv[1])
    results = {}
    for case, keys in CASES:
        rows = [r for name in (f"{case}_base", case, f"{case}_window")
                if (out / name).exists() for r in runs(out / name)]
        ref = next(fig for n, impact, _, fig in rows if n == 32 and impact is None)
        print(f"\n{case} (reference: 32 substeps, no impact substeps)\n")
        print("| substeps | impact substeps | window s | " +
              " | ".join(f"{k} (error)" for k in keys) +
              " | refined steps | contact losses | wall s / sim s | steps/s |")
        print("|---:|---:|---:|" + "---:|" * (len(keys) + 4))
        for n, impact, window, fig in rows:
            cells = [f"{fig[k]:.5g} ({fig[k] - ref[k]:+.3g})" for k in keys]
            refined = fig["impact_refined_steps"]
            window_text = "–" if impact is None else f"{window if window is not None else 0.1:g}"
            print(f"| {n} | {impact or '–'} | {window_text} | " + " | ".join(cells)
                  + f" | {'–' if refined is None else refined} | {fig['contact_losses']} "
                  f"| {fig['wall_s_per_sim_s']:.3f} | {fig['steps_per_s']:,.0f} |")
        results[case] = [{"substeps": n, "impact_substeps": impact, "impact_window_s": window,
                          **fig} for n, impact, window, fig in rows]
    (out / "results.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
