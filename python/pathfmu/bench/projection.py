"""Cost of the geometric lateral error (pathfmu.geometry.project_points) against the run it is
measured on: runs the dlc and mixed_road scenarios once (controller 1) through both FMUs, then
times the vectorised project_points and the one-point-after-the-other project_points_sequential
on each run's X, Y, alternating them, and prints min / median wall and min CPU time of N rounds
beside the run's own wall time. Checks that both give the same e_y and s (max difference printed).
Also the one-time cost of making a path's geometry in a fresh process (cargo's up-to-date check
of control's path_samples example, then path_samples itself), measured once per path.

Usage: .venv/bin/python -m pathfmu.bench.projection [ROUNDS]   (default 5). Not a row of
``pathfmu bench`` (yet): a stand-alone measurement.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from pathfmu import geometry as geo
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario


def main(rounds: int) -> None:
    cases = {}
    for name in ("dlc", "mixed_road"):
        rec = run_scenario(resolve_scenario(name), echo_fmu_errors=False)
        geo._samples_binary.cache_clear()
        geo._geometry_cached.cache_clear()
        t0 = time.perf_counter()
        g = geo.run_geometry(rec.controller_parameters)
        print(f"{name}: path geometry made in {time.perf_counter() - t0:.2f} s (cargo check + path_samples, once)",
              flush=True)
        x, y = np.asarray(rec.result.data["X"], float), np.asarray(rec.result.data["Y"], float)
        cases[name] = (g, x, y, rec.wall_time)
    fns = (geo.project_points_sequential, geo.project_points)
    wall = {(n, f.__name__): [] for n in cases for f in fns}
    cpu = {k: [] for k in wall}
    for _ in range(rounds):
        for n, (g, x, y, _) in cases.items():
            for f in fns:
                t0, c0 = time.perf_counter(), time.process_time()
                f(g, x, y)
                wall[n, f.__name__].append(time.perf_counter() - t0)
                cpu[n, f.__name__].append(time.process_time() - c0)
    for n, (g, x, y, run_wall) in cases.items():
        (e0, s0), (e1, s1) = (f(g, x, y) for f in fns)
        print(f"{n}: {x.size} samples, path {g.s.size} points, run {run_wall:.2f} s wall; "
              f"max |difference| e_y {np.nanmax(np.abs(e1 - e0)):.1e} m, s {np.nanmax(np.abs(s1 - s0)):.1e} m")
        for f in fns:
            w, c = wall[n, f.__name__], cpu[n, f.__name__]
            print(f"  {f.__name__:26s} wall min {min(w) * 1e3:7.1f} ms  median {statistics.median(w) * 1e3:7.1f} ms"
                  f"  cpu min {min(c) * 1e3:7.1f} ms  ({rounds} rounds)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
