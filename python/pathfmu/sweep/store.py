"""The results directory of a sweep: Parquet rows written as runs finish, read back as one table.

Layout of ``DIR`` (``results/sweeps/<name>/`` by default)::

    sweep.json        what the sweep is: name, spec hash, FMU hashes, planned runs, last update
    spec.toml         the spec as it was last run
    plan.parquet      one row per planned run: run id, labels, parameters, replay command
    parts/part-*.parquet   results appended while the sweep runs (one file per finished batch)
    results.parquet   the compacted results (written at the end of a sweep)
    .lock             held (flock) by the sweep writing to DIR

A part is written to a temporary name and renamed into place, so a killed sweep leaves whole
parts only. :meth:`ResultStore.read` concatenates ``results.parquet`` and the parts in the order
they were written and keeps the *last* row of each run id (one row per run id; a later row
replaces a ``lost`` run re-run with ``--retry-lost``). :meth:`ResultStore.compact` writes that
table as ``results.parquet`` and then deletes the parts it read.
"""

from __future__ import annotations

import dataclasses
import fcntl
import json
import os
import time
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import pyarrow as pa
import pyarrow.parquet as pq

from pathfmu.errors import UsageError
from pathfmu.metrics import Metrics
from pathfmu.sweep.plan import Plan, toml_literal
from pathfmu.sweep.worker import SYNTHESIS_OUTPUTS

RESULTS = "results.parquet"
PLAN = "plan.parquet"
MANIFEST = "sweep.json"
PARTS = "parts"

LABEL_COLUMNS: tuple[tuple[str, pa.DataType], ...] = (
    ("run_id", pa.string()), ("sweep", pa.string()), ("scenario", pa.string()), ("scenario_ref", pa.string()),
    ("controller", pa.int64()), ("variant", pa.string()), ("draw", pa.int64()), ("grid_index", pa.int64()),
    ("replay", pa.string()),
)
"""Which run it is (from the plan)."""
OUTCOME_COLUMNS: tuple[tuple[str, pa.DataType], ...] = (
    ("status", pa.string()), ("error", pa.string()), ("fmu_errors", pa.string()), ("attempts", pa.int64()),
    ("completed_steps", pa.int64()), ("stopped_at_path_end", pa.bool_()),
)
"""How it ended (``status``: :data:`pathfmu.sweep.worker.STATUSES`)."""
TIMING_COLUMNS = ("t_instantiate", "t_init", "t_synthesis", "t_stepping", "t_close", "t_total", "cpu_total",
                  "worker_extract_s")
"""Seconds (see :mod:`pathfmu.sweep.worker`)."""
WORKER_COLUMNS: tuple[tuple[str, pa.DataType], ...] = (
    ("worker", pa.string()), ("host", pa.string()), ("pid", pa.int64()), ("worker_run_index", pa.int64()),
    ("started_at", pa.float64()),
    ("finished_at", pa.float64()), ("plant_sha256", pa.string()), ("controller_sha256", pa.string()),
)
"""Where and when it ran (``*_at``: Unix time [s]) and on which FMU builds (SHA-256 prefixes)."""

_ARROW = {"int": pa.int64(), "float": pa.float64(), "bool": pa.bool_(), "str": pa.string()}
_PARAM_ARROW = {"int64": pa.int64(), "float64": pa.float64(), "bool": pa.bool_(), "string": pa.string()}


def metric_columns() -> list[tuple[str, pa.DataType]]:
    """Every field of :class:`pathfmu.metrics.Metrics` with its Arrow type."""
    return [(f.name, _ARROW[str(f.type)]) for f in dataclasses.fields(Metrics)]


def result_schema(param_types: Mapping[str, str]) -> pa.Schema:
    """The schema of a result row: labels, parameters (``section.key``), outcome, metrics,
    synthesis values, timings, worker."""
    fields = [*LABEL_COLUMNS]
    fields += [(name, _PARAM_ARROW[kind]) for name, kind in param_types.items()]
    fields += [*OUTCOME_COLUMNS, *metric_columns()]
    fields += [(c, pa.float64()) for c in SYNTHESIS_OUTPUTS]
    fields += [(c, pa.float64()) for c in TIMING_COLUMNS]
    fields += [*WORKER_COLUMNS]
    return pa.schema(fields)


def _param_value(value: Any, kind: str) -> Any:
    if value is None:
        return None
    if kind == "string":
        return value if isinstance(value, str) else toml_literal(value)
    if kind == "float64":
        return float(value)
    return value


def planned_row(plan: Plan, index: int) -> dict[str, Any]:
    """The label and parameter columns of run ``index`` of ``plan``."""
    run = plan.runs[index]
    row: dict[str, Any] = {"run_id": run.run_id, "sweep": plan.spec.name, "scenario": run.scenario.name,
                           "scenario_ref": run.scenario_ref, "controller": run.controller, "variant": run.variant,
                           "draw": run.draw, "grid_index": run.grid_index, "replay": run.replay_command()}
    for name, kind in plan.param_types.items():
        row[name] = _param_value(run.params.get(name), kind)
    return row


def _read_file(path: Path) -> pa.Table:
    try:
        return pq.read_table(path)
    except (OSError, pa.ArrowInvalid) as exc:
        raise UsageError(f"cannot read {path} as Parquet: {exc}") from None


def _concat(tables: Sequence[pa.Table]) -> pa.Table:
    return pa.concat_tables(tables, promote_options="permissive")


def last_per_run(table: pa.Table) -> pa.Table:
    """One row per ``run_id``: the last one, in the order of first appearance."""
    ids = table.column("run_id").to_pylist()
    last = {rid: i for i, rid in enumerate(ids)}
    if len(last) == len(ids):
        return table
    return table.take(pa.array(sorted(last.values()), type=pa.int64()))


def read_results(path: str | Path) -> pa.Table:
    """The results of a sweep directory (compacted results and parts) or of one Parquet file,
    one row per run id."""
    path = Path(path)
    if path.is_dir():
        files = ([path / RESULTS] if (path / RESULTS).is_file() else []) + sorted((path / PARTS).glob("part-*.parquet"))
        if not files:
            raise UsageError(f"{path} holds no sweep results ({RESULTS} or {PARTS}/part-*.parquet)")
    elif path.is_file():
        files = [path]
    else:
        raise UsageError(f"{path} does not exist")
    return last_per_run(_concat([_read_file(f) for f in files]))


class ResultStore:
    """A sweep's results directory (see the module docstring), locked while open."""

    def __init__(self, directory: Path) -> None:
        self.directory = Path(directory)
        self.parts = self.directory / PARTS
        self.parts.mkdir(parents=True, exist_ok=True)
        self._lock = open(self.directory / ".lock", "w")  # noqa: SIM115 - held until close()
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._lock.close()
            raise UsageError(f"another pathfmu sweep is writing to {self.directory}") from None
        for tmp in self.parts.glob("*.tmp"):
            tmp.unlink(missing_ok=True)
        self._seq = 0

    def close(self) -> None:
        """Release the lock."""
        if not self._lock.closed:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()

    def __enter__(self) -> "ResultStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def files(self) -> list[Path]:
        """``results.parquet`` (if any) and the parts, in the order they were written."""
        results = self.directory / RESULTS
        return ([results] if results.is_file() else []) + sorted(self.parts.glob("part-*.parquet"))

    def read(self) -> pa.Table | None:
        """Every recorded row, one per run id (None when nothing is recorded yet)."""
        files = self.files()
        return last_per_run(_concat([_read_file(f) for f in files])) if files else None

    def append(self, rows: Iterable[Mapping[str, Any]], schema: pa.Schema) -> Path | None:
        """Write ``rows`` as one new part (atomically); returns its path (None for no rows)."""
        rows = list(rows)
        if not rows:
            return None
        self._seq += 1
        name = f"part-{time.time_ns():020d}-{os.getpid()}-{self._seq:06d}.parquet"
        table = pa.Table.from_pylist([dict(r) for r in rows], schema=schema)
        self._write(table, self.parts / name)
        return self.parts / name

    def compact(self) -> pa.Table | None:
        """Rewrite everything recorded as ``results.parquet`` and delete the parts."""
        files = self.files()
        if not files:
            return None
        table = last_per_run(_concat([_read_file(f) for f in files]))
        self._write(table, self.directory / RESULTS)
        for f in files:
            if f.parent == self.parts:
                f.unlink(missing_ok=True)
        return table

    def write_plan(self, plan: Plan) -> None:
        """``plan.parquet``, ``spec.toml`` and ``sweep.json`` for ``plan``."""
        rows = [planned_row(plan, i) for i in range(len(plan.runs))]
        labels = pa.schema([*LABEL_COLUMNS, *[(n, _PARAM_ARROW[k]) for n, k in plan.param_types.items()]])
        self._write(pa.Table.from_pylist(rows, schema=labels), self.directory / PLAN)
        self._write_text(self.directory / "spec.toml", plan.spec.text)

    def write_manifest(self, data: Mapping[str, Any]) -> None:
        """``sweep.json``."""
        self._write_text(self.directory / MANIFEST, json.dumps(dict(data), indent=2) + "\n")

    def manifest(self) -> dict[str, Any] | None:
        """The contents of ``sweep.json`` (None if there is none)."""
        path = self.directory / MANIFEST
        return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None

    @staticmethod
    def _write(table: pa.Table, path: Path) -> None:
        tmp = path.with_name(path.name + ".tmp")
        pq.write_table(table, tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)

    @staticmethod
    def _write_text(path: Path, text: str) -> None:
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
