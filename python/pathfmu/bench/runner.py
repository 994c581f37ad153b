"""Row 8 of ``pathfmu bench``: the fmpy runner's own time per 10 ms step, measured by
:mod:`pathfmu.bench_runner` (what ``pathfmu bench-runner`` prints): the fast ctypes loop minus
the same FMU calls alone, against the generic loop (the runner before) minus the same calls,
thread CPU time, DLC with controller 1."""

from __future__ import annotations

from pathfmu import bench_runner
from pathfmu.bench.settings import Settings
from pathfmu.bench.table import Row, failed_row, median, met, minmed, ratio
from pathfmu.scenario import resolve_scenario

LABEL = "fmpy runner's own time per step (fast loop − FMU calls), DLC, controller 1"


def runner_row(s: Settings) -> Row:
    """Row 8 (its "met?" also requires the three loops' trajectories to be bit-identical)."""
    try:
        scenario = resolve_scenario("dlc").with_overrides(controller=1)
        result = bench_runner.bench(scenario, repeat=s.runner_rounds, fmu_dir=s.fmu_dir)
    except Exception as exc:  # noqa: BLE001 - a failed measurement is a row saying so
        return failed_row("8", LABEL, exc)
    fast = bench_runner.own_time_us(result, "fast", "cpu")
    generic = bench_runner.own_time_us(result, "generic", "cpu")
    ok = median(fast) <= bench_runner.TARGET_US and result.identical
    why = "trajectories bit-identical" if result.identical else f"trajectories DIFFER: {result.mismatch}"
    return Row("8", LABEL, minmed(fast, "µs thread CPU"),
               comparison=f"generic loop (the runner before) − FMU calls: {minmed(generic, 'µs')}",
               ratio=ratio(median(generic), median(fast)), target=f"≤ {bench_runner.TARGET_US:g} µs",
               met=met(ok, why))
