"""Turn a sweep's results into Markdown tables and PNG figures.

Reads a sweep directory (results.parquet and any parts; only the runs of its plan) or a results
Parquet file and writes report.md and figures/ into the output directory: per scenario, variant
and controller the runs, completed, settled, share with max|e_y| <= 0.15/0.3/0.5 m and the
median/p95/worst max|e_y|; the outcomes and most frequent errors; histograms and ECDFs of
max|e_y|; failure-rate maps over pairs of parameters (--map); the worst runs with the
`pathfmu run` command that replays each alone; the cost of a run. The paper-reproduction report
is `pathfmu main --report-only`."""

from __future__ import annotations

import argparse
from pathlib import Path

from pathfmu.errors import EXIT_OK, UsageError

NAME = "report"
HELP = "tables and figures (max|e_y| distributions, failure maps, worst runs) of a sweep's results"
EXAMPLES = """
pathfmu report results/sweeps/robustness
pathfmu report results/sweeps/robustness --map plant.m,road.mu --map plant.steer_tau,plant.steer_delay
pathfmu report results.parquet --out /tmp/report --failure 0.3 --worst 10
"""
EXIT_CHECK = "not used (the report states what it finds)"


def _pair(text: str) -> tuple[str, str]:
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 2 or not all(parts):
        raise argparse.ArgumentTypeError(f"expected two parameters A,B (e.g. plant.m,road.mu), got {text!r}")
    return parts[0], parts[1]


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu report``."""
    parser.add_argument("results", type=Path, help="a sweep directory or a results .parquet file")
    parser.add_argument("--out", type=Path,
                        help="output directory (default <sweep dir>/report, or <file stem>_report beside a .parquet)")
    parser.add_argument("--map", dest="maps", action="append", type=_pair, default=[], metavar="A,B",
                        help="failure-rate map over two parameters, e.g. plant.m,road.mu (repeatable)")
    parser.add_argument("--bins", type=int, default=5,
                        help="bins per map axis with more than 12 distinct values (default %(default)s)")
    parser.add_argument("--failure", default="unsettled", metavar="unsettled|incomplete|METRES",
                        help="what counts as failed in the maps: not settled (default), not completed, "
                             "or not completed or max|e_y| above METRES")
    parser.add_argument("--worst", type=int, default=5, help="worst runs listed per controller (default %(default)s)")


def execute(args: argparse.Namespace) -> int:
    """Write the report and print its summary table."""
    try:
        from pathfmu.sweep import report
    except ImportError as exc:
        from pathfmu.errors import ToolError

        raise ToolError(f"pathfmu report needs pyarrow ({exc}): bash scripts/setup.sh installs it") from None
    if not args.results.exists():
        raise UsageError(f"{args.results} does not exist")
    res = report.load(args.results)
    if args.out is not None:
        out = args.out
    elif args.results.is_dir():
        out = args.results / "report"
    else:
        out = args.results.with_name(args.results.stem + "_report")
    path = report.write_report(res, out, maps=args.maps, bins=args.bins, worst=args.worst, failure=args.failure)
    print(report.summary_table(res))
    print(f"wrote {path}")
    print(f"      {out / 'figures'}/")
    return EXIT_OK
