"""`pathfmu sweep` as a user runs it, with real processes: a `dask scheduler` and two `dask worker`
processes on localhost, workers killed with SIGKILL in the middle of runs (one run retried, one
retried until it is recorded as lost); and a sweep process killed half-way and started again
(it resumes: nothing recorded is lost or recomputed, no run is recorded twice).

Every process a test starts runs in its own session and is killed at the end of the test."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from pathfmu.sweep.store import read_results
from pathfmu.sweep.worker import START_TOPIC

distributed = pytest.importorskip("distributed")

BIN = Path(sys.executable).parent
LONG_RUNS = """
[sweep]
name = "{name}"
scenarios = ["dlc"]
controllers = [3]

[fixed]
"scenario.step" = 0.001      # 1 ms steps: runs long enough (0.5 to 2 s) to be killed mid-run
"scenario.duration" = {duration}

[grid]
"plant.m" = {masses}
"""


def _spec(tmp: Path, name: str, masses: list[float], duration: float, controllers: str = "[3]") -> Path:
    path = tmp / f"{name}.toml"
    path.write_text(LONG_RUNS.format(name=name, duration=duration, masses=masses).replace(
        "controllers = [3]", f"controllers = {controllers}"), encoding="utf-8")
    return path


class Processes:
    """Processes started by a test (each in its own session), all killed by :meth:`kill_all`."""

    def __init__(self, log_dir: Path) -> None:
        self.log_dir = log_dir
        self.started: list[subprocess.Popen] = []

    def start(self, name: str, args: list[str], env: dict[str, str] | None = None) -> subprocess.Popen:
        out = open(self.log_dir / f"{name}.log", "w")  # noqa: SIM115 - closed with the process
        proc = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT, start_new_session=True,
                                env={**os.environ, **(env or {})})
        proc.log_path = self.log_dir / f"{name}.log"  # type: ignore[attr-defined]
        self.started.append(proc)
        return proc

    def kill_all(self) -> None:
        for proc in self.started:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            proc.wait(timeout=30)


@pytest.fixture
def procs(tmp_path: Path):
    p = Processes(tmp_path)
    yield p
    p.kill_all()


def _log(proc: subprocess.Popen) -> str:
    return Path(proc.log_path).read_text(encoding="utf-8", errors="replace")  # type: ignore[attr-defined]


def _wait_for(predicate, timeout: float, what: str, poll: float = 0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(poll)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def test_killed_workers_retry_and_lose_runs(procs: Processes, tmp_path: Path,
                                            plant_fmu: Path, controller_fmu: Path) -> None:
    scheduler_file = tmp_path / "scheduler.json"
    # one task at a time per single-threaded worker: a kill hits the run it is running, nothing queued
    env = {"DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION": "1.0"}
    procs.start("scheduler", [str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
                              "--no-dashboard", "--scheduler-file", str(scheduler_file)], env)
    _wait_for(scheduler_file.is_file, 60, "the scheduler file")
    address = json.loads(scheduler_file.read_text(encoding="utf-8"))["address"]
    for i in (1, 2):
        procs.start(f"worker{i}", [str(BIN / "dask"), "worker", address, "--nthreads", "1", "--nworkers", "1",
                                   "--no-dashboard", "--local-directory", str(tmp_path / f"w{i}"),
                                   "--death-timeout", "60"])
    watcher = distributed.Client(address, timeout="60s")
    try:
        watcher.wait_for_workers(2, timeout=60)
        spec = _spec(tmp_path, "kills", [1300.0, 1340.0, 1380.0, 1420.0, 1460.0, 1500.0], 8.0)
        out = tmp_path / "out"
        sweep = procs.start("sweep", [str(BIN / "pathfmu"), "sweep", str(spec), "--scheduler", address,
                                      "--retries", "1", "--out", str(out), "--progress", "off"])
        seen = 0
        starts: list[dict] = []

        def next_start(accept):
            def poll():
                nonlocal seen
                events = watcher.get_events(START_TOPIC)
                for _, msg in events[seen:]:
                    seen += 1
                    starts.append(msg)
                    if accept(msg):
                        return msg
                return None
            return _wait_for(poll, 120, "a run to start")

        first = next_start(lambda m: True)
        os.kill(first["pid"], signal.SIGKILL)  # 8000 steps take 0.5 s or more: killed mid-run
        second = next_start(lambda m: m["run_id"] != first["run_id"])
        os.kill(second["pid"], signal.SIGKILL)
        again = next_start(lambda m: m["run_id"] == second["run_id"])  # its one retry
        os.kill(again["pid"], signal.SIGKILL)

        sweep.wait(timeout=300)
        log = _log(sweep)
        assert sweep.returncode == 1, log  # a run was lost
        assert "1 run(s) lost or crashed" in log
        raw = pq.read_table(out / "results.parquet").to_pylist()
        ids = [r["run_id"] for r in raw]
        planned = pq.read_table(out / "plan.parquet").column("run_id").to_pylist()
        assert sorted(ids) == sorted(planned) and len(set(ids)) == len(ids) == 6  # every run exactly once
        rows = {r["run_id"]: r for r in raw}
        retried = rows[first["run_id"]]
        # recorded by the attempt that completed, not the killed one; that worker process may
        # itself be killed later, while running another run (e.g. the lost run's retry)
        assert retried["status"] == "ok" and retried["attempts"] == 2 and retried["pid"] != first["pid"]
        lost = rows[second["run_id"]]
        assert lost["status"] == "lost" and lost["attempts"] == 2
        assert "KilledWorker" in lost["error"] and "died while running it 2 time(s)" in lost["error"]
        assert lost["max_ey"] is None and lost["pid"] is None
        others = [r for rid, r in rows.items() if rid not in (first["run_id"], second["run_id"])]
        # never interrupted: one attempt each (a run on a worker at its kill would count two); the
        # process that recorded one may have been killed afterwards, while running a later run
        assert all(r["status"] == "ok" and r["attempts"] == 1 and r["pid"] is not None for r in others)
        assert all(r["completed_steps"] == 8000 for r in others)
        # the scheduler's allowed-failures is back to what it was (the dask default, 3)
        assert watcher.run_on_scheduler(lambda dask_scheduler: dask_scheduler.allowed_failures) == 3
    finally:
        watcher.close()


def _recorded(out: Path) -> list[dict]:
    try:
        return read_results(out).to_pylist()
    except Exception:  # noqa: BLE001 - nothing written yet
        return []


def test_killed_sweep_resumes_without_duplicates_or_recomputation(procs: Processes, tmp_path: Path,
                                                                   plant_fmu: Path, controller_fmu: Path) -> None:
    spec = _spec(tmp_path, "resume", [1300.0 + 25 * i for i in range(8)], 2.0, controllers="[3, 4]")
    out = tmp_path / "out"
    cmd = [str(BIN / "pathfmu"), "sweep", str(spec), "--workers", "2", "--out", str(out), "--progress", "off"]
    first = procs.start("first", cmd)
    _wait_for(lambda: len(_recorded(out)) >= 2, 240, "two recorded runs", poll=0.05)
    os.kill(first.pid, signal.SIGKILL)  # the sweep process itself (its local cluster goes with it)
    first.wait(timeout=30)
    killed_at = time.time()
    if _alive_group(first.pid):  # its worker processes, should any outlive it
        os.killpg(first.pid, signal.SIGKILL)
    before = {r["run_id"]: r for r in _recorded(out)}
    assert 2 <= len(before) < 16, f"{len(before)} runs recorded before the kill: the kill came too late"

    second = procs.start("second", cmd)
    second.wait(timeout=300)
    log = _log(second)
    assert second.returncode == 0, log
    assert f"{len(before)} already recorded in {out}: skipped" in log
    assert f"ran {16 - len(before)} in" in log
    raw = pq.read_table(out / "results.parquet").to_pylist()
    ids = [r["run_id"] for r in raw]
    assert len(ids) == len(set(ids)) == 16 and all(r["status"] == "ok" for r in raw)
    after = {r["run_id"]: r for r in raw}
    for rid, row in before.items():
        assert after[rid] == row  # the same row: not recomputed, nothing lost
    assert all(r["started_at"] > killed_at for rid, r in after.items() if rid not in before)


def _alive_group(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except (ProcessLookupError, PermissionError):
        return False
