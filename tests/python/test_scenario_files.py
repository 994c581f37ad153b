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
