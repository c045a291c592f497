"""Table of bench/plant_speed/run.sh: best-of steps/s per side, the ratio, and how far the
physical results (every numeric log column, the summary's peak contact force) moved."""
import csv
import json
import sys
from pathlib import Path

WALL_COLUMNS = {"wall_time_s"}


def summary(path):
    return json.loads((path / "summary.json").read_text())


def log_rows(path):
    with open(path / "log.csv", newline="") as f:
        return list(csv.reader(f))


def max_log_difference(a, b):
    """Largest absolute difference over the numeric log columns, with the column's name."""
    ra, rb = log_rows(a), log_rows(b)
    if ra[0] != rb[0] or len(ra) != len(rb):
        return (float("nan"), "log shapes differ")
    worst = (0.0, "")
    for row_a, row_b in zip(ra[1:], rb[1:]):
        for name, x, y in zip(ra[0], row_a, row_b):
            try:
                d = abs(float(x) - float(y))
            except ValueError:
                continue
            if d > worst[0]:
                worst = (d, name)
    return worst


def main():
    out, repeats, base_rev, names = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4:]
    rows = []
    for name in names:
        side = {}
        for s in ("base", "new"):
            runs = [summary(out / f"{name}.{s}.{i}") for i in range(repeats)]
            best = min(r["wall_time_s"] for r in runs)
            steps = runs[0]["physics_steps"]
            side[s] = {
                "physics_steps": steps,
                "best_wall_s": best,
                "steps_per_s": steps / best,
                "real_time_factor": runs[0]["sim_time_s"] / best,
                "peak_contact_force_n": runs[0].get("peak_contact_force_n"),
            }
        diff, column = max_log_difference(out / f"{name}.base.0", out / f"{name}.new.0")
        rows.append({"case": name, "base": side["base"], "new": side["new"],
                     "speedup": side["base"]["best_wall_s"] / side["new"]["best_wall_s"],
                     "max_log_difference": diff, "max_log_difference_column": column})
    (out / "results.json").write_text(json.dumps({"base_rev": base_rev, "repeats": repeats,
                                                   "cases": rows}, indent=2))
    print(f"base: {base_rev}   new: this checkout   best of {repeats}, one core each")
    print(f"{'case':<14}{'base steps/s':>14}{'new steps/s':>14}{'speed-up':>10}{'new RTF':>9}"
          f"{'peak F base → new (N)':>26}   largest log difference")
    for r in rows:
        b, n = r["base"], r["new"]
        peak = f"{b['peak_contact_force_n']:.4f} → {n['peak_contact_force_n']:.4f}"
        print(f"{r['case']:<14}{b['steps_per_s']:>14,.0f}{n['steps_per_s']:>14,.0f}"
              f"{r['speedup']:>9.2f}×{n['real_time_factor']:>9.2f}{peak:>26}   "
              f"{r['max_log_difference']:.2e} ({r['max_log_difference_column']})")


if __name__ == "__main__":
    main()
