"""The SSPs of the DLC and the ramp (scenarios/ssp/<name>/SystemStructure.ssd).

`ssp build` zips a system structure with the packaged FMUs into target/ssp/<name>.ssp.
`ssp run` builds it (unless --ssp names one), runs it with fmpy.ssp and libcosim, runs the
scenario file of the same name with the fmpy runner (Gauss-Seidel and Jacobi), and prints each
master's metrics and their differences (docs/scenarios.md, "SSP")."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from pathfmu import fmu as pf
from pathfmu import ssp as ps
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK, UsageError
from pathfmu.metrics import compute_metrics
from pathfmu.progress import add_progress_option, progress_bar
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario

NAME = "ssp"
HELP = "build target/ssp/<name>.ssp, or run it with fmpy.ssp and libcosim against the runner"
EXAMPLES = """
pathfmu ssp build ramp
pathfmu ssp run dlc
pathfmu ssp run ramp --ssp target/ssp/ramp.ssp
"""
EXIT_CHECK = "ssp run: a master that should run this SSP failed (the unchanged simulate_ssp may fail: it is shown, not required)"

REQUIRED_MASTERS = ("runner gauss-seidel", "runner jacobi", "fmpy.ssp", "libcosim")
"""Masters whose failure makes ``ssp run`` exit 1 (libcosim only when it is installed)."""


def _known() -> list[str]:
    return sorted(p.parent.name for p in ps.SSP_SOURCE_DIR.glob(f"*/{ps.SSD_NAME}"))


def _check_name(name: str) -> None:
    if not ps.ssd_path(name).is_file():
        raise UsageError(f"no system structure {name!r} in {ps.SSP_SOURCE_DIR}; known: {_known()}")


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu ssp build|run``."""
    sub = parser.add_subparsers(dest="action", metavar="<action>", required=True)
    build = sub.add_parser("build", help="zip the SSD and the FMUs into <out>/<name>.ssp",
                           description="Zip scenarios/ssp/<name>/SystemStructure.ssd and the packaged FMUs it "
                                       "names into <out>/<name>.ssp.")
    run = sub.add_parser("run", help="run the SSP with fmpy.ssp, libcosim and the runner; print the differences",
                         description=__doc__.split("\n\n")[1])
    for p in (build, run):
        p.add_argument("name", nargs="?", default="dlc", help="system structure in scenarios/ssp/ (default %(default)s)")
        p.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    build.add_argument("--out", type=Path, default=ps.SSP_OUT_DIR, help="output directory (default %(default)s)")
    run.add_argument("--ssp", type=Path, help="an existing .ssp (default: build target/ssp/<name>.ssp first)")
    add_progress_option(run)


def execute(args: argparse.Namespace) -> int:
    """``build``: write the archive. ``run``: run every master, print the tables."""
    if args.action == "build":
        _check_name(args.name)
        print(f"wrote {ps.build_ssp(args.name, fmu_dir=args.fmu_dir, out_dir=args.out)}")
        return EXIT_OK
    if args.ssp is not None and not args.ssp.is_file():
        raise UsageError(f"--ssp {args.ssp} does not exist")
    if args.ssp is None:
        _check_name(args.name)
    return _run(args)


def _run(args: argparse.Namespace) -> int:
    from pathfmu.ssp_libcosim import libcosim_available, run_libcosim

    ssp = args.ssp or ps.build_ssp(args.name, fmu_dir=args.fmu_dir)
    exp = ps.experiment(ssp)
    runs: dict[str, np.ndarray] = {}
    walls: dict[str, float] = {}
    failed: list[str] = []

    def timed(label: str, fn: Callable[[Any], np.ndarray]) -> None:
        bar = progress_bar(label, args.progress)
        t = time.perf_counter()
        try:
            runs[label] = fn(bar)
        except Exception as exc:  # noqa: BLE001 - report and go on with the other masters
            print(f"{label}: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
            failed.append(label)
            return
        walls[label] = time.perf_counter() - t

    scenario = resolve_scenario(args.name)
    timed("runner gauss-seidel", lambda bar: run_scenario(scenario, fmu_dir=args.fmu_dir, progress=bar).result.data)
    timed("runner jacobi", lambda bar: run_scenario(scenario.with_overrides(coupling="jacobi"),
                                                    fmu_dir=args.fmu_dir, progress=bar).result.data)
    timed("fmpy.ssp", lambda bar: ps.run_fmpy_ssp(ssp, progress=bar))
    timed("fmpy.ssp simulate_ssp as is", lambda bar: ps.run_fmpy_ssp(ssp, initial_transfer=False))
    reason = libcosim_available()
    if reason is None:
        timed("libcosim", lambda bar: run_libcosim(ssp, progress=bar).data)
    else:
        print(f"libcosim: not available ({reason})", file=sys.stderr)
    # compare over the SSP's window t_1 .. t_N
    window = {k: v[(np.rint(v["time"] / exp.step) >= 1) & (np.rint(v["time"] / exp.step) <= exp.n_steps)]
              for k, v in runs.items()}
    print(f"{Path(ssp).name}: t = {exp.start + exp.step:g} .. {exp.stop:g} s, h = {exp.step:g} s")
    print(f"{'master':30s} {'wall s':>6s} {'RMS e_y':>9s} {'max|e_y|':>9s} {'RMS e_v':>9s} {'RMS e_psi':>9s}")
    for k, v in window.items():
        m = compute_metrics(v)
        print(f"{k:30s} {walls[k]:6.2f} {m.rms_ey:9.6f} {m.max_ey:9.4f} {m.rms_ev:9.5f} {m.rms_epsi:9.6f}")
    names = ("X", "Y", "psi", "vx", "vy", "r", "delta_cmd", "Fx_cmd", "e_y")
    for ref in ("runner gauss-seidel", "runner jacobi"):
        if ref not in window:
            continue
        print(f"\ndifferences from {ref} (max |a - b| over common rows; |RMS e_y(a) - RMS e_y(b)|):")
        for k, v in window.items():
            if k == ref:
                continue
            d = ps.compare(v, window[ref], names, exp.step)
            cols = "  ".join(f"{n} {d.max_abs[n]:.2e}" for n in ("Y", "X", "psi", "delta_cmd", "Fx_cmd", "e_y"))
            print(f"  {k:30s} rows {d.rows}  {cols}  dRMS e_y {d.rms_ey_diff:.2e}")
    bad = [m for m in failed if m in REQUIRED_MASTERS]
    if bad:
        print(f"failed: {', '.join(bad)}", file=sys.stderr)
    return EXIT_CHECK_FAILED if bad else EXIT_OK
