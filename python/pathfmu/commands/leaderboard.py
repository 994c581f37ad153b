"""Run every controller variant on every scenario of the suite through the two FMUs and write
the leaderboard: a Markdown table and a CSV with, per run, max|e_y|, RMS e_y (both from X, Y
and the path geometry, :mod:`pathfmu.geometry`), RMS e_psi,
max tyre utilisation, max |delta|, max steering rate and its share of the plant's rate limit,
whether the run reached the path's end and settled, its wall time and max |e_y,geometry −
e_y,controller|; and one PNG per scenario of the geometric e_y over s. Each run is exactly
`pathfmu run SCENARIO --controller N --set ...` (the table lists that command for runs that
failed; the CSV for every run)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu import leaderboard as lb
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK
from pathfmu.progress import ProgressBar, add_progress_option, progress_bar

NAME = "leaderboard"
HELP = "run every controller variant on every scenario and write the leaderboard (Markdown + CSV)"
EXAMPLES = """
pathfmu leaderboard
pathfmu leaderboard --scenarios dlc ramp --variants aware lqr-fair
pathfmu leaderboard --duration 2 --out /tmp/lb
pathfmu leaderboard --list
"""
EXIT_CHECK = "a run errored (e.g. an FMU error at initialization) or stopped early; they are listed"
EPILOG = "variants (controller option + design parameters):\n" + "\n".join(
    f"  {v.name:9s} controller {v.controller} {' '.join(v.sets())}: {v.description}" for v in lb.VARIANTS
) + "\nscenarios: " + " ".join(lb.SCENARIOS) + " (scripts/scenarios/<name>.toml)\n" \
    "outputs: OUT/leaderboard.md, OUT/leaderboard.csv, OUT/ey_<scenario>.png (geometric e_y over s)"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu leaderboard``."""
    parser.add_argument("--scenarios", nargs="+", metavar="NAME", default=list(lb.SCENARIOS),
                        help="named scenarios or scenario files (default: the whole suite)")
    parser.add_argument("--variants", nargs="+", metavar="NAME", help="controller variants (default: all; see below)")
    parser.add_argument("--duration", type=float,
                        help="simulated time of every run [s] (default: each scenario's; the runs still stop at the path end)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--out", type=Path, default=lb.DEFAULT_OUT, help="output directory (default %(default)s)")
    parser.add_argument("--list", action="store_true", help="list the variants and scenarios and exit")
    add_progress_option(parser)


def execute(args: argparse.Namespace) -> int:
    """Run the table; 0 when every run was made and none stopped early, 1 otherwise."""
    variants = lb.variants_by_name(args.variants)
    if args.list:
        for v in lb.VARIANTS:
            print(f"{v.name:9s} controller {v.controller} {' '.join(v.sets())}  {v.description}")
        print("scenarios:", " ".join(lb.SCENARIOS))
        return EXIT_OK
    bar = progress_bar("leaderboard", args.progress)
    progress = bar if isinstance(bar, ProgressBar) else None
    rows = lb.run_leaderboard(args.scenarios, variants, fmu_dir=args.fmu_dir, duration=args.duration,
                              progress=progress)
    args.out.mkdir(parents=True, exist_ok=True)
    header = (f"Leaderboard, commit {lb.git_commit()}: `pathfmu leaderboard"
              + (f" --scenarios {' '.join(args.scenarios)}" if list(args.scenarios) != list(lb.SCENARIOS) else "")
              + (f" --variants {' '.join(args.variants)}" if args.variants else "")
              + (f" --duration {args.duration:g}" if args.duration is not None else "") + "`\n")
    text = lb.markdown(rows, header)
    (args.out / "leaderboard.md").write_text(text, encoding="utf-8")
    lb.write_csv(rows, args.out / "leaderboard.csv")
    figures = lb.write_figures(rows, args.out)
    print(text, end="")
    print(f"wrote {args.out / 'leaderboard.md'}\n      {args.out / 'leaderboard.csv'}")
    for path in figures:
        print(f"      {path}")
    failed = [r for r in rows if r.status in ("error", "stopped")]
    for r in failed:
        print(f"leaderboard: {r.scenario} / {r.variant} {r.status}: {r.error}", file=sys.stderr)
    return EXIT_CHECK_FAILED if failed else EXIT_OK
