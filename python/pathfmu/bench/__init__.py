"""``pathfmu bench``: every speed figure of issue 12 measured in one run and written as one
table (docs/performance.md). One module per row group:

====  ==========================================  =========================================
row   figure                                      module
====  ==========================================  =========================================
1     LMI synthesis through the FMU vs cvxpy      :mod:`pathfmu.bench.synthesis`
2     reuse of a synthesis (2nd instance, reset)  :mod:`pathfmu.bench.synthesis`
3     binary and archive sizes, unzip time        :mod:`pathfmu.bench.binaries`
4, 5  plant and controller step                   :mod:`pathfmu.bench.steps`
6, 7  whole run and batch via the Rust master     :mod:`pathfmu.bench.master`
8     the fmpy runner's own time per step         :mod:`pathfmu.bench.runner`
====  ==========================================  =========================================

:mod:`pathfmu.bench.table` holds the table, :mod:`pathfmu.bench.settings` the repetitions.
A row group that fails gives rows saying so (the reason in the measured cell); the others run.
"""

from __future__ import annotations

import sys
from typing import Callable, Sequence

from pathfmu.bench import binaries, master, runner, steps, synthesis
from pathfmu.bench.settings import Settings
from pathfmu.bench.table import Header, Row, failed_row, load_average

ROWS = tuple(range(1, 9))
"""The row groups, as ``--only`` takes them."""
NAMES = {1: "LMI synthesis", 2: "synthesis reuse", 3: "binary size and unzip", 4: "plant step",
         5: "controller step", 6: "whole run (Rust master)", 7: "batch (Rust master)",
         8: "fmpy runner overhead"}
"""What each row group measures (progress lines, failure rows)."""


def run(only: Sequence[int], s: Settings, command: str,
        log: Callable[[str], None] = lambda m: print(m, file=sys.stderr, flush=True)) -> tuple[Header, list[Row]]:
    """Measure the row groups ``only`` (in row order) and return the header and the rows."""
    header = Header.start(command)
    wanted = sorted(set(only))
    rows: list[Row] = []
    single_run_s = None
    groups: dict[int, Callable[[], list[Row]]] = {
        1: lambda: synthesis.synthesis_rows(s),
        2: lambda: synthesis.reuse_rows(s),
        3: lambda: binaries.binary_rows(s),
        8: lambda: [runner.runner_row(s)],
    }
    step_rows: list[Row] | None = None
    for g in wanted:
        log(f"bench: row {g}, {NAMES[g]} ...")
        try:
            if g in groups:
                rows += groups[g]()
            elif g in (4, 5):
                # one step_cost run measures both groups
                if step_rows is None:
                    step_rows = steps.step_rows(s)
                rows += [r for r in step_rows if r.key.startswith(str(g))]
            elif g == 6:
                got, single_run_s = master.whole_run_rows(s)
                rows += got
            elif g == 7:
                rows.append(master.batch_row(s, single_run_s))
        except Exception as exc:  # noqa: BLE001 - a row group that fails is a row saying so
            rows.append(failed_row(str(g), NAMES[g], exc))
    header.load_end = load_average()
    return header, rows
