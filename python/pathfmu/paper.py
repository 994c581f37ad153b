"""Reproduce the paper's Sect. 4 comparison end to end from the packaged FMUs.

Runs the ``dlc`` and ``ramp`` scenarios with every controller the PathController.fmu offers
(1 and 2, plus 3 and 4 when its XML declares them) **with the paper's design**
(:data:`pathfmu.designs.PAPER`: the rows of the reproduction do not move when the FMU's default
does), writes each run's CSV and JSON to the results directory, reruns controllers 1 and 2 for a
few single-change variants (:data:`SENSITIVITY`, ``results/sensitivity/``), runs the FMU's
default design beside them (:func:`run_default`, ``results/default_design/``), writes
``report.md`` with the figures, and prints the comparison tables.

Command line: ``pathfmu main [--results DIR] [--scenarios dlc ramp]`` (:mod:`pathfmu.commands.main`).
Build the FMUs first (``cargo xtask fmu``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Sequence

from pathfmu import fmu as pf
from pathfmu import report
from pathfmu.designs import with_design
from pathfmu.progress import progress_bar
from pathfmu.run import RunRecord, apply_sets, run_scenario, write_outputs
from pathfmu.scenario import resolve_scenario


SENSITIVITY: tuple[tuple[str, str, tuple[str, ...], tuple[int, ...]], ...] = (
    ("no_stiffness_mismatch", "plant tyre_lky = 1 (no cornering-stiffness mismatch at static load)",
     ("plant.tyre_lky=1.0",), (1, 2)),
    ("smc2_literal", "controller 2 with eq. 58 read literally (smc2_literal = true, errata 21)",
     ("controller.smc2_literal=true",), (2,)),
    ("ideal_steering", "plant steering without dead time, 1 ms lag, 10 rad/s rate limit",
     ("plant.steer_delay=0.0", "plant.steer_tau=0.001", "plant.steer_rate_max=10.0"), (1, 2)),
    ("plant_iz_sprung", "plant Iz = 1536.7 kg·m² (CarSim sprung value, inside controller 1's Iz range)",
     ("plant.Iz=1536.7",), (1, 2)),
)
"""Single-change variants rerun for the report's sensitivity table: (key, description, --set
overrides, controllers)."""


def run_sensitivity(results: Path, scenarios: Sequence[str], progress: str = "auto",
                    fmu_dir: Path | None = None) -> None:
    """Run every :data:`SENSITIVITY` variant into ``results/sensitivity/<key>/`` (``progress``: a
    :func:`~pathfmu.progress.progress_bar` mode)."""
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir))
    controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir))
    for key, description, sets, controllers in SENSITIVITY:
        out = results / "sensitivity" / key
        out.mkdir(parents=True, exist_ok=True)
        (out / "variant.json").write_text(json.dumps({"key": key, "description": description, "set": list(sets)}) + "\n")
        for name in scenarios:
            base = apply_sets(with_design(resolve_scenario(name), "paper"), sets)
            for c in controllers:
                sc = base.with_overrides(controller=c)
                bar = progress_bar(f"{key}: {name} ctrl{c}", progress)
                rec = run_scenario(sc, progress=bar, plant_info=plant_info, controller_info=controller_info)
                write_outputs(rec, out)


def comparison_table(records: dict[str, dict[int, RunRecord]]) -> str:
    """Plain-text table: RMS per controller and ctrl1/ctrl2 ratios beside the paper's."""
    lines = []
    head = f"{'scenario':8s} {'ctrl':>4s} {'RMS e_v [m/s]':>14s} {'RMS e_y [m]':>12s} {'RMS e_psi [rad]':>16s} {'max|e_y|':>9s} {'util':>6s} corridor"
    lines.append(head)
    lines.append("-" * len(head))
    for name, runs in records.items():
        for c in sorted(runs):
            m = runs[c].metrics
            lines.append(f"{name:8s} {c:4d} {m.rms_ev:14.4f} {m.rms_ey:12.4f} {m.rms_epsi:16.5f} "
                         f"{m.max_ey:9.3f} {m.max_util:6.3f} {'PASS' if m.corridor_pass else 'FAIL'}")
        if 1 in runs and 2 in runs:
            m1, m2 = runs[1].metrics, runs[2].metrics
            ours = [report.ratio_pct(getattr(m1, k), getattr(m2, k)) for k in ("rms_ev", "rms_ey", "rms_epsi")]
            paper = report.PAPER_RATIOS.get(name)
            lines.append(f"{name:8s} ctrl1/ctrl2 ours : v {ours[0]:6.2f} %   y {ours[1]:6.2f} %   psi {ours[2]:6.2f} %")
            if paper:
                lines.append(f"{name:8s} ctrl1/ctrl2 paper: v {paper[0]:6.2f} %   y {paper[1]:6.2f} %   psi {paper[2]:6.2f} %")
        lines.append("")
    return "\n".join(lines)


def run_all(results: Path, scenarios: Sequence[str], controllers: Sequence[int] | None = None,
            progress: str = "auto", fmu_dir: Path | None = None) -> dict[str, dict[int, RunRecord]]:
    """Run every scenario with every controller with the paper's design; write the outputs;
    return the records (``progress``: a :func:`~pathfmu.progress.progress_bar` mode)."""
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir))
    controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir))
    offered = [c for c in pf.controller_options(controller_info) if 1 <= c <= 4]
    chosen = [c for c in (controllers or offered) if c in offered]
    records: dict[str, dict[int, RunRecord]] = {}
    for name in scenarios:
        base = with_design(resolve_scenario(name), "paper")
        for c in chosen:
            sc = base.with_overrides(controller=c)
            bar = progress_bar(f"{name} ctrl{c}", progress)
            rec = run_scenario(sc, progress=bar, plant_info=plant_info, controller_info=controller_info)
            write_outputs(rec, results)
            if rec.result.error:
                print(f"  {name} ctrl{c} stopped early: {rec.result.error}", file=sys.stderr)
            records.setdefault(name, {})[c] = rec
    return records


DEFAULT_DIR = "default_design"
"""Subdirectory of the results with the runs of the FMU's default design (:func:`run_default`)."""

DEFAULT_CONTROLLERS = (1, 2, 3)
"""Controllers whose default differs from the paper's design (``lateral_design = 2`` for 1 and 2,
``lqr_actuator`` for 3)."""


def run_default(results: Path, scenarios: Sequence[str], progress: str = "auto",
                fmu_dir: Path | None = None) -> dict[str, dict[int, RunRecord]]:
    """Run :data:`DEFAULT_CONTROLLERS` with PathController's defaults (the actuator-aware design,
    docs/controller.md §7) into ``results/default_design/``; return the records."""
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir))
    controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir))
    offered = set(pf.controller_options(controller_info))
    out = results / DEFAULT_DIR
    out.mkdir(parents=True, exist_ok=True)
    records: dict[str, dict[int, RunRecord]] = {}
    for name in scenarios:
        base = with_design(resolve_scenario(name), "default")
        for c in (c for c in DEFAULT_CONTROLLERS if c in offered):
            bar = progress_bar(f"{name} ctrl{c} (default design)", progress)
            rec = run_scenario(base.with_overrides(controller=c), progress=bar, plant_info=plant_info,
                               controller_info=controller_info)
            write_outputs(rec, out)
            if rec.result.error:
                print(f"  {name} ctrl{c} (default design) stopped early: {rec.result.error}", file=sys.stderr)
            records.setdefault(name, {})[c] = rec
    return records
