"""Run a sweep's plan on dask.distributed and record every run in its results directory.

:func:`run_sweep`:

1. opens the :class:`~pathfmu.sweep.store.ResultStore` (locked), reads what is recorded and
   skips every planned run whose id has a row (a ``lost`` row too, unless ``retry_lost``);
2. connects to ``scheduler`` or starts a ``LocalCluster`` of ``workers`` single-threaded worker
   processes (default: one per core; settings :data:`LOCAL_CLUSTER_CONFIG`), sets the
   scheduler's ``allowed_failures`` to ``retries`` for the sweep (restored afterwards on an
   existing scheduler): a task whose worker dies while running it is rescheduled up to
   ``retries`` times, then dask gives up with ``KilledWorker`` and the run is recorded as
   ``lost`` with that reason;
3. makes the centre line of every path the runs to do follow (:func:`plan_geometries`; a path
   whose geometry cannot be made is reported, and its runs' e_y figures are the controller's),
   registers the :class:`~pathfmu.sweep.worker.FmuCachePlugin` (every worker extracts each FMU
   once and holds the geometries) and submits one task per run (key ``pathfmu-run-<run id>``);
4. as results come in, writes each batch as one Parquet part with the plan's labels, the
   attempts (how many times a worker started the run: the ``pathfmu-sweep-start`` events) and
   the row the worker measured; at the end compacts the parts into ``results.parquet``.

A lost connection to the scheduler (or a cancelled task) stops the sweep with a
:class:`~pathfmu.errors.ToolError`; what was recorded stays, and the same command resumes.
"""

from __future__ import annotations

import logging
import os
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from pathfmu import __version__
from pathfmu import fmu as pf
from pathfmu.errors import ToolError, UsageError
from pathfmu.geometry import PathGeometry, path_geometry, scenario_path_key
from pathfmu.progress import progress_bar
from pathfmu.sweep.plan import Plan
from pathfmu.sweep.store import ResultStore, planned_row, result_schema
from pathfmu.sweep.worker import START_TOPIC, STATUSES, FmuCachePlugin, run_task

TASK_PREFIX = "pathfmu-run-"
"""Dask key of a run's task: prefix + run id."""
LOCAL_CLUSTER_CONFIG = {
    # a single-threaded worker holds only the run it is running: a worker that dies takes one
    # run with it, not also one queued behind it (dask's default 1.1 sends two)
    "distributed.scheduler.worker-saturation": 1.0,
    # the workers' statistical profiler (a stack sample every 10 ms) is of no use for FMU runs
    "distributed.worker.profile.enabled": False,
}
"""dask settings of the local cluster (an existing scheduler keeps its own; docs/sweeps.md)."""
INFRASTRUCTURE_FAILURES = ("lost", "crashed")
"""Statuses that say nothing about the closed loop (the sweep exits 1 when a run has one)."""


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did."""

    directory: Path
    planned: int
    skipped: int
    ran: int = 0
    wall: float = 0.0
    """Seconds from the first submission to the last result."""
    workers: int = 0
    status: Counter = field(default_factory=Counter)
    """Status → runs, over every planned run recorded (this time or before)."""
    retried: int = 0
    """Runs of this session that a worker started more than once."""

    @property
    def throughput(self) -> float:
        """Runs per second of this session (NaN when nothing ran)."""
        return self.ran / self.wall if self.ran and self.wall > 0 else float("nan")

    @property
    def infrastructure_failures(self) -> int:
        """Recorded runs with a status of :data:`INFRASTRUCTURE_FAILURES`."""
        return sum(self.status[s] for s in INFRASTRUCTURE_FAILURES)


def _fmu_hashes(plant: bytes, controller: bytes) -> dict[str, str]:
    from pathfmu.sweep.worker import sha256_bytes

    return {"plant": sha256_bytes(plant), "controller": sha256_bytes(controller)}


def _check_builds(table: Any, hashes: dict[str, str], allow: bool, directory: Path) -> None:
    if table is None or allow:
        return
    for role in ("plant", "controller"):
        recorded = {h for h in table.column(f"{role}_sha256").to_pylist() if h}
        other = recorded - {hashes[role][:16]}
        if other:
            raise UsageError(f"{directory} holds runs made with another build of the {role} FMU "
                             f"(sha256 {sorted(other)[0]}…, now {hashes[role][:16]}…): use another --out, "
                             "or --allow-fmu-change to add runs of this build to them")


def plan_geometries(plan: Plan, indices: list[int], controller_fmu: Path,
                    echo: Callable[[str], None] = print) -> dict[tuple[str, str, int], PathGeometry]:
    """Path key → centre line (:func:`pathfmu.geometry.path_geometry`) of every path the runs
    ``indices`` of ``plan`` follow; a path whose geometry cannot be made is left out, with one
    line through ``echo`` saying why."""
    info = pf.load_info(Path(controller_fmu))
    out: dict[tuple[str, str, int], PathGeometry] = {}
    refused: set[tuple[str, str, int]] = set()
    for i in indices:
        key = scenario_path_key(plan.runs[i].scenario, info)
        if key in out or key in refused:
            continue
        try:
            out[key] = path_geometry(*key, controller_fmu=Path(controller_fmu))
        except ToolError as exc:
            refused.add(key)
            echo(f"  no path geometry for path {key[0]!r} (road_id {key[1]!r}, lane_id {key[2]}): "
                 f"{' '.join(str(exc).split())}; its runs' e_y figures are the controller's (ey_source = controller)")
    return out


def _connect(scheduler: str | None, workers: int | None, retries: int, timeout: float) -> tuple[Any, Any]:
    """(client, cluster or None)."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=f"{timeout}s"), None
        except (OSError, TimeoutError) as exc:
            raise ToolError(f"cannot reach the dask scheduler at {scheduler} within {timeout:g} s: "
                            f"{' '.join(str(exc).split())}") from None
    n = workers or os.cpu_count() or 1
    with dask.config.set(LOCAL_CLUSTER_CONFIG | {"distributed.scheduler.allowed-failures": retries}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _set_allowed_failures(client: Any, value: int) -> int:
    def swap(dask_scheduler: Any = None, n: int = value) -> int:
        previous = dask_scheduler.allowed_failures
        dask_scheduler.allowed_failures = n
        return previous

    return int(client.run_on_scheduler(swap))


def run_sweep(
    plan: Plan,
    directory: Path,
    plant_fmu: Path,
    controller_fmu: Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    progress: str = "auto",
    retry_lost: bool = False,
    allow_fmu_change: bool = False,
    connect_timeout: float = 20.0,
    client: Any = None,
    echo: Callable[[str], None] = print,
) -> SweepOutcome:
    """Run every planned run not yet recorded in ``directory`` (see the module docstring).

    ``client``: an open ``distributed.Client`` to use (several sweeps on one cluster); it is
    left open, and ``workers``/``scheduler`` are then ignored.
    """
    if retries < 0:
        raise UsageError(f"--retries must be >= 0, got {retries}")
    if workers is not None and workers < 1:
        raise UsageError(f"--workers must be >= 1, got {workers}")
    plant_bytes, ctrl_bytes = Path(plant_fmu).read_bytes(), Path(controller_fmu).read_bytes()
    hashes = _fmu_hashes(plant_bytes, ctrl_bytes)
    schema = result_schema(plan.param_types)
    directory.mkdir(parents=True, exist_ok=True)
    with ResultStore(directory) as store:
        recorded = store.compact()
        _check_builds(recorded, hashes, allow_fmu_change, directory)
        done: dict[str, str] = {}
        if recorded is not None:
            done = dict(zip(recorded.column("run_id").to_pylist(), recorded.column("status").to_pylist()))
        todo = [i for i, r in enumerate(plan.runs)
                if r.run_id not in done or (retry_lost and done[r.run_id] == "lost")]
        outcome = SweepOutcome(directory=directory, planned=len(plan.runs), skipped=len(plan.runs) - len(todo))
        store.write_plan(plan)
        manifest = {"name": plan.spec.name, "spec": plan.spec.source, "spec_sha256": plan.spec.sha256,
                    "planned": len(plan.runs), "shape": dict(plan.shape), "fmus": hashes,
                    "pathfmu": __version__, "updated": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        store.write_manifest(manifest)
        echo(f"sweep {plan.spec.name}: {plan.describe()}")
        if outcome.skipped:
            echo(f"  {outcome.skipped} already recorded in {directory}: skipped")
        if todo:
            geometries = plan_geometries(plan, todo, Path(controller_fmu), echo)
            _execute(plan, todo, store, schema, plant_bytes, ctrl_bytes, outcome, workers, scheduler, retries,
                     progress, echo, connect_timeout, client, geometries)
        final = store.compact()
    planned_ids = {r.run_id for r in plan.runs}
    if final is not None:
        outcome.status = Counter(s for rid, s in zip(final.column("run_id").to_pylist(),
                                                     final.column("status").to_pylist()) if rid in planned_ids)
    return outcome


def _execute(plan: Plan, todo: list[int], store: ResultStore, schema: Any, plant_bytes: bytes, ctrl_bytes: bytes,
             outcome: SweepOutcome, workers: int | None, scheduler: str | None, retries: int, progress: str,
             echo: Callable[[str], None], connect_timeout: float, given_client: Any,
             geometries: dict[tuple[str, str, int], PathGeometry]) -> None:
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    if given_client is not None:
        client, cluster = given_client, None
    else:
        client, cluster = _connect(scheduler, workers, retries, connect_timeout)
    previous_failures = None
    plugin = FmuCachePlugin(plant_bytes, ctrl_bytes, geometries)
    starts: Counter = Counter()

    def on_start(event: Any) -> None:
        starts[event[1]["run_id"]] += 1

    try:
        previous_failures = _set_allowed_failures(client, retries)
        client.register_plugin(plugin, name=plugin.name)
        outcome.workers = len(client.scheduler_info(n_workers=-1)["workers"])
        where = (scheduler or (f"the given client's cluster ({outcome.workers} worker(s))" if given_client else
                               f"a local cluster of {outcome.workers} worker process(es)"))
        echo(f"  running {len(todo)} on {where} (retries {retries})")
        if outcome.workers == 0:
            echo("  the scheduler has no workers yet: the runs start when workers connect")
        client.subscribe_topic(START_TOPIC, on_start)
        by_key = {TASK_PREFIX + plan.runs[i].run_id: i for i in todo}
        keys = list(by_key)
        t0 = time.perf_counter()
        futures = client.map(run_task, [plugin.name] * len(todo), [plan.runs[i].payload() for i in todo],
                             key=keys, pure=False)
        bar = progress_bar("sweep", progress)
        for batch in as_completed(futures, with_results=True, raise_errors=False).batches():
            rows = []
            for future, result in batch:
                index = by_key[future.key]
                row = planned_row(plan, index)
                if future.status == "finished":
                    row.update(result)
                else:
                    exc = result[1] if isinstance(result, tuple) and len(result) == 3 else result
                    if isinstance(exc, KilledWorker):
                        row.update(status="lost", error=f"the worker died while running it {retries + 1} "
                                                        f"time(s): KilledWorker: {exc}")
                    elif future.status == "cancelled" or type(exc).__name__ in ("CancelledError", "FutureCancelledError"):
                        store.append(rows, schema)  # keep what this batch finished
                        raise ToolError(f"the dask scheduler cancelled run {plan.runs[index].run_id} "
                                        f"(connection lost?): {exc}; rerun the same command to resume")
                    else:
                        row.update(status="crashed", error=f"{type(exc).__name__}: {exc}")
                row["attempts"] = starts.get(plan.runs[index].run_id) or (retries + 1 if row["status"] == "lost" else 1)
                if row["attempts"] > 1:
                    outcome.retried += 1
                rows.append(row)
                future.release()
            store.append(rows, schema)
            outcome.ran += len(rows)
            if bar is not None:
                bar(outcome.ran, len(todo))
        outcome.wall = time.perf_counter() - t0
    finally:
        try:
            client.unsubscribe_topic(START_TOPIC)
            if cluster is None:  # an existing cluster: leave it as it was
                client.unregister_worker_plugin(plugin.name)
                if previous_failures is not None:
                    _set_allowed_failures(client, previous_failures)
        except Exception:  # noqa: BLE001 - best effort on a scheduler that may be gone
            pass
        if given_client is None:
            client.close()
        if cluster is not None:
            cluster.close()


__all__ = ["SweepOutcome", "plan_geometries", "run_sweep", "STATUSES"]
