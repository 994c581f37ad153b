"""Reproduce the paper's Sect. 4 comparison end to end from the packaged FMUs (what
`bash scripts/main.sh` runs after building them).

Runs the `dlc` and `ramp` scenarios with every controller the PathController.fmu offers (1 and
2, plus 3 and 4 when its XML declares them) with the paper's design (lateral_design = 1,
lqr_actuator = false), writes each run's CSV and JSON to the results directory, reruns
controllers 1 and 2 for the single-change variants of the report's sensitivity table
(results/sensitivity/), runs controllers 1-3 with the FMU's default (actuator-aware) design
beside them (results/default_design/), writes report.md with its figures and prints both
comparison tables. --report-only rebuilds report.md from the runs already there."""

from __future__ import annotations

import argparse
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu import paper, paths, report
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK
from pathfmu.progress import PROGRESS_MODES

NAME = "main"
HELP = "the paper reproduction: dlc and ramp with every controller, report.md with figures"
EXAMPLES = """
pathfmu main
pathfmu main --scenarios dlc --controllers 1 2 --no-sensitivity
pathfmu main --report-only --results results
"""
EXIT_CHECK = "a run left its corridor or stopped early"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu main``."""
    parser.add_argument("--results", type=Path, default=paths.results_dir(),
                        help="output directory (default %(default)s)")
    parser.add_argument("--scenarios", nargs="+", default=["dlc", "ramp"], help="scenarios to run (default dlc ramp)")
    parser.add_argument("--controllers", nargs="+", type=int, help="controllers (default: all the FMU offers among 1-4)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--progress", choices=PROGRESS_MODES, default="auto",
                        help="progress bars on stderr (auto: only when stderr is a terminal)")
    parser.add_argument("--no-progress", action="store_const", dest="progress", const="off",
                        help="same as --progress off")
    parser.add_argument("--no-sensitivity", action="store_true",
                        help="skip the single-change variants of the report's sensitivity table")
    parser.add_argument("--no-default-design", action="store_true",
                        help="skip the runs of the FMU's default (actuator-aware) design beside the paper's")
    parser.add_argument("--report-only", action="store_true",
                        help="run nothing: rebuild report.md and the figures from the runs in --results")
    parser.add_argument("--no-stiffness", action="store_true",
                        help="skip measuring the plant's cornering stiffness for the report (needs VehiclePlant.fmu)")


def execute(args: argparse.Namespace) -> int:
    """Run everything, write the report; 0 when every run completed inside its corridor."""
    plant_fmu = pf.fmu_path(pf.PLANT_NAME, args.fmu_dir)
    if args.report_only:
        path = report.build_report(args.results, plant_fmu=plant_fmu, measure_stiffness=not args.no_stiffness)
        print(f"wrote {path}")
        return EXIT_OK
    records = paper.run_all(args.results, args.scenarios, args.controllers, progress=args.progress,
                            fmu_dir=args.fmu_dir)
    if not args.no_sensitivity:
        paper.run_sensitivity(args.results, args.scenarios, progress=args.progress, fmu_dir=args.fmu_dir)
    default = {}
    if not args.no_default_design:
        default = paper.run_default(args.results, args.scenarios, progress=args.progress, fmu_dir=args.fmu_dir)
    print()
    print("the paper's design (lateral_design = 1, lqr_actuator = false):")
    print(paper.comparison_table(records))
    if default:
        print("PathController's default design (actuator-aware, docs/controller.md section 7):")
        print(paper.comparison_table(default))
    path = report.build_report(args.results, plant_fmu=plant_fmu, measure_stiffness=not args.no_stiffness)
    print(f"report : {path}")
    print(f"figures: {args.results / 'figures'}")
    print(f"runs   : {args.results}/<scenario>_ctrl<N>.csv and .json")
    ok = all(r.metrics.corridor_pass and not r.result.error
             for recs in (records, default) for runs in recs.values() for r in runs.values())
    return EXIT_OK if ok else EXIT_CHECK_FAILED
