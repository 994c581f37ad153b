"""Closed-loop scenarios through fmpy: sanity bounds and reference-trajectory regression.

Each (scenario, controller, design) runs once per session. Bounds are the issue's requirements,
not fitted to results: stay within the 1 m corridor, no NaN, the ramp's safe speed profile
keeps tyre utilisation below 1 for controller 1; the default (actuator-aware) design meets the
accuracy targets of docs/controller.md §7 through both FMUs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.util import read_csv

from pathfmu import fmu as pf
from pathfmu import reference as ref
from pathfmu.designs import with_design
from pathfmu.run import RunRecord, run_scenario
from pathfmu.scenario import resolve_scenario

_CACHE: dict[tuple[str, int, str], RunRecord] = {}


@pytest.fixture(scope="session")
def run(plant_fmu, controller_fmu):  # noqa: ANN001, ANN201 - fixture returning a function
    """run(name, controller, design="default") -> RunRecord, cached for the session."""
    plant_info, controller_info = pf.load_info(plant_fmu), pf.load_info(controller_fmu)

    def _run(name: str, controller: int, design: str = "default") -> RunRecord:
        key = (name, controller, design)
        if key not in _CACHE:
            sc = with_design(resolve_scenario(name), design).with_overrides(controller=controller)
            _CACHE[key] = run_scenario(sc, plant_info=plant_info, controller_info=controller_info)
        return _CACHE[key]

    return _run


PAIRS = [(s, c) for s in ("dlc", "ramp") for c in (1, 2)]


@pytest.mark.parametrize("name, controller", PAIRS)
def test_run_completes_finite_in_corridor(run, name: str, controller: int) -> None:  # noqa: ANN001
    rec = run(name, controller)
    m = rec.metrics
    assert rec.result.error is None
    # the scenario durations are upper bounds: the run must end at the path's end
    assert rec.result.stopped, f"path end not reached within {rec.scenario.duration} s"
    assert rec.result.completed_steps == len(rec.result.data) < rec.scenario.n_steps
    assert m.finite
    assert m.max_ey <= 1.0, f"left the 1 m corridor: max |e_y| = {m.max_ey:.3f} m"
    assert m.corridor_pass


@pytest.mark.parametrize("name, controller", PAIRS)
def test_manoeuvre_is_completed(run, name: str, controller: int) -> None:  # noqa: ANN001
    d = run(name, controller).result.data
    if name == "dlc":
        assert d["X"][-1] > 160.0  # past the second lane change (straight after X = 160 m)
        assert abs(d["Y"][-1]) < 0.5  # back in the original lane
    else:
        # the ramp turns left by 90 deg + two 25.5 deg clothoids = 140.9 deg
        assert d["psi"][-1] == pytest.approx(math.radians(140.9), abs=math.radians(5))


def test_ramp_speed_profile_keeps_utilisation_below_one(run) -> None:  # noqa: ANN001
    m = run("ramp", 1).metrics
    assert m.max_util < 1.0, f"max tyre utilisation {m.max_util:.3f}"


def test_ramp_speed_profile_is_active(run) -> None:  # noqa: ANN001
    d = run("ramp", 1).result.data
    # 0.95 sqrt(0.35 g 45) = 11.8 m/s on the arc, below the 15 m/s start
    assert np.min(d["vx_ref"]) < 12.5
    assert d["vx_ref"][0] == pytest.approx(15.0, abs=0.5)


def test_dlc_reference_speed_is_constant(run) -> None:  # noqa: ANN001
    d = run("dlc", 1).result.data
    assert np.max(np.abs(d["vx_ref"] - 25.0)) < 1e-6


@pytest.mark.parametrize("name, controller", PAIRS)
def test_physical_sanity(run, name: str, controller: int) -> None:  # noqa: ANN001
    rec = run(name, controller)
    m = rec.metrics
    steer_max = float(rec.plant_parameters.get("steer_max", 0.6))
    assert m.max_delta <= steer_max + 1e-9
    assert m.max_beta < math.radians(10.0)
    assert m.max_steer_rate <= float(rec.plant_parameters.get("steer_rate_max", math.inf)) * 1.001
    assert 0.0 < m.vx_min and m.vx_max < 30.0


@pytest.mark.parametrize("name, controller, design", ref.REFERENCE_SCENARIOS)
def test_reference_trajectory(run, name: str, controller: int, design: str) -> None:  # noqa: ANN001
    path = ref.scenario_reference_path(name, controller, design)
    assert path.is_file(), f"{path} missing: run `python -m pathfmu.make_reference --scenarios` and review it"
    report = ref.band_violations(run(name, controller, design).result.data, read_csv(str(path)), ref.SCENARIO_BAND)
    bad = {k: v for k, v in report.items() if v["outside"]}
    assert not bad, f"{name} ctrl{controller} ({design}) outside the reference band: {bad}"


def test_default_design_meets_the_accuracy_targets_on_the_dlc(run) -> None:  # noqa: ANN001
    """Issue targets for the default controller on the DLC (docs/controller.md §7)."""
    m = run("dlc", 1).metrics
    assert m.finite and m.corridor_pass
    assert m.max_ey <= 0.05, m.max_ey
    assert m.rms_ey <= 0.015, m.rms_ey
    assert math.degrees(m.rms_epsi) <= 0.5, math.degrees(m.rms_epsi)


def test_default_design_meets_the_accuracy_target_on_the_ramp(run) -> None:  # noqa: ANN001
    m = run("ramp", 1).metrics
    assert m.finite and m.corridor_pass
    assert m.max_ey <= 0.05, m.max_ey
    assert m.max_util < 1.0, m.max_util


@pytest.mark.parametrize("name", ["dlc", "ramp"])
def test_default_design_is_more_accurate_than_the_papers(run, name: str) -> None:  # noqa: ANN001
    for c in (1, 2):
        new, paper = run(name, c).metrics, run(name, c, "paper").metrics
        assert new.max_ey < paper.max_ey and new.rms_ey < paper.rms_ey, (name, c, new.max_ey, paper.max_ey)


def test_extra_controllers_complete(run, controller_info) -> None:  # noqa: ANN001
    extra = [c for c in pf.controller_options(controller_info) if c > 2]
    if not extra:
        pytest.skip("this PathController.fmu offers only controllers 1 and 2")
    for c in extra:
        for name in ("dlc", "ramp"):
            m = run(name, c).metrics
            assert m.finite, (name, c)
            assert m.corridor_pass, f"{name} controller {c}: max |e_y| = {m.max_ey:.3f} m"


def test_user_scenario_file_with_csv_path(tmp_path, plant_fmu, controller_fmu) -> None:  # noqa: ANN001
    """A scenario written by a user: own CSV path (straight then R = 80 m left arc), JSON format."""
    import json

    s = np.linspace(0.0, 150.0, 301)
    x = np.where(s < 50.0, s, 50.0 + 80.0 * np.sin((s - 50.0) / 80.0))
    y = np.where(s < 50.0, 0.0, 80.0 * (1.0 - np.cos((s - 50.0) / 80.0)))
    (tmp_path / "paths").mkdir()
    with open(tmp_path / "paths" / "bend.csv", "w") as f:
        f.write("x,y\n")
        for xi, yi in zip(x, y):
            f.write(f"{xi:.6f},{yi:.6f}\n")
    spec = {"scenario": {"name": "bend", "duration": 6.0, "controller": 1},
            "road": {"mu": 0.9}, "plant": {"m": 1500.0, "vx0": 15.0},
            "controller": {"path": "paths/bend.csv", "v_cruise": 15.0, "mu_est": 0.9}}
    (tmp_path / "bend.json").write_text(json.dumps(spec))
    from pathfmu import cli

    code = cli.main(["run", str(tmp_path / "bend.json"), "--out", str(tmp_path / "out"), "--progress", "off",
                             "--fmu-dir", str(plant_fmu.parent)])
    assert code == 0
    summary = json.loads((tmp_path / "out" / "bend_ctrl1.json").read_text())
    m = summary["metrics"]
    assert m["finite"] and m["corridor_pass"]
    assert summary["controller_parameters"]["path"].endswith("bend.csv")
    assert summary["plant_parameters"]["m"] == 1500.0
    d = read_csv(str(tmp_path / "out" / "bend_ctrl1.csv"))
    assert d["psi"][-1] > 0.3  # it followed the left arc (about 0.5 rad of heading by 6 s)
