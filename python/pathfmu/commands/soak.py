"""Soak the packaged FMUs: many load -> instantiate -> run -> free cycles in one process, watching
the resident set size; the growth between the second and the last tenth of the cycles must stay
within a bound per kind of cycle (pathfmu.soak and docs/reliability.md say how it is measured).
Kinds: slave (fmpy FMU2Slave on one extraction), simulate (fmpy.simulate_fmu on the .fmu file),
instantiate (load, instantiate, free: no step)."""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu import soak
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK, UsageError
from pathfmu.progress import add_progress_option, progress_bar

NAME = "soak"
HELP = "load/run/unload cycles of the FMUs with the RSS watched (leak check)"
EXAMPLES = """
pathfmu soak --cycles 1000 --kind all --fmu both
pathfmu soak --cycles 100 --fmu PathController --kind slave --keep-loaded
pathfmu soak --cycles 1000 --json soak.json
"""
EXIT_CHECK = "a cycle failed or the RSS grew beyond the bound of its kind"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu soak``."""
    parser.add_argument("--cycles", type=int, default=1000, help="cycles per FMU and kind (1000)")
    parser.add_argument("--steps", type=int, default=soak.DEFAULT_STEPS,
                        help=f"communication steps of {soak.H} s per cycle ({soak.DEFAULT_STEPS})")
    parser.add_argument("--kind", choices=("slave", "simulate", "instantiate", "both", "all"),
                        default="both", help="both = slave and simulate (default); all = the three")
    parser.add_argument("--fmu", choices=(pf.PLANT_NAME, pf.CONTROLLER_NAME, "both"), default="both")
    parser.add_argument("--controller", type=int, default=None,
                        help="PathController's `controller` parameter (default: its start value, 1)")
    parser.add_argument("--keep-loaded", action="store_true",
                        help="hold the shared library loaded during slave/instantiate runs")
    parser.add_argument("--fmu-dir", type=Path, default=None,
                        help="directory of the .fmu files (default $PATHFMU_FMU_DIR or target/fmu)")
    parser.add_argument("--json", type=Path, default=None, help="write the results (with traces) here")
    add_progress_option(parser)


def execute(args: argparse.Namespace) -> int:
    """Run the soaks, print one line each; 0 when every one completed within its bound."""
    if args.cycles < 4:
        raise UsageError(f"--cycles must be at least 4 to measure growth, got {args.cycles}")
    names = (pf.PLANT_NAME, pf.CONTROLLER_NAME) if args.fmu == "both" else (args.fmu,)
    kinds = {"both": ("slave", "simulate"), "all": ("slave", "simulate", "instantiate")}.get(
        args.kind, (args.kind,))
    results = []
    for name in names:
        info = pf.load_info(pf.require_fmu(name, args.fmu_dir))
        for kind in kinds:
            bar = progress_bar(f"{name} {kind}", args.progress)
            on_cycle = (lambda k, bar=bar: bar(k + 1, args.cycles)) if bar is not None else None
            r = soak.soak(info, kind, args.cycles, args.steps, args.controller, on_cycle=on_cycle,
                          keep_loaded=args.keep_loaded and kind != "simulate")
            print(r.line(), flush=True)
            results.append(r)
    if args.json is not None:
        args.json.write_text(json.dumps([asdict(r) for r in results], indent=1))
    return EXIT_OK if all(r.ok for r in results) else EXIT_CHECK_FAILED
