"""What runs on a sweep worker: the FMU cache and one instrumented closed-loop run per task.

:class:`FmuCache` extracts each FMU once into a worker-local directory, reads its model
description once and keeps its shared library loaded (one ``ctypes.CDLL`` handle held for the
worker's life, so fmpy's load and unload around every instance never unmaps and re-maps it). On
dask it travels as :class:`FmuCachePlugin`, a ``WorkerPlugin`` that carries the two ``.fmu``
files' bytes: every worker, including one that joins or is restarted later, sets it up from
those bytes in its own ``local_directory`` (no shared file system needed) and removes the files
again at teardown. :func:`run_task` is the dask task; :func:`execute_run` does the work and never
raises: every outcome is a result row (``status`` + ``error``):

``ok``         the run reached its path end or its duration with finite outputs;
``stopped``    stepping ended early (an FMI call failed or was discarded while stepping, or the
               plant's outputs became non-finite); the metrics cover the steps made;
``fmu_error``  an FMI call failed before stepping (e.g. an infeasible LMI synthesis in
               ``fmi2ExitInitializationMode``), with the FMU's logged reason;
``invalid``    the scenario could not be built on the worker (e.g. a path file missing there);
``crashed``    an unexpected Python exception (a bug in pathfmu: the traceback's last lines).

Timings (wall clock, s): ``t_instantiate`` (both ``fmi2Instantiate``), ``t_init`` (setup and
initialization of both FMUs except the controller's ``fmi2ExitInitializationMode``),
``t_synthesis`` (that call: the gain synthesis and its verification, the speed profile),
``t_stepping`` (first to last step), ``t_close`` (terminate and free), ``t_total``; ``cpu_total``
is the task thread's CPU time. ``worker_extract_s`` is the one-time extraction of the worker;
``worker_run_index`` counts the runs its cache has served (1 for the first run after extraction).

Lateral error: the client makes the centre line of every path in the plan once
(:func:`pathfmu.geometry.path_geometry`) and sends the geometries with the plugin; a run whose
path (``path``, ``road_id``, ``lane_id`` as read back from the controller) has one gets every
e_y figure from the plant's X, Y against it (``ey_source`` = ``geometry``, ``max_ey_ctrl`` and
``max_ey_diff`` beside), as ``pathfmu run`` and ``pathfmu leaderboard`` do; one without, from
the controller's e_y (``ey_source`` = ``controller``).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import socket
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np
from fmpy import extract
from fmpy.fmi1 import FMICallException

from pathfmu import cosim
from pathfmu import fmu as pf
from pathfmu.fmu_log import LogCapture
from pathfmu.geometry import PathGeometry, path_key
from pathfmu.metrics import compute_metrics
from pathfmu.run import PATH_END_OUTPUT, _fmu_errors, metrics_on_geometry, real_outputs
from pathfmu.scenario import Scenario, ScenarioError, scenario_from_dict

START_TOPIC = "pathfmu-sweep-start"
"""Event topic a worker logs at the start of every run (``{"run_id", "worker", "pid"}``)."""

SYNTHESIS_OUTPUTS = {
    "synth_gamma_star": "gamma_star",
    "synth_gamma": "gamma",
    "synth_time_fmu": "synthesis_time",
    "synth_iterations": "synthesis_iterations",
    "synth_lmi_max_eig": "lmi_max_eig",
    "synth_closed_loop_max_re": "closed_loop_max_re",
    "synth_reused": "synthesis_reused",
    "synth_backoff": "aware_backoff",
    "synth_sampled_max_radius": "aware_sampled_max_radius",
}
"""Result column → PathController calculated parameter recorded after initialization."""

STATUSES = ("ok", "stopped", "fmu_error", "invalid", "crashed", "lost")
"""Every ``status`` a result row can have (``lost``: the worker died, set by the client)."""


def sha256_bytes(data: bytes) -> str:
    """Hex SHA-256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


class FmuCache:
    """The two FMUs extracted once in ``directory``: model descriptions, extraction directories
    and loaded libraries, reused by every run of the process."""

    def __init__(self, fmus: Mapping[str, bytes], directory: Path) -> None:
        t0 = time.perf_counter()
        self.directory = Path(directory)
        self.infos: dict[str, pf.FmuInfo] = {}
        self.unzipdirs: dict[str, str] = {}
        self.sha256: dict[str, str] = {}
        self._libraries: list[ctypes.CDLL] = []
        self.runs = 0
        """Runs this cache has served (each run's ``worker_run_index``)."""
        for role, data in fmus.items():
            sha = sha256_bytes(data)
            target = self.directory / f"{role}-{sha[:16]}"
            target.mkdir(parents=True, exist_ok=True)
            fmu_file = target / f"{role}.fmu"
            fmu_file.write_bytes(data)
            info = pf.load_info(fmu_file)
            unzipdir = extract(str(fmu_file), unzipdir=str(target / "unzipped"))
            ident = info.md.coSimulation.modelIdentifier
            self._libraries.append(ctypes.CDLL(str(Path(unzipdir) / "binaries" / "linux64" / f"{ident}.so")))
            self.infos[role], self.unzipdirs[role], self.sha256[role] = info, unzipdir, sha
        self.extract_s = time.perf_counter() - t0

    @classmethod
    def from_paths(cls, plant: Path, controller: Path, directory: Path) -> "FmuCache":
        """A cache of the FMU files at these paths (for runs without dask)."""
        return cls({"plant": Path(plant).read_bytes(), "controller": Path(controller).read_bytes()}, directory)

    def close(self) -> None:
        """Remove the extracted files (the libraries stay loaded until the process ends)."""
        shutil.rmtree(self.directory, ignore_errors=True)


try:
    from distributed import WorkerPlugin
except ImportError:  # pragma: no cover - distributed is pinned in requirements.txt
    WorkerPlugin = object  # type: ignore[assignment,misc]


def geometries_sha256(geometries: Mapping[tuple[str, str, int], PathGeometry]) -> str:
    """Hex SHA-256 of path keys and centre lines (what the workers compute e_y against)."""
    h = hashlib.sha256()
    for key in sorted(geometries):
        g = geometries[key]
        h.update(repr(key).encode())
        for a in (g.s, g.x, g.y, g.psi, g.kappa):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    return h.hexdigest()


class FmuCachePlugin(WorkerPlugin):  # type: ignore[misc,valid-type]
    """The dask worker plugin that gives every worker its :class:`FmuCache` (see the module
    docstring) and the path geometries of the sweep (every worker, also one that joins later,
    gets them once with the plugin); ``name`` includes the FMUs' hashes and that of the
    geometries, so sweeps of different builds or paths on one cluster do not share a cache."""

    def __init__(self, plant: bytes, controller: bytes,
                 geometries: Mapping[tuple[str, str, int], PathGeometry] | None = None) -> None:
        self.fmus = {"plant": plant, "controller": controller}
        self.geometries = dict(geometries or {})
        self.name = f"pathfmu-fmus-{sha256_bytes(plant)[:8]}-{sha256_bytes(controller)[:8]}"
        if self.geometries:
            self.name += f"-{geometries_sha256(self.geometries)[:8]}"
        self.cache: FmuCache | None = None

    def setup(self, worker: Any) -> None:
        """Extract both FMUs into the worker's local directory."""
        base = Path(getattr(worker, "local_directory", None) or tempfile.gettempdir())
        self.cache = FmuCache(self.fmus, Path(tempfile.mkdtemp(prefix="pathfmu-fmus-", dir=base)))

    def teardown(self, worker: Any) -> None:
        """Remove the extracted files."""
        if self.cache is not None:
            self.cache.close()


def run_task(plugin_name: str, payload: Mapping[str, Any]) -> dict[str, Any]:
    """The dask task of one run: :func:`execute_run` with this worker's :class:`FmuCache` and
    the plugin's path geometries."""
    from distributed import get_worker

    worker = get_worker()
    plugin = worker.plugins.get(plugin_name)
    if plugin is None or getattr(plugin, "cache", None) is None:
        raise RuntimeError(f"worker {worker.address} has no FMU cache {plugin_name!r} (plugin not set up)")
    worker.log_event(START_TOPIC, {"run_id": payload["run_id"], "worker": worker.address, "pid": os.getpid()})
    return execute_run(plugin.cache, payload, worker=worker.address, geometries=getattr(plugin, "geometries", None))


class _Clock:
    """Wall-clock marks of one run."""

    def __init__(self) -> None:
        self.t: dict[str, float] = {}

    def __call__(self, mark: str) -> None:
        self.t[mark] = time.perf_counter()


def _timed(fn: Callable[[], None], clock: _Clock, name: str) -> Callable[[], None]:
    def wrapper() -> None:
        clock(name + "_start")
        try:
            fn()
        finally:
            clock(name + "_end")
    return wrapper


def execute_run(cache: FmuCache, payload: Mapping[str, Any], worker: str = "local",
                geometries: Mapping[tuple[str, str, int], PathGeometry] | None = None) -> dict[str, Any]:
    """Run one sweep run on the cached FMUs; returns its measured row (never raises).
    ``geometries``: path key (:func:`pathfmu.geometry.path_key`) → centre line, for the
    geometric e_y (module docstring)."""
    started = time.time()
    cpu0 = time.thread_time()
    row: dict[str, Any] = {"run_id": payload["run_id"], "worker": worker, "host": socket.gethostname(),
                           "pid": os.getpid(), "started_at": started, "worker_extract_s": cache.extract_s,
                           "plant_sha256": cache.sha256["plant"][:16],
                           "controller_sha256": cache.sha256["controller"][:16]}
    cache.runs += 1
    row["worker_run_index"] = cache.runs
    clock = _Clock()
    clock("start")
    try:
        data = {k: dict(v) for k, v in payload["scenario"].items()}
        source = data["scenario"].pop("source", None)
        scenario = scenario_from_dict(data, source=source)
        row.update(_simulate(cache, scenario, clock, geometries or {}))
    except ScenarioError as exc:
        row.update(status="invalid", error=" ".join(str(exc).split()))
    except Exception as exc:  # noqa: BLE001 - a bug must become a recorded row, not a lost sweep
        tb = traceback.format_exception(type(exc), exc, exc.__traceback__)
        row.update(status="crashed", error="".join(tb[-3:]).strip())
    clock("end")
    t = clock.t
    row["t_total"] = t["end"] - t["start"]
    row["cpu_total"] = time.thread_time() - cpu0
    row["finished_at"] = time.time()
    return row


def _simulate(cache: FmuCache, scenario: Scenario, clock: _Clock,
              geometries: Mapping[tuple[str, str, int], PathGeometry]) -> dict[str, Any]:
    plant_info, ctrl_info = cache.infos["plant"], cache.infos["controller"]
    out: dict[str, Any] = {}
    stop_output = PATH_END_OUTPUT if scenario.stop_at_path_end else None
    plant = controller = None
    clock("instantiating")
    try:
        try:
            plant = pf.Slave(plant_info, instance_name="plant", log=LogCapture(echo_errors=False),
                             unzipdir=cache.unzipdirs["plant"])
            controller = pf.Slave(ctrl_info, instance_name="controller", logging_on=True,
                                  log=LogCapture(echo_errors=False), unzipdir=cache.unzipdirs["controller"])
            controller.raw.setDebugLogging(True, [])
        except Exception as exc:  # noqa: BLE001 - fmpy raises a plain Exception when instantiation fails
            clock("instantiated")
            out.update(status="fmu_error", error=f"instantiation failed: {type(exc).__name__}: {exc}")
            out["t_instantiate"] = clock.t["instantiated"] - clock.t["instantiating"]
            return out
        clock("instantiated")
        controller.exit_initialization = _timed(controller.exit_initialization, clock, "synthesis")  # type: ignore[method-assign]
        try:
            result = cosim.run_coupled(
                plant, controller, scenario,
                plant_outputs=real_outputs(plant_info), controller_outputs=real_outputs(ctrl_info),
                plant_start=dict(scenario.plant), controller_start=scenario.controller_start_values(),
                stop_on_error=False, stop_output=stop_output, marks=clock,
            )
        except FMICallException as exc:
            errors = _fmu_errors(plant, controller)
            reasons = "; ".join(errors) or "the FMUs logged no reason"
            out.update(status="fmu_error", error=" ".join(f"{exc} {reasons}".split()))
            if errors:
                out["fmu_errors"] = "; ".join(errors[:20])
            _init_timings(out, clock)
            return out
        _init_timings(out, clock)
        out["t_stepping"] = clock.t["loop_end"] - clock.t["loop_start"]
        names = [p for p in SYNTHESIS_OUTPUTS.values() if p in ctrl_info.variables]
        synth = controller.get(names)
        for column, param in SYNTHESIS_OUTPUTS.items():
            out[column] = float(synth[param]) if param in synth else None
        key = path_key(controller.get([n for n in ("path", "road_id", "lane_id") if n in ctrl_info.variables]))
        errors = _fmu_errors(plant, controller)
    finally:
        t_close = time.perf_counter()
        for slave in (controller, plant):
            if slave is not None:
                slave.close()
        out["t_close"] = time.perf_counter() - t_close
    out["completed_steps"] = result.completed_steps
    out["stopped_at_path_end"] = result.stopped
    if result.completed_steps > 0:
        geometry = geometries.get(key)
        if geometry is None:
            metrics = compute_metrics(result.data, corridor=scenario.corridor)
        else:
            metrics = metrics_on_geometry(result.data, scenario.corridor, geometry)[0]
        out.update(metrics.to_dict())
    if result.error or result.completed_steps == 0:
        out["status"] = "stopped"
        out["error"] = " ".join((result.error or "no step completed").split())
        if errors:
            out["fmu_errors"] = "; ".join(errors[:20])
    else:
        out["status"] = "ok"
    return out


def _init_timings(out: dict[str, Any], clock: _Clock) -> None:
    t = clock.t
    out["t_instantiate"] = t["instantiated"] - t["instantiating"]
    if "synthesis_end" in t:
        out["t_synthesis"] = t["synthesis_end"] - t["synthesis_start"]
        init_end = t.get("loop_start", t["synthesis_end"])
        out["t_init"] = (init_end - t["instantiated"]) - out["t_synthesis"]
    else:
        out["t_init"] = (t.get("loop_start") or time.perf_counter()) - t["instantiated"]
