"""Run a grid and/or seeded Monte Carlo sweep of closed-loop runs on dask.distributed.

The spec (TOML, docs/sweeps.md) names base scenarios and controllers and what varies: fixed
values, a grid, random draws (the same draws for every controller) and derived values written
as expressions. Every run is one task; each worker extracts the FMUs once. Results go to
Parquet in the output directory as runs finish, keyed by a run id that is a hash of the run's
full parameter set: running the same command again skips every recorded run (a killed sweep
resumes). A run whose worker dies is retried up to --retries times, then recorded as lost; an
FMU error in a run (e.g. an infeasible synthesis) is a recorded result."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK
from pathfmu.progress import add_progress_option

NAME = "sweep"
HELP = "run a grid / Monte Carlo sweep on dask.distributed, results to Parquet (resumable)"
EXAMPLES = """
pathfmu sweep study.toml
pathfmu sweep study.toml --workers 2 --out /tmp/study
pathfmu sweep study.toml --scheduler tcp://127.0.0.1:8786 --retries 3
pathfmu sweep study.toml --dry-run
pathfmu report results/sweeps/<name>
"""
EXIT_CHECK = "a run was lost (its worker died more than --retries times) or crashed in pathfmu's code"
EPILOG = """\
results (DIR = --out, default results/sweeps/<spec name>):
  DIR/results.parquet  one row per run: run id, labels, parameters, status, error, metrics,
                       timings, worker (parts in DIR/parts/ while the sweep runs)
  DIR/plan.parquet     the planned runs with their replay commands; DIR/sweep.json, DIR/spec.toml
statuses: ok, stopped (ended early while stepping), fmu_error (e.g. infeasible synthesis),
  invalid, crashed (a bug), lost (the worker died --retries + 1 times)."""


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu sweep``."""
    parser.add_argument("spec", type=Path, help="sweep spec (.toml, see docs/sweeps.md)")
    parser.add_argument("--out", type=Path, help="results directory (default results/sweeps/<spec name>)")
    parser.add_argument("--workers", type=int,
                        help="worker processes of the local cluster (default: one per core)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="use this running dask scheduler and its workers instead of a local cluster")
    parser.add_argument("--connect-timeout", type=float, default=20.0, metavar="SECONDS",
                        help="how long to try to reach --scheduler (default %(default)s s)")
    parser.add_argument("--retries", type=int, default=2,
                        help="times a run is retried when its worker dies while running it (default %(default)s)")
    parser.add_argument("--retry-lost", action="store_true",
                        help="run again the runs recorded as lost by an earlier sweep")
    parser.add_argument("--allow-fmu-change", action="store_true",
                        help="add runs to a results directory whose runs were made with other FMU builds")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--dry-run", action="store_true",
                        help="print the plan (counts, the first runs and their replay commands) and run nothing")
    add_progress_option(parser)


def execute(args: argparse.Namespace) -> int:
    """Plan and run the sweep; 0 when every planned run is recorded and none was lost or crashed."""
    from pathfmu.errors import ToolError, UsageError

    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError as exc:
        raise ToolError(f"pathfmu sweep needs dask.distributed and pyarrow ({exc}): "
                        "bash scripts/setup.sh installs them") from None
    from pathfmu.sweep.engine import run_sweep
    from pathfmu.sweep.plan import build_plan
    from pathfmu.sweep.spec import load_spec

    if args.workers is not None and args.scheduler:
        raise UsageError("--workers starts a local cluster; with --scheduler the cluster's workers are used")
    spec = load_spec(args.spec)
    plant_fmu = pf.require_fmu(pf.PLANT_NAME, args.fmu_dir)
    controller_fmu = pf.require_fmu(pf.CONTROLLER_NAME, args.fmu_dir)
    plan = build_plan(spec, pf.load_info(plant_fmu), pf.load_info(controller_fmu))
    out = args.out or paths.results_dir() / "sweeps" / spec.name
    if args.dry_run:
        print(f"sweep {spec.name}: {plan.describe()}; results would go to {out}")
        for run in plan.runs[:10]:
            print(f"  {run.run_id}  {run.replay_command()}")
        if len(plan.runs) > 10:
            print(f"  ... {len(plan.runs) - 10} more")
        return EXIT_OK
    outcome = run_sweep(plan, out, plant_fmu, controller_fmu, workers=args.workers, scheduler=args.scheduler,
                        retries=args.retries, progress=args.progress, retry_lost=args.retry_lost,
                        allow_fmu_change=args.allow_fmu_change, connect_timeout=args.connect_timeout)
    counts = ", ".join(f"{s} {n}" for s, n in sorted(outcome.status.items()))
    if outcome.ran:
        print(f"  ran {outcome.ran} in {outcome.wall:.1f} s ({outcome.throughput:.2f} runs/s on "
              f"{outcome.workers} worker(s)); {outcome.retried} retried after a worker died")
    print(f"  recorded {sum(outcome.status.values())} of {outcome.planned}: {counts}")
    print(f"  results: {out / 'results.parquet'}")
    print(f"  report : pathfmu report {out}")
    if outcome.infrastructure_failures:
        print(f"pathfmu sweep: {outcome.infrastructure_failures} run(s) lost or crashed (see their error column; "
              "--retry-lost runs the lost ones again)", file=sys.stderr)
        return EXIT_CHECK_FAILED
    return EXIT_OK
