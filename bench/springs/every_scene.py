"""The table of bench/springs/every_scene.sh: per scene, each summary figure with the implicit
springs (before) → the default (now), the 32-substep run in brackets, and ✓ where now is at least
as close to it as before. Usage: every_scene.py OUT_DIR."""

import json
import sys
from pathlib import Path

KEYS = ["peak_contact_force_n", "final_force_n", "first_contact_time_s", "contact_losses"]


def load(out: Path, scene: str, variant: str):
    path = out / f"{scene}.{variant}" / "summary.json"
    return json.loads(path.read_text()) if path.exists() else None


def number(summary: dict, key: str):
    value = summary.get(key)
    return value if isinstance(value, (int, float)) else None


def cell(before, now, ref, key: str) -> str:
    if before is None and now is None:
        return "–"
    text = lambda v: "–" if v is None else f"{v:.4g}"
    mark = ""
    if None not in (before, now, ref) and key != "contact_losses":
        mark = " ✓" if abs(now - ref) <= abs(before - ref) + 1e-9 else " ✗"
    return f"{text(before)} → {text(now)} ({text(ref)}){mark}"


def main() -> None:
    out = Path(sys.argv[1])
    scenes = sorted({p.name.rsplit(".", 1)[0] for p in out.iterdir() if p.is_dir()})
    print("| scene | status | " + " | ".join(KEYS) + " |")
    print("|---|---|" + "---|" * len(KEYS))
    for scene in scenes:
        runs = [load(out, scene, v) for v in ("implicit", "auto", "ref")]
        if None in runs:
            print(f"| {scene} | missing run | " + " | ".join("–" for _ in KEYS) + " |")
            continue
        status = "/".join(r["status"] for r in runs)
        cells = [cell(*(number(r, k) for r in runs), k) for k in KEYS]
        name = scene.removeprefix("scenes_").removesuffix("_toml")
        print(f"| {name} | {status} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
