"""Benchmark the fmpy runner's own Python time per communication step: the generic loop (the
runner before), the fast ctypes loop (pathfmu run) and the bare FMU calls of the same run, each
stepping the same scenario after the same initialization, alternating over several rounds;
prints min and median of thread CPU and wall time per step and the difference (the runner's own
time), and checks that the three trajectories are bit-identical (pathfmu.bench_runner)."""

from __future__ import annotations

import argparse
from pathlib import Path

from pathfmu import bench_runner
from pathfmu import fmu as pf
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK, UsageError
from pathfmu.progress import add_progress_option, progress_bar
from pathfmu.run import apply_sets
from pathfmu.scenario import COUPLINGS, resolve_scenario

NAME = "bench-runner"
HELP = "time the runner's own Python per step against the bare FMU calls (table, min/median)"
EXAMPLES = """
pathfmu bench-runner
pathfmu bench-runner ramp --controller 3 --repeat 11
pathfmu bench-runner dlc --coupling jacobi
"""
EXIT_CHECK = "the three loops' trajectories were not bit-identical"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu bench-runner``."""
    parser.add_argument("scenario", nargs="?", default="dlc", help="named scenario or scenario file (default %(default)s)")
    parser.add_argument("--controller", type=int, default=1, help="PathController `controller` (default %(default)s)")
    parser.add_argument("--coupling", choices=COUPLINGS, help="coupling scheme (default: the scenario's)")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario value (as pathfmu run)")
    parser.add_argument("--repeat", type=int, default=7, help="rounds of the three loops (default %(default)s)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    add_progress_option(parser)


def execute(args: argparse.Namespace) -> int:
    """Run the benchmark and print its table."""
    if args.repeat < 1:
        raise UsageError(f"--repeat must be at least 1, got {args.repeat}")
    scenario = apply_sets(resolve_scenario(args.scenario), args.sets)
    scenario = scenario.with_overrides(controller=args.controller, coupling=args.coupling)
    result = bench_runner.bench(scenario, repeat=args.repeat, fmu_dir=args.fmu_dir,
                                progress=progress_bar("rounds", args.progress))
    print(bench_runner.table(result))
    return EXIT_OK if result.identical else EXIT_CHECK_FAILED
