"""The sweep spec: a TOML file that names base scenarios, controllers and what varies.

Reference and a complete example: ``docs/sweeps.md``. In short::

    [sweep]                     # required
    name = "robustness"         # results go to results/sweeps/<name>/ unless --out
    scenarios = ["dlc"]         # named scenarios or .toml/.json files (relative to this file)
    controllers = [1, 2, 3, 4]  # optional: default = each scenario's own controller
    draws = 150                 # Monte Carlo draws (with [random]); seed is then required
    seed = 2024

    [fixed]                     # one value for every run (like --set)
    "scenario.duration" = 8.0

    [grid]                      # full factorial: a list, or {start, stop, num} (linspace)
    "plant.steer_tau" = [0.05, 0.1, 0.2]

    [random]                    # one value per draw: uniform, loguniform, normal, choice
    "plant.m" = { dist = "uniform", low = 1200, high = 1700 }

    [derived]                   # expressions (pathfmu.sweep.expr), evaluated in this order
    "plant.Iz" = "1964 * plant.m / 1410"

    [[variant]]                 # optional, crossed with everything like the controllers
    name = "mu_est = mu"
    derived = { "controller.mu_est" = "road.mu" }

Parameter names are ``section.key`` with section ``scenario`` (duration, step, coupling,
corridor, stop_at_path_end), ``road`` (mu, grade), ``plant`` and ``controller`` (any parameter of
the FMU), or ``var`` (a value of the spec's own: recorded and usable in expressions, not sent
to an FMU). Keys may be written quoted (``"plant.m" = …``) or as a sub-table (``[grid.plant]``
then ``m = […]``). Each name is set in one place only.

Draws: draw ``i`` of parameter ``p`` comes from its own generator seeded with ``(seed, i,
key(p))`` (``key`` = the first 8 bytes of SHA-256 of the name): the same for every controller,
variant, grid point and scenario; adding draws or parameters leaves the existing draws as they
are.
"""

from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from pathfmu.errors import UsageError
from pathfmu.sweep.expr import Expression, ExpressionError, parse

SECTIONS = ("scenario", "road", "plant", "controller", "var")
"""The sections a parameter name may start with."""
SCENARIO_KEYS = ("duration", "step", "coupling", "corridor", "stop_at_path_end")
"""The run settings a sweep may set (the scenario's name and controller come from [sweep])."""
ROAD_KEYS = ("mu", "grade")
"""The road inputs a sweep may set."""
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "choice")
"""The ``dist`` values of a ``[random]`` entry."""
MAX_TRUNCATION_TRIES = 10_000
"""A truncated normal is drawn by rejection; this many rejections in a row is an error."""

_SPEC_SECTIONS = {"sweep", "fixed", "grid", "random", "derived", "variant"}
_SWEEP_KEYS = {"name", "description", "scenarios", "controllers", "draws", "seed"}


class SpecError(UsageError):
    """The sweep spec is invalid (exit code 2); the message names the entry."""


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def check_name(name: str, where: str) -> str:
    """``name`` if it is a valid ``section.key`` for a sweep, else :class:`SpecError`."""
    if not isinstance(name, str) or name.count(".") != 1:
        raise SpecError(f"[{where}] {name!r}: a parameter is written section.key, section one of {list(SECTIONS)}")
    section, key = name.split(".")
    if section not in SECTIONS or not key.isidentifier():
        raise SpecError(f"[{where}] {name!r}: a parameter is written section.key, section one of {list(SECTIONS)}")
    if section == "scenario" and key not in SCENARIO_KEYS:
        hint = "; the controller comes from [sweep] controllers" if key == "controller" else ""
        raise SpecError(f"[{where}] {name!r}: a sweep may set scenario.{{{', '.join(SCENARIO_KEYS)}}}{hint}")
    if section == "road" and key not in ROAD_KEYS:
        raise SpecError(f"[{where}] {name!r}: the road inputs are road.mu and road.grade")
    if section == "controller" and key == "controller":
        raise SpecError(f"[{where}] {name!r}: the controller option comes from [sweep] controllers")
    return name


def _flatten(table: Any, where: str, is_leaf: Any) -> dict[str, Any]:
    """``{"plant.m": leaf}`` from either quoted keys or ``[where.section]`` sub-tables."""
    if not isinstance(table, dict):
        raise SpecError(f"[{where}] must be a table")
    out: dict[str, Any] = {}
    for key, value in table.items():
        if "." in key:
            items = [(key, value)]
        elif key in SECTIONS and isinstance(value, dict) and not is_leaf(value):
            items = [(f"{key}.{sub}", leaf) for sub, leaf in value.items()]
        else:
            raise SpecError(f"[{where}] {key!r}: a parameter is written section.key, section one of {list(SECTIONS)}")
        for name, leaf in items:
            out[check_name(name, where)] = leaf
    return out


@dataclass(frozen=True)
class Distribution:
    """One ``[random]`` entry: ``kind`` in :data:`DISTRIBUTIONS` and its parameters."""

    name: str
    kind: str
    params: Mapping[str, Any]

    def sample(self, rng: np.random.Generator) -> Any:
        """One value drawn with ``rng``."""
        p = self.params
        if self.kind == "uniform":
            return float(rng.uniform(p["low"], p["high"]))
        if self.kind == "loguniform":
            return float(math.exp(rng.uniform(math.log(p["low"]), math.log(p["high"]))))
        if self.kind == "normal":
            lo, hi = p.get("low", -math.inf), p.get("high", math.inf)
            for _ in range(MAX_TRUNCATION_TRIES):
                x = float(rng.normal(p["mean"], p["std"]))
                if lo <= x <= hi:
                    return x
            raise SpecError(f"[random] {self.name}: the normal({p['mean']}, {p['std']}) truncated to "
                            f"[{lo}, {hi}] gave no value in {MAX_TRUNCATION_TRIES} tries")
        values = p["values"]
        return values[int(rng.choice(len(values), p=p.get("weights")))]


def _distribution(name: str, entry: Any) -> Distribution:
    where = f"[random] {name}"
    if not isinstance(entry, dict) or "dist" not in entry:
        raise SpecError(f"{where}: expected {{ dist = \"uniform\" | \"loguniform\" | \"normal\" | \"choice\", ... }}")
    kind = entry["dist"]
    wanted = {"uniform": ({"low", "high"}, set()), "loguniform": ({"low", "high"}, set()),
              "normal": ({"mean", "std"}, {"low", "high"}), "choice": ({"values"}, {"weights"})}
    if kind not in wanted:
        raise SpecError(f"{where}: dist must be one of {list(DISTRIBUTIONS)}, got {kind!r}")
    required, optional = wanted[kind]
    params = {k: v for k, v in entry.items() if k != "dist"}
    missing, extra = required - set(params), set(params) - required - optional
    if missing or extra:
        raise SpecError(f"{where}: {kind} takes {sorted(required)}"
                        + (f" and optionally {sorted(optional)}" if optional else "")
                        + f"; got {sorted(params)}")
    if kind == "choice":
        values = params["values"]
        if not isinstance(values, list) or not values:
            raise SpecError(f"{where}: values must be a non-empty list")
        if "weights" in params:
            w = params["weights"]
            if (not isinstance(w, list) or len(w) != len(values) or not all(_is_number(x) and x >= 0 for x in w)
                    or sum(w) <= 0):
                raise SpecError(f"{where}: weights must be {len(values)} numbers >= 0 with a positive sum")
            params["weights"] = [float(x) / float(sum(w)) for x in w]
        return Distribution(name, kind, params)
    for k, v in params.items():
        if not (_is_number(v) and math.isfinite(v)):
            raise SpecError(f"{where}: {k} must be a finite number, got {v!r}")
        params[k] = float(v)
    if kind in ("uniform", "loguniform") and not params["low"] < params["high"]:
        raise SpecError(f"{where}: low must be < high, got {params['low']} and {params['high']}")
    if kind == "loguniform" and params["low"] <= 0:
        raise SpecError(f"{where}: loguniform needs low > 0, got {params['low']}")
    if kind == "normal":
        if params["std"] <= 0:
            raise SpecError(f"{where}: std must be > 0, got {params['std']}")
        if params.get("low", -math.inf) >= params.get("high", math.inf):
            raise SpecError(f"{where}: low must be < high")
    return Distribution(name, kind, params)


def _grid_values(name: str, entry: Any) -> tuple[Any, ...]:
    where = f"[grid] {name}"
    if isinstance(entry, list):
        if not entry:
            raise SpecError(f"{where}: the list of values is empty")
        if len({repr(v) for v in entry}) != len(entry):
            raise SpecError(f"{where}: a value is listed twice: {entry}")
        return tuple(entry)
    if isinstance(entry, dict) and set(entry) == {"start", "stop", "num"}:
        start, stop, num = entry["start"], entry["stop"], entry["num"]
        if not (_is_number(start) and _is_number(stop) and math.isfinite(start) and math.isfinite(stop)):
            raise SpecError(f"{where}: start and stop must be finite numbers")
        if not (isinstance(num, int) and not isinstance(num, bool) and num >= 1):
            raise SpecError(f"{where}: num must be an integer >= 1, got {num!r}")
        if num > 1 and start == stop:
            raise SpecError(f"{where}: start == stop with num > 1 repeats one value")
        return tuple(float(x) for x in np.linspace(float(start), float(stop), num))
    raise SpecError(f"{where}: expected a list of values or {{ start = a, stop = b, num = n }}")


def _fixed_value(name: str, value: Any, where: str) -> Any:
    if isinstance(value, dict):
        raise SpecError(f"[{where}] {name}: expected a value, got a table")
    if isinstance(value, float) and not math.isfinite(value):
        raise SpecError(f"[{where}] {name}: must be finite, got {value!r}")
    return value


def _derived(table: Any, where: str) -> dict[str, Expression]:
    out = {}
    for name, text in _flatten(table, where, lambda v: False).items():
        try:
            out[name] = parse(text)
        except ExpressionError as exc:
            raise SpecError(f"[{where}] {name}: {exc}") from None
    return out


@dataclass(frozen=True)
class Variant:
    """One ``[[variant]]``: a name and its own fixed values and derived expressions."""

    name: str
    fixed: Mapping[str, Any] = field(default_factory=dict)
    derived: Mapping[str, Expression] = field(default_factory=dict)


BASE_VARIANT = Variant(name="")
"""The single variant of a spec without ``[[variant]]``."""


@dataclass(frozen=True)
class SweepSpec:
    """A parsed, checked sweep spec (see the module docstring)."""

    name: str
    scenarios: tuple[str, ...]
    controllers: tuple[int, ...] | None
    draws: int
    seed: int | None
    fixed: Mapping[str, Any]
    grid: Mapping[str, tuple[Any, ...]]
    random: Mapping[str, Distribution]
    derived: Mapping[str, Expression]
    variants: tuple[Variant, ...]
    description: str = ""
    source: str | None = None
    text: str = ""

    @property
    def sha256(self) -> str:
        """SHA-256 of the spec's text."""
        return hashlib.sha256(self.text.encode("utf-8")).hexdigest()

    def names(self) -> list[str]:
        """Every parameter name the spec sets, in spec order (variants' names last)."""
        names = [*self.fixed, *self.grid, *self.random, *self.derived]
        for v in self.variants:
            names += [n for n in (*v.fixed, *v.derived) if n not in names]
        return names

    def draw(self, index: int) -> dict[str, Any]:
        """The ``[random]`` values of draw ``index`` (see the module docstring for the seeding)."""
        out = {}
        for name, dist in self.random.items():
            rng = np.random.default_rng(np.random.SeedSequence([int(self.seed or 0), index, name_key(name)]))
            out[name] = dist.sample(rng)
        return out


def name_key(name: str) -> int:
    """The stable integer of a parameter name in the draws' seeds (first 8 bytes of SHA-256)."""
    return int.from_bytes(hashlib.sha256(name.encode("utf-8")).digest()[:8], "little")


def _int_list(value: Any, key: str) -> tuple[int, ...]:
    if (not isinstance(value, list) or not value
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise SpecError(f"[sweep] {key} must be a non-empty list of integers, got {value!r}")
    if len(set(value)) != len(value):
        raise SpecError(f"[sweep] {key} lists a value twice: {value}")
    return tuple(value)


def _variants(entries: Any) -> tuple[Variant, ...]:
    if not isinstance(entries, list) or not entries or not all(isinstance(e, dict) for e in entries):
        raise SpecError("[[variant]] entries must be tables with a name and fixed and/or derived")
    out = []
    for i, entry in enumerate(entries):
        bad = set(entry) - {"name", "fixed", "derived"}
        if bad or not isinstance(entry.get("name"), str) or not entry["name"].strip():
            raise SpecError(f"[[variant]] #{i + 1}: needs a non-empty name and only fixed/derived tables, got {sorted(entry)}")
        where = f"variant {entry['name']!r}"
        fixed = {n: _fixed_value(n, v, where + " fixed")
                 for n, v in _flatten(entry.get("fixed", {}), where + " fixed", lambda v: False).items()}
        derived = _derived(entry.get("derived", {}), where + " derived")
        both = set(fixed) & set(derived)
        if both:
            raise SpecError(f"[[variant]] {entry['name']!r}: {sorted(both)} both fixed and derived")
        out.append(Variant(entry["name"], fixed, derived))
    names = [v.name for v in out]
    if len(set(names)) != len(names):
        raise SpecError(f"[[variant]] names must differ: {names}")
    return tuple(out)


def spec_from_dict(data: Mapping[str, Any], base: Path | None = None, source: str | None = None,
                   text: str = "") -> SweepSpec:
    """Check the parsed TOML and build a :class:`SweepSpec`; scenario files are resolved
    relative to ``base`` (the spec's directory)."""
    unknown = set(data) - _SPEC_SECTIONS
    if unknown:
        raise SpecError(f"unknown section(s) {sorted(unknown)}; allowed: {sorted(_SPEC_SECTIONS)}")
    sweep = data.get("sweep")
    if not isinstance(sweep, dict):
        raise SpecError("the spec needs a [sweep] table with name and scenarios")
    bad = set(sweep) - _SWEEP_KEYS
    if bad:
        raise SpecError(f"unknown [sweep] key(s) {sorted(bad)}; allowed: {sorted(_SWEEP_KEYS)}")
    name = sweep.get("name")
    if not isinstance(name, str) or not name.strip() or any(c in name for c in "/\\\0") or name in (".", ".."):
        raise SpecError(f"[sweep] name must be a non-empty string usable as a directory name, got {name!r}")
    scenarios = sweep.get("scenarios")
    if isinstance(scenarios, str):
        scenarios = [scenarios]
    if not isinstance(scenarios, list) or not scenarios or not all(isinstance(s, str) and s for s in scenarios):
        raise SpecError(f"[sweep] scenarios must be a non-empty list of scenario names or files, got {scenarios!r}")
    resolved = []
    for s in scenarios:
        p = Path(s)
        if p.suffix.lower() in (".toml", ".json") and not p.is_absolute() and base is not None:
            s = str((base / p).resolve())
        resolved.append(s)
    if len(set(resolved)) != len(resolved):
        raise SpecError(f"[sweep] scenarios lists one twice: {scenarios}")
    controllers = _int_list(sweep["controllers"], "controllers") if "controllers" in sweep else None

    fixed = {n: _fixed_value(n, v, "fixed")
             for n, v in _flatten(data.get("fixed", {}), "fixed", lambda v: False).items()}
    grid = {n: _grid_values(n, v) for n, v in _flatten(
        data.get("grid", {}), "grid", lambda v: set(v) == {"start", "stop", "num"}).items()}
    random = {n: _distribution(n, v) for n, v in _flatten(
        data.get("random", {}), "random", lambda v: "dist" in v).items()}
    derived = _derived(data.get("derived", {}), "derived")
    variants = _variants(data["variant"]) if "variant" in data else (BASE_VARIANT,)

    seen: dict[str, str] = {}
    for where, names in (("fixed", fixed), ("grid", grid), ("random", random), ("derived", derived)):
        for n in names:
            if n in seen:
                raise SpecError(f"{n} is set in both [{seen[n]}] and [{where}]: set each parameter in one place")
            seen[n] = where
    for v in variants:
        for n in (*v.fixed, *v.derived):
            if n in seen:
                raise SpecError(f"variant {v.name!r} sets {n}, which [{seen[n]}] already sets for every run")

    draws, seed = sweep.get("draws"), sweep.get("seed")
    if random:
        if not (isinstance(draws, int) and not isinstance(draws, bool) and draws >= 1):
            raise SpecError(f"[sweep] draws must be an integer >= 1 with [random] parameters, got {draws!r}")
        if not (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0):
            raise SpecError(f"[sweep] seed must be an integer >= 0 with [random] parameters (draws are seeded), got {seed!r}")
    elif draws is not None or seed is not None:
        raise SpecError("[sweep] draws and seed belong to a Monte Carlo: add [random] parameters or remove them")

    _check_derived_order(derived, variants)
    return SweepSpec(name=name, description=str(sweep.get("description", "")), scenarios=tuple(resolved),
                     controllers=controllers, draws=int(draws or 0), seed=seed, fixed=fixed, grid=grid,
                     random=random, derived=derived, variants=variants, source=source, text=text)


def _check_derived_order(derived: Mapping[str, Expression], variants: tuple[Variant, ...]) -> None:
    """A derived expression may read values set anywhere except by a later derived entry (names
    the spec does not set at all are read from the base scenario or the FMU's start value when
    the plan is made)."""
    for v in variants:
        order = [*derived.items(), *v.derived.items()]
        later = {n for n, _ in order}
        for name, ex in order:
            later.discard(name)
            ahead = sorted(ex.names & (later | {name}))
            if ahead:
                where = "[derived]" if name in derived else f"variant {v.name!r} derived"
                raise SpecError(f"{where} {name} = {ex.text!r} reads {ahead}, derived at or after it: "
                                "order the derived entries so that each reads only earlier ones")


def load_spec(path: str | Path) -> SweepSpec:
    """Read and check a sweep spec file (TOML)."""
    path = Path(path)
    if not path.is_file():
        raise SpecError(f"sweep spec {path} does not exist")
    text = path.read_text(encoding="utf-8")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"cannot parse {path}: {exc}") from None
    return spec_from_dict(data, base=path.resolve().parent, source=str(path.resolve()), text=text)
