"""VehiclePlant through fmpy.simulate_fmu (Co-Simulation) against reviewed reference CSVs.

Manoeuvre and band are defined once in pathfmu.reference; regenerate the CSVs with
`python -m pathfmu.make_reference --plant` after an intended model change, and review them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy.util import read_csv

from pathfmu import fmu as pf
from pathfmu import reference as ref
from pathfmu.make_reference import single_track_yaw_rate


_RUNS: dict[int, np.ndarray] = {}


def _simulate(plant_fmu: Path, model: int) -> np.ndarray:
    if model not in _RUNS:
        _RUNS[model] = ref.simulate_step_steer(plant_fmu, model)
    return _RUNS[model]


@pytest.fixture(scope="module", params=(1, 2), ids=("model1", "model2"))
def step_steer(request: pytest.FixtureRequest, plant_fmu: Path) -> tuple[int, np.ndarray]:
    """(model, result) of the reference step steer."""
    return request.param, _simulate(plant_fmu, request.param)


def _reference(model: int) -> np.ndarray:
    path = ref.plant_reference_path(model)
    assert path.is_file(), f"{path} missing: run `python -m pathfmu.make_reference --plant` and review it"
    return read_csv(str(path))


def test_step_steer_within_reference_band(step_steer: tuple[int, np.ndarray]) -> None:
    model, res = step_steer
    report = ref.band_violations(res, _reference(model), ref.PLANT_BAND)
    bad = {k: v for k, v in report.items() if v["outside"]}
    assert not bad, f"model {model} outside the band: {bad}"


def test_band_detects_a_five_percent_yaw_rate_change(step_steer: tuple[int, np.ndarray]) -> None:
    model, res = step_steer
    perturbed = res.copy()
    perturbed["r"] = perturbed["r"] * 1.05
    report = ref.band_violations(perturbed, _reference(model), ref.PLANT_BAND)
    assert report["r"]["outside"] > 0


def test_band_detects_a_truncated_run(step_steer: tuple[int, np.ndarray]) -> None:
    model, res = step_steer
    report = ref.band_violations(res[: len(res) // 2], _reference(model), ref.PLANT_BAND)
    assert report["vx"]["outside"] > 0


def test_single_track_steady_yaw_rate_matches_eq6(plant_fmu: Path, plant_info: pf.FmuInfo) -> None:
    """model 1 is the linear single-track model: its steady yaw rate is paper eq. 6 exactly."""
    res = _simulate(plant_fmu, 1)
    params = plant_info.start_values(("parameter",))
    r_th = single_track_yaw_rate(params, float(res["vx"][-1]), ref.STEP_STEER_ANGLE)
    assert res["r"][-1] == pytest.approx(r_th, rel=0.02)


def test_no_response_before_the_step(step_steer: tuple[int, np.ndarray]) -> None:
    _, res = step_steer
    before = res["time"] < ref.STEP_STEER_TIME
    assert np.max(np.abs(res["r"][before])) < 1e-9
    assert np.max(np.abs(res["Y"][before])) < 1e-9
