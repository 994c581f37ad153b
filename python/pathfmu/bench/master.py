"""Rows 6 and 7 of ``pathfmu bench``: whole runs through the Rust master (``pathfmu-master``,
``master/``): the DLC with controllers 3 and 1 against the same scenario through the fmpy
runner (``pathfmu run``'s :func:`pathfmu.run.run_scenario`), and a batch of DLC runs with
controller 1 and different plant parameters per run (``pathfmu-master --batch``, the batch file
written by master's ``make_batch`` example) against issue 12's 1,000 runs in ≤ 60 s."""

from __future__ import annotations

import csv
import subprocess
import tempfile
import time
from pathlib import Path

from pathfmu import cargo
from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu.bench.settings import FULL_BATCH_RUNS, Settings
from pathfmu.bench.table import Row, failed_row, median, met, minmed, ratio
from pathfmu.errors import ToolError
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario

SCENARIO = "dlc"
"""The scenario of rows 6 and 7 (about 10 s: it ends at the path's end, X = 250 m)."""
CONTROLLERS = ((3, "6a"), (1, "6b"))
"""Row 6: (controller, row)."""
BATCH_TARGET_S = 60.0
"""Issue 12: 1,000 DLC runs with controller 1 in ≤ 60 s."""
BATCH_SEED = 2024
"""Seed of the batch's plant draws (as README's batch figure)."""


def master_binary(s: Settings) -> Path:
    """The release ``pathfmu-master``."""
    return cargo.release_binary("master", "pathfmu-master", kind="bin", build=s.build)


def _fmu_dir(s: Settings) -> Path:
    return Path(s.fmu_dir) if s.fmu_dir is not None else pf.fmu_dir()


def _scenario_file() -> Path:
    return paths.scenario_dir() / f"{SCENARIO}.toml"


def _run(cmd: list[str], timeout: float) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True, timeout=timeout)
    except subprocess.CalledProcessError as exc:
        raise ToolError(f"{Path(cmd[0]).name} failed (exit {exc.returncode}): {exc.stderr.strip()[-300:]}") from exc


def master_run_s(exe: Path, s: Settings, controller: int) -> float:
    """Wall seconds of one ``pathfmu-master`` process running the scenario (process start,
    extraction, instantiation, synthesis and stepping)."""
    cmd = [str(exe), str(_scenario_file()), "--fmu-dir", str(_fmu_dir(s)), "--controller", str(controller)]
    t0 = time.perf_counter()
    _run(cmd, timeout=600)
    return time.perf_counter() - t0


def whole_run_rows(s: Settings) -> tuple[list[Row], float | None]:
    """Row 6: per round, for each controller, the Rust master and the fmpy runner, alternating.
    Also returns the median master run of controller 1 [s] (None when not measured), row 7's
    comparison."""
    labels = {c: f"whole DLC run (≈ 10 s), controller {c}, Rust master (pathfmu-master process)"
              for c, _ in CONTROLLERS}
    try:
        exe = master_binary(s)
        plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME, s.fmu_dir))
        controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, s.fmu_dir))
        base = resolve_scenario(SCENARIO)
        rust: dict[int, list[float]] = {c: [] for c, _ in CONTROLLERS}
        fmpy: dict[int, list[float]] = {c: [] for c, _ in CONTROLLERS}
        tasks = [(c, side) for c, _ in CONTROLLERS for side in ("rust", "fmpy")]
        for r in range(s.master_rounds):
            for c, side in (tasks if r % 2 == 0 else tasks[::-1]):
                if side == "rust":
                    rust[c].append(master_run_s(exe, s, c))
                else:
                    rec = run_scenario(base.with_overrides(controller=c), plant_info=plant_info,
                                       controller_info=controller_info, stop_on_error=True)
                    if rec.result.error:
                        raise RuntimeError(f"fmpy run of controller {c} failed: {rec.result.error}")
                    fmpy[c].append(rec.wall_time)
    except Exception as exc:  # noqa: BLE001 - a failed measurement is rows saying so
        return [failed_row(key, labels[c], exc) for c, key in CONTROLLERS], None
    return [Row(key, labels[c], minmed(rust[c], "s", digits=3),
                comparison=f"fmpy runner (pathfmu run, in process): {minmed(fmpy[c], 's', digits=3)}",
                ratio=ratio(median(fmpy[c]), median(rust[c])))
            for c, key in CONTROLLERS], median(rust[1])


def batch_row(s: Settings, single_run_s: float | None = None) -> Row:
    """Row 7: ``s.batch_runs`` DLC runs, controller 1, one thread, synthesis included (the
    first run solves, the others reuse it when the design is the same: the plant draws change
    only the plant). ``single_run_s``: row 6's median fresh controller-1 run, for the comparison."""
    n = s.batch_runs
    label = f"batch: {n} DLC runs, controller 1, plant drawn per run (pathfmu-master --batch, 1 thread)"
    try:
        exe = master_binary(s)
        maker = cargo.release_binary("master", "make_batch", build=s.build)
        with tempfile.TemporaryDirectory(prefix="pathfmu-bench-") as tmp:
            runs, rows_csv = Path(tmp) / "runs.toml", Path(tmp) / "rows.csv"
            runs.write_text(_run([str(maker), str(n), str(BATCH_SEED), str(_scenario_file())], timeout=600).stdout)
            t0 = time.perf_counter()
            proc = subprocess.run([str(exe), "--batch", str(runs), "--fmu-dir", str(_fmu_dir(s)), "--threads", "1",
                                   "--out", str(rows_csv)], capture_output=True, text=True, timeout=3600)
            wall = time.perf_counter() - t0
            if not rows_csv.is_file():
                raise ToolError(f"pathfmu-master --batch wrote no rows (exit {proc.returncode}): "
                                f"{proc.stderr.strip()[-300:]}")
            with open(rows_csv, newline="", encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
    except Exception as exc:  # noqa: BLE001
        return failed_row("7", label, exc)
    bad = sum(r["status"] != "ok" for r in rows)
    reused = sum(float(r["synthesis_reused"] or 0) == 1.0 for r in rows)
    per_1000 = wall * FULL_BATCH_RUNS / max(len(rows), 1)
    why = (f"{per_1000:.1f} s per 1000 runs" + ("" if n == FULL_BATCH_RUNS else ", scaled from the runs measured")
           + f"; {len(rows) - bad}/{n} ok, {reused} reused the synthesis")
    row = Row("7", label, f"{wall:.2f} s (n=1)", target=f"≤ {BATCH_TARGET_S:g} s per {FULL_BATCH_RUNS} runs",
              met=met(per_1000 <= BATCH_TARGET_S and bad == 0 and len(rows) == n, why))
    if single_run_s is not None:
        row.comparison = (f"{n} × one fresh controller-1 run of row 6 (its median {single_run_s:.3f} s): "
                          f"{n * single_run_s:.1f} s")
        row.ratio = ratio(n * single_run_s, wall)
    return row
