"""`pathfmu bench` (pathfmu.bench): on the packaged FMUs, a quick run of its cheap rows writes the
markdown table with the expected rows and columns, every measured cell a finite number (positive
where it is a time or a size) or an explicit failure; a row whose binary is missing is a row
saying so, not a crash; bad options are one-line usage errors. No timing is asserted."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from pathfmu.bench import binaries
from pathfmu.bench.table import COLUMNS, FAILED, NONE

REPO = Path(__file__).resolve().parents[2]
PATHFMU = Path(sys.executable).with_name("pathfmu")
CHEAP = {"2": ("2a", "2b"), "3": ("3a", "3b", "3c", "3d", "3e", "3f"), "8": ("8",)}
"""Rows measured here (`--quick`: a few seconds each) and the table rows each gives."""
DIFFERENCES = {"8"}
"""Rows whose figures are differences of two timings (loop − FMU calls): finite, of either sign."""
FIGURE = re.compile(r"^(-?\d+(?:\.\d+)?)(?: / (-?\d+(?:\.\d+)?))? (\S+)")
"""A figure: ``value unit`` or ``min / median unit``."""


def _bench(*args: str, env: dict[str, str] | None = None, timeout: int = 300) -> subprocess.CompletedProcess[str]:
    assert PATHFMU.is_file(), f"the pathfmu console script is missing beside {sys.executable} (scripts/setup.sh)"
    return subprocess.run([str(PATHFMU), "bench", *args], capture_output=True, text=True, timeout=timeout,
                          env=env, cwd=REPO)


def _table(text: str) -> dict[str, list[str]]:
    """Table rows of the markdown by their key; also checks the heading row."""
    lines = [line for line in text.splitlines() if line.startswith("|")]
    assert [c.strip() for c in lines[0].strip("|").split("|")] == list(COLUMNS)
    rows = {}
    for line in lines[2:]:
        cells = [c.strip() for c in line.strip("|").split(" | ")]
        assert len(cells) == len(COLUMNS), line
        rows[cells[0]] = cells
    return rows


def _numbers(cell: str) -> list[float]:
    """The figures of a measured or comparison cell (after an optional ``label: ``)."""
    text = cell.split(": ", 1)[1] if ": " in cell and not FIGURE.match(cell) else cell
    m = FIGURE.match(text)
    assert m, f"no figure in {cell!r}"
    return [float(g) for g in m.groups()[:2] if g is not None]


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory, plant_fmu: Path, controller_fmu: Path) -> tuple[subprocess.CompletedProcess[str], Path]:
    out = tmp_path_factory.mktemp("bench") / "bench.md"
    proc = _bench("--quick", "--only", ",".join(CHEAP), "--no-build", "--out", str(out))
    return proc, out


def test_quick_run_writes_the_expected_rows_and_columns(quick: tuple[subprocess.CompletedProcess[str], Path]) -> None:
    proc, out = quick
    assert proc.returncode == 0, proc.stdout + proc.stderr
    text = out.read_text(encoding="utf-8")
    assert text in proc.stdout  # the printed table is the written one
    for line in ("- CPU: ", "- load average (1, 5, 15 min): ", "- git commit: ", "- date: ",
                 "- command: `pathfmu bench --quick --only 2,3,8 --no-build`"):
        assert line in text, line
    rows = _table(text)
    assert set(rows) == {k for keys in CHEAP.values() for k in keys}


def test_every_measured_cell_is_a_finite_figure_or_a_failure(quick: tuple[subprocess.CompletedProcess[str], Path]) -> None:
    _, out = quick
    for key, (_, figure, measured, comparison, ratio, target, met) in _table(out.read_text(encoding="utf-8")).items():
        assert figure, key
        for cell in (measured, comparison):
            if cell.startswith(FAILED) or cell.startswith(NONE):
                continue
            for x in _numbers(cell):
                assert math.isfinite(x), (key, cell)
                assert x > 0 or key in DIFFERENCES, (key, cell)
        assert measured.startswith(FAILED) or (measured.endswith(")") and "(n=" in measured), (key, measured)
        if ratio != NONE:
            assert float(ratio.split("×")[0]) > 0, (key, ratio)
        if target != NONE:
            assert met.startswith(("yes", "no")), (key, met)


def test_reuse_rows_report_the_flag(quick: tuple[subprocess.CompletedProcess[str], Path]) -> None:
    _, out = quick
    rows = _table(out.read_text(encoding="utf-8"))
    for key in ("2a", "2b"):
        assert "synth_reused = 1 in 2/2" in rows[key][6], rows[key]


def test_a_missing_binary_is_a_failed_row_not_a_crash(tmp_path: Path, plant_fmu: Path) -> None:
    env = dict(os.environ, CARGO_TARGET_DIR=str(tmp_path / "no-target"))
    out = tmp_path / "bench.md"
    proc = _bench("--quick", "--only", "4", "--no-build", "--out", str(out), env=env)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr
    rows = _table(out.read_text(encoding="utf-8"))
    # step_cost measures rows 4 and 5 together; --only 4 reports row 4's variants
    assert set(rows) == {"4a", "4b", "4c"}
    for cells in rows.values():
        assert cells[2].startswith(f"{FAILED}: ToolError: ") and "step_cost does not exist" in cells[2], cells


@pytest.mark.parametrize("args, says", [
    (("--only", "9"), "--only takes row numbers 1-8"),
    (("--only", "1,x"), "--only takes row numbers 1-8"),
    (("--batch-runs", "0"), "--batch-runs must be at least 1"),
    (("--quick", "--only"), "expected one argument"),
])
def test_bad_options_are_one_line_usage_errors(args: tuple[str, ...], says: str, tmp_path: Path) -> None:
    proc = _bench(*args, "--out", str(tmp_path / "b.md"))
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr
    assert says in proc.stderr
    assert not (tmp_path / "b.md").exists()


def test_size_budgets_are_the_ones_xtask_enforces() -> None:
    source = (REPO / "xtask" / "src" / "main.rs").read_text(encoding="utf-8")
    found = {m["id"]: (int(m["bin"].replace("_", "")), int(m["fmu"].replace("_", "")))
             for m in re.finditer(r'id: "(?P<id>\w+)".*?binary: (?P<bin>[\d_]+),\s*fmu: (?P<fmu>[\d_]+)', source, re.S)}
    assert found == binaries.BUDGETS
