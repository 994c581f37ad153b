"""The leaderboard's pivot (scenario × variant, max |e_y| / RMS e_y) and its place in the README.

:func:`pivot_markdown` formats the table the README's "Tracking benchmark" section shows: one row
per scenario, one column per variant (:data:`PIVOT_ORDER` first, then any other in the order
given), each cell ``max / RMS`` of the geometric lateral error [m] (3 and 4 decimals), with
``(corridor)`` when the run left its corridor, ``(stopped)`` when it ended early, ``error`` when
it could not be made and ``—`` when it was not run; above the table a caption line naming the
commit and whether the tree had uncommitted changes. :func:`replace_block` puts such a block
between the marker lines :data:`BEGIN` and :data:`END` of a text, and :func:`write_readme` does
that to a file in one rename (never a partial file). ``pathfmu leaderboard`` writes it
(:mod:`pathfmu.commands.leaderboard`).
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Any, Mapping, Sequence

from pathfmu.errors import UsageError

BEGIN = "<!-- leaderboard:begin -->"
"""Marker line before the written block (the whole line, surrounding blanks ignored)."""
END = "<!-- leaderboard:end -->"
"""Marker line after the written block."""
PIVOT_ORDER: tuple[str, ...] = ("aware", "aware-c2", "lqr-fair", "mpc", "paper", "paper-c2", "lqr", "stanley")
"""Column order of the pivot: the actuator-aware designs and the default first (as the README
has always shown them), the paper's design and the plain baselines after."""


def _number(value: Any) -> float:
    """A float from a Row field or a CSV cell ('' and None are NaN)."""
    if value is None or value == "":
        return math.nan
    return float(value)


def cell(row: Mapping[str, Any]) -> str:
    """The pivot cell of one leaderboard row (a :meth:`pathfmu.leaderboard.Row.cells` dict or a
    CSV row of strings)."""
    status = str(row.get("status", ""))
    if status == "error":
        return "error"
    max_ey, rms_ey = _number(row.get("max_ey")), _number(row.get("rms_ey"))
    text = (f"{max_ey:.3f}" if math.isfinite(max_ey) else "—") + " / " + \
        (f"{rms_ey:.4f}" if math.isfinite(rms_ey) else "—")
    if status == "corridor":
        text += " (corridor)"
    elif status == "stopped":
        text += " (stopped)"
    return text


def column_order(variants: Sequence[str]) -> list[str]:
    """The variants present, :data:`PIVOT_ORDER` first, then the others as given."""
    present = list(dict.fromkeys(variants))
    return [v for v in PIVOT_ORDER if v in present] + [v for v in present if v not in PIVOT_ORDER]


def caption(commit: str) -> str:
    """The line above the table: what it is and where it was measured (``commit`` as
    :func:`pathfmu.leaderboard.git_commit` gives it: short hash, ``+dirty`` for a changed tree)."""
    if commit.endswith("+dirty"):
        where = f"commit {commit[:-len('+dirty')]} with uncommitted changes"
    elif commit == "unknown":
        where = "an unknown commit (not a git checkout)"
    else:
        where = f"commit {commit} (clean tree)"
    return f"max |e_y| / RMS e_y [m], written by `pathfmu leaderboard` at {where}:"


def pivot_markdown(rows: Sequence[Mapping[str, Any]], commit: str) -> str:
    """Caption, blank line and the pivot table (rows: scenario order of first appearance)."""
    scenarios = list(dict.fromkeys(str(r["scenario"]) for r in rows))
    variants = column_order([str(r["variant"]) for r in rows])
    by_key = {(str(r["scenario"]), str(r["variant"])): r for r in rows}
    lines = [caption(commit), "", "| scenario | " + " | ".join(variants) + " |", "|---" * (len(variants) + 1) + "|"]
    for s in scenarios:
        cells = [cell(by_key[s, v]) if (s, v) in by_key else "—" for v in variants]
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _marker_lines(lines: list[str], marker: str) -> list[int]:
    return [i for i, line in enumerate(lines) if line.strip() == marker]


def replace_block(text: str, block: str, where: str = "the text") -> str:
    """``text`` with everything between the lines :data:`BEGIN` and :data:`END` replaced by
    ``block`` (the marker lines kept); :class:`~pathfmu.errors.UsageError` naming ``where`` and
    the markers unless each marker is there exactly once, BEGIN first."""
    lines = text.splitlines(keepends=True)
    begin, end = _marker_lines(lines, BEGIN), _marker_lines(lines, END)
    if len(begin) != 1 or len(end) != 1 or begin[0] > end[0]:
        found = f"found {len(begin)} begin and {len(end)} end marker line(s)"
        raise UsageError(f"{where} must hold the line {BEGIN} and, after it, the line {END}, once each "
                         f"({found}); the leaderboard table is written between them")
    body = block if block.endswith("\n") else block + "\n"
    return "".join(lines[:begin[0] + 1]) + body + "".join(lines[end[0]:])


def _read(path: Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"cannot read {path}: {exc.strerror or exc}") from None


def check_readme(path: Path) -> None:
    """Refuse (:class:`~pathfmu.errors.UsageError`) a README that cannot be read or lacks the markers."""
    replace_block(_read(path), "", str(path))


def write_readme(path: Path, block: str) -> None:
    """Put ``block`` between the markers of the file ``path``: the new text is written to a
    temporary file beside it and renamed over it (the file keeps its permissions), so a failure
    leaves the old file as it was."""
    path = Path(path)
    new = replace_block(_read(path), block, str(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(new)
        os.chmod(tmp, path.stat().st_mode & 0o7777)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
