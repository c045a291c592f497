"""Chiu & Lee's surface-location uncertainty as a sweep from Python, its results in polars.

    python examples/python/jic_sweep.py [OUT_DIR]

Writes a sweep file into OUT_DIR (the JIC of scenes/jic/nominal_sim.toml with the block's face
−10°, 0° and +10° off the expected place, as scenes/jic/sweeps/offset_environment.toml does
over 9 offsets and 3 materials), runs it with ``forcelab.sweep`` (each variant in its own
process, 2 at a time) and prints the final and peak force of each variant as a polars table.
Prints "ok" when every variant ended ok and the JIC held its 4 N within 10 %, as in Fig. 6.
Needs polars (``pip install polars``).
"""

import math
import sys
from pathlib import Path

import forcelab

REPO = Path(__file__).resolve().parents[2]
OFFSETS_DEG = [-10.0, 0.0, 10.0]
BEAM_M = 0.4


def face(theta_deg: float) -> str:
    """The block's face θ off the expected place: its point on the 0.40 m beam and its normal."""
    t = math.radians(theta_deg)
    point = [BEAM_M * math.cos(t), BEAM_M * math.sin(t), 0.0]
    normal = [math.sin(t), -math.cos(t), 0.0]
    return f"[{point}, {normal}]"


def write_sweep(out: Path) -> Path:
    """The sweep file: one axis setting the face's point and normal together."""
    base = REPO / "scenes" / "jic" / "nominal_sim.toml"
    values = ",\n    ".join(face(t) for t in OFFSETS_DEG)
    text = f'''base = "{base}"

[[axis]]
name = "d0_deg"
keys = ["environment.surface_point_m", "environment.surface_normal"]
labels = {OFFSETS_DEG}
values = [
    {values},
]
'''
    path = out / "jic_offsets.toml"
    path.write_text(text)
    return path


def main() -> int:
    import polars as pl

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "out" / "jic_sweep_py"
    out.mkdir(parents=True, exist_ok=True)
    result = forcelab.sweep(write_sweep(out), jobs=2, out=out / "sweep")
    table = result.to_polars().select(["d0_deg", "status", "final_force_n", "peak_contact_force_n"])
    print(table)
    held = table.filter(pl.col("status") == "ok")["final_force_n"]
    if result.ok and len(held) == len(OFFSETS_DEG) and all(abs(f - 4.0) < 0.4 for f in held):
        print("ok")
        return 0
    print(f"not ok: {result.counts}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
