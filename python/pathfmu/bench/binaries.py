"""Row 3 of ``pathfmu bench``: the size of each packaged FMU and of its binary against the size
budgets that ``cargo xtask fmu`` enforces, and the time to extract (inflate) each ``.fmu`` as
every importer does before loading it (``fmpy.extract``)."""

from __future__ import annotations

import shutil
import time
import zipfile

from fmpy import extract

from pathfmu import fmu as pf
from pathfmu.bench.settings import Settings
from pathfmu.bench.table import NONE, Row, failed_row, minmed

BUDGETS = {
    pf.CONTROLLER_NAME: (4_000_000, 1_500_000),
    pf.PLANT_NAME: (1_000_000, 500_000),
}
"""(binary, archive) budgets in bytes, as ``xtask/src/main.rs`` (``FMUS``, ``Budget``) declares
them (tests/python/test_bench.py checks that the two agree)."""
BINARY = "binaries/linux64/{}.so"
"""The binary's path inside the archive."""


def _mb(n: int) -> str:
    return f"{n / 1e6:.3f} MB"


def _size_row(key: str, label: str, size: int, budget: int) -> Row:
    return Row(key, label, f"{_mb(size)} (n=1)", comparison=f"xtask budget: {_mb(budget)}",
               ratio=f"{size / budget:.2f}× of budget", target=f"≤ {budget / 1e6:g} MB",
               met="yes" if size <= budget else "no")


def size_rows(s: Settings) -> list[Row]:
    """The binary (inside the archive, uncompressed) and the archive of each FMU."""
    rows = []
    for name, (bin_key, fmu_key) in ((pf.CONTROLLER_NAME, ("3a", "3b")), (pf.PLANT_NAME, ("3c", "3d"))):
        bin_budget, fmu_budget = BUDGETS[name]
        try:
            path = pf.require_fmu(name, s.fmu_dir)
            with zipfile.ZipFile(path) as zf:
                so = zf.getinfo(BINARY.format(name)).file_size
            rows.append(_size_row(bin_key, f"size of {name}.so", so, bin_budget))
            rows.append(_size_row(fmu_key, f"size of {name}.fmu", path.stat().st_size, fmu_budget))
        except Exception as exc:  # noqa: BLE001 - a missing FMU is a row saying so
            rows.append(failed_row(bin_key, f"size of {name}.so", exc))
            rows.append(failed_row(fmu_key, f"size of {name}.fmu", exc))
    return rows


def unzip_rows(s: Settings) -> list[Row]:
    """``fmpy.extract`` wall seconds of each .fmu (alternating), the extracted files removed
    after each."""
    names = (pf.CONTROLLER_NAME, pf.PLANT_NAME)
    keys = {pf.CONTROLLER_NAME: "3e", pf.PLANT_NAME: "3f"}
    paths = {n: pf.require_fmu(n, s.fmu_dir) for n in names}
    times: dict[str, list[float]] = {n: [] for n in names}
    for r in range(s.unzip_rounds):
        for n in (names if r % 2 == 0 else names[::-1]):
            t0 = time.perf_counter()
            d = extract(str(paths[n]))
            times[n].append(time.perf_counter() - t0)
            shutil.rmtree(d, ignore_errors=True)
    return [Row(keys[n], f"unzip (inflate) {n}.fmu with fmpy.extract", minmed(times[n], "ms", 1e3, digits=2),
                comparison=NONE) for n in names]


def binary_rows(s: Settings) -> list[Row]:
    """Row 3 whole: sizes, then extraction times (a failure of the latter is its own rows)."""
    rows = size_rows(s)
    try:
        rows += unzip_rows(s)
    except Exception as exc:  # noqa: BLE001
        rows += [failed_row(k, f"unzip (inflate) {n}.fmu with fmpy.extract", exc)
                 for k, n in (("3e", pf.CONTROLLER_NAME), ("3f", pf.PLANT_NAME))]
    return rows
