"""`pathfmu leaderboard`: the variants as data, and the table holding exactly what `pathfmu run`
(pathfmu.run.run_scenario) measures for the same run, with e_y from X, Y and the path geometry
(pathfmu.geometry); errors are rows and a non-zero exit."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from pathfmu import cli
from pathfmu import leaderboard as lb
from pathfmu import leaderboard_pivot as pivot
from pathfmu.geometry import run_geometry
from pathfmu.metrics import geometric_metrics
from pathfmu.run import apply_sets, run_scenario
from pathfmu.scenario import resolve_scenario


def test_variants_are_the_documented_designs() -> None:
    by_name = {v.name: (v.controller, dict(v.params)) for v in lb.VARIANTS}
    assert by_name == {
        "paper": (1, {"lateral_design": 1}),
        "paper-c2": (2, {"lateral_design": 1}),
        "aware": (1, {"lateral_design": 2}),
        "aware-c2": (2, {"lateral_design": 2}),
        "lqr": (3, {"lqr_actuator": False}),
        "lqr-fair": (3, {"lqr_actuator": True}),
        "stanley": (4, {}),
        "mpc": (5, {}),
    }
    assert lb.variants_by_name(["lqr-fair"])[0].sets() == ["controller.lqr_actuator=true"]
    assert set(lb.SCENARIOS) == {"dlc", "ramp", "dlc_mu1", "dlc_mu05", "iso3888_2", "slalom", "mixed_road"}


def test_unknown_variant_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["leaderboard", "--variants", "nope", "--progress", "off"]) == 2
    assert "nope" in capsys.readouterr().err


def test_table_holds_what_the_runner_measures(tmp_path: Path, plant_fmu: Path, controller_fmu: Path) -> None:
    out = tmp_path / "lb"
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n{pivot.BEGIN}\nold\n{pivot.END}\nafter\n")
    code = cli.main(["leaderboard", "--scenarios", "dlc", "slalom", "--variants", "aware", "lqr-fair",
                     "--duration", "1.5", "--fmu-dir", str(plant_fmu.parent), "--out", str(out),
                     "--readme", str(readme), "--progress", "off"])
    assert code == 0
    rows = lb.read_csv(out / "leaderboard.csv")
    # The pivot of exactly these rows, in pivot.md and between the README's markers.
    table = (out / "pivot.md").read_text()
    assert table == pivot.pivot_markdown(rows, lb.git_commit())
    assert readme.read_text() == f"# x\n{pivot.BEGIN}\n{table}{pivot.END}\nafter\n"
    assert "| dlc | " in table and "| slalom | " in table and "| scenario | aware | lqr-fair |" in table
    assert [(r["scenario"], r["variant"]) for r in rows] == [
        ("dlc", "aware"), ("dlc", "lqr-fair"), ("slalom", "aware"), ("slalom", "lqr-fair")]
    md = (out / "leaderboard.md").read_text()
    assert md.count("\n| dlc |") == 2 and md.count("\n| slalom |") == 2
    for name in ("ey_dlc.png", "ey_slalom.png"):  # one figure per scenario
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for row in rows:
        variant = lb.variants_by_name([row["variant"]])[0]
        sc = apply_sets(resolve_scenario(row["scenario"]), variant.sets())
        sc = sc.with_overrides(controller=variant.controller, duration=1.5)
        rec = run_scenario(sc, fmu_dir=plant_fmu.parent, echo_fmu_errors=False)
        geometry = run_geometry(rec.controller_parameters, plant_fmu.parent)
        m, ey_diff = geometric_metrics(rec.result.data, geometry, corridor=sc.corridor)
        want = {
            "max_ey": m.max_ey, "rms_ey": m.rms_ey, "rms_epsi_deg": math.degrees(m.rms_epsi),
            "max_util": m.max_util, "max_delta_deg": math.degrees(m.max_delta),
            "max_steer_rate_deg": math.degrees(m.max_steer_rate),
            "rate_usage": m.max_steer_rate / rec.plant_parameters["steer_rate_max"],
            "max_ey_diff": ey_diff,
        }
        for key, value in want.items():
            assert float(row[key]) == value, f"{row['scenario']}/{row['variant']} {key}: {row[key]} vs {value}"
        assert row["controller"] == str(variant.controller)
        # The geometric and the controller's e_y are two measurements of the same error.
        assert abs(m.max_ey - rec.metrics.max_ey) <= ey_diff <= 1e-4
        # 1.5 s is before either path's end: not completed, and too short to be judged settled.
        assert row["completed"] == "False" and row["settled"] == str(m.settled) == "False"
        assert row["status"] == ("ok" if m.corridor_pass else "corridor")
        assert row["command"] == f"pathfmu run {row['scenario']} --controller {variant.controller} " \
                                 f"--set {variant.sets()[0]} --duration 1.5"
        # The controller ran the variant's design.
        key, value = variant.params[0]
        assert rec.controller_parameters[key] == value


def test_a_run_that_cannot_be_made_is_listed_and_fails_the_command(
        tmp_path: Path, plant_fmu: Path, controller_fmu: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = (Path(resolve_scenario("dlc").source).read_text()
            .replace('path = "dlc"', 'path = "/no/such/road.xodr"').replace('name = "dlc"', 'name = "broken"'))
    broken = tmp_path / "broken.toml"
    broken.write_text(text)
    out = tmp_path / "lb"
    code = cli.main(["leaderboard", "--scenarios", str(broken), "--variants", "stanley", "--duration", "0.5",
                     "--fmu-dir", str(plant_fmu.parent), "--out", str(out), "--progress", "off"])
    assert code == 1
    err = capsys.readouterr().err
    assert "stanley error" in err and "/no/such/road.xodr" in err
    (row,) = lb.read_csv(out / "leaderboard.csv")
    assert row["status"] == "error" and "OpenDRIVE" in row["error"]
    assert "Runs that errored" in (out / "leaderboard.md").read_text()
