"""Validate packaged FMUs: fmpy's validation (fmpy validate) plus pathfmu's own checks: FMI 2.0
co-simulation structure, the coupling contract of VehiclePlant and PathController, exactly the
34 FMI functions exported, only the C runtime as dependencies, and a smoke run (instantiate,
initialize, one step). Without arguments: both FMUs in the FMU directory."""

from __future__ import annotations

import argparse
import zipfile
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK, EXIT_TOOL, FmuError, FmuNotFoundError
from pathfmu.validate import validate

NAME = "validate"
HELP = "fmpy validate + pathfmu's checks (contract, exported symbols, dependencies, smoke run)"
EXAMPLES = """
pathfmu validate
pathfmu validate target/fmu/PathController.fmu --no-smoke
pathfmu validate --fmu-dir /tmp/build
"""
EXIT_CHECK = "a check found a problem (4 when none did but a check could not run: nm or readelf missing)"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu validate``."""
    parser.add_argument("fmus", nargs="*", type=Path, metavar="FMU",
                        help="FMU files (default: VehiclePlant.fmu and PathController.fmu in --fmu-dir)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--no-smoke", action="store_true", help="skip the instantiate/initialize/step run")


def execute(args: argparse.Namespace) -> int:
    """Print every check of every FMU; 0 when all pass."""
    paths = args.fmus or [pf.require_fmu(n, args.fmu_dir) for n in (pf.PLANT_NAME, pf.CONTROLLER_NAME)]
    failed = skipped = 0
    for path in paths:
        if not path.is_file():
            raise FmuNotFoundError(f"{path} does not exist")
        try:
            checks = validate(path, smoke=not args.no_smoke)
        except (zipfile.BadZipFile, OSError, ValueError) as exc:
            raise FmuError(f"{path} cannot be read as an FMU: {exc}") from exc
        print(path)
        for check in checks:
            print(f"  {check.line()}")
        failed += sum(c.status == "fail" for c in checks)
        skipped += sum(c.status == "skipped" and any("not installed" in p for p in c.problems) for c in checks)
    verdict = "problems found" if failed else ("no problems found" + (" (some checks skipped)" if skipped else ""))
    print(verdict)
    if failed:
        return EXIT_CHECK_FAILED
    return EXIT_TOOL if skipped else EXIT_OK
