#!/usr/bin/env python3
"""Run a pathfmu scenario: PathController.fmu coupled to VehiclePlant.fmu through fmpy.

Library use: :func:`run_scenario` returns a :class:`RunRecord` (trajectories, metrics, the
parameter values both FMUs actually used); :func:`write_outputs` writes the CSV and JSON files.
Command-line use: see ``pathfmu_run.py --help``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence, TextIO

from fmpy.util import write_csv

import pathfmu_cosim as cosim
import pathfmu_fmu as pf
from pathfmu_metrics import Metrics, compute_metrics
from pathfmu_scenario import Scenario, ScenarioError, named_scenarios, resolve_scenario

DEFAULT_OUT = pf.REPO_ROOT / "results"
PATH_END_OUTPUT = "path_end"
"""PathController output that tells the vehicle has reached the end of its path."""

COUPLING_HELP = """\
coupling schemes (--coupling):
  gauss-seidel (default): at each communication point t_k the controller reads the plant's
      outputs y(t_k), steps t_k -> t_k+h and outputs the commands u_k; then the plant steps
      t_k -> t_k+h with u_k held. No delay beyond the controller's sample-and-hold (the plant's
      actuator dead times and lags come on top).
  jacobi: both FMUs exchange the values they hold at t_k and step in parallel; the plant gets
      the command computed from y(t_{k-1}): one communication step of extra delay.
  Row k of the CSV holds the plant outputs at t_k and the controller outputs applied on
  [t_k, t_k+h) (k = 0 .. N-1, N = duration/step)."""


class ProgressBar:
    """A one-line text progress indicator on a stream (updates at most once per percent)."""

    def __init__(self, label: str, stream: TextIO = sys.stderr, width: int = 30) -> None:
        self.label = label
        self.stream = stream
        self.width = width
        self._last = -1

    def __call__(self, k: int, n: int) -> None:
        pct = int(100 * k / n) if n else 100
        if pct == self._last:
            return
        self._last = pct
        filled = self.width * pct // 100
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {pct:3d}%")
        if k >= n:
            self.stream.write("\n")
        self.stream.flush()


def progress_bar(label: str, mode: str = "auto", stream: TextIO | None = None) -> ProgressBar | None:
    """The progress bar of one run, or None for no bar.

    ``mode`` is "on" (always, e.g. to force it into a log), "off" (never) or "auto": only when
    the stream it is drawn on (default stderr) is a terminal, so redirected or captured output
    gets no carriage-return updates."""
    stream = sys.stderr if stream is None else stream
    if mode not in ("auto", "on", "off"):
        raise ValueError(f"progress mode {mode!r} must be auto, on or off")
    isatty = getattr(stream, "isatty", None)
    show = mode == "on" or (mode == "auto" and callable(isatty) and isatty())
    return ProgressBar(label, stream=stream) if show else None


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


def run_scenario(
    scenario: Scenario,
    fmu_dir: Path | None = None,
    progress: cosim.ProgressFn | None = None,
    stop_on_error: bool = False,
    plant_info: pf.FmuInfo | None = None,
    controller_info: pf.FmuInfo | None = None,
) -> RunRecord:
    """Run one scenario through fmpy and compute its metrics."""
    plant_info = plant_info or pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir))
    controller_info = controller_info or pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir))
    ctrl_start = scenario.controller_start_values()
    _check_parameters(plant_info, dict(scenario.plant), "plant")
    _check_parameters(controller_info, ctrl_start, "controller")
    options = pf.controller_options(controller_info)
    if scenario.controller not in options:
        raise ScenarioError(f"controller = {scenario.controller} is not offered by this PathController.fmu: {options}")

    t_wall = time.perf_counter()
    with pf.Slave(plant_info, instance_name="plant") as plant, \
            pf.Slave(controller_info, instance_name="controller", logging_on=True) as controller:
        controller.raw.setDebugLogging(True, [])
        stop = None
        if scenario.stop_at_path_end:
            var = controller_info.variables.get(PATH_END_OUTPUT)
            if var is None or var.causality != "output":
                raise ScenarioError(f"stop_at_path_end needs a PathController output {PATH_END_OUTPUT!r}")
            stop = lambda: bool(controller.get([PATH_END_OUTPUT])[PATH_END_OUTPUT])  # noqa: E731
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
            stop=stop,
        )
        plant_params = _parameter_values(plant)
        ctrl_params = _parameter_values(controller)
        log_lines = [line for line in controller.log.lines() if "[OK]" not in line or "synth" in line.lower()]
    wall = time.perf_counter() - t_wall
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
    )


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
    from pathfmu_scenario import scenario_from_dict

    base = Path(scenario.source).parent if scenario.source else None
    return scenario_from_dict(data, base=base, source=scenario.source)


def build_parser() -> argparse.ArgumentParser:
    """The command-line interface."""
    parser = argparse.ArgumentParser(
        prog="pathfmu_run.py",
        description=(
            "Run a closed-loop scenario: PathController.fmu <-> VehiclePlant.fmu (FMI 2.0 "
            "co-simulation through fmpy's FMU2Slave). Writes <out>/<scenario>_ctrl<N>.csv "
            "(time + every Real output of both FMUs) and a .json summary with metrics and the "
            "parameter values the FMUs used."
        ),
        epilog=COUPLING_HELP
        + "\n\nexamples:\n  pathfmu_run.py dlc --controller 2\n  pathfmu_run.py ramp --duration 10 --set controller.mu_est=0.3"
        + "\n  pathfmu_run.py my_scenario.toml --out /tmp/runs",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("scenario", nargs="?", default="dlc",
                        help="named scenario (%(default)s; see --list) or a .toml/.json scenario file")
    parser.add_argument("--controller", type=int, help="PathController `controller` option (1 paper, 2 paper's controller 2, 3 LQR+FF, 4 Stanley+FF)")
    parser.add_argument("--step", type=float, help="communication step [s] (scenario default, usually 0.01)")
    parser.add_argument("--duration", type=float,
                        help="simulated time [s]; an upper bound when the scenario stops at the path end (default)")
    parser.add_argument("--coupling", choices=("gauss-seidel", "jacobi"), help="coupling scheme (see below)")
    parser.add_argument("--corridor", type=float, help="pass/fail corridor half-width [m] (default 1)")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario value, e.g. plant.m=1500, controller.mu_est=0.5, road.mu=0.5 (repeatable)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output directory (default %(default)s)")
    parser.add_argument("--progress", choices=("auto", "on", "off"), default="auto",
                        help="progress bar on stderr (auto: when stderr is a terminal)")
    parser.add_argument("--list", action="store_true", help="list the named scenarios and exit")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the process exit code (1 when the corridor is left)."""
    args = build_parser().parse_args(argv)
    if args.list:
        for name in named_scenarios():
            sc = resolve_scenario(name)
            print(f"{name:10s} {sc.description}")
        return 0
    try:
        scenario = apply_sets(resolve_scenario(args.scenario), args.sets)
        scenario = scenario.with_overrides(controller=args.controller, step=args.step, duration=args.duration,
                                           coupling=args.coupling, corridor=args.corridor)
        bar = progress_bar(f"{scenario.name} ctrl{scenario.controller}", args.progress)
        record = run_scenario(scenario, fmu_dir=args.fmu_dir, progress=bar)
    except (ScenarioError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    csv_path, json_path = write_outputs(record, args.out)
    m = record.metrics
    if record.result.error:
        print(f"run stopped early: {record.result.error}", file=sys.stderr)
    print(f"{scenario.name} controller {scenario.controller} ({scenario.coupling}, h = {scenario.step} s, "
          f"{record.result.completed_steps} steps, {record.wall_time:.1f} s wall)")
    print(f"  RMS  e_v {m.rms_ev:.4f} m/s   e_y {m.rms_ey:.4f} m   e_psi {m.rms_epsi:.5f} rad")
    print(f"  max |e_y| {m.max_ey:.3f} m  |beta| {math.degrees(m.max_beta):.2f} deg  util {m.max_util:.3f}  "
          f"|delta| {math.degrees(m.max_delta):.2f} deg")
    print(f"  corridor +-{m.corridor:g} m: {'PASS' if m.corridor_pass else 'FAIL'}")
    print(f"  wrote {csv_path}\n        {json_path}")
    return 0 if (m.corridor_pass and not record.result.error) else 1


if __name__ == "__main__":
    sys.exit(main())
