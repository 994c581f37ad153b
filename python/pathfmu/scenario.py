"""Declarative scenario description for pathfmu runs (TOML or JSON files).

A scenario file has four parts (see ``docs/scenarios.md`` for the full reference)::

    [scenario]                 # run settings
    name = "dlc"
    description = "..."
    duration = 8.0             # s, simulated time
    step = 0.01                # s, communication step (= controller sample time)
    controller = 1             # PathController `controller` option
    coupling = "gauss-seidel"  # or "jacobi"
    corridor = 1.0             # m, half-width of the pass/fail corridor around the path
    stop_at_path_end = true    # end the run when the controller reports the path's end (default)

    [road]                     # VehiclePlant inputs that the scenario (not the controller) drives
    mu = 0.75                  # constant, or [[t0, mu0], [t1, mu1], ...] held piecewise constant
    grade = 0.0                # rad, same forms

    [plant]                    # VehiclePlant parameter start values (any parameter name)
    m = 1410.0

    [controller]               # PathController parameter start values (any parameter name)
    path = "dlc"               # built-in name, CSV or .xodr file (relative to the scenario file, else the FMU's resources)

Named scenarios are the files in ``scripts/scenarios/<name>.toml`` (:data:`SCENARIO_DIR`).
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

from pathfmu import paths

SCENARIO_DIR = paths.scenario_dir()
"""Directory of the named scenario files shipped with pathfmu (``scripts/scenarios/`` of the
checkout, or the installed copy: :func:`pathfmu.paths.scenario_dir`)."""

COUPLINGS = ("gauss-seidel", "jacobi")
"""Supported coupling schemes (see :mod:`pathfmu.cosim`)."""

BUILTIN_PATHS = ("dlc", "ramp", "iso3888_2", "slalom")
"""Path names that PathController generates itself (anything else is a CSV or OpenDRIVE file)."""

Schedule = tuple[tuple[float, float], ...]
"""Piecewise-constant signal: ((t0, v0), (t1, v1), ...), value v_i held from t_i on."""


class ScenarioError(ValueError):
    """A scenario file or value is invalid; the message names the key and the value seen."""


def _schedule(key: str, value: Any) -> Schedule:
    """Parse a scalar or a list of [time, value] pairs into a sorted :data:`Schedule`."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        v = float(value)
        if not math.isfinite(v):
            raise ScenarioError(f"road.{key} must be finite, got {value!r}")
        return ((0.0, v),)
    if isinstance(value, (list, tuple)) and value:
        pairs = []
        for item in value:
            if not (isinstance(item, (list, tuple)) and len(item) == 2):
                raise ScenarioError(f"road.{key} entries must be [time, value] pairs, got {item!r}")
            t, v = float(item[0]), float(item[1])
            if not (math.isfinite(t) and math.isfinite(v)):
                raise ScenarioError(f"road.{key} entries must be finite, got {item!r}")
            pairs.append((t, v))
        pairs.sort()
        return tuple(pairs)
    raise ScenarioError(f"road.{key} must be a number or a list of [time, value] pairs, got {value!r}")


def _bool(key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(f"scenario.{key} must be true or false, got {value!r}")
    return value


def schedule_value(schedule: Schedule, t: float) -> float:
    """Value of a piecewise-constant :data:`Schedule` at time ``t`` (first value before t0)."""
    value = schedule[0][1]
    for t_i, v_i in schedule:
        if t + 1e-12 >= t_i:
            value = v_i
        else:
            break
    return value


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run: plant and controller parameters, road inputs and run settings."""

    name: str
    duration: float
    step: float = 0.01
    controller: int = 1
    coupling: str = "gauss-seidel"
    corridor: float = 1.0
    stop_at_path_end: bool = True
    description: str = ""
    mu: Schedule = ((0.0, 1.0),)
    grade: Schedule = ((0.0, 0.0),)
    plant: Mapping[str, Any] = field(default_factory=dict)
    controller_params: Mapping[str, Any] = field(default_factory=dict)
    source: str | None = None

    def __post_init__(self) -> None:
        if not self.name:
            raise ScenarioError("scenario.name must not be empty")
        if not (math.isfinite(self.step) and self.step > 0):
            raise ScenarioError(f"scenario.step must be > 0 s, got {self.step!r}")
        if not (math.isfinite(self.duration) and self.duration >= self.step):
            raise ScenarioError(
                f"scenario.duration must be >= step ({self.step} s), got {self.duration!r}"
            )
        if self.coupling not in COUPLINGS:
            raise ScenarioError(f"scenario.coupling must be one of {COUPLINGS}, got {self.coupling!r}")
        if not (math.isfinite(self.corridor) and self.corridor > 0):
            raise ScenarioError(f"scenario.corridor must be > 0 m, got {self.corridor!r}")
        if isinstance(self.controller, bool) or int(self.controller) != self.controller:
            raise ScenarioError(f"scenario.controller must be an integer, got {self.controller!r}")
        if "controller" in self.controller_params:
            raise ScenarioError("set the controller option as scenario.controller, not [controller].controller")

    @property
    def n_steps(self) -> int:
        """Number of communication steps: round(duration / step)."""
        return int(round(self.duration / self.step))

    def controller_start_values(self) -> dict[str, Any]:
        """PathController start values including the ``controller`` option."""
        values = dict(self.controller_params)
        values["controller"] = int(self.controller)
        return values

    def with_overrides(self, **changes: Any) -> "Scenario":
        """A copy with run settings replaced (``None`` values are ignored)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly description (the same sections as the file format)."""
        return {
            "scenario": {
                "name": self.name,
                "description": self.description,
                "duration": self.duration,
                "step": self.step,
                "controller": self.controller,
                "coupling": self.coupling,
                "corridor": self.corridor,
                "stop_at_path_end": self.stop_at_path_end,
                "source": self.source,
            },
            "road": {"mu": [list(p) for p in self.mu], "grade": [list(p) for p in self.grade]},
            "plant": dict(self.plant),
            "controller": dict(self.controller_params),
        }


_ALLOWED_SECTIONS = {"scenario", "road", "plant", "controller"}
_ALLOWED_SCENARIO_KEYS = {"name", "description", "duration", "step", "controller", "coupling", "corridor",
                          "stop_at_path_end"}


def _resolve_path_value(value: Any, base: Path) -> Any:
    """A file path value relative to the scenario file becomes absolute; built-ins stay, and so
    does a relative OpenDRIVE name (``*.xodr``) with no such file beside the scenario file:
    PathController looks that up in its resources/ (e.g. ``mixed_road.xodr``), then in the
    working directory."""
    if not isinstance(value, str) or value in BUILTIN_PATHS:
        return value
    p = Path(value)
    if not p.is_absolute():
        candidate = (base / p).resolve()
        if value.lower().endswith(".xodr") and not candidate.exists():
            return value
        p = candidate
    return str(p)


def scenario_from_dict(data: Mapping[str, Any], base: Path | None = None, source: str | None = None) -> Scenario:
    """Build a :class:`Scenario` from the parsed file contents; ``base`` resolves relative paths."""
    unknown = set(data) - _ALLOWED_SECTIONS
    if unknown:
        raise ScenarioError(f"unknown section(s) {sorted(unknown)}; allowed: {sorted(_ALLOWED_SECTIONS)}")
    sc = dict(data.get("scenario", {}))
    bad = set(sc) - _ALLOWED_SCENARIO_KEYS
    if bad:
        raise ScenarioError(f"unknown [scenario] key(s) {sorted(bad)}; allowed: {sorted(_ALLOWED_SCENARIO_KEYS)}")
    if "duration" not in sc:
        raise ScenarioError("[scenario] needs a duration (s)")
    road = dict(data.get("road", {}))
    bad = set(road) - {"mu", "grade"}
    if bad:
        raise ScenarioError(f"unknown [road] key(s) {sorted(bad)}; allowed: ['grade', 'mu']")
    ctrl = dict(data.get("controller", {}))
    if "path" in ctrl and base is not None:
        ctrl["path"] = _resolve_path_value(ctrl["path"], base)
    try:
        return Scenario(
            name=str(sc.get("name", "scenario")),
            description=str(sc.get("description", "")),
            duration=float(sc["duration"]),
            step=float(sc.get("step", 0.01)),
            controller=sc.get("controller", 1),
            coupling=str(sc.get("coupling", "gauss-seidel")),
            corridor=float(sc.get("corridor", 1.0)),
            stop_at_path_end=_bool("stop_at_path_end", sc.get("stop_at_path_end", True)),
            mu=_schedule("mu", road.get("mu", 1.0)),
            grade=_schedule("grade", road.get("grade", 0.0)),
            plant=dict(data.get("plant", {})),
            controller_params=ctrl,
            source=source,
        )
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ScenarioError):
            raise
        raise ScenarioError(f"invalid scenario value: {exc}") from exc


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario from a ``.toml`` or ``.json`` file."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"scenario file {path} does not exist")
    text = path.read_text(encoding="utf-8")
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            data = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise ScenarioError(f"cannot parse {path}: {exc}") from exc
    return scenario_from_dict(data, base=path.parent, source=str(path))


def named_scenarios() -> list[str]:
    """Names of the scenario files shipped in :data:`SCENARIO_DIR`."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.toml"))


def resolve_scenario(name_or_path: str) -> Scenario:
    """A named scenario (``dlc``, ``ramp``, …) or a scenario file path."""
    candidate = Path(name_or_path)
    if candidate.suffix.lower() in (".toml", ".json") or candidate.is_file():
        return load_scenario(candidate)
    named = SCENARIO_DIR / f"{name_or_path}.toml"
    if named.is_file():
        return load_scenario(named)
    raise ScenarioError(
        f"unknown scenario {name_or_path!r}: not a file and not one of {named_scenarios()}"
    )
