"""`pathfmu run` and pathfmu.run.run_scenario(geometric_ey=True): every e_y figure measured from
the plant's X, Y against the path (as the leaderboard measures it), the controller's max |e_y|
and the largest difference beside it in the JSON summary; without a path geometry, the
controller's e_y with the reason."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from pathfmu import cli
from pathfmu import geometry as geo
from pathfmu import run as run_mod
from pathfmu.errors import ToolError
from pathfmu.metrics import compute_metrics
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario

EY_FIGURES = ("max_ey", "rms_ey", "corridor_pass", "max_ey_tail", "settled")


def test_run_summary_has_the_geometric_and_the_controllers_maxima(
        tmp_path: Path, plant_fmu: Path, controller_fmu: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = cli.main(["run", "slalom", "--duration", "4", "--fmu-dir", str(plant_fmu.parent), "--out", str(tmp_path),
                     "--progress", "off"])
    assert code == 0
    summary = json.loads((tmp_path / "slalom_ctrl1.json").read_text(encoding="utf-8"))
    m = summary["metrics"]
    assert m["ey_source"] == "geometry" and summary["ey_note"] == ""
    # The same figures as e_y computed here from the written X, Y and the path the controller followed.
    rec = run_scenario(resolve_scenario("slalom").with_overrides(duration=4.0), fmu_dir=plant_fmu.parent,
                       echo_fmu_errors=False)
    g = geo.run_geometry(rec.controller_parameters, plant_fmu.parent)
    ey = geo.project_points_sequential(g, rec.result.data["X"], rec.result.data["Y"])[0]
    want = compute_metrics(rec.result.data, rec.scenario.corridor, ey=ey).to_dict()
    for key in EY_FIGURES + ("max_ey_ctrl", "max_ey_diff"):
        assert m[key] == want[key], key
    assert m["max_ey_ctrl"] == rec.metrics.max_ey  # the controller's own, as before
    assert m["max_ey_diff"] == float(np.max(np.abs(ey - rec.result.data["e_y"])))
    assert 0 < m["max_ey_diff"] <= 1e-4 and m["max_ey"] > 0.005
    out = capsys.readouterr().out
    assert f"the controller's own: max |e_y| {m['max_ey_ctrl']:.3f} m" in out


def test_without_a_path_geometry_the_metrics_are_the_controllers(
        monkeypatch: pytest.MonkeyPatch, plant_fmu: Path, controller_fmu: Path) -> None:
    def refuse(*_args, **_kwargs):
        raise ToolError("cargo is not on PATH (needed to build control's path_samples example)")

    monkeypatch.setattr(run_mod, "run_geometry", refuse)
    sc = resolve_scenario("dlc").with_overrides(duration=2.0)
    rec = run_scenario(sc, fmu_dir=plant_fmu.parent, echo_fmu_errors=False, geometric_ey=True)
    plain = run_scenario(sc, fmu_dir=plant_fmu.parent, echo_fmu_errors=False)
    assert rec.metrics == plain.metrics and rec.metrics.ey_source == "controller"
    assert math.isnan(rec.metrics.max_ey_diff) and rec.metrics.max_ey_ctrl == rec.metrics.max_ey
    assert rec.ey_trace is None
    assert rec.ey_note == ("e_y from the controller: no path geometry (cargo is not on PATH (needed to build "
                           "control's path_samples example))")
    assert rec.summary()["ey_note"] == rec.ey_note
