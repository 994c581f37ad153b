"""Measure every speed figure of issue 12 in one run, on the packaged FMUs (`cargo xtask fmu`)
and release builds of the Rust helpers (built with cargo first unless --no-build), and print
one table, also written as markdown (default results/bench.md): figure | measured (min /
median, n) | comparison measured in the same run | ratio | issue target | met?. Rows: 1 LMI
synthesis through the FMU (synthesis_time; paper design controllers 1 and 2 with lmi_solver 1
and 2, the default design) against cvxpy + Clarabel on the same LMIs; 2 reuse of a synthesis
by a second instance and after fmi2Reset (synthesis_reused); 3 binary and .fmu sizes against
the xtask budgets, unzip time; 4 plant step (models 2 and 1); 5 controller step (controllers
1-5); 6 whole DLC run through the Rust master (controllers 3 and 1) against the fmpy runner;
7 a batch of DLC runs through pathfmu-master --batch; 8 the fmpy runner's own time per step.
Measured variants alternate; a row that fails says so in the table (docs/performance.md)."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from pathfmu import bench
from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu.bench import settings
from pathfmu.bench.table import FAILED, markdown
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK, UsageError

NAME = "bench"
HELP = "every speed figure of issue 12 in one run: one table, also written to results/bench.md"
EXAMPLES = """
pathfmu bench
pathfmu bench --quick
pathfmu bench --only 1,2 --out /tmp/synthesis.md
pathfmu bench --only 7 --batch-runs 200
pathfmu bench --quick --only 3,8 --no-build
"""
EXIT_CHECK = "a row's measurement failed (the table says which and why)"
EPILOG = """\
Takes a few minutes (the batch of 1,000 runs alone about a minute); --quick is a smoke check
with few repetitions and a batch of 50 runs. scripts/bench.sh builds everything and runs this."""


def parse_only(text: str) -> list[int]:
    """``--only``'s comma-separated row numbers (1-8)."""
    rows = []
    for part in text.split(","):
        part = part.strip()
        if not part.isdigit() or int(part) not in bench.ROWS:
            raise UsageError(f"--only takes row numbers {bench.ROWS[0]}-{bench.ROWS[-1]} separated by "
                             f"commas, got {part!r} in {text!r}")
        rows.append(int(part))
    return rows


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu bench``."""
    parser.add_argument("--quick", action="store_true",
                        help=f"few repetitions and a batch of {settings.QUICK_BATCH_RUNS} runs (a smoke check)")
    parser.add_argument("--only", metavar="ROW,...", help="only these rows (1-8, comma-separated; default all)")
    parser.add_argument("--out", type=Path, default=paths.results_dir() / "bench.md",
                        help="markdown file to write (default %(default)s)")
    parser.add_argument("--batch-runs", type=int, metavar="N",
                        help=f"DLC runs of row 7 (default {settings.FULL_BATCH_RUNS}, "
                             f"{settings.QUICK_BATCH_RUNS} with --quick)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--no-build", action="store_true",
                        help="use the release Rust binaries as they are (default: cargo builds them first)")


def _command_line(args: argparse.Namespace) -> str:
    """The command as it was given (for the table's header)."""
    words = ["pathfmu", NAME] + (["--quick"] if args.quick else []) + (["--only", args.only] if args.only else [])
    words += ["--batch-runs", str(args.batch_runs)] if args.batch_runs is not None else []
    words += ["--fmu-dir", str(args.fmu_dir)] if args.fmu_dir is not None else []
    words += ["--no-build"] if args.no_build else []
    return " ".join(shlex.quote(w) for w in words)


def execute(args: argparse.Namespace) -> int:
    """Measure, print the table, write it; 0 when every row was measured (targets missed are
    reported in the table, not in the exit code)."""
    only = parse_only(args.only) if args.only else list(bench.ROWS)
    if args.batch_runs is not None and args.batch_runs < 1:
        raise UsageError(f"--batch-runs must be at least 1, got {args.batch_runs}")
    if args.out.exists() and args.out.is_dir():
        raise UsageError(f"--out {args.out} is a directory; give a file path")
    s = settings.settings(args.quick, args.batch_runs, args.fmu_dir, build=not args.no_build)
    command = _command_line(args)
    header, rows = bench.run(only, s, command)
    text = markdown(header, rows)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text, encoding="utf-8")
    print(text, end="")
    print(f"wrote {args.out}")
    failed = [r.key for r in rows if r.measured.startswith(FAILED)]
    if failed:
        print(f"pathfmu bench: rows not measured: {', '.join(failed)}", file=sys.stderr)
        return EXIT_CHECK_FAILED
    return EXIT_OK
