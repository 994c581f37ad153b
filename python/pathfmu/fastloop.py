"""The coupling loop of :func:`pathfmu.cosim.run_coupled` for real FMUs, through bare ctypes calls.

It makes the same FMI calls as the generic loop of :mod:`pathfmu.cosim`, in the same order and
with the same arguments, so the trajectories are bit-identical (``tests/python/test_fast_loop.py``
compares the two on both FMUs, both couplings, an FMU error and the path-end stop), but the
Python work per communication step is cut down to the calls themselves:

- every channel's value references sit in preallocated C arrays: one ``fmi2SetReal``, one
  ``fmi2DoStep`` and one ``fmi2GetReal`` per FMU and step (plus ``fmi2GetBoolean`` of
  ``path_end`` when the run stops at the path's end);
- the FMUs write their outputs straight into a preallocated float64 record with one row per
  communication point and read their inputs straight from it: no per-step lists, dicts or
  conversions. The row layout is::

      time | plant outputs | [X Y psi vx vy r] | mu grade | [delta_cmd Fx_cmd] | controller outputs

  The bracketed copies exist only when the coupled variables are not already a contiguous run
  of the recorded outputs in the coupling order (with pathfmu's FMUs they are: the plant's
  first six Real outputs are X … r, the controller's first two delta_cmd, Fx_cmd); the plant's
  ``fmi2GetReal`` then asks for those value references a second time. The controller reads its
  six inputs from the row the plant wrote; the plant reads ``mu, grade, delta_cmd, Fx_cmd``
  (the generic loop's order) from four adjacent cells. The road inputs and the time column are
  computed for all steps before the loop (the same ``t0 + k·h`` and schedule lookups);
- the status of every call is checked inline; a status above ``fmi2Warning`` raises fmpy's
  ``FMICallException`` with fmpy's message, so errors read exactly as in the generic loop;
- the finiteness check of the plant outputs is one ``sum`` over the row (a sum of finite
  numbers is finite unless it overflows; only then are the values checked one by one).

:class:`Channels` holds that set-up; ``pathfmu bench-runner`` (:mod:`pathfmu.bench_runner`)
uses it to time the FMU calls alone.
"""

from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from fmpy.fmi1 import FMICallException

from pathfmu.cosim import (
    CONTROLLER_TO_PLANT,
    PLANT_TO_CONTROLLER,
    ROAD_INPUTS,
    CoSimError,
    CoSimResult,
    ProgressFn,
    ctrl_column_name,
)
from pathfmu.fmu import CApi, Slave
from pathfmu.scenario import Scenario, schedule_value


def _run_start(names: Sequence[str], wanted: Sequence[str]) -> int | None:
    """Index where ``wanted`` occurs in ``names`` as a contiguous run, in order (None if not)."""
    m = len(wanted)
    for i in range(len(names) - m + 1):
        if tuple(names[i:i + m]) == tuple(wanted):
            return i
    return None


def _vr_array(vrs: Sequence[int]) -> Any:
    return (ctypes.c_uint * len(vrs))(*vrs)


@dataclass
class Channels:
    """Record, value-reference arrays and ctypes entry points of one coupled run."""

    plant: CApi
    controller: CApi
    rec: np.ndarray
    """float64 record, ``n + 1`` rows (the last one receives the outputs after the last step)."""
    stride: int
    """Bytes per record row."""
    base: int
    """Address of ``rec[0, 0]``."""
    y_off: int
    """Byte offset in a row of the six plant outputs the controller reads."""
    road_off: int
    """Byte offset of ``mu, grade, delta_cmd, Fx_cmd`` (the plant's inputs)."""
    p_out_off: int
    """Byte offset where the plant's ``fmi2GetReal`` writes (column 1)."""
    c_out_off: int
    """Byte offset where the controller's ``fmi2GetReal`` writes."""
    p_in: int
    """Address of the plant's input value references (mu, grade, delta_cmd, Fx_cmd)."""
    c_in: int
    """Address of the controller's input value references (X, Y, psi, vx, vy, r)."""
    p_out: int
    """Address of the value references of the plant's ``fmi2GetReal``."""
    c_out: int
    """Address of the value references of the controller's ``fmi2GetReal``."""
    n_p_in: int
    """Number of plant inputs set per step (4)."""
    n_c_in: int
    """Number of controller inputs set per step (6)."""
    n_p_out: int
    """Number of values the plant's ``fmi2GetReal`` returns (recorded outputs, plus copies)."""
    n_c_out: int
    """Number of values the controller's ``fmi2GetReal`` returns (copies, plus recorded outputs)."""
    visible: list[int]
    """Record columns of ``time``, the plant outputs and the controller outputs, in that order."""
    plant_cols: slice
    """Record columns of the recorded plant outputs."""
    keep: tuple[Any, ...] = ()
    """The value-reference arrays the addresses point into."""


def prepare(plant: Slave, controller: Slave, scenario: Scenario, plant_outputs: Sequence[str],
            controller_outputs: Sequence[str], t0: float) -> Channels:
    """Lay out the record for ``scenario.n_steps`` steps and bind both instances' entry points.

    Fills the time column (t_k = t0 + k·h) and the road columns (the scenario's ``mu`` and
    ``grade`` schedules at t_k) of every step row.
    """
    n, h = scenario.n_steps, scenario.step
    p_out = list(plant.value_references(plant_outputs))
    y_at = _run_start(plant_outputs, PLANT_TO_CONTROLLER)
    if y_at is None:
        y_col = 1 + len(p_out)
        p_out += plant.value_references(PLANT_TO_CONTROLLER)
    else:
        y_col = 1 + y_at
    road_col = 1 + len(p_out)
    c_out = list(controller.value_references(controller_outputs))
    dup_u = tuple(controller_outputs[:len(CONTROLLER_TO_PLANT)]) != CONTROLLER_TO_PLANT
    if dup_u:
        c_out = list(controller.value_references(CONTROLLER_TO_PLANT)) + c_out
    c_col = road_col + len(ROAD_INPUTS)
    first_ctrl = c_col + (len(CONTROLLER_TO_PLANT) if dup_u else 0)
    width = c_col + len(c_out)

    rec = np.full((n + 1, width), np.nan)
    rec[:n, 0] = t0 + np.arange(n) * h
    for j, schedule in enumerate((scenario.mu, scenario.grade)):
        rec[:n, road_col + j] = [schedule_value(schedule, t0 + k * h) for k in range(n)]
    p_in = _vr_array(plant.value_references((*ROAD_INPUTS, *CONTROLLER_TO_PLANT)))
    c_in = _vr_array(controller.value_references(PLANT_TO_CONTROLLER))
    p_out_vr, c_out_vr = _vr_array(p_out), _vr_array(c_out)
    n_plant = len(plant_outputs)
    return Channels(
        plant=plant.c_api(), controller=controller.c_api(), rec=rec, stride=8 * width,
        base=rec.ctypes.data, y_off=8 * y_col, road_off=8 * road_col, p_out_off=8,
        c_out_off=8 * c_col,
        p_in=ctypes.addressof(p_in), c_in=ctypes.addressof(c_in),
        p_out=ctypes.addressof(p_out_vr), c_out=ctypes.addressof(c_out_vr),
        n_p_in=len(p_in), n_c_in=len(c_in), n_p_out=len(p_out), n_c_out=len(c_out),
        visible=[0, *range(1, 1 + n_plant), *range(first_ctrl, first_ctrl + len(controller_outputs))],
        plant_cols=slice(1, 1 + n_plant), keep=(p_in, c_in, p_out_vr, c_out_vr),
    )


def _check(function: str, status: int) -> None:
    if status > 1:  # above fmi2Warning, as fmpy's wrappers
        raise FMICallException(function=function, status=status)


def initialize(plant: Slave, controller: Slave, ch: Channels, scenario: Scenario,
               plant_start: Mapping[str, Any], controller_start: Mapping[str, Any], t0: float) -> None:
    """The generic loop's initialization (plant first, the controller sees y(t0) in its
    initialization mode), with the outputs read into record row 0."""
    t_stop = t0 + scenario.n_steps * scenario.step
    pa, ca = ch.plant, ch.controller
    plant.enter_initialization(plant_start, t0, t_stop)
    plant.set({"mu": schedule_value(scenario.mu, t0), "grade": schedule_value(scenario.grade, t0),
               **{c: 0.0 for c in CONTROLLER_TO_PLANT}})
    plant.exit_initialization()
    _check("fmi2GetReal", pa.get_real(pa.component, ch.p_out, ch.n_p_out, ch.base + ch.p_out_off))
    controller.enter_initialization(controller_start, t0, t_stop)
    _check("fmi2SetReal", ca.set_real(ca.component, ch.c_in, ch.n_c_in, ch.base + ch.y_off))
    controller.exit_initialization()
    _check("fmi2GetReal", ca.get_real(ca.component, ch.c_out, ch.n_c_out, ch.base + ch.c_out_off))


def run_fast(
    plant: Slave,
    controller: Slave,
    scenario: Scenario,
    plant_outputs: Sequence[str],
    controller_outputs: Sequence[str],
    plant_start: Mapping[str, Any],
    controller_start: Mapping[str, Any],
    t0: float = 0.0,
    progress: ProgressFn | None = None,
    stop_on_error: bool = True,
    stop: Callable[[], bool] | None = None,
    stop_output: str | None = None,
    marks: Callable[[str], None] | None = None,
) -> CoSimResult:
    """:func:`pathfmu.cosim.run_coupled` for two :class:`~pathfmu.fmu.Slave` instances (see the
    module docstring); same arguments and result."""
    h = scenario.step
    n = scenario.n_steps
    gauss_seidel = scenario.coupling == "gauss-seidel"
    plant_outputs = tuple(plant_outputs)
    controller_outputs = tuple(controller_outputs)
    ctrl_cols = [ctrl_column_name(c, plant_outputs) for c in controller_outputs]
    ch = prepare(plant, controller, scenario, plant_outputs, controller_outputs, t0)
    pa, ca = ch.plant, ch.controller
    pc, cc = pa.component, ca.component
    p_set, p_get, p_step = pa.set_real, pa.get_real, pa.do_step
    c_set, c_get, c_step = ca.set_real, ca.get_real, ca.do_step
    p_in, c_in, p_out, c_out = ch.p_in, ch.c_in, ch.p_out, ch.c_out
    n_p, n_c, n_c_in, n_p_in = ch.n_p_out, ch.n_c_out, ch.n_c_in, ch.n_p_in
    base, stride = ch.base, ch.stride
    y_off, road_off, p_out_off, c_out_off = ch.y_off, ch.road_off, ch.p_out_off, ch.c_out_off
    c_out_next = stride + c_out_off if not gauss_seidel else c_out_off
    width = stride // 8
    flat = memoryview(ch.rec.reshape(-1))
    p_first, p_last = ch.plant_cols.start, ch.plant_cols.stop
    isfinite = math.isfinite

    stop_flag = ctypes.c_int(0)
    stop_vr = None
    if stop_output is not None:
        stop_vr = _vr_array(controller.value_references([stop_output]))
    c_getb = ca.get_boolean
    stop_vr_addr = ctypes.addressof(stop_vr) if stop_vr is not None else 0
    stop_addr = ctypes.addressof(stop_flag)

    initialize(plant, controller, ch, scenario, plant_start, controller_start, t0)

    error: str | None = None
    stopped = False
    k = 0
    if marks is not None:
        marks("loop_start")
    for k in range(n):
        t = t0 + k * h  # never accumulated
        row = base + k * stride
        try:
            if gauss_seidel:
                if (st := c_set(cc, c_in, n_c_in, row + y_off)) > 1:
                    _check("fmi2SetReal", st)
                if (st := c_step(cc, t, h, 1)) > 1:
                    _check("fmi2DoStep", st)
                if (st := c_get(cc, c_out, n_c, row + c_out_off)) > 1:
                    _check("fmi2GetReal", st)
                if (st := p_set(pc, p_in, n_p_in, row + road_off)) > 1:
                    _check("fmi2SetReal", st)
                if (st := p_step(pc, t, h, 1)) > 1:
                    _check("fmi2DoStep", st)
            else:
                if (st := p_set(pc, p_in, n_p_in, row + road_off)) > 1:
                    _check("fmi2SetReal", st)
                if (st := c_set(cc, c_in, n_c_in, row + y_off)) > 1:
                    _check("fmi2SetReal", st)
                if (st := p_step(pc, t, h, 1)) > 1:
                    _check("fmi2DoStep", st)
                if (st := c_step(cc, t, h, 1)) > 1:
                    _check("fmi2DoStep", st)
                if (st := c_get(cc, c_out, n_c, row + c_out_next)) > 1:
                    _check("fmi2GetReal", st)
            if (st := p_get(pc, p_out, n_p, row + stride + p_out_off)) > 1:
                _check("fmi2GetReal", st)
        except Exception as exc:  # noqa: BLE001 - re-raised or reported with the step
            error = f"step {k} (t = {t:.4f} s) failed: {type(exc).__name__}: {exc}"
            if stop_on_error:
                raise CoSimError(error) from exc
            break
        i0 = (k + 1) * width
        if not isfinite(sum(flat[i0 + p_first:i0 + p_last])) and \
                not all(map(isfinite, flat[i0 + p_first:i0 + p_last])):
            error = f"plant outputs became non-finite after step {k} (t = {t + h:.4f} s)"
            k += 1
            if stop_on_error:
                raise CoSimError(error)
            break
        if progress is not None:
            progress(k + 1, n)
        if stop_vr is not None:
            if (st := c_getb(cc, stop_vr_addr, 1, stop_addr)) > 1:
                _check("fmi2GetBoolean", st)
            if stop_flag.value:
                k += 1
                stopped = True
                break
        elif stop is not None and stop():
            k += 1
            stopped = True
            break
    else:
        k = n
    if marks is not None:
        marks("loop_end")

    completed = k
    if progress is not None and completed < n:
        progress(max(completed, 1), max(completed, 1))  # a run that ended early closes at 100 %
    cols = ["time", *plant_outputs, *ctrl_cols]
    data = np.zeros(completed, dtype=[(c, np.float64) for c in cols])
    for name, j in zip(cols, ch.visible):
        data[name] = ch.rec[:completed, j]
    return CoSimResult(
        data=data,
        plant_outputs=plant_outputs,
        controller_outputs=tuple(ctrl_cols),
        completed_steps=completed,
        error=error,
        stopped=stopped,
    )
