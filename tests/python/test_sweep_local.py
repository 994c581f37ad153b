"""Sweeps on a real dask LocalCluster (2 worker processes, one thread each) with the packaged FMUs:
every run recorded once, the same draws for every controller, one extraction per worker, a
run's row equal to `pathfmu run` of its replay command, an infeasible synthesis recorded as a
result, a re-run that skips everything, and the report of the results."""

from __future__ import annotations

import json
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from pathfmu import fmu as pf
from pathfmu.sweep import report
from pathfmu.sweep.engine import run_sweep
from pathfmu.sweep.plan import build_plan
from pathfmu.sweep.spec import spec_from_dict
from pathfmu.sweep.store import read_results

distributed = pytest.importorskip("distributed")

SPEC = """
[sweep]
name = "local"
scenarios = ["dlc"]
controllers = [3, 4]
draws = 2
seed = 3

[fixed]
"scenario.duration" = 2.5

[grid]
"plant.steer_tau" = [0.05, 0.12]

[random]
"plant.m" = { dist = "uniform", low = 1250, high = 1650 }
"road.mu" = { dist = "uniform", low = 0.6, high = 1.0 }

[derived]
"plant.Iz" = "1964 * plant.m / 1410"
"controller.mu_est" = "road.mu"
"""

INFEASIBLE = """
[sweep]
name = "infeasible"
scenarios = ["dlc"]
controllers = [1]

[fixed]
"scenario.duration" = 0.5
"controller.formulation" = 2   # the paper's eq. 28 as printed: infeasible (errata 10)
"controller.lateral_design" = 1   # the formulation of the paper's design
"""

REUSE = """
[sweep]
name = "reuse"
scenarios = ["dlc"]
controllers = [1]
draws = 4
seed = 5

[fixed]
"scenario.duration" = 0.5

[random]
"plant.m" = { dist = "uniform", low = 1250, high = 1650 }
"""


def _plan(text: str, plant_fmu: Path, controller_fmu: Path):
    return build_plan(spec_from_dict(tomllib.loads(text), text=text), pf.load_info(plant_fmu),
                      pf.load_info(controller_fmu))


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                       silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def swept(client, plant_fmu: Path, controller_fmu: Path, tmp_path_factory: pytest.TempPathFactory):
    """(plan, results directory, outcome, log lines) of the main sweep."""
    out = tmp_path_factory.mktemp("sweep")
    plan = _plan(SPEC, plant_fmu, controller_fmu)
    log: list[str] = []
    outcome = run_sweep(plan, out, plant_fmu, controller_fmu, client=client, progress="off", echo=log.append)
    return plan, out, outcome, log


def test_every_run_recorded_once(swept) -> None:
    plan, out, outcome, log = swept
    raw = pq.read_table(out / "results.parquet")
    ids = raw.column("run_id").to_pylist()
    assert sorted(ids) == sorted(r.run_id for r in plan.runs) and len(set(ids)) == len(ids) == 8
    assert outcome.ran == 8 and outcome.skipped == 0 and dict(outcome.status) == {"ok": 8}
    assert outcome.infrastructure_failures == 0 and outcome.workers == 2
    assert not list((out / "parts").glob("*.parquet"))  # compacted
    rows = raw.to_pylist()
    assert all(r["attempts"] == 1 and r["completed_steps"] == 250 for r in rows)
    assert all(r["error"] is None for r in rows)
    assert any("8 runs" in line for line in log)


def test_lateral_error_is_geometric_with_the_controllers_beside(swept) -> None:
    _, out, _, _ = swept
    rows = read_results(out).to_pylist()
    assert {r["ey_source"] for r in rows} == {"geometry"}
    for r in rows:
        # two measurements of one error (tests/python/test_geometry.py bounds them on the DLC)
        assert 0 < r["max_ey_diff"] <= 1e-4
        assert abs(r["max_ey"] - r["max_ey_ctrl"]) <= r["max_ey_diff"]
        assert r["max_ey"] > 1e-3  # the runs leave the path: not a comparison of zeros


def test_same_draws_and_derived_values(swept) -> None:
    plan, out, _, _ = swept
    rows = read_results(out).to_pylist()
    for draw in (0, 1):
        values = {(r["plant.m"], r["road.mu"], r["plant.Iz"], r["controller.mu_est"]) for r in rows if r["draw"] == draw}
        assert len(values) == 1  # both controllers and both grid points
        m, mu, iz, mu_est = values.pop()
        assert (m, mu) == (plan.spec.draw(draw)["plant.m"], plan.spec.draw(draw)["road.mu"])
        assert iz == 1964 * m / 1410 and mu_est == mu


def test_each_worker_extracts_once(swept) -> None:
    _, out, _, _ = swept
    rows = read_results(out).to_pylist()
    by_pid: dict[int, list[dict]] = {}
    for r in rows:
        by_pid.setdefault(r["pid"], []).append(r)
    assert len(by_pid) <= 2
    for pid_rows in by_pid.values():
        # the runs of one worker process were served by one cache: indices 1..n, one extraction time
        assert sorted(r["worker_run_index"] for r in pid_rows) == list(range(1, len(pid_rows) + 1))
        assert len({r["worker_extract_s"] for r in pid_rows}) == 1
        assert len({r["worker"] for r in pid_rows}) == 1
    for r in rows:
        parts = r["t_instantiate"] + r["t_init"] + r["t_synthesis"] + r["t_stepping"] + r["t_close"]
        assert 0 < parts <= r["t_total"] and r["cpu_total"] > 0


def test_row_equals_the_replay_command(swept, tmp_path: Path) -> None:
    _, out, _, _ = swept
    row = max(read_results(out).to_pylist(), key=lambda r: r["max_ey"])
    words = shlex.split(row["replay"])
    assert words[:2] == ["pathfmu", "run"]
    pathfmu = Path(sys.executable).with_name("pathfmu")
    proc = subprocess.run([str(pathfmu), *words[1:], "--out", str(tmp_path), "--progress", "off"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / f"dlc_ctrl{row['controller']}.json").read_text(encoding="utf-8"))
    for name, value in summary["metrics"].items():
        assert row[name] == value, name  # bit for bit: the same scenario through the same loop
    assert summary["completed_steps"] == row["completed_steps"]


def test_infeasible_synthesis_is_a_recorded_result(client, plant_fmu: Path, controller_fmu: Path,
                                                   tmp_path: Path) -> None:
    plan = _plan(INFEASIBLE, plant_fmu, controller_fmu)
    outcome = run_sweep(plan, tmp_path, plant_fmu, controller_fmu, client=client, progress="off",
                        echo=lambda _: None)
    assert dict(outcome.status) == {"fmu_error": 1} and outcome.infrastructure_failures == 0
    (row,) = read_results(tmp_path).to_pylist()
    assert row["status"] == "fmu_error"
    assert "fmi2ExitInitializationMode" in row["error"] and "infeasible" in row["error"]
    assert "infeasible" in row["fmu_errors"]
    assert row["max_ey"] is None and row["completed_steps"] is None
    assert row["t_synthesis"] > 0 and row["t_stepping"] is None
    assert row["controller.formulation"] == 2 and row["attempts"] == 1


def test_synthesis_reuse_is_recorded_per_worker(client, plant_fmu: Path, controller_fmu: Path,
                                                tmp_path: Path) -> None:
    # only the plant varies: every run of a worker process after its first reuses that synthesis
    plan = _plan(REUSE, plant_fmu, controller_fmu)
    outcome = run_sweep(plan, tmp_path, plant_fmu, controller_fmu, client=client, progress="off",
                        echo=lambda _: None)
    assert dict(outcome.status) == {"ok": 4}
    rows = read_results(tmp_path).to_pylist()
    by_pid: dict[int, list[dict]] = {}
    for r in rows:
        by_pid.setdefault(r["pid"], []).append(r)
    for pid_rows in by_pid.values():
        # a worker that already synthesised these inputs (e.g. in an earlier test) reuses from its first run on
        reused = [r["synth_reused"] for r in sorted(pid_rows, key=lambda r: r["worker_run_index"])]
        assert set(reused) <= {0.0, 1.0} and all(reused[1:])
    assert len({(r["synth_gamma"], r["synth_gamma_star"], r["synth_backoff"]) for r in rows}) == 1
    assert all(r["synth_backoff"] >= 1 and 0 < r["synth_sampled_max_radius"] < 1 for r in rows)


def test_rerun_skips_every_recorded_run(swept, client, plant_fmu: Path, controller_fmu: Path) -> None:
    plan, out, _, _ = swept
    before = read_results(out).to_pylist()
    log: list[str] = []
    again = run_sweep(plan, out, plant_fmu, controller_fmu, client=client, progress="off", echo=log.append)
    assert again.ran == 0 and again.skipped == 8 and dict(again.status) == {"ok": 8}
    assert read_results(out).to_pylist() == before  # nothing recomputed, nothing lost
    assert any("8 already recorded" in line for line in log)


def test_report_of_the_sweep(swept, tmp_path: Path) -> None:
    _, out, _, _ = swept
    res = report.load(out)
    assert res.planned == 8 and len(res.rows) == 8
    path = report.write_report(res, tmp_path, maps=[("plant.m", "road.mu"), ("plant.steer_tau", "road.mu")])
    text = path.read_text(encoding="utf-8")
    assert "| dlc | 3 | 4 | 4 (100.0 %) |" in text and "| dlc | 4 | 4 | 4 (100.0 %) |" in text
    for name in ("hist_dlc.png", "ecdf_dlc.png", "failmap_dlc_plant_m__road_mu.png",
                 "failmap_dlc_plant_steer_tau__road_mu.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 1000
        assert f"figures/{name}" in text
    worst = max((r for r in res.rows if r["controller"] == 3), key=lambda r: r["max_ey"])
    assert worst["replay"] in text
    assert "Extraction of both FMUs, once per worker process" in text
    diff = max(r["max_ey_diff"] for r in res.rows)
    assert (f"8 run(s) have every e_y figure (max|e_y|, corridor, settled) from the plant's X, Y against the "
            f"path geometry; largest max|e_y,geometry − e_y,controller| {diff:.1e} m") in text
    assert "own e_y output" not in text


def test_report_names_runs_recorded_with_the_controllers_e_y(swept) -> None:
    _, out, _, _ = swept
    res = report.load(out)
    for r in res.rows[:3]:  # as rows recorded before the column existed, or without a geometry
        r["ey_source"] = None if r is res.rows[0] else "controller"
    note = report.ey_source_note(res)
    assert note.startswith("Lateral error: 5 run(s) have every e_y figure")
    assert note.endswith("; 3 run(s) from PathController's own e_y output (no path geometry, or recorded "
                         "before the geometric e_y; column ey_source).")


def test_a_run_without_its_path_geometry_uses_the_controllers_e_y(plant_fmu: Path, controller_fmu: Path,
                                                                 tmp_path: Path) -> None:
    from pathfmu.sweep.worker import FmuCache, execute_run

    plan = _plan(REUSE, plant_fmu, controller_fmu)
    cache = FmuCache.from_paths(plant_fmu, controller_fmu, tmp_path / "cache")
    try:
        row = execute_run(cache, plan.runs[0].payload(), geometries={})
    finally:
        cache.close()
    assert row["status"] == "ok" and row["ey_source"] == "controller"
    assert row["max_ey"] == row["max_ey_ctrl"] > 0 and row["max_ey_diff"] is None


def test_plan_geometries_one_per_path_and_the_reason_for_a_missing_one(
        monkeypatch: pytest.MonkeyPatch, plant_fmu: Path, controller_fmu: Path) -> None:
    from pathfmu.errors import ToolError
    from pathfmu.sweep import engine

    plan = _plan(SPEC, plant_fmu, controller_fmu)
    geometries = engine.plan_geometries(plan, list(range(len(plan.runs))), controller_fmu, echo=print)
    assert list(geometries) == [("dlc", "", 0)]  # 8 runs, one path
    calls, log = [], []

    def refuse(*key, **_kwargs):
        calls.append(key)
        raise ToolError("cargo is not on PATH")

    monkeypatch.setattr(engine, "path_geometry", refuse)
    assert engine.plan_geometries(plan, list(range(len(plan.runs))), controller_fmu, echo=log.append) == {}
    assert calls == [("dlc", "", 0)]  # asked once, not once per run
    assert log == ["  no path geometry for path 'dlc' (road_id '', lane_id 0): cargo is not on PATH; "
                   "its runs' e_y figures are the controller's (ey_source = controller)"]
