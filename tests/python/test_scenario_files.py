"""Scenario files: the shipped dlc/ramp definitions, the file format's checks, --set overrides."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import pathfmu.run as pathfmu_run
from pathfmu import cli
from pathfmu.scenario import (
    Scenario,
    ScenarioError,
    load_scenario,
    named_scenarios,
    resolve_scenario,
    schedule_value,
    scenario_from_dict,
)


def test_named_scenarios_present() -> None:
    assert {"dlc", "ramp"} <= set(named_scenarios())


def test_dlc_matches_paper_section_4_1() -> None:
    sc = resolve_scenario("dlc")
    assert schedule_value(sc.mu, 0.0) == 0.75
    assert sc.plant["m"] == 1410.0 and sc.plant["vx0"] == 25.0
    assert sc.controller_params["v_cruise"] == 25.0
    assert sc.controller_params["m_nom"] == 1200.0 and sc.controller_params["Iz_nom"] == 1081.0
    assert sc.controller_params["path"] == "dlc"
    assert sc.step == 0.01 and sc.coupling == "gauss-seidel" and sc.corridor == 1.0
    assert sc.stop_at_path_end
    assert sc.plant["tyre_lky"] == 0.8  # the documented cornering-stiffness mismatch


def test_ramp_matches_paper_section_4_2() -> None:
    sc = resolve_scenario("ramp")
    assert schedule_value(sc.mu, 0.0) == 0.35
    assert sc.controller_params["mu_est"] == 0.35
    assert sc.plant["vx0"] == 15.0 and sc.plant["m"] == 1410.0
    assert sc.controller_params["path"] == "ramp"


def test_unknown_scenario_name_lists_known_ones() -> None:
    with pytest.raises(ScenarioError, match="dlc"):
        resolve_scenario("no_such_scenario")


def test_schedule_piecewise_constant() -> None:
    sc = scenario_from_dict({"scenario": {"duration": 2.0}, "road": {"mu": [[1.0, 0.3], [0.0, 0.9]]}})
    assert sc.mu == ((0.0, 0.9), (1.0, 0.3))
    assert schedule_value(sc.mu, 0.999) == 0.9 and schedule_value(sc.mu, 1.0) == 0.3


@pytest.mark.parametrize(
    "data, message",
    [
        ({"scenario": {}}, "duration"),
        ({"scenario": {"duration": 1.0, "step": 0.0}}, "step"),
        ({"scenario": {"duration": 1.0, "coupling": "parallel"}}, "coupling"),
        ({"scenario": {"duration": 1.0, "durration": 2}}, "durration"),
        ({"scenario": {"duration": 1.0}, "roads": {}}, "roads"),
        ({"scenario": {"duration": 1.0}, "road": {"mu": "wet"}}, "road.mu"),
        ({"scenario": {"duration": 1.0}, "road": {"mu": [[0.0]]}}, "road.mu"),
        ({"scenario": {"duration": 1.0}, "controller": {"controller": 2}}, "scenario.controller"),
        ({"scenario": {"duration": 1.0, "corridor": -1}}, "corridor"),
        ({"scenario": {"duration": 0.001, "step": 0.01}}, "duration"),
    ],
)
def test_invalid_scenarios_say_what_is_wrong(data: dict, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        scenario_from_dict(data)


def test_json_and_toml_files_load_the_same(tmp_path: Path) -> None:
    data = {"scenario": {"name": "x", "duration": 3.0, "controller": 2}, "road": {"mu": 0.5},
            "plant": {"m": 1500.0}, "controller": {"path": "paths/my.csv"}}
    (tmp_path / "x.json").write_text(json.dumps(data))
    (tmp_path / "x.toml").write_text(
        '[scenario]\nname = "x"\nduration = 3.0\ncontroller = 2\n[road]\nmu = 0.5\n'
        '[plant]\nm = 1500.0\n[controller]\npath = "paths/my.csv"\n'
    )
    a, b = load_scenario(tmp_path / "x.json"), load_scenario(tmp_path / "x.toml")
    assert a.to_dict()["plant"] == b.to_dict()["plant"] == {"m": 1500.0}
    # a CSV path is resolved relative to the scenario file, built-in names are kept
    assert a.controller_params["path"] == str((tmp_path / "paths/my.csv").resolve())
    assert a.controller == b.controller == 2


def test_broken_toml_is_a_scenario_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[scenario\nduration = 1")
    with pytest.raises(ScenarioError, match="cannot parse"):
        load_scenario(bad)


def test_set_overrides_typed_values() -> None:
    sc = pathfmu_run.apply_sets(resolve_scenario("dlc"),
                                ["plant.m=1500", "controller.mu_est=0.5", "road.mu=0.5",
                                 "scenario.duration=2.5", "controller.path=ramp"])
    assert sc.plant["m"] == 1500 and sc.controller_params["mu_est"] == 0.5
    assert schedule_value(sc.mu, 0.0) == 0.5 and sc.duration == 2.5
    assert sc.controller_params["path"] == "ramp"


@pytest.mark.parametrize("item", ["plant.m", "m=1500", "vehicle.m=1"])
def test_set_rejects_malformed(item: str) -> None:
    with pytest.raises(ScenarioError):
        pathfmu_run.apply_sets(resolve_scenario("dlc"), [item])


def test_cli_help_states_coupling(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["run", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "gauss-seidel" in out and "jacobi" in out and "delay" in out


def test_scenario_n_steps() -> None:
    assert Scenario(name="a", duration=8.0, step=0.01).n_steps == 800


# --- The scenario suite (issue 10): the new files, their values and runs through both masters ---

SUITE = ("dlc_mu1", "dlc_mu05", "iso3888_2", "slalom", "mixed_road")


@pytest.mark.parametrize("name", SUITE)
def test_suite_files_state_their_sources(name: str) -> None:
    sc = resolve_scenario(name)
    text = Path(sc.source).read_text()
    header = text.split("[scenario]")[0]
    assert "Where the numbers come from" in header and f"pathfmu run {name}" in header
    assert sc.name == name and sc.stop_at_path_end and sc.step == 0.01
    # The model mismatch of dlc.toml on every scenario of the suite.
    assert sc.plant["m"] == 1410.0 and sc.plant["tyre_lky"] == 0.8
    assert sc.controller_params["m_nom"] == 1200.0 and sc.controller_params["Iz_nom"] == 1081.0
    assert sc.controller_params["mu_est"] == schedule_value(sc.mu, 0.0)


def test_suite_values() -> None:
    mu1, mu05 = resolve_scenario("dlc_mu1"), resolve_scenario("dlc_mu05")
    assert (schedule_value(mu1.mu, 0.0), mu1.plant["vx0"], mu1.controller_params["v_cruise"]) == (1.0, 25.0, 25.0)
    assert (schedule_value(mu05.mu, 0.0), mu05.plant["vx0"], mu05.controller_params["v_cruise"]) == (0.5, 20.0, 20.0)
    assert mu1.controller_params["path"] == mu05.controller_params["path"] == "dlc"
    iso = resolve_scenario("iso3888_2")
    assert iso.controller_params["path"] == "iso3888_2"
    assert abs(iso.plant["vx0"] - 70.0 / 3.6) < 1e-3
    assert resolve_scenario("slalom").controller_params["path"] == "slalom"
    road = resolve_scenario("mixed_road")
    # Not beside the scenario file: left relative, for the FMU's resources.
    assert road.controller_params["path"] == "mixed_road.xodr"
    assert (road.controller_params["road_id"], road.controller_params["lane_id"]) == ("", 0)
    assert road.plant["Y0"] == -5.25  # centre of lane -2 (two 3.5 m lanes right of the reference line)


def test_path_files_relative_to_the_scenario_or_the_resources(tmp_path: Path) -> None:
    (tmp_path / "p.csv").write_text("x,y\n0,0\n10,0\n20,0\n")
    data = {"scenario": {"duration": 1.0}, "controller": {"path": "p.csv"}}
    assert scenario_from_dict(data, base=tmp_path).controller_params["path"] == str(tmp_path / "p.csv")
    data["controller"]["path"] = "missing.csv"
    assert scenario_from_dict(data, base=tmp_path).controller_params["path"] == str(tmp_path / "missing.csv")
    data["controller"]["path"] = "elsewhere.xodr"
    assert scenario_from_dict(data, base=tmp_path).controller_params["path"] == "elsewhere.xodr"
    (tmp_path / "here.xodr").write_text("")
    data["controller"]["path"] = "here.xodr"
    assert scenario_from_dict(data, base=tmp_path).controller_params["path"] == str(tmp_path / "here.xodr")


def _run(name: str, controller: int, fmu_dir: Path, sets: list[str]):
    sc = pathfmu_run.apply_sets(resolve_scenario(name), sets).with_overrides(controller=controller)
    return pathfmu_run.run_scenario(sc, fmu_dir=fmu_dir, echo_fmu_errors=False)


@pytest.mark.parametrize("name", SUITE)
def test_suite_runs_to_the_path_end(name: str, plant_fmu: Path, controller_fmu: Path) -> None:
    rec = _run(name, 3, plant_fmu.parent, ["controller.lqr_actuator=true"])
    assert rec.result.error is None and rec.result.stopped, "reached PathController's path_end"
    assert rec.metrics.finite
    assert rec.controller_parameters["path"] == resolve_scenario(name).controller_params["path"]


def test_mixed_road_profile_brakes_and_accelerates(plant_fmu: Path, controller_fmu: Path) -> None:
    rec = _run("mixed_road", 3, plant_fmu.parent, ["controller.lqr_actuator=true"])
    d = rec.result.data
    assert d["s"][-1] >= 2000.0, "at least 2 km of road"
    vref, ax = d["vx_ref"], d["ax_ref"]
    assert vref.max() == 25.0, "straights at v_cruise"
    # Braking for the R 60 m and R 30 m bends (lane -2: R 54.75 / 35.25 m), accelerating after.
    assert vref.min() < 0.95 * (9.81 * 35.25) ** 0.5 + 0.1
    assert ax.min() < -2.5 and ax.max() > 2.5
    first_brake = int((ax < -2.5).argmax())
    assert (ax[first_brake:] > 2.5).any(), "accelerates again after braking"
    assert (vref[first_brake:] == 25.0).any(), "back at v_cruise after the first bend"


def _master_binary() -> Path:
    import os
    repo = Path(__file__).resolve().parents[2]
    target = Path(os.environ.get("CARGO_TARGET_DIR", repo / "target"))
    for profile in ("debug", "release"):
        exe = target / profile / "pathfmu-master"
        if exe.is_file():
            return exe
    pytest.fail(f"pathfmu-master not built under {target} (scripts/test.sh builds it with `cargo build -p master`)")


@pytest.mark.parametrize("name,controller", [("mixed_road", 3), ("iso3888_2", 1)])
def test_rust_master_runs_the_new_scenarios_as_fmpy_does(tmp_path: Path, plant_fmu: Path, controller_fmu: Path,
                                                         name: str, controller: int) -> None:
    import csv
    import subprocess

    import numpy as np

    toml = Path(resolve_scenario(name).source)
    out = tmp_path / "rust.csv"
    subprocess.run([str(_master_binary()), str(toml), "--fmu-dir", str(plant_fmu.parent), "--controller",
                    str(controller), "--out", str(out)], check=True, capture_output=True, text=True)
    with out.open() as f:
        rows = list(csv.DictReader(f))
    rust = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    py = _run(name, controller, plant_fmu.parent, []).result.data
    assert len(rust["time"]) == len(py["time"]) > 1000
    for col in ["X", "Y", "psi", "vx", "delta_cmd", "Fx_cmd", "e_y", "vx_ref"]:
        assert np.array_equal(rust[col], py[col]), f"{name} {col}"
