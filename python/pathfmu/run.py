"""Run a pathfmu scenario: PathController.fmu coupled to VehiclePlant.fmu through fmpy.

Library use: :func:`run_scenario` returns a :class:`RunRecord` (trajectories, metrics, the
parameter values both FMUs actually used; with ``geometric_ey`` the e_y figures are measured from
the plant's X, Y against the path, :func:`geometric_metrics`); :func:`write_outputs` writes the CSV and JSON files;
:func:`apply_sets` applies ``section.key=value`` overrides. Command line: ``pathfmu run --help``
(:mod:`pathfmu.commands.run`).
"""

from __future__ import annotations

import json
import math
import time
import tomllib
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.util import write_csv

from pathfmu import cosim
from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu.errors import FmuError, ToolError
from pathfmu.fmu_log import LogCapture
from pathfmu.geometry import project_points, run_geometry
from pathfmu.metrics import Metrics, compute_metrics
from pathfmu.scenario import Scenario, ScenarioError, scenario_from_dict

DEFAULT_OUT = paths.results_dir()
"""Default output directory (``<repo>/results``)."""

PATH_END_OUTPUT = "path_end"
"""PathController output that tells the vehicle has reached the end of its path."""


@dataclass
class RunRecord:
    """Everything one run produced."""

    scenario: Scenario
    result: cosim.CoSimResult
    metrics: Metrics
    plant_parameters: dict[str, Any]
    controller_parameters: dict[str, Any]
    plant_fmu: dict[str, str]
    controller_fmu: dict[str, str]
    wall_time: float
    controller_log: list[str] = field(default_factory=list)
    fmu_errors: list[str] = field(default_factory=list)
    """Messages of status fmi2Error/fmi2Fatal that the FMUs logged, ``<instance>: <text>``."""
    ey_trace: dict[str, Any] | None = None
    """With the geometric e_y: ``{"s": …, "e_y": …}``, the arc length of each row's nearest path
    point and the e_y measured there (:func:`pathfmu.geometry.project_points`); else None."""
    ey_note: str = ""
    """Why the metrics use the controller's e_y although the geometric one was asked for."""

    @property
    def stem(self) -> str:
        """File stem of this run's outputs: ``<scenario>_ctrl<N>``."""
        return f"{self.scenario.name}_ctrl{self.scenario.controller}"

    def summary(self) -> dict[str, Any]:
        """The JSON summary written beside the CSV."""
        return {
            "scenario": self.scenario.to_dict(),
            "coupling": self.scenario.coupling,
            "completed_steps": self.result.completed_steps,
            "stopped_at_path_end": self.result.stopped,
            "error": self.result.error,
            "metrics": self.metrics.to_dict(),
            "fmus": {"plant": self.plant_fmu, "controller": self.controller_fmu},
            "plant_parameters": _jsonable(self.plant_parameters),
            "controller_parameters": _jsonable(self.controller_parameters),
            "controller_log": self.controller_log,
            "fmu_errors": self.fmu_errors,
            "ey_note": self.ey_note,
            "wall_time_s": round(self.wall_time, 3),
        }


def _jsonable(values: dict[str, Any]) -> dict[str, Any]:
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in values.items()}


def _check_parameters(info: pf.FmuInfo, values: dict[str, Any], section: str) -> None:
    """Every override must name a parameter (not an input/output) of that FMU."""
    variables = info.variables
    for name in values:
        var = variables.get(name)
        if var is None:
            params = info.names("parameter")
            raise ScenarioError(f"[{section}] {name!r} is not a variable of {info.md.modelName}; parameters: {params}")
        if var.causality != "parameter":
            raise ScenarioError(
                f"[{section}] {name!r} of {info.md.modelName} has causality {var.causality!r}; only parameters can be set"
            )


def _parameter_values(slave: pf.Slave) -> dict[str, Any]:
    """Values of all parameters and calculated parameters as the instance reports them."""
    names = slave.info.names("parameter") + slave.info.names("calculatedParameter")
    return slave.get(names)


def _fmu_meta(info: pf.FmuInfo) -> dict[str, str]:
    return {"path": str(info.path), "guid": info.md.guid, "generationTool": str(info.md.generationTool)}


def real_outputs(info: pf.FmuInfo) -> list[str]:
    """Real-typed outputs of an FMU in XML order (everything the runner records)."""
    return [v.name for v in info.md.modelVariables if v.causality == "output" and v.type == "Real"]


@contextmanager
def coupled_slaves(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo,
                   echo_fmu_errors: bool = True) -> Iterator[tuple[pf.Slave, pf.Slave]]:
    """The plant and controller instances of one run, opened as :func:`run_scenario` opens them
    (instance names ``plant`` and ``controller``; the controller with debug logging on, so that
    its synthesis messages reach the log), closed on exit."""
    with pf.Slave(plant_info, instance_name="plant", log=LogCapture(echo_errors=echo_fmu_errors)) as plant, \
            pf.Slave(controller_info, instance_name="controller", logging_on=True,
                     log=LogCapture(echo_errors=echo_fmu_errors)) as controller:
        controller.raw.setDebugLogging(True, [])
        yield plant, controller


def run_scenario(
    scenario: Scenario,
    fmu_dir: Path | None = None,
    progress: cosim.ProgressFn | None = None,
    stop_on_error: bool = False,
    plant_info: pf.FmuInfo | None = None,
    controller_info: pf.FmuInfo | None = None,
    loop: str = "auto",
    echo_fmu_errors: bool = True,
    marks: Callable[[str], None] | None = None,
    geometric_ey: bool = False,
) -> RunRecord:
    """Run one scenario through fmpy and compute its metrics.

    ``loop`` selects the coupling loop (:func:`pathfmu.cosim.run_coupled`: "auto" = the fast
    ctypes loop, "generic" = the name-based loop; both give bit-identical results).
    ``echo_fmu_errors`` false keeps the FMUs' error messages off stderr (the caller reports
    them: they are in :attr:`RunRecord.fmu_errors` and in the :class:`~pathfmu.errors.FmuError`
    raised when an FMI call fails outside the stepping loop, e.g. an infeasible synthesis in
    fmi2ExitInitializationMode). A failing step ends the run with ``result.error`` set unless
    ``stop_on_error``. ``marks``: see :func:`pathfmu.cosim.run_coupled` (benchmarks).
    ``geometric_ey``: the e_y figures from X, Y against the path the controller followed
    (:func:`geometric_metrics`; the controller's e_y, with :attr:`RunRecord.ey_note` saying why,
    when the path geometry cannot be made); without it, from the controller's e_y output.
    """
    plant_info = plant_info or pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir))
    controller_info = controller_info or pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir))
    ctrl_start = scenario.controller_start_values()
    _check_parameters(plant_info, dict(scenario.plant), "plant")
    _check_parameters(controller_info, ctrl_start, "controller")
    options = pf.controller_options(controller_info)
    if scenario.controller not in options:
        raise ScenarioError(f"controller = {scenario.controller} is not offered by this PathController.fmu: {options}")
    stop_output = None
    if scenario.stop_at_path_end:
        var = controller_info.variables.get(PATH_END_OUTPUT)
        if var is None or var.causality != "output":
            raise ScenarioError(f"stop_at_path_end needs a PathController output {PATH_END_OUTPUT!r}")
        stop_output = PATH_END_OUTPUT

    t_wall = time.perf_counter()
    with coupled_slaves(plant_info, controller_info, echo_fmu_errors) as (plant, controller):
        try:
            result = cosim.run_coupled(
                plant,
                controller,
                scenario,
                plant_outputs=real_outputs(plant_info),
                controller_outputs=real_outputs(controller_info),
                plant_start=dict(scenario.plant),
                controller_start=ctrl_start,
                progress=progress,
                stop_on_error=stop_on_error,
                stop_output=stop_output,
                loop=loop,
                marks=marks,
            )
        except FMICallException as exc:
            reasons = "; ".join(_fmu_errors(plant, controller)) or "the FMUs logged no reason"
            raise FmuError(f"{exc} {reasons}") from exc
        plant_params = _parameter_values(plant)
        ctrl_params = _parameter_values(controller)
        log_lines = [line for line in controller.log.lines() if "[OK]" not in line or "synth" in line.lower()]
        fmu_errors = _fmu_errors(plant, controller)
    wall = time.perf_counter() - t_wall
    trace, note = None, ""
    if geometric_ey:
        metrics, trace, note = geometric_metrics(result.data, scenario.corridor, ctrl_params,
                                                 Path(controller_info.path).parent)
    else:
        metrics = compute_metrics(result.data, corridor=scenario.corridor)
    return RunRecord(
        scenario=scenario,
        result=result,
        metrics=metrics,
        plant_parameters=plant_params,
        controller_parameters=ctrl_params,
        plant_fmu=_fmu_meta(plant_info),
        controller_fmu=_fmu_meta(controller_info),
        wall_time=wall,
        controller_log=log_lines[:50],
        fmu_errors=fmu_errors[:20],
        ey_trace=trace,
        ey_note=note,
    )


def geometric_metrics(data, corridor: float, controller_parameters: dict[str, Any],
                      fmu_dir: Path | None = None) -> tuple[Metrics, dict[str, Any] | None, str]:
    """(metrics, trace, note) of a recorded run with e_y from its X, Y against the path the
    controller followed (its ``path``, ``road_id``, ``lane_id`` as read back from the FMU;
    :func:`pathfmu.geometry.run_geometry`, :func:`pathfmu.geometry.project_points`): every e_y
    figure of the :class:`~pathfmu.metrics.Metrics` is geometric, ``max_ey_ctrl`` and
    ``max_ey_diff`` compare with the controller's e_y; trace as :attr:`RunRecord.ey_trace`.
    When the geometry cannot be made (no checkout to build ``path_samples`` in, cargo missing,
    …) the metrics are of the controller's e_y, trace None, and note says why."""
    try:
        g = run_geometry(controller_parameters, fmu_dir)
    except ToolError as exc:
        note = f"e_y from the controller: no path geometry ({' '.join(str(exc).split())})"
        return compute_metrics(data, corridor=corridor), None, note
    metrics, s, ey = metrics_on_geometry(data, corridor, g)
    return metrics, {"s": s, "e_y": ey}, ""


def metrics_on_geometry(data, corridor: float, geometry) -> tuple[Metrics, np.ndarray, np.ndarray]:
    """(metrics, s, e_y) of a recorded run with e_y from its X, Y against the centre line
    ``geometry`` (:func:`pathfmu.geometry.project_points`: e_y and the arc length s of each
    row's nearest path point); the one place the sweep workers, :func:`geometric_metrics` and
    the leaderboard measure the geometric e_y."""
    ey, s = project_points(geometry, np.asarray(data["X"], dtype=float), np.asarray(data["Y"], dtype=float))
    return compute_metrics(data, corridor=corridor, ey=ey), s, ey


def _fmu_errors(*slaves: pf.Slave) -> list[str]:
    """``<instance>: <message>`` for every error message the slaves logged."""
    return [f"{s.info.md.modelName}: {text}" for s in slaves for text in s.errors()]


def write_outputs(record: RunRecord, out_dir: Path) -> tuple[Path, Path]:
    """Write ``<stem>.csv`` (fmpy conventions: ``time`` first) and ``<stem>.json`` to out_dir."""
    out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = out_dir / f"{record.stem}.csv"
    json_path = out_dir / f"{record.stem}.json"
    write_csv(str(csv_path), record.result.data)
    json_path.write_text(json.dumps(record.summary(), indent=2, sort_keys=False) + "\n", encoding="utf-8")
    return csv_path, json_path


def _parse_literal(text: str) -> Any:
    """A TOML literal (number, boolean, string in quotes, array); bare words stay strings."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_sets(scenario: Scenario, assignments: Sequence[str]) -> Scenario:
    """Apply ``section.key=value`` overrides (sections: scenario, road, plant, controller)."""
    if not assignments:
        return scenario
    data = scenario.to_dict()
    for item in assignments:
        if "=" not in item or "." not in item.split("=", 1)[0]:
            raise ScenarioError(f"--set expects section.key=value, got {item!r}")
        lhs, rhs = item.split("=", 1)
        section, key = lhs.strip().split(".", 1)
        if section not in data:
            raise ScenarioError(f"--set section must be one of {sorted(data)}, got {section!r}")
        data[section][key] = _parse_literal(rhs.strip())
    data["scenario"].pop("source", None)
    base = Path(scenario.source).parent if scenario.source else None
    return scenario_from_dict(data, base=base, source=scenario.source)
