"""Benchmark of sweep throughput with 1 and 2 local workers, and of what a run costs.

``.venv/bin/python -m pathfmu.sweep.bench`` runs one fixed sweep (the DLC to its path end with
every controller in ``--controllers``, ``--draws`` seeded draws of mass, friction and
cornering stiffness) on a fresh ``LocalCluster`` per round, alternating the worker counts
(1, 2, 1, 2, …) over ``--rounds`` rounds, each into a new results directory, and prints

- per round: runs, the wall time from the first submission to the last result (what
  ``runs/s`` divides by; the cluster start and the FMU extraction come before it and are shown
  as ``start-up``), the workers' summed task CPU time over that wall time (cores kept busy),
  and the 1-minute load average before and after;
- the median runs/s per worker count and the speed-up;
- the median per-run timings per controller from the 1-worker rounds and the workers'
  one-time extraction (see :mod:`pathfmu.sweep.worker` for what each timing covers).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time
import tomllib
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu.sweep.engine import run_sweep
from pathfmu.sweep.plan import build_plan
from pathfmu.sweep.report import TIMINGS
from pathfmu.sweep.spec import spec_from_dict
from pathfmu.sweep.store import read_results

SPEC = """
[sweep]
name = "bench"
scenarios = ["dlc"]
controllers = {controllers}
draws = {draws}
seed = 2024

[random]
"plant.m" = {{ dist = "uniform", low = 1200, high = 1700 }}
"road.mu" = {{ dist = "uniform", low = 0.6, high = 1.0 }}
"plant.tyre_lky" = {{ dist = "uniform", low = 0.8, high = 1.2 }}

[derived]
"plant.Iz" = "1964 * plant.m / 1410"
"controller.mu_est" = "road.mu"
"""


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its tables."""
    parser = argparse.ArgumentParser(prog="python -m pathfmu.sweep.bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--controllers", default="1,2,3,4", help="controllers of the sweep (default %(default)s)")
    parser.add_argument("--draws", type=int, default=6, help="draws per controller (default %(default)s)")
    parser.add_argument("--workers", default="1,2", help="worker counts to alternate (default %(default)s)")
    parser.add_argument("--rounds", type=int, default=2, help="rounds of each worker count (default %(default)s)")
    parser.add_argument("--fmu-dir", type=Path, help="directory with the .fmu files")
    args = parser.parse_args(argv)
    controllers = [int(c) for c in args.controllers.split(",")]
    counts = [int(w) for w in args.workers.split(",")]
    text = SPEC.format(controllers=controllers, draws=args.draws)
    plant_fmu = pf.require_fmu(pf.PLANT_NAME, args.fmu_dir)
    ctrl_fmu = pf.require_fmu(pf.CONTROLLER_NAME, args.fmu_dir)
    plan = build_plan(spec_from_dict(tomllib.loads(text), text=text), pf.load_info(plant_fmu),
                      pf.load_info(ctrl_fmu))
    print(f"sweep: {plan.describe()}; {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs")
    rows = []
    by_workers: dict[int, list[float]] = {w: [] for w in counts}
    one_worker_rows: list[dict] = []
    with tempfile.TemporaryDirectory(prefix="pathfmu-bench-") as tmp:
        for rnd in range(args.rounds):
            for w in (counts if rnd % 2 == 0 else counts[::-1]):
                out = Path(tmp) / f"r{rnd}-w{w}"
                load0 = os.getloadavg()[0]
                t0 = time.perf_counter()
                outcome = run_sweep(plan, out, plant_fmu, ctrl_fmu, workers=w, progress="off", echo=lambda _: None)
                total = time.perf_counter() - t0
                load1 = os.getloadavg()[0]
                result = read_results(out).to_pylist()
                bad = [r for r in result if r["status"] != "ok"]
                if bad:
                    raise SystemExit(f"bench: {len(bad)} runs did not complete: {bad[0]['error']}")
                cpu = sum(r["cpu_total"] for r in result)
                by_workers[w].append(outcome.throughput)
                if w == 1:
                    one_worker_rows += result
                rows.append((w, rnd + 1, outcome.ran, outcome.wall, outcome.throughput, total - outcome.wall,
                             cpu / outcome.wall, load0, load1))
    print("\n| workers | round | runs | wall [s] | runs/s | start-up [s] | cores busy | load avg before → after |")
    print("|---|---|---|---|---|---|---|---|")
    for w, rnd, n, wall, rate, start, busy, l0, l1 in rows:
        print(f"| {w} | {rnd} | {n} | {wall:.1f} | {rate:.3f} | {start:.1f} | {busy:.2f} | {l0:.2f} → {l1:.2f} |")
    med = {w: statistics.median(v) for w, v in by_workers.items() if v}
    print("\n| workers | median runs/s | speed-up vs 1 worker |")
    print("|---|---|---|")
    for w, rate in med.items():
        print(f"| {w} | {rate:.3f} | {rate / med[counts[0]]:.2f}× |")
    if one_worker_rows:
        print("\nper-run timings, median over the 1-worker rounds [ms]:")
        print("\n| controller | runs | " + " | ".join(TIMINGS) + " |")
        print("|---|---|" + "---|" * len(TIMINGS))
        for c in controllers:
            rs = [r for r in one_worker_rows if r["controller"] == c]
            cells = [f"{1e3 * statistics.median(r[t] for r in rs):.1f}" for t in TIMINGS]
            print(f"| {c} | {len(rs)} | " + " | ".join(cells) + " |")
        extract = sorted({(r["pid"], r["worker_extract_s"]) for r in one_worker_rows})
        print(f"\nextraction of both FMUs, once per worker process: median "
              f"{1e3 * statistics.median(e for _, e in extract):.0f} ms over {len(extract)} worker process(es)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
