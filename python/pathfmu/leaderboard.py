"""The leaderboard: every (controller variant × scenario) through the two FMUs, one table.

A *variant* is a PathController ``controller`` option plus the parameters that select its
design (:data:`VARIANTS`; adding a controller is one entry). Each run is exactly what
``pathfmu run SCENARIO --controller N --set controller.KEY=VALUE …`` runs (:func:`run_one`
builds it with :func:`pathfmu.run.apply_sets` and runs it with :func:`pathfmu.run.run_scenario`),
and every figure in the table is a field of that run's :class:`pathfmu.metrics.Metrics`, computed
with the path geometry (:mod:`pathfmu.geometry`): the lateral error figures (max and RMS e_y, the
corridor status, settled) come from the plant's X, Y against the centre line the controller
follows, not from the controller's own e_y output; the column ``max_ey_diff`` is the largest
difference between the two over the run. The table adds units (degrees) and the rate usage only; the README's
scenario × variant pivot of it is :mod:`pathfmu.leaderboard_pivot`. Command line: ``pathfmu leaderboard``
(:mod:`pathfmu.commands.leaderboard`).
"""

from __future__ import annotations

import csv
import math
import re
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu.errors import PathfmuError, UsageError
from pathfmu.geometry import run_geometry
from pathfmu.metrics import max_abs
from pathfmu.run import apply_sets, metrics_on_geometry, run_scenario
from pathfmu.scenario import resolve_scenario


@dataclass(frozen=True)
class Variant:
    """A controller as the leaderboard runs it: the ``controller`` option and its parameters."""

    name: str
    controller: int
    params: tuple[tuple[str, Any], ...] = ()
    description: str = ""

    def sets(self) -> list[str]:
        """The ``--set controller.KEY=VALUE`` overrides of this variant (TOML literals)."""
        out = []
        for key, value in self.params:
            literal = ("true" if value else "false") if isinstance(value, bool) else repr(value)
            out.append(f"controller.{key}={literal}")
        return out


VARIANTS: tuple[Variant, ...] = (
    Variant("paper", 1, (("lateral_design", 1),), "controller 1, the paper's robust LMI design (errata-corrected)"),
    Variant("paper-c2", 2, (("lateral_design", 1),), "controller 2, the paper's \"controller 2\""),
    Variant("aware", 1, (("lateral_design", 2),), "controller 1 with the actuator-aware design"),
    Variant("aware-c2", 2, (("lateral_design", 2),), "controller 2 with the actuator-aware design"),
    Variant("lqr", 3, (("lqr_actuator", False),), "controller 3, the plain LQR + feedforward"),
    Variant("lqr-fair", 3, (("lqr_actuator", True),), "controller 3, LQR on the actuator-augmented model"),
    Variant("stanley", 4, (), "controller 4, Stanley + feedforward"),
    Variant("mpc", 5, (), "controller 5, linear time-varying MPC of the steering (offset-free)"),
)
"""The controller variants, in table order. A new controller is one more entry here."""

SCENARIOS: tuple[str, ...] = ("dlc", "ramp", "dlc_mu1", "dlc_mu05", "iso3888_2", "slalom", "mixed_road")
"""The scenarios of the suite (``scripts/scenarios/<name>.toml``), in table order."""

DEFAULT_OUT = paths.results_dir() / "leaderboard"
"""Default output directory: ``results/leaderboard/``."""

COLUMNS: tuple[tuple[str, str], ...] = (
    ("scenario", "scenario"),
    ("variant", "variant"),
    ("controller", "ctrl"),
    ("status", "status"),
    ("max_ey", "max\\|e_y\\| [m]"),
    ("rms_ey", "RMS e_y [m]"),
    ("rms_epsi_deg", "RMS e_ψ [deg]"),
    ("max_util", "max util [-]"),
    ("max_delta_deg", "max \\|δ\\| [deg]"),
    ("max_steer_rate_deg", "max \\|δ̇\\| [deg/s]"),
    ("rate_usage", "rate usage [-]"),
    ("completed", "completed"),
    ("settled", "settled"),
    ("wall_time", "wall [s]"),
    ("max_ey_diff", "max \\|e_y,geo − e_y,ctrl\\| [m]"),
)
"""(CSV column, Markdown header) of the table, in order."""


@dataclass
class Row:
    """One run of the leaderboard."""

    scenario: str
    variant: str
    controller: int
    status: str
    """``ok`` (completed inside the corridor), ``corridor`` (left it), ``stopped`` (ended early
    while stepping) or ``error`` (the run could not be made: e.g. an FMU error at initialization)."""
    max_ey: float = math.nan
    rms_ey: float = math.nan
    rms_epsi_deg: float = math.nan
    max_util: float = math.nan
    max_delta_deg: float = math.nan
    max_steer_rate_deg: float = math.nan
    rate_usage: float = math.nan
    """max |δ̇| over the plant's steering-rate limit ``steer_rate_max`` (as the plant ran)."""
    completed: bool = False
    """The run reached the path's end (PathController's ``path_end``)."""
    settled: bool = False
    """:attr:`pathfmu.metrics.Metrics.settled` (last 2 s: max |e_y| ≤ 0.05 m, no sustained steering oscillation)."""
    wall_time: float = math.nan
    max_ey_diff: float = math.nan
    """max |e_y,geometry − e_y,controller| over the run (:func:`pathfmu.metrics.geometric_metrics`)."""
    error: str = ""
    command: str = ""
    extra: dict[str, Any] = field(default_factory=dict)
    """The geometric trace of a finished run: ``s`` and ``e_y`` arrays (:func:`geometric_run`)."""

    def cells(self) -> dict[str, Any]:
        """The CSV columns of this row (every :data:`COLUMNS` key, then error and command)."""
        out = {key: getattr(self, key) for key, _ in COLUMNS}
        out["error"] = self.error
        out["command"] = self.command
        return out


def variants_by_name(names: Sequence[str] | None) -> list[Variant]:
    """The variants named (all of :data:`VARIANTS` for None), refusing unknown names."""
    if not names:
        return list(VARIANTS)
    known = {v.name: v for v in VARIANTS}
    bad = [n for n in names if n not in known]
    if bad:
        raise UsageError(f"unknown variant(s) {bad}; known: {list(known)}")
    return [known[n] for n in names]


def replay_command(scenario: str, variant: Variant, duration: float | None) -> str:
    """The ``pathfmu run`` command that makes the same run alone."""
    parts = ["pathfmu run", scenario, f"--controller {variant.controller}"]
    parts += [f"--set {s}" for s in variant.sets()]
    if duration is not None:
        parts.append(f"--duration {duration:g}")
    return " ".join(parts)


def run_one(scenario_name: str, variant: Variant, fmu_dir: Path | None = None, duration: float | None = None,
            infos: tuple[pf.FmuInfo, pf.FmuInfo] | None = None):
    """The :class:`pathfmu.run.RunRecord` of one (scenario, variant), as ``pathfmu run`` makes it
    (with the geometric e_y)."""
    scenario = apply_sets(resolve_scenario(scenario_name), variant.sets())
    scenario = scenario.with_overrides(controller=variant.controller, duration=duration)
    plant_info, controller_info = infos if infos else (None, None)
    return run_scenario(scenario, fmu_dir=fmu_dir, echo_fmu_errors=False,
                        plant_info=plant_info, controller_info=controller_info, geometric_ey=True)


def geometric_run(record, fmu_dir: Path | None = None):
    """(:class:`pathfmu.metrics.Metrics`, max |e_y,geometry − e_y,controller|, s, e_y) of a run,
    with e_y (one value per recorded row) from X, Y against the path the controller followed (its
    ``path``, ``road_id``, ``lane_id`` as read back from the FMU) and s the arc length of each
    row's nearest path point (:func:`pathfmu.geometry.project_points`); the same figures as
    :func:`pathfmu.metrics.geometric_metrics`. A record made with the geometric e_y
    (:func:`run_one`) is used as it is; a path geometry that cannot be made is a
    :class:`~pathfmu.errors.ToolError`."""
    data = record.result.data
    if record.ey_trace is not None and record.metrics.ey_source == "geometry":
        m, s, ey = record.metrics, record.ey_trace["s"], record.ey_trace["e_y"]
    else:
        geometry = run_geometry(record.controller_parameters, fmu_dir)
        m, s, ey = metrics_on_geometry(data, record.scenario.corridor, geometry)
    return m, max_abs(ey - np.asarray(data["e_y"], dtype=float)), s, ey


def geometric_metrics(record, fmu_dir: Path | None = None):
    """The first two items of :func:`geometric_run`: the metrics and max |e_y,geo − e_y,ctrl|."""
    return geometric_run(record, fmu_dir)[:2]


def row_of(scenario: str, variant: Variant, record, duration: float | None = None,
           fmu_dir: Path | None = None) -> Row:
    """The table row of a finished run (every figure a field of its :func:`geometric_metrics`)."""
    m, ey_diff, s_geo, ey_geo = geometric_run(record, fmu_dir)
    rate_max = record.plant_parameters.get("steer_rate_max")
    usage = m.max_steer_rate / rate_max if rate_max else math.nan
    if record.result.error:
        status = "stopped"
    elif not m.corridor_pass:
        status = "corridor"
    else:
        status = "ok"
    error = record.result.error or ""
    if record.fmu_errors:
        error = f"{error} ({'; '.join(record.fmu_errors)})" if error else "; ".join(record.fmu_errors)
    return Row(
        scenario=scenario, variant=variant.name, controller=variant.controller, status=status,
        max_ey=m.max_ey, rms_ey=m.rms_ey, rms_epsi_deg=math.degrees(m.rms_epsi), max_util=m.max_util,
        max_delta_deg=math.degrees(m.max_delta), max_steer_rate_deg=math.degrees(m.max_steer_rate),
        rate_usage=usage, completed=bool(record.result.stopped), settled=bool(m.settled),
        wall_time=record.wall_time, max_ey_diff=ey_diff, error=error,
        command=replay_command(scenario, variant, duration), extra={"s": s_geo, "e_y": ey_geo},
    )


def run_leaderboard(scenarios: Sequence[str], variants: Sequence[Variant], fmu_dir: Path | None = None,
                    duration: float | None = None,
                    progress: Callable[[int, int], None] | None = None) -> list[Row]:
    """Every (scenario, variant), scenario-major; a run that cannot be made is an ``error`` row."""
    infos = (pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir)),
             pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir)))
    for name in scenarios:
        resolve_scenario(name)  # a bad scenario name fails before anything runs
    rows: list[Row] = []
    total = len(scenarios) * len(variants)
    for scenario in scenarios:
        for variant in variants:
            t0 = time.perf_counter()
            try:
                record = run_one(scenario, variant, fmu_dir, duration, infos)
                rows.append(row_of(scenario, variant, record, duration, fmu_dir))
            except PathfmuError as exc:
                rows.append(Row(scenario=scenario, variant=variant.name, controller=variant.controller,
                                status="error", error=str(exc), wall_time=time.perf_counter() - t0,
                                command=replay_command(scenario, variant, duration)))
            if progress:
                progress(len(rows), total)
    return rows


def _fmt(key: str, value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if not math.isfinite(value):
            return "—"
        if key == "max_ey_diff":
            return f"{value:.1e}"
        digits = {"max_ey": 3, "rms_ey": 4, "rms_epsi_deg": 3, "max_util": 3, "max_delta_deg": 2,
                  "max_steer_rate_deg": 1, "rate_usage": 2, "wall_time": 1}.get(key, 4)
        return f"{value:.{digits}f}"
    return str(value)


def markdown(rows: Sequence[Row], header: str = "") -> str:
    """The table as Markdown (one line per run), with the errors listed under it."""
    lines = [header] if header else []
    lines.append("| " + " | ".join(h for _, h in COLUMNS) + " |")
    lines.append("|" + "---|" * len(COLUMNS))
    for r in rows:
        cells = r.cells()
        lines.append("| " + " | ".join(_fmt(k, cells[k]) for k, _ in COLUMNS) + " |")
    failed = [r for r in rows if r.status in ("error", "stopped")]
    if failed:
        lines.append("")
        lines.append("Runs that errored or stopped early:")
        lines.extend(f"- {r.scenario} / {r.variant}: {r.error} (replay: `{r.command}`)" for r in failed)
    return "\n".join(lines) + "\n"


def write_figures(rows: Sequence[Row], out_dir: Path) -> list[Path]:
    """One PNG per scenario, ``ey_<scenario>.png`` in ``out_dir``: the geometric e_y over the
    path's arc length s of every variant that ran (rows without a trace are left out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for scenario in dict.fromkeys(r.scenario for r in rows):
        traced = [r for r in rows if r.scenario == scenario and "e_y" in r.extra]
        if not traced:
            continue
        fig, ax = plt.subplots(figsize=(9, 4.5))
        for r in traced:
            ax.plot(r.extra["s"], r.extra["e_y"], lw=1.0, label=f"{r.variant} (max {r.max_ey:.3f} m)")
        ax.axhline(0.0, color="0.5", lw=0.5)
        ax.set_xlabel("s along the path [m]")
        ax.set_ylabel("e_y from X, Y and the path [m] (left > 0)")
        ax.set_title(f"{scenario}: lateral error of every variant")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(scenario).stem)
        path = out_dir / f"ey_{stem}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def write_csv(rows: Sequence[Row], path: Path) -> None:
    """The table as CSV (full precision, one row per run, plus error text and replay command)."""
    keys = [k for k, _ in COLUMNS] + ["error", "command"]
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.cells().items()})


def read_csv(path: Path) -> list[dict[str, str]]:
    """The rows of a leaderboard CSV as strings (floats written with ``repr``: exact)."""
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def git_commit() -> str:
    """The checkout's commit (short hash, ``+dirty`` if it has changes), or ``unknown``."""
    root = paths.REPO_ROOT
    if root is None:
        return "unknown"
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True, timeout=10).stdout.strip()
        return commit + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
