"""The table of ``pathfmu bench``: its rows, how a measured figure is written, its header
(machine, load, commit, date) and the markdown it is written as (docs/performance.md)."""

from __future__ import annotations

import datetime
import math
import os
import statistics
import subprocess
from dataclasses import dataclass
from typing import Sequence

from pathfmu import paths
from pathfmu.bench_runner import cpu_model

COLUMNS = ("row", "figure", "measured (min / median, n)", "comparison measured in the same run",
           "ratio", "issue target", "met?")
"""Column headings of the table."""
NONE = "—"
"""A cell with nothing to say (no comparison, no target)."""
FAILED = "FAILED"
"""First word of a cell whose measurement failed (followed by the reason)."""


@dataclass
class Row:
    """One line of the table; ``key`` is the row group and letter (e.g. ``"1a"``)."""

    key: str
    figure: str
    measured: str
    comparison: str = NONE
    ratio: str = NONE
    target: str = NONE
    met: str = NONE


def failed_row(key: str, figure: str, exc: BaseException) -> Row:
    """The row of a measurement that raised ``exc``: says so, with the reason, in every cell
    that would have held a figure."""
    reason = f"{FAILED}: {type(exc).__name__}: {' '.join(str(exc).split())}"[:300]
    return Row(key, figure, reason, met="no (not measured)")


def minmed(values: Sequence[float], unit: str, scale: float = 1.0, digits: int = 1) -> str:
    """``"min / median unit (n=N)"`` of ``values`` times ``scale``."""
    v = [x * scale for x in values]
    return f"{min(v):.{digits}f} / {statistics.median(v):.{digits}f} {unit} (n={len(v)})"


def median(values: Sequence[float]) -> float:
    """The median (what a row's "met?" and ratio are decided on)."""
    return float(statistics.median(values))


def ratio(a: float, b: float, digits: int = 1) -> str:
    """``a / b`` as ``"12.3×"``, or :data:`NONE` when it is not a finite positive number."""
    if b <= 0 or not math.isfinite(a / b) or a <= 0:
        return NONE
    return f"{a / b:.{digits}f}×"


def met(ok: bool, why: str = "") -> str:
    """``"yes"``/``"no"``, with ``why`` in parentheses."""
    return ("yes" if ok else "no") + (f" ({why})" if why else "")


def git_commit() -> str:
    """Short commit of the checkout, ``+dirty`` when the work tree has changes; ``unknown``
    outside a checkout or without git."""
    if paths.REPO_ROOT is None:
        return "unknown (no checkout)"
    try:
        head = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=paths.REPO_ROOT,
                              capture_output=True, text=True, check=True, timeout=30).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=paths.REPO_ROOT,
                               capture_output=True, text=True, check=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown (git failed)"
    return head + ("+dirty" if dirty else "")


def load_average() -> str:
    """The 1, 5 and 15 minute load averages."""
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


@dataclass
class Header:
    """What the table's header states about the run."""

    command: str
    cpu: str
    load_start: str
    load_end: str = ""
    commit: str = ""
    date: str = ""

    @classmethod
    def start(cls, command: str) -> "Header":
        """The header at the start of a run (load, commit and date now)."""
        now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        return cls(command=command, cpu=cpu_model(), load_start=load_average(), commit=git_commit(), date=now)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def markdown(header: Header, rows: Sequence[Row]) -> str:
    """The whole table as markdown: header lines, then one table row per :class:`Row`."""
    lines = [
        "# pathfmu bench",
        "",
        f"- command: `{header.command}`",
        f"- CPU: {header.cpu}",
        f"- load average (1, 5, 15 min): {header.load_start} at start, {header.load_end} at end",
        f"- git commit: {header.commit}",
        f"- date: {header.date}",
        "- times: min / median over n alternating repetitions; \"met?\" and ratios use the medians "
        "(docs/performance.md says how each row is measured)",
        "",
        "| " + " | ".join(COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    for r in rows:
        cells = (r.key, r.figure, r.measured, r.comparison, r.ratio, r.target, r.met)
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"
