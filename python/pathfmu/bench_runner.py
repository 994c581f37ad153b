"""Benchmark of the fmpy runner's own Python time per communication step (``pathfmu bench-runner``).

Three loops step the same scenario on the same packaged FMUs, each after the same
initialization (:func:`pathfmu.run.coupled_slaves`, then the coupled initialization), and only
the stepping is timed (from the first ``fmi2SetReal`` of step 0 to the last call of the last
step):

``generic``
    the name-based loop of :mod:`pathfmu.cosim` (``run_scenario(loop="generic")``): the runner
    as it was before the fast loop, kept as the reference implementation;
``fast``
    the ctypes loop of :mod:`pathfmu.fastloop` (``run_scenario()``, what ``pathfmu run`` uses);
``FMU calls``
    :func:`bare_loop`: the same FMI calls with the same arguments through the same ctypes entry
    points and the same record buffer, and nothing else (no status checks, no finiteness check,
    no progress): the time spent calling the FMUs, including ctypes' own cost of a call.

Runner overhead = loop − FMU calls. To show how much of "FMU calls" is ctypes rather than the
FMUs, :func:`bare_loop` also runs with every entry point replaced by a C function that does
nothing (libc's ``labs``, given the same argument types: it reads one integer register and
returns, whatever else is passed), over the same number of steps: ``ctypes only``. Times are this thread's CPU time (``time.thread_time``, not
disturbed by other processes taking the CPU) and wall time, per step; the table gives the
minimum and the median over ``repeat`` rounds, the three loops alternating within each round
(their order reversed every other round). All three must give bit-identical trajectories;
the benchmark checks that and fails otherwise.
"""

from __future__ import annotations

import ctypes
import dataclasses
import os
import platform
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from pathfmu import fastloop
from pathfmu.cosim import ctrl_column_name
from pathfmu import fmu as pf
from pathfmu.run import PATH_END_OUTPUT, coupled_slaves, real_outputs, run_scenario
from pathfmu.scenario import Scenario

LOOPS = ("generic", "fast", "FMU calls")
"""The timed loops (``ctypes only`` is measured with ``FMU calls``)."""
TARGET_US = 15.0
"""Target of the runner's own time per step (issue 12, item 5) [µs]."""


def bare_loop(ch: fastloop.Channels, scenario: Scenario, stop_vr: int, stop_flag: ctypes.c_int) -> int:
    """The FMI calls of one run and nothing else; returns the number of steps taken.

    Same calls, order and arguments as :func:`pathfmu.fastloop.run_fast` (Gauss–Seidel or
    Jacobi as the scenario says; ``fmi2GetBoolean`` of the path-end flag after every step when
    ``stop_vr`` is non-zero), statuses ignored.
    """
    pa, ca = ch.plant, ch.controller
    pc, cc = pa.component, ca.component
    p_set, p_get, p_step = pa.set_real, pa.get_real, pa.do_step
    c_set, c_get, c_step, c_getb = ca.set_real, ca.get_real, ca.do_step, ca.get_boolean
    p_in, c_in, p_out, c_out = ch.p_in, ch.c_in, ch.p_out, ch.c_out
    n_p, n_c, n_c_in, n_p_in = ch.n_p_out, ch.n_c_out, ch.n_c_in, ch.n_p_in
    base, stride = ch.base, ch.stride
    y_off, road_off, p_out_next, c_out_off = ch.y_off, ch.road_off, ch.stride + ch.p_out_off, ch.c_out_off
    stop_addr = ctypes.addressof(stop_flag)
    h, t0 = scenario.step, 0.0
    n = scenario.n_steps
    if scenario.coupling == "gauss-seidel":
        for k in range(n):
            t = t0 + k * h
            row = base + k * stride
            c_set(cc, c_in, n_c_in, row + y_off)
            c_step(cc, t, h, 1)
            c_get(cc, c_out, n_c, row + c_out_off)
            p_set(pc, p_in, n_p_in, row + road_off)
            p_step(pc, t, h, 1)
            p_get(pc, p_out, n_p, row + p_out_next)
            if stop_vr:
                c_getb(cc, stop_vr, 1, stop_addr)
                if stop_flag.value:
                    return k + 1
        return n
    c_out_next = stride + c_out_off
    for k in range(n):
        t = t0 + k * h
        row = base + k * stride
        p_set(pc, p_in, n_p_in, row + road_off)
        c_set(cc, c_in, n_c_in, row + y_off)
        p_step(pc, t, h, 1)
        c_step(cc, t, h, 1)
        c_get(cc, c_out, n_c, row + c_out_next)
        p_get(pc, p_out, n_p, row + p_out_next)
        if stop_vr:
            c_getb(cc, stop_vr, 1, stop_addr)
            if stop_flag.value:
                return k + 1
    return n


class _Clock:
    """Records thread CPU and wall time at the loop's start and end marks."""

    def __init__(self) -> None:
        self.cpu = self.wall = 0.0
        self._start = (0.0, 0.0)

    def __call__(self, mark: str) -> None:
        now = (time.thread_time(), time.perf_counter())
        if mark == "loop_start":
            self._start = now
        else:
            self.cpu, self.wall = now[0] - self._start[0], now[1] - self._start[1]


@dataclass
class Sample:
    """One timed loop: steps taken, thread CPU and wall seconds, and its trajectory."""

    steps: int
    cpu: float
    wall: float
    data: np.ndarray = field(repr=False)


def time_runner(scenario: Scenario, loop: str, plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> Sample:
    """One run of ``run_scenario`` with ``loop`` ("generic" or "auto"), its stepping timed."""
    clock = _Clock()
    rec = run_scenario(scenario, plant_info=plant_info, controller_info=controller_info, loop=loop,
                       stop_on_error=True, marks=clock)
    return Sample(rec.result.completed_steps, clock.cpu, clock.wall, rec.result.data)


def _noop_api(component: int) -> pf.CApi:
    """A :class:`~pathfmu.fmu.CApi` whose every entry point is libc's ``labs`` (a no-op here)."""
    libc = ctypes.CDLL(None)

    def fn(argtypes: tuple) -> object:
        f = libc["labs"]
        f.argtypes = argtypes
        f.restype = ctypes.c_int
        return f

    return pf.CApi(component=component, set_real=fn(pf._PTR_ARGS), get_real=fn(pf._PTR_ARGS),
                   get_boolean=fn(pf._PTR_ARGS),
                   do_step=fn((ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int)))


def time_fmu_calls(scenario: Scenario, plant_info: pf.FmuInfo,
                   controller_info: pf.FmuInfo) -> tuple[Sample, Sample]:
    """:func:`bare_loop` after the runner's initialization, timed the same way; then the same
    loop over as many steps with no-op entry points (``ctypes only``)."""
    plant_outputs, controller_outputs = real_outputs(plant_info), real_outputs(controller_info)
    with coupled_slaves(plant_info, controller_info) as (plant, controller):
        ch = fastloop.prepare(plant, controller, scenario, plant_outputs, controller_outputs, 0.0)
        fastloop.initialize(plant, controller, ch, scenario, dict(scenario.plant),
                            scenario.controller_start_values(), 0.0)
        stop_vr = (ctypes.c_uint * 1)(*controller.value_references([PATH_END_OUTPUT]))
        flag = ctypes.c_int(0)
        addr = ctypes.addressof(stop_vr) if scenario.stop_at_path_end else 0
        c0, w0 = time.thread_time(), time.perf_counter()
        steps = bare_loop(ch, scenario, addr, flag)
        cpu, wall = time.thread_time() - c0, time.perf_counter() - w0
    noop = dataclasses.replace(ch, plant=_noop_api(ch.plant.component), controller=_noop_api(ch.controller.component))
    flag.value = 0
    c0, w0 = time.thread_time(), time.perf_counter()
    bare_loop(noop, scenario.with_overrides(duration=steps * scenario.step), addr, flag)
    only = Sample(steps, time.thread_time() - c0, time.perf_counter() - w0, np.zeros(0))
    cols = ["time", *plant_outputs, *(ctrl_column_name(c, plant_outputs) for c in controller_outputs)]
    data = np.zeros(steps, dtype=[(c, np.float64) for c in cols])
    for name, j in zip(cols, ch.visible):
        data[name] = ch.rec[:steps, j]
    return Sample(steps, cpu, wall, data), only


@dataclass
class BenchResult:
    """Every sample of every loop, and whether their trajectories were identical."""

    scenario: Scenario
    samples: dict[str, list[Sample]]
    identical: bool
    mismatch: str = ""

    def per_step_us(self, loop: str, clock: str) -> list[float]:
        """µs per step of each sample of ``loop`` (``clock`` "cpu" or "wall")."""
        return [1e6 * getattr(s, clock) / s.steps for s in self.samples[loop]]


def _same(a: np.ndarray, b: np.ndarray) -> str:
    if a.dtype != b.dtype or len(a) != len(b):
        return f"different shape: {len(a)} vs {len(b)} rows"
    bad = [n for n in a.dtype.names if not np.array_equal(a[n], b[n], equal_nan=True)]
    return f"columns differ: {bad[:5]}" if bad else ""


def bench(scenario: Scenario, repeat: int = 7, fmu_dir: Path | None = None,
          progress: Callable[[int, int], None] | None = None) -> BenchResult:
    """Run the three loops ``repeat`` times each, alternating; compare the trajectories."""
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME, fmu_dir))
    controller_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, fmu_dir))
    samples: dict[str, list[Sample]] = {k: [] for k in (*LOOPS, "ctypes only")}
    for r in range(repeat):
        for loop in (LOOPS if r % 2 == 0 else tuple(reversed(LOOPS))):
            if loop == "FMU calls":
                calls, only = time_fmu_calls(scenario, plant_info, controller_info)
                samples[loop].append(calls)
                samples["ctypes only"].append(only)
            else:
                samples[loop].append(time_runner(scenario, "generic" if loop == "generic" else "auto",
                                                 plant_info, controller_info))
        if progress is not None:
            progress(r + 1, repeat)
    reference = samples["generic"][0].data
    mismatch = ""
    for loop in LOOPS:
        for s in samples[loop]:
            mismatch = mismatch or (f"{loop}: {m}" if (m := _same(reference, s.data)) else "")
    return BenchResult(scenario, samples, identical=not mismatch, mismatch=mismatch)


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``) and the number of CPUs."""
    name = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    name = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{name}, {os.cpu_count()} CPUs"


def own_time_us(result: BenchResult, loop: str, clock: str, minus: str = "FMU calls") -> list[float]:
    """µs per step of ``loop`` minus ``minus`` (default: the bare FMU calls, i.e. the loop's own
    time), paired by round; ``clock`` "cpu" or "wall"."""
    a, b = result.per_step_us(loop, clock), result.per_step_us(minus, clock)
    return [x - y for x, y in zip(a, b)]


def table(result: BenchResult) -> str:
    """The benchmark table (µs per communication step, min / median)."""
    def mm(values: list[float]) -> str:
        return f"{min(values):8.1f} {statistics.median(values):8.1f}"

    def diff(loop: str, clock: str, minus: str = "FMU calls") -> list[float]:
        return own_time_us(result, loop, clock, minus)

    def inside(clock: str) -> list[float]:
        return diff("FMU calls", clock, "ctypes only")

    def python(clock: str) -> list[float]:
        return [x - y for x, y in zip(result.per_step_us("fast", clock), inside(clock))]

    sc = result.scenario
    steps = result.samples["fast"][0].steps
    lines = [
        f"scenario {sc.name}, controller {sc.controller}, {sc.coupling}, h = {sc.step} s, {steps} steps; "
        f"{len(result.samples['fast'])} rounds, loops alternating",
        f"CPU: {cpu_model()}; load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}",
        "",
        f"{'µs per step':52s} {'CPU min':>8s} {'median':>8s} {'wall min':>8s} {'median':>8s}",
    ]
    rows = [
        ("generic loop (the runner before, loop='generic')", "generic", None),
        ("fast loop (pathfmu run)", "fast", None),
        ("FMU calls alone (same calls via ctypes, nothing else)", "FMU calls", None),
        ("  of which ctypes only (same loop, no-op C functions)", "ctypes only", None),
        ("runner's own time, generic = generic - FMU calls", None, "generic"),
        ("runner's own time, fast = fast - FMU calls", None, "fast"),
    ]
    for label, loop, d in rows:
        if loop is not None:
            cpu, wall = result.per_step_us(loop, "cpu"), result.per_step_us(loop, "wall")
        else:
            cpu, wall = diff(d, "cpu"), diff(d, "wall")
        lines.append(f"{label:52s} {mm(cpu)} {mm(wall)}")
    lines.append(f"{'time inside the FMUs = FMU calls - ctypes only':52s} {mm(inside('cpu'))} {mm(inside('wall'))}")
    lines.append(f"{'fast loop incl. ctypes = fast - inside the FMUs':52s} {mm(python('cpu'))} {mm(python('wall'))}")
    own = statistics.median(diff("fast", "cpu"))
    before = statistics.median(diff("generic", "cpu"))
    lines += [
        "",
        f"fast loop's own time per step (median CPU): {own:.1f} µs, target ≤ {TARGET_US:g} µs: "
        f"{'met' if own <= TARGET_US else 'NOT met'}; generic loop's: {before:.1f} µs "
        f"({before / own:.1f}x)" if own > 0 else f"fast loop's own time per step: {own:.1f} µs",
        "trajectories: bit-identical across the three loops" if result.identical
        else f"trajectories: DIFFER ({result.mismatch})",
    ]
    return "\n".join(lines)
