"""Tuning a force gain with scipy.optimize over runs.

    python examples/python/tune_force_gain.py [OUT_DIR]

Volpe & Khosla's proportional explicit force control (eq. 1, scenes/volpe/proportional_force.toml:
the DD Arm II pressing the aluminium block through the Lord sensor at 300 Hz): the gain K_fp
that minimises the RMS force error of the 10 N press, found by ``scipy.optimize.minimize_scalar``
(bounded), each evaluation one ``forcelab.run`` of the scene with ``controller.params.kfp``
set. Prints each evaluation and the optimum, and "ok" when the optimum's error is below the
scene's own gain's. Needs scipy (``pip install scipy``).
"""

import sys
from pathlib import Path

import forcelab

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "scenes" / "volpe" / "proportional_force.toml"
METRIC = "rms_force_error_n"


def main() -> int:
    from scipy.optimize import minimize_scalar

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "out" / "tune_force_gain_py"
    base = forcelab.load_scene(SCENE)
    evaluations = []

    def error_n(kfp: float) -> float:
        scene = base.copy()
        scene["controller.params.kfp"] = float(kfp)
        result = forcelab.run(scene, out=out / f"kfp_{kfp:.4f}", progress=False)
        error = result.summary[METRIC] if result.ok else float("inf")
        evaluations.append((kfp, error))
        print(f"K_fp = {kfp:.4f}: {METRIC} = {error:.4f} N ({result.status})")
        return error

    start = error_n(base["controller.params.kfp"])
    best = minimize_scalar(error_n, bounds=(0.05, 4.0), method="bounded",
                           options={"maxiter": 8, "xatol": 0.02})
    print(f"optimum K_fp = {best.x:.4f}: {best.fun:.4f} N after {len(evaluations)} runs "
          f"(the scene's {base['controller.params.kfp']}: {start:.4f} N)")
    if best.fun <= start:
        print("ok")
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main())
