#!/usr/bin/env python3
"""Reproduce the paper's Sect. 4 comparison end to end from the packaged FMUs.

Runs the ``dlc`` and ``ramp`` scenarios with every controller the PathController.fmu offers
(1 and 2, plus 3 and 4 when its XML declares them), writes each run's CSV and JSON to the results
directory, reruns controllers 1 and 2 for a few single-change variants (:data:`SENSITIVITY`,
``results/sensitivity/``), writes ``report.md`` with the figures, and prints the comparison table.

Usage: ``.venv/bin/python scripts/pathfmu_main.py [--results DIR] [--scenarios dlc ramp]``.
Build the FMUs first (``cargo xtask fmu``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Sequence

import pathfmu_fmu as pf
import pathfmu_report as report
from pathfmu_run import RunRecord, apply_sets, progress_bar, run_scenario, write_outputs
from pathfmu_scenario import ScenarioError, resolve_scenario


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


def run_sensitivity(results: Path, scenarios: Sequence[str], progress: bool = True) -> None:
    """Run every :data:`SENSITIVITY` variant into ``results/sensitivity/<key>/``."""
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME))
    controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME))
    for key, description, sets, controllers in SENSITIVITY:
        out = results / "sensitivity" / key
        out.mkdir(parents=True, exist_ok=True)
        (out / "variant.json").write_text(json.dumps({"key": key, "description": description, "set": list(sets)}) + "\n")
        for name in scenarios:
            base = apply_sets(resolve_scenario(name), sets)
            for c in controllers:
                sc = base.with_overrides(controller=c)
                bar = progress_bar(f"{key}: {name} ctrl{c}", "auto" if progress else "off")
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
            progress: bool = True) -> dict[str, dict[int, RunRecord]]:
    """Run every scenario with every controller; write the outputs; return the records."""
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME))
    controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME))
    offered = [c for c in pf.controller_options(controller_info) if 1 <= c <= 4]
    chosen = [c for c in (controllers or offered) if c in offered]
    records: dict[str, dict[int, RunRecord]] = {}
    for name in scenarios:
        base = resolve_scenario(name)
        for c in chosen:
            sc = base.with_overrides(controller=c)
            bar = progress_bar(f"{name} ctrl{c}", "auto" if progress else "off")
            rec = run_scenario(sc, progress=bar, plant_info=plant_info, controller_info=controller_info)
            write_outputs(rec, results)
            if rec.result.error:
                print(f"  {name} ctrl{c} stopped early: {rec.result.error}", file=sys.stderr)
            records.setdefault(name, {})[c] = rec
    return records


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; exit code 1 if any run left its corridor or stopped early."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=pf.REPO_ROOT / "results", help="output directory (default %(default)s)")
    parser.add_argument("--scenarios", nargs="+", default=["dlc", "ramp"], help="scenarios to run (default dlc ramp)")
    parser.add_argument("--controllers", nargs="+", type=int, help="controllers (default: all the FMU offers among 1-4)")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bars (default: bars on stderr when it is a terminal)")
    parser.add_argument("--no-sensitivity", action="store_true",
                        help="skip the single-change variants of the report's sensitivity table")
    args = parser.parse_args(argv)
    try:
        records = run_all(args.results, args.scenarios, args.controllers, progress=not args.no_progress)
        if not args.no_sensitivity:
            run_sensitivity(args.results, args.scenarios, progress=not args.no_progress)
    except (FileNotFoundError, ScenarioError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print()
    print(comparison_table(records))
    path = report.build_report(args.results, plant_fmu=pf.fmu_path(pf.PLANT_NAME))
    print(f"report : {path}")
    print(f"figures: {args.results / 'figures'}")
    print(f"runs   : {args.results}/<scenario>_ctrl<N>.csv and .json")
    ok = all(r.metrics.corridor_pass and not r.result.error for runs in records.values() for r in runs.values())
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
