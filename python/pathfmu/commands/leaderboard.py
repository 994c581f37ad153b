"""Run every controller variant on every scenario of the suite through the two FMUs and write
the leaderboard: a Markdown table and a CSV with, per run, max|e_y|, RMS e_y (both from X, Y
and the path geometry, :mod:`pathfmu.geometry`), RMS e_psi,
max tyre utilisation, max |delta|, max steering rate and its share of the plant's rate limit,
whether the run reached the path's end and settled, its wall time and max |e_y,geometry −
e_y,controller|; and one PNG per scenario of the geometric e_y over s. Each run is exactly
`pathfmu run SCENARIO --controller N --set ...` (the table lists that command for runs that
failed; the CSV for every run). The pivot of max|e_y| / RMS e_y per scenario × variant goes to
OUT/pivot.md and, for the whole suite, between the leaderboard markers of the checkout's
README.md (or of --readme PATH; --no-readme skips it)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu import leaderboard as lb
from pathfmu import leaderboard_pivot as pivot
from pathfmu import paths
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK
from pathfmu.progress import ProgressBar, add_progress_option, progress_bar

NAME = "leaderboard"
HELP = "run every controller variant on every scenario and write the leaderboard (Markdown + CSV)"
EXAMPLES = """
pathfmu leaderboard
pathfmu leaderboard --scenarios dlc ramp --variants aware lqr-fair
pathfmu leaderboard --duration 2 --out /tmp/lb --no-readme
pathfmu leaderboard --scenarios dlc --readme /tmp/README.md
pathfmu leaderboard --list
"""
EXIT_CHECK = "a run errored (e.g. an FMU error at initialization) or stopped early; they are listed"
EPILOG = "variants (controller option + design parameters):\n" + "\n".join(
    f"  {v.name:9s} controller {v.controller} {' '.join(v.sets())}: {v.description}" for v in lb.VARIANTS
) + "\nscenarios: " + " ".join(lb.SCENARIOS) + " (scripts/scenarios/<name>.toml)\n" \
    "outputs: OUT/leaderboard.md, OUT/leaderboard.csv, OUT/ey_<scenario>.png (geometric e_y over s),\n" \
    "  OUT/pivot.md (max|e_y| / RMS e_y per scenario x variant, commit, clean or not) and the same\n" \
    f"  pivot between the lines {pivot.BEGIN} and {pivot.END} of the README"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu leaderboard``."""
    parser.add_argument("--scenarios", nargs="+", metavar="NAME", default=list(lb.SCENARIOS),
                        help="named scenarios or scenario files (default: the whole suite)")
    parser.add_argument("--variants", nargs="+", metavar="NAME", help="controller variants (default: all; see below)")
    parser.add_argument("--duration", type=float,
                        help="simulated time of every run [s] (default: each scenario's; the runs still stop at the path end)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--out", type=Path, default=lb.DEFAULT_OUT, help="output directory (default %(default)s)")
    readme = parser.add_mutually_exclusive_group()
    readme.add_argument("--readme", type=Path, metavar="PATH",
                        help="write the pivot between the leaderboard markers of PATH (default: the checkout's "
                             "README.md, and only when the whole suite runs: all scenarios and variants, "
                             "no --duration); missing markers fail before anything runs")
    readme.add_argument("--no-readme", action="store_true", help="do not write the pivot into any README")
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
    readme, why_not = _readme_target(args)
    if readme is not None:
        pivot.check_readme(readme)  # before the runs: a README without markers fails now
    bar = progress_bar("leaderboard", args.progress)
    progress = bar if isinstance(bar, ProgressBar) else None
    commit = lb.git_commit()  # before anything is written
    rows = lb.run_leaderboard(args.scenarios, variants, fmu_dir=args.fmu_dir, duration=args.duration,
                              progress=progress)
    args.out.mkdir(parents=True, exist_ok=True)
    header = (f"Leaderboard, commit {commit}: `pathfmu leaderboard"
              + (f" --scenarios {' '.join(args.scenarios)}" if list(args.scenarios) != list(lb.SCENARIOS) else "")
              + (f" --variants {' '.join(args.variants)}" if args.variants else "")
              + (f" --duration {args.duration:g}" if args.duration is not None else "") + "`\n")
    text = lb.markdown(rows, header)
    (args.out / "leaderboard.md").write_text(text, encoding="utf-8")
    lb.write_csv(rows, args.out / "leaderboard.csv")
    figures = lb.write_figures(rows, args.out)
    table = pivot.pivot_markdown([r.cells() for r in rows], commit)
    (args.out / "pivot.md").write_text(table, encoding="utf-8")
    print(text, end="")
    print(f"wrote {args.out / 'leaderboard.md'}\n      {args.out / 'leaderboard.csv'}\n      {args.out / 'pivot.md'}")
    for path in figures:
        print(f"      {path}")
    if readme is not None:
        pivot.write_readme(readme, table)
        print(f"      {readme} (the table between {pivot.BEGIN} and {pivot.END})")
    elif why_not:
        print(f"README not written: {why_not}")
    failed = [r for r in rows if r.status in ("error", "stopped")]
    for r in failed:
        print(f"leaderboard: {r.scenario} / {r.variant} {r.status}: {r.error}", file=sys.stderr)
    return EXIT_CHECK_FAILED if failed else EXIT_OK


def _readme_target(args: argparse.Namespace) -> tuple[Path | None, str]:
    """(README to write or None, why none when that is worth saying)."""
    if args.no_readme:
        return None, ""
    if args.readme is not None:
        return args.readme, ""
    if paths.REPO_ROOT is None:
        return None, "not run from a checkout (give --readme PATH)"
    whole = (list(args.scenarios) == list(lb.SCENARIOS) and not args.variants and args.duration is None)
    if not whole:
        return None, "only part of the suite ran (give --readme PATH to write its table anyway)"
    return paths.REPO_ROOT / "README.md", ""
