"""Expand a :class:`~pathfmu.sweep.spec.SweepSpec` into the runs it describes.

Order: for each scenario, variant, grid point (``itertools.product`` of the ``[grid]`` entries in
spec order) and draw, the values are

1. ``[fixed]``, the grid point, the draw's ``[random]`` values, the variant's ``fixed``;
2. then ``[derived]`` and the variant's ``derived``, in order, each over the values so far; a
   name the spec does not set is read from the base scenario (``plant.m = 1410.0`` of
   ``dlc.toml``) or else from the FMU's declared start value;

and one run per controller. Every value is applied to the base scenario exactly as ``pathfmu run
--set section.key=value`` applies it (:func:`pathfmu.run.apply_sets` on the value's TOML literal,
:func:`toml_literal`), so :meth:`PlannedRun.replay_command` reproduces the run bit for bit.

Run id (:func:`run_id`): the first 16 hex digits of SHA-256 over the canonical JSON of the run's
full scenario (every setting, road input, plant and controller value, the controller option;
not its description or the file it came from), its ``var`` values, its variant name and draw
index. So the same run in a re-run of the spec, or in an edited spec that still contains it,
has the same id, and nothing else has.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import shlex
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

from pathfmu import fmu as pf
from pathfmu.run import _check_parameters, apply_sets
from pathfmu.scenario import Scenario, ScenarioError, resolve_scenario
from pathfmu.sweep.spec import SpecError, SweepSpec, Variant
from pathfmu.sweep.expr import ExpressionError

ID_LENGTH = 16
"""Hex digits of a run id."""


def toml_literal(value: Any) -> str:
    """``value`` as a TOML literal (what ``--set section.key=<literal>`` parses back to it)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_literal(v) for v in value) + "]"
    raise SpecError(f"cannot write {value!r} as a TOML value")


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def run_id(scenario: Scenario, var: Mapping[str, Any], variant: str, draw: int) -> str:
    """The run's id (see the module docstring)."""
    sc = scenario.to_dict()
    sc["scenario"].pop("source", None)
    sc["scenario"].pop("description", None)
    digest = hashlib.sha256(_canonical({"scenario": sc, "var": dict(var), "variant": variant,
                                        "draw": draw}).encode("utf-8")).hexdigest()
    return digest[:ID_LENGTH]


@dataclass(frozen=True)
class PlannedRun:
    """One run of a sweep: its id, labels, the values the spec gave it and its scenario."""

    run_id: str
    scenario_ref: str
    """The scenario as the spec names it (a name, or the file's absolute path)."""
    scenario: Scenario
    variant: str
    draw: int
    """Draw index, -1 without ``[random]``."""
    grid_index: int
    """Index of the grid point, -1 without ``[grid]``."""
    params: Mapping[str, Any] = field(default_factory=dict)
    """Every value the spec set for this run (``section.key``), ``var.*`` included."""

    @property
    def controller(self) -> int:
        """The PathController ``controller`` option."""
        return int(self.scenario.controller)

    def sets(self) -> list[str]:
        """The ``--set`` arguments that turn the base scenario into this run."""
        return [f"{n}={toml_literal(v)}" for n, v in self.params.items() if not n.startswith("var.")]

    def replay_command(self) -> str:
        """A ``pathfmu run`` command line that runs this run alone."""
        words = ["pathfmu", "run", self.scenario_ref, "--controller", str(self.controller)]
        for s in self.sets():
            words += ["--set", s]
        return shlex.join(words)

    def payload(self) -> dict[str, Any]:
        """What a worker needs: the id and the scenario as a plain dict."""
        return {"run_id": self.run_id, "scenario": self.scenario.to_dict()}


@dataclass(frozen=True)
class Plan:
    """The runs of a spec and the type of each parameter column."""

    spec: SweepSpec
    runs: tuple[PlannedRun, ...]
    param_types: Mapping[str, str]
    """``section.key`` → "int64", "float64", "bool" or "string" (TOML literal text)."""
    shape: Mapping[str, int]
    """Counts per axis: scenarios, variants, grid_points, draws, controllers."""

    def describe(self) -> str:
        """"N runs = 1 scenario x 2 variants x 3 grid points x 150 draws x 4 controllers"."""
        s = self.shape
        parts = [f"{s['scenarios']} scenario(s)", f"{s['variants']} variant(s)", f"{s['grid_points']} grid point(s)",
                 f"{s['draws']} draw(s)", f"{s['controllers']} controller(s)"]
        return f"{len(self.runs)} runs = " + " x ".join(parts)


def _scenario_value(base: Scenario, name: str, infos: Mapping[str, pf.FmuInfo]) -> Any:
    """The value ``name`` has in ``base`` (or the FMU's start value) when the spec does not set it."""
    section, key = name.split(".")
    if section == "scenario":
        return getattr(base, key)
    if section == "road":
        schedule = getattr(base, key)
        if len(schedule) == 1:
            return schedule[0][1]
        raise SpecError(f"{name} of scenario {base.name!r} is a schedule, not one number: set it in the spec")
    if section in infos:
        values = base.plant if section == "plant" else base.controller_params
        if key in values:
            return values[key]
        var = infos[section].variables.get(key)
        if var is not None and var.start is not None:
            return pf.parse_start(var)
    raise SpecError(f"{name} is not set by the spec, scenario {base.name!r} or the FMU's start values")


def _check_names(spec: SweepSpec, infos: Mapping[str, pf.FmuInfo]) -> None:
    for section in ("plant", "controller"):
        names = {n.split(".")[1]: None for n in spec.names() if n.startswith(section + ".")}
        try:
            _check_parameters(infos[section], names, section)
        except ScenarioError as exc:
            raise SpecError(str(exc)) from None


def _check_range(run: PlannedRun, infos: Mapping[str, pf.FmuInfo]) -> None:
    for name, value in run.params.items():
        section, key = name.split(".")
        if section not in infos:
            continue
        var = infos[section].variables[key]
        if var.type not in ("Real", "Integer") or isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        lo = float(var.min) if var.min is not None else -math.inf
        hi = float(var.max) if var.max is not None else math.inf
        if not lo <= value <= hi:
            raise SpecError(f"{name} = {value!r} ({_labels(run)}) is outside the range [{var.min}, {var.max}] "
                            f"that {infos[section].md.modelName} declares: bound the distribution or the grid")


def _labels(run: PlannedRun) -> str:
    parts = [f"scenario {run.scenario.name}"]
    if run.variant:
        parts.append(f"variant {run.variant!r}")
    if run.grid_index >= 0:
        parts.append(f"grid point {run.grid_index}")
    if run.draw >= 0:
        parts.append(f"draw {run.draw}")
    return ", ".join(parts)


def _column_type(values: Sequence[Any]) -> str:
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return "bool"
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return "int64"
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return "float64"
    return "string"


def _values(spec: SweepSpec, variant: Variant, point: Mapping[str, Any], draw: Mapping[str, Any],
            base: Scenario, infos: Mapping[str, pf.FmuInfo]) -> dict[str, Any]:
    values: dict[str, Any] = {**spec.fixed, **point, **draw, **variant.fixed}
    for name, ex in [*spec.derived.items(), *variant.derived.items()]:
        env = dict(values)
        for n in ex.names - set(env):
            env[n] = _scenario_value(base, n, infos)
        try:
            values[name] = ex.evaluate(env)
        except ExpressionError as exc:
            raise SpecError(f"derived {name}: {exc}") from None
    return values


def build_plan(spec: SweepSpec, plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> Plan:
    """Every run of ``spec``; raises :class:`SpecError` for a name that is no parameter of its
    FMU, a value outside the FMU's declared range, an unknown scenario or controller option, or
    two runs with the same id."""
    infos = {"plant": plant_info, "controller": controller_info}
    _check_names(spec, infos)
    options = pf.controller_options(controller_info)
    for c in spec.controllers or ():
        if c not in options:
            raise SpecError(f"[sweep] controllers: {c} is not offered by this PathController.fmu: {options}")
    bases = []
    for ref in spec.scenarios:
        try:
            bases.append((ref, resolve_scenario(ref)))
        except ScenarioError as exc:
            raise SpecError(f"[sweep] scenarios: {exc}") from None
    grid_names = list(spec.grid)
    points = [dict(zip(grid_names, combo)) for combo in itertools.product(*spec.grid.values())]
    draws = [spec.draw(i) for i in range(spec.draws)] if spec.random else [{}]

    runs: list[PlannedRun] = []
    seen: dict[str, PlannedRun] = {}
    for ref, base in bases:
        controllers = spec.controllers or (int(base.controller),)
        for c in controllers:
            if c not in options:
                raise SpecError(f"scenario {base.name!r}: controller {c} is not offered by this PathController.fmu: {options}")
        for variant in spec.variants:
            for gi, point in enumerate(points):
                for di, draw in enumerate(draws):
                    values = _values(spec, variant, point, draw, base, infos)
                    sets = [f"{n}={toml_literal(v)}" for n, v in values.items() if not n.startswith("var.")]
                    try:
                        scenario = apply_sets(base, sets)
                    except ScenarioError as exc:
                        raise SpecError(f"scenario {base.name!r}: {exc}") from None
                    var = {n: v for n, v in values.items() if n.startswith("var.")}
                    for c in controllers:
                        sc = scenario.with_overrides(controller=c)
                        rid = run_id(sc, var, variant.name, di if spec.random else -1)
                        run = PlannedRun(run_id=rid, scenario_ref=ref, scenario=sc, variant=variant.name,
                                         draw=di if spec.random else -1, grid_index=gi if spec.grid else -1,
                                         params=values)
                        if rid in seen:
                            raise SpecError(f"two runs of the spec are the same run ({_labels(seen[rid])} and "
                                            f"{_labels(run)}, controller {c}): list each scenario once")
                        seen[rid] = run
                        _check_range(run, infos)
                        runs.append(run)
    names = spec.names()
    types = {n: _column_type([r.params.get(n) for r in runs]) for n in names}
    shape = {"scenarios": len(bases), "variants": len(spec.variants), "grid_points": len(points),
             "draws": max(spec.draws, 1), "controllers": len(spec.controllers) if spec.controllers else 1}
    return Plan(spec=spec, runs=tuple(runs), param_types=types, shape=shape)
