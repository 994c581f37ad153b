"""Rows 1 and 2 of ``pathfmu bench``: PathController's LMI synthesis through the release FMU
(calculated parameter ``synthesis_time``) against cvxpy + Clarabel on the same LMIs
(:mod:`pathfmu.lmi_cvxpy`, what ``pathfmu lmi-crosscheck --bench`` times), and the reuse of a
verified synthesis by a second instance and after ``fmi2Reset`` (``synthesis_reused``).

Every instance of one round shares one extraction, so they run in one loaded library (the
process-wide store of verified syntheses, ``control/src/design/reuse.rs``, lives there). Row 1
switches the reuse off (``reuse_synthesis = false``) so that every instance solves."""

from __future__ import annotations

import json
import shutil
import time
from dataclasses import dataclass
from typing import Any

from fmpy import extract

from pathfmu import fmu as pf
from pathfmu import lmi_cvxpy
from pathfmu.bench.settings import Settings
from pathfmu.bench.table import FAILED, NONE, Row, failed_row, median, met, minmed, ratio

PAPER_TARGET_S = 0.020
"""Issue 12: the paper's design synthesised in ≤ 20 ms."""
DEFAULT_TARGET_S = 0.030
"""Issue 12: the default (actuator-aware) design in ≤ 30 ms."""
CVXPY_FACTOR = 20.0
"""Issue 12: the synthesis ≥ 20× faster than cvxpy + Clarabel on the same LMIs."""


@dataclass(frozen=True)
class Variant:
    """One synthesis measured through the FMU: its row, label and start values."""

    key: str
    label: str
    start: dict[str, Any]
    cvxpy_controller: int | None
    """The cvxpy design it is compared with (None: no cvxpy formulation of these LMIs)."""


VARIANTS = (
    Variant("1a", "synthesis, paper design, controller 1, lmi_solver 1 (clarabel)",
            dict(controller=1, lateral_design=1, lmi_solver=1), 1),
    Variant("1b", "synthesis, paper design, controller 1, lmi_solver 2 (native)",
            dict(controller=1, lateral_design=1, lmi_solver=2), 1),
    Variant("1c", "synthesis, paper design, controller 2, lmi_solver 1 (clarabel)",
            dict(controller=2, lateral_design=1, lmi_solver=1), 2),
    Variant("1d", "synthesis, paper design, controller 2, lmi_solver 2 (native)",
            dict(controller=2, lateral_design=1, lmi_solver=2), 2),
    Variant("1e", "synthesis, default design (lateral_design 2), controller 1",
            dict(controller=1, lateral_design=2), None),
)


def initialize(info: pf.FmuInfo, unzipdir: str, start: dict[str, Any]) -> tuple[pf.Slave, float]:
    """A PathController instance in the library extracted at ``unzipdir``, initialised with
    ``start``; returns it (open: the caller closes it) and the wall seconds of
    ``fmi2ExitInitializationMode`` (where the synthesis runs)."""
    slave = pf.Slave(info, unzipdir=unzipdir)
    try:
        slave.enter_initialization(start, 0.0, None)
        t0 = time.perf_counter()
        slave.exit_initialization()
        return slave, time.perf_counter() - t0
    except BaseException:
        slave.close()
        raise


def synthesis_values(slave: pf.Slave) -> tuple[float, bool]:
    """``synthesis_time`` [s] and ``synthesis_reused`` of an initialised instance."""
    got = slave.get(["synthesis_time", "synthesis_reused"])
    return float(got["synthesis_time"]), bool(got["synthesis_reused"])


def _fmu_time(info: pf.FmuInfo, unzipdir: str, variant: Variant) -> float:
    slave, _ = initialize(info, unzipdir, variant.start | {"reuse_synthesis": False})
    with slave:
        seconds, reused = synthesis_values(slave)
    if reused:
        raise RuntimeError(f"{variant.key}: synthesis_reused = 1 with reuse_synthesis = false")
    return seconds


def _cvxpy_time(controller: int) -> float:
    """cvxpy + Clarabel, steps 1 and 2, build and solve [s] (as ``lmi-crosscheck --bench``)."""
    r = lmi_cvxpy.solve(lmi_cvxpy.load_params(json.dumps({"controller": controller})), step2=True)
    if r["status"] not in ("optimal", "optimal_inaccurate"):
        raise RuntimeError(f"cvxpy status {r['status']}")
    return r["total_time_s"]


def synthesis_rows(s: Settings) -> list[Row]:
    """Row 1: each :data:`VARIANTS` entry and cvxpy on controllers 1 and 2, alternating."""
    info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, s.fmu_dir))
    try:
        import cvxpy  # noqa: F401
        cvxpy_error = None
    except ImportError as exc:
        cvxpy_error = exc
    tasks: list[tuple[str, Any]] = [(v.key, v) for v in VARIANTS]
    if cvxpy_error is None:
        tasks += [(f"cvxpy{c}", c) for c in (1, 2)]
    times: dict[str, list[float]] = {k: [] for k, _ in tasks}
    errors: dict[str, BaseException] = {}
    unzipdir = extract(str(info.path))
    try:
        for r in range(s.synthesis_rounds):
            for key, what in (tasks if r % 2 == 0 else tasks[::-1]):
                if key in errors:
                    continue
                try:
                    times[key].append(_cvxpy_time(what) if key.startswith("cvxpy") else _fmu_time(info, unzipdir, what))
                except Exception as exc:  # noqa: BLE001 - a failed variant is a row saying so
                    errors[key] = exc
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    rows = []
    for v in VARIANTS:
        if v.key in errors:
            rows.append(failed_row(v.key, v.label, errors[v.key]))
            continue
        t = times[v.key]
        target_s = PAPER_TARGET_S if v.cvxpy_controller else DEFAULT_TARGET_S
        fast = median(t) <= target_s
        slow = "" if fast else f"median {1e3 * median(t):.1f} ms > {1e3 * target_s:g} ms"
        row = Row(v.key, v.label, minmed(t, "ms", 1e3), target=f"≤ {1e3 * target_s:g} ms",
                  met=met(fast, slow))
        if v.cvxpy_controller is not None:
            row.target += f"; ≥ {CVXPY_FACTOR:g}× faster than cvxpy"
            ck = f"cvxpy{v.cvxpy_controller}"
            if cvxpy_error is not None or ck in errors:
                row.comparison = (f"{FAILED}: cvxpy is not installed ({cvxpy_error})" if cvxpy_error is not None
                                  else f"{FAILED}: cvxpy: {errors[ck]}")
                row.met = met(fast, "; ".join(filter(None, (slow, "cvxpy not measured"))))
            else:
                c = times[ck]
                row.comparison = f"cvxpy + Clarabel, same LMIs, steps 1+2: {minmed(c, 'ms', 1e3)}"
                row.ratio = ratio(median(c), median(t))
                factor = median(c) / median(t)
                behind = "" if factor >= CVXPY_FACTOR else f"{factor:.1f}× < {CVXPY_FACTOR:g}×"
                row.met = met(fast and not behind, "; ".join(filter(None, (slow, behind))))
        else:
            row.comparison = f"{NONE} (no cvxpy formulation of the actuator-aware LMIs)"
        rows.append(row)
    return rows


REUSE_DESIGN = dict(controller=1)
"""Row 2's design: PathController's default (controller 1, lateral_design 2, reuse on)."""


def reuse_rows(s: Settings) -> list[Row]:
    """Row 2: per round, a fresh extraction; instance A solves, instance B (same library, same
    design) and A after ``fmi2Reset`` + re-initialisation should reuse A's synthesis. Timed:
    ``fmi2ExitInitializationMode`` wall seconds of each."""
    info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, s.fmu_dir))
    fresh, second, again = [], [], []
    reused_second, reused_again, reported = [], [], []
    for _ in range(s.reuse_rounds):
        unzipdir = extract(str(info.path))
        try:
            a, t_fresh = initialize(info, unzipdir, REUSE_DESIGN)
            with a:
                syn_a, reused_a = synthesis_values(a)
                if reused_a:
                    raise RuntimeError("the first instance of a freshly loaded library reports synthesis_reused = 1")
                b, t_second = initialize(info, unzipdir, REUSE_DESIGN)
                with b:
                    syn_b, reused_b = synthesis_values(b)
                a.raw.reset()
                a.enter_initialization(REUSE_DESIGN, 0.0, None)
                t0 = time.perf_counter()
                a.exit_initialization()
                t_again = time.perf_counter() - t0
                _, reused_r = synthesis_values(a)
        finally:
            shutil.rmtree(unzipdir, ignore_errors=True)
        fresh.append(t_fresh)
        second.append(t_second)
        again.append(t_again)
        reused_second.append(reused_b)
        reused_again.append(reused_r)
        reported.append((syn_a, syn_b))
    n = len(fresh)
    same = all(a == b for a, b in reported)
    cmp = f"fresh instance (synthesis solved): {minmed(fresh, 'ms', 1e3)}"
    rows = []
    for key, label, t, flags in (
        ("2a", "reuse: 2nd instance, same design (default, controller 1), fmi2ExitInitializationMode", second, reused_second),
        ("2b", "reuse: fmi2Reset + re-initialisation, same design, fmi2ExitInitializationMode", again, reused_again),
    ):
        k = sum(flags)
        why = f"synth_reused = 1 in {k}/{n}"
        if key == "2a":
            why += ("; its synthesis_time = the fresh one's, as documented" if same
                    else "; its synthesis_time differs from the fresh one's")
        rows.append(Row(key, label, minmed(t, "ms", 1e3, digits=2), comparison=cmp,
                        ratio=ratio(median(fresh), median(t)), target="synth_reused = 1",
                        met=met(k == n, why)))
    return rows
