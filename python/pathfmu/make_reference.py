"""Regenerate the reference CSVs in ``tests/python/reference/`` from the packaged FMUs.

Run after an intended change of the plant or controller, then *review* before committing:
the script prints the checks below and writes review plots to ``results/reference_review/``.

- plant step steer, model 1 and 2 (see :mod:`pathfmu.reference`): prints the steady yaw rate
  against the single-track prediction r = vx·δ/(L + K·vx²) (paper eq. 6) using the plant's own
  m, lf, lr, Cf, Cr and the speed at the end of the run;
- closed-loop scenarios dlc and ramp with controllers 1 and 2, the default design and the
  paper's (:mod:`pathfmu.designs`): prints the metrics.

Usage: ``.venv/bin/python -m pathfmu.make_reference [--plant] [--scenarios]`` (default both;
``scripts/make_reference.py`` is a thin wrapper kept for one release).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from fmpy.util import write_csv

from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu import reference as ref
from pathfmu.designs import with_design
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario

REVIEW_DIR = paths.results_dir() / "reference_review"


def single_track_yaw_rate(params: dict, vx: float, delta: float) -> float:
    """Steady-state yaw rate of the linear single-track model (paper eq. 6, errata 1)."""
    m, lf, lr, cf, cr = (float(params[k]) for k in ("m", "lf", "lr", "Cf", "Cr"))
    L = lf + lr
    K = m * (cr * lr - cf * lf) / (cf * cr * L)
    return vx * delta / (L + K * vx * vx)


def make_plant(plant_fmu: Path) -> None:
    """Plant step-steer references for model 1 and 2, with a theory check printed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    info = pf.load_info(plant_fmu)
    params = info.start_values(("parameter",))
    fig, axes = plt.subplots(3, 2, figsize=(11, 8))
    for model in (1, 2):
        res = ref.simulate_step_steer(plant_fmu, model)
        out = ref.plant_reference_path(model)
        out.parent.mkdir(parents=True, exist_ok=True)
        write_csv(str(out), res)
        vx_end, r_end = float(res["vx"][-1]), float(res["r"][-1])
        r_th = single_track_yaw_rate(params, vx_end, ref.STEP_STEER_ANGLE)
        print(f"model {model}: wrote {out}")
        print(f"  end: vx {vx_end:.3f} m/s, r {r_end:.5f} rad/s, single-track steady r at that vx "
              f"{r_th:.5f} rad/s ({100 * (r_end / r_th - 1):+.2f} %), ay {res['ay'][-1]:.3f} m/s^2, "
              f"beta {math.degrees(res['beta'][-1]):.3f} deg, delta {math.degrees(res['delta'][-1]):.3f} deg")
        for ax, name in zip(axes.flat, ("r", "vy", "ay", "delta", "vx", "Y")):
            ax.plot(res["time"], res[name], label=f"model {model}")
            ax.set_title(name)
            ax.grid(True)
    axes.flat[0].legend()
    fig.suptitle("VehiclePlant 2 deg step steer at 20 m/s (reference review)")
    fig.tight_layout()
    REVIEW_DIR.mkdir(parents=True, exist_ok=True)
    fig.savefig(REVIEW_DIR / "plant_step_steer.png", dpi=90)
    plt.close(fig)


def make_scenarios() -> None:
    """Closed-loop references for dlc and ramp, controllers 1 and 2, both designs."""
    for name, controller, design in ref.REFERENCE_SCENARIOS:
        scenario = with_design(resolve_scenario(name), design).with_overrides(controller=controller)
        record = run_scenario(scenario, stop_on_error=True)
        data = ref.resample(record.result.data, ref.SCENARIO_COLUMNS, ref.SCENARIO_SAMPLE)
        out = ref.scenario_reference_path(name, controller, design)
        write_csv(str(out), data)
        m = record.metrics
        print(f"{name} ctrl{controller} ({design}): wrote {out} ({len(data)} rows); RMS e_v {m.rms_ev:.4f} "
              f"e_y {m.rms_ey:.4f} e_psi {m.rms_epsi:.5f}; max|e_y| {m.max_ey:.3f} util {m.max_util:.3f} "
              f"corridor {'PASS' if m.corridor_pass else 'FAIL'}")


def main(argv: list[str] | None = None) -> int:
    """Entry point."""
    parser = argparse.ArgumentParser(prog="python -m pathfmu.make_reference", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--plant", action="store_true", help="only the plant step-steer references")
    parser.add_argument("--scenarios", action="store_true", help="only the closed-loop scenario references")
    args = parser.parse_args(argv)
    both = not (args.plant or args.scenarios)
    if args.plant or both:
        make_plant(pf.require_fmu(pf.PLANT_NAME))
    if args.scenarios or both:
        make_scenarios()
    print("review the numbers above and results/reference_review/ before committing", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
