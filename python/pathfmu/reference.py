"""Reference manoeuvres and tolerance bands shared by :mod:`pathfmu.make_reference` and the tests.

One definition of each reference run lives here, so the generator and the regression tests
cannot drift apart:

- plant step steer (``plant_step_steer_model{1,2}.csv``): VehiclePlant alone through
  ``fmpy.simulate_fmu`` (Co-Simulation), vx0 = 20 m/s, μ = 1, flat road, no longitudinal force,
  road-wheel command δ_cmd = 0 until 0.5 s then 2°, 5 s, communication step 10 ms;
- closed-loop scenarios (``scenario_<name>_ctrl<N>.csv`` with the default design,
  ``scenario_<name>_ctrl<N>_paper.csv`` with the paper's, :mod:`pathfmu.designs`): the named
  scenario through :func:`pathfmu.run.run_scenario`, a subset of columns resampled every 50 ms.

Band: a sample passes when |y − y_ref| <= atol_frac · range(y_ref) + rtol · |y_ref| + 1e-9, where
range is max − min of the reference signal (see :data:`PLANT_BAND`, :data:`SCENARIO_BAND`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pathfmu import paths

REFERENCE_DIR = paths.reference_dir()
"""The reviewed reference CSVs (``tests/python/reference`` of the checkout)."""

STEP_STEER_TIME = 0.5
STEP_STEER_ANGLE = math.radians(2.0)
STEP_STEER_DURATION = 5.0
STEP_STEER_VX0 = 20.0
STEP = 0.01

PLANT_COLUMNS = ("X", "Y", "psi", "vx", "vy", "r", "ay", "beta", "delta")
SCENARIO_COLUMNS = ("X", "Y", "psi", "vx", "vy", "r", "beta", "delta", "delta_cmd", "Fx_cmd",
                    "e_y", "e_psi", "s", "vx_ref")
SCENARIO_SAMPLE = 0.05
REFERENCE_SCENARIOS = tuple((name, c, design) for design in ("default", "paper")
                            for name in ("dlc", "ramp") for c in (1, 2))
"""(scenario, controller, design) of every closed-loop reference."""


@dataclass(frozen=True)
class Band:
    """Tolerance band: atol_frac of the reference signal's range plus rtol of its magnitude."""

    atol_frac: float
    rtol: float


PLANT_BAND = Band(atol_frac=0.005, rtol=0.001)
"""Open-loop plant: 0.5 % of range + 0.1 % relative."""

SCENARIO_BAND = Band(atol_frac=0.02, rtol=0.01)
"""Closed loop: 2 % of range + 1 % relative."""


def step_steer_input() -> np.ndarray:
    """fmpy input signal of the step-steer manoeuvre (repeated time = discontinuity)."""
    rows = [
        (0.0, 0.0, 0.0, 1.0, 0.0),
        (STEP_STEER_TIME, 0.0, 0.0, 1.0, 0.0),
        (STEP_STEER_TIME, STEP_STEER_ANGLE, 0.0, 1.0, 0.0),
        (STEP_STEER_DURATION, STEP_STEER_ANGLE, 0.0, 1.0, 0.0),
    ]
    dtype = [("time", np.float64), ("delta_cmd", np.float64), ("Fx_cmd", np.float64),
             ("mu", np.float64), ("grade", np.float64)]
    return np.array(rows, dtype=dtype)


def simulate_step_steer(plant_fmu: Path, model: int) -> np.ndarray:
    """Run the plant step steer with ``model`` (1 single-track, 2 two-track) through fmpy."""
    from fmpy import simulate_fmu

    return simulate_fmu(
        str(plant_fmu),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=STEP_STEER_DURATION,
        output_interval=STEP,
        start_values={"model": model, "vx0": STEP_STEER_VX0},
        input=step_steer_input(),
        output=list(PLANT_COLUMNS),
    )


def plant_reference_path(model: int) -> Path:
    """Reference CSV of the plant step steer for ``model``."""
    return REFERENCE_DIR / f"plant_step_steer_model{model}.csv"


def scenario_reference_path(name: str, controller: int, design: str = "default") -> Path:
    """Reference CSV of a closed-loop scenario run with ``design`` (:mod:`pathfmu.designs`)."""
    suffix = "" if design == "default" else f"_{design}"
    return REFERENCE_DIR / f"scenario_{name}_ctrl{controller}{suffix}.csv"


def resample(data: np.ndarray, columns: tuple[str, ...], interval: float) -> np.ndarray:
    """Every ``interval`` seconds of a fixed-step result (rows whose time is a multiple)."""
    t = data["time"]
    stride = max(int(round(interval / float(t[1] - t[0]))), 1) if len(t) > 1 else 1
    picked = data[::stride]
    out = np.zeros(len(picked), dtype=[("time", np.float64)] + [(c, np.float64) for c in columns])
    out["time"] = picked["time"]
    for c in columns:
        out[c] = picked[c]
    return out


def band_violations(result: np.ndarray, reference: np.ndarray, band: Band) -> dict[str, Any]:
    """Per column of the reference: number of samples outside the band and the worst excess.

    Compares at the reference's time points (the result is interpolated linearly); a result that
    is shorter than the reference counts every missing sample as a violation.
    """
    t_ref = reference["time"]
    t = result["time"]
    report: dict[str, Any] = {}
    covered = t_ref <= t[-1] + 1e-9
    for name in reference.dtype.names:
        if name == "time":
            continue
        y_ref = reference[name]
        if name not in result.dtype.names:
            report[name] = {"outside": len(y_ref), "worst": math.inf, "reason": "column missing"}
            continue
        y = np.interp(t_ref, t, result[name])
        tol = band.atol_frac * float(np.ptp(y_ref)) + band.rtol * np.abs(y_ref) + 1e-9
        err = np.abs(y - y_ref)
        bad = (err > tol) | ~np.isfinite(y) | ~covered
        worst = float(np.max(err - tol)) if np.any(bad) else 0.0
        report[name] = {"outside": int(np.sum(bad)), "worst": worst,
                        "first_time": float(t_ref[np.argmax(bad)]) if np.any(bad) else None}
    return report
