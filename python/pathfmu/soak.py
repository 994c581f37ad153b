"""Soak test of the packaged FMUs: many load → instantiate → run → free cycles in one process,
watching the process's resident set size (issue 6, item 5).

Three kinds of cycle, each run ``--cycles`` times per FMU (``both`` = the first two, the issue's):

- ``slave``: fmpy's low-level ``FMU2Slave`` on one extraction of the FMU. Each cycle loads the
  shared library, ``fmi2Instantiate`` → ``fmi2SetupExperiment`` → enter/exit initialization (the
  controller's LMI synthesis happens here) → ``--steps`` × ``fmi2DoStep`` → ``fmi2Terminate`` →
  ``fmi2FreeInstance``, and unloads the library (fmpy's ``freeInstance`` does both).
- ``simulate``: ``fmpy.simulate_fmu`` on the ``.fmu`` file: extract, read the model description,
  load, simulate ``--steps`` communication steps, free, unload, delete the extraction.
- ``instantiate``: ``FMU2Slave`` load → ``fmi2Instantiate`` → ``fmi2FreeInstance`` → unload, with
  no step in between (a master that only inspects an FMU).

"Unload" is fmpy's ``dlclose``: it runs the FMU library's unload hook (which frees the interface
the library built on its first instantiation) and unmaps the library, so ``simulate`` (a new
extraction, hence a new path and a new library copy, per call) must come back to the same RSS
as the other kinds.

After every cycle Python's cyclic garbage collector runs (``gc.collect()``: fmpy's ``FMU2Slave``
objects form reference cycles that would otherwise pile up until a rare full collection and look
like ~2-3 KiB of growth per cycle) and the RSS is read from ``/proc/self/status`` (``VmRSS``). *Growth* is the median
RSS of the last window minus the median RSS of the second window, a window being a tenth of the
cycles (at least 10): for 1,000 cycles, cycles 900–999 against cycles 100–199. Medians ignore the
odd allocator spike; skipping the first window ignores the one-off warm-up (Python imports,
allocator arenas, fmpy's caches). A leak of ``b`` bytes per cycle shows as growth of about
``0.8 * cycles * b``.

Usage (the documented full run, about as long as 2,000 initialisations of each FMU)::

    .venv/bin/pathfmu soak --cycles 1000 --fmu-dir target/fmu --json soak.json

(:mod:`pathfmu.commands.soak`; ``scripts/soak.py`` is a thin wrapper kept for one release.)

Exit status 0 when every run completed without an exception and its growth is at most the
bound, 1 otherwise.
"""

from __future__ import annotations

import gc
import shutil
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from pathfmu import fmu as pf

H = 0.01
"""Communication step [s]."""

DEFAULT_STEPS = 20
"""Communication steps per cycle."""

GROWTH_LIMIT_KIB = {"slave": 1024, "simulate": 2048, "instantiate": 1024}
"""Largest allowed RSS growth [KiB] between the second and the last window, per kind of cycle.

1 MiB over the ~800 cycles between the two windows of a 1,000-cycle run catches any leak of more
than ~1.3 KiB per ``FMU2Slave`` cycle (13 KiB per cycle at CI's 100 cycles). ``simulate_fmu``
gets twice that: each call also parses the XML, allocates numpy result arrays and creates and
deletes a temporary directory in Python, whose allocator need not return memory promptly."""

PLANT_INPUTS = {"delta_cmd": 0.02, "Fx_cmd": 300.0, "mu": 1.0, "grade": 0.0}
CONTROLLER_INPUTS = {"X": 0.0, "Y": 0.0, "psi": 0.0, "vx": 20.0, "vy": 0.0, "r": 0.0}


def rss_kib() -> int:
    """Resident set size of this process [KiB], from ``/proc/self/status``."""
    with open("/proc/self/status", encoding="ascii") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS line in /proc/self/status")


def window(n: int) -> int:
    """Window length for ``n`` cycles: a tenth, at least 10 (and at most n // 2)."""
    return max(1, min(n // 2, max(10, n // 10)))


def growth_kib(rss: list[int]) -> float:
    """Median of the last window minus median of the second window [KiB] (see module doc)."""
    n = len(rss)
    if n < 4:
        raise ValueError(f"need at least 4 cycles to measure growth, got {n}")
    w = window(n)
    second = rss[w:2 * w] if 2 * w <= n - w else rss[:w]
    return float(statistics.median(rss[-w:]) - statistics.median(second))


def slope_bytes_per_cycle(rss: list[int]) -> float:
    """Least-squares slope of RSS against the cycle index after the first window [bytes/cycle]."""
    w = window(len(rss))
    ys = rss[w:] if len(rss) - w >= 2 else rss
    xs = range(len(ys))
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    return 1024.0 * sxy / sxx if sxx else 0.0


@dataclass
class SoakResult:
    """One soak run: which FMU and kind of cycle, the RSS trace and its summary."""

    fmu: str
    kind: str
    keep_loaded: bool
    cycles: int
    steps: int
    seconds: float
    rss_first_kib: int
    rss_second_window_median_kib: float
    rss_last_window_median_kib: float
    rss_max_kib: int
    growth_kib: float
    limit_kib: float
    slope_bytes_per_cycle: float
    error: str | None = None
    rss_kib: list[int] = field(default_factory=list, repr=False)

    @property
    def ok(self) -> bool:
        """Completed every cycle and grew at most ``limit_kib``."""
        return self.error is None and self.growth_kib <= self.limit_kib

    def line(self) -> str:
        """One human-readable summary line."""
        verdict = "ok" if self.ok else "FAIL"
        extra = f"  error: {self.error}" if self.error else ""
        kind = self.kind + ("+pinned" if self.keep_loaded else "")
        return (f"{self.fmu:15s} {kind:18s} {self.cycles:5d} cycles {self.seconds:7.1f} s  RSS "
                f"{self.rss_first_kib / 1024:6.1f} -> {self.rss_last_window_median_kib / 1024:6.1f} MiB"
                f" (max {self.rss_max_kib / 1024:6.1f})  growth {self.growth_kib:+8.0f} KiB "
                f"(limit {self.limit_kib:.0f})  slope {self.slope_bytes_per_cycle:+8.1f} B/cycle"
                f"  {verdict}{extra}")


def start_values(info: pf.FmuInfo, controller: int | None) -> dict[str, object]:
    """Parameters for the soak: the declared defaults, with ``controller`` chosen if given."""
    if info.md.coSimulation.modelIdentifier == pf.CONTROLLER_NAME and controller is not None:
        return {"controller": controller}
    return {}


def inputs_of(info: pf.FmuInfo) -> dict[str, float]:
    """Nominal inputs: straight running at 20 m/s."""
    if info.md.coSimulation.modelIdentifier == pf.PLANT_NAME:
        return dict(PLANT_INPUTS)
    return dict(CONTROLLER_INPUTS)


def make_slave_cycle(info: pf.FmuInfo, unzipdir: str, steps: int,
                     params: dict[str, object]) -> Callable[[], None]:
    """One ``FMU2Slave`` load → instantiate → init → steps → terminate → free → unload cycle."""
    from fmpy.fmi2 import FMU2Slave

    md = info.md
    variables = info.variables
    ins = inputs_of(info)
    in_vrs = [variables[n].valueReference for n in ins]
    in_vals = list(ins.values())
    ints = {variables[n].valueReference: int(v) for n, v in params.items()}
    out_vrs = [v.valueReference for v in md.modelVariables
               if v.causality == "output" and v.type == "Real"]

    def cycle() -> None:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="soak")
        fmu.instantiate(loggingOn=False)
        if ints:
            fmu.setInteger(list(ints), list(ints.values()))
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal(in_vrs, in_vals)
        fmu.exitInitializationMode()
        for k in range(steps):
            fmu.setReal(in_vrs, in_vals)
            fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        out = fmu.getReal(out_vrs)
        if not all(x == x and abs(x) != float("inf") for x in out):
            raise RuntimeError(f"non-finite output after {steps} steps: {out}")
        fmu.terminate()
        fmu.freeInstance()

    return cycle


def make_instantiate_cycle(info: pf.FmuInfo, unzipdir: str) -> Callable[[], None]:
    """One ``FMU2Slave`` load → instantiate → free → unload cycle (no initialization, no step)."""
    from fmpy.fmi2 import FMU2Slave

    md = info.md

    def cycle() -> None:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="soak")
        fmu.instantiate(loggingOn=False)
        fmu.freeInstance()

    return cycle


def make_simulate_cycle(info: pf.FmuInfo, steps: int,
                        params: dict[str, object]) -> Callable[[], None]:
    """One ``fmpy.simulate_fmu`` cycle on the ``.fmu`` file (extract, load, run, free, delete)."""
    from fmpy import simulate_fmu

    starts: dict[str, object] = dict(params)
    starts.update(inputs_of(info))  # inputs' start values: fmpy sets them before initialization
    path = str(info.path)

    def cycle() -> None:
        result = simulate_fmu(path, validate=False, start_time=0.0, stop_time=steps * H,
                              step_size=H, output_interval=H, start_values=starts,
                              fmi_type="CoSimulation")
        if len(result) < steps:
            raise RuntimeError(f"simulate_fmu returned {len(result)} rows, expected {steps + 1}")

    return cycle


def soak(info: pf.FmuInfo, kind: str, cycles: int, steps: int = DEFAULT_STEPS,
         controller: int | None = None, on_cycle: Callable[[int], None] | None = None,
         limit_kib: float | None = None, keep_loaded: bool = False) -> SoakResult:
    """Run ``cycles`` cycles of ``kind`` ("slave", "simulate" or "instantiate") and summarise the
    RSS trace.

    ``on_cycle(k)`` is called after each cycle (tests use it to inject a deliberate leak).
    ``keep_loaded`` (slave and instantiate only) holds one extra handle on the FMU's shared
    library for the whole run, so fmpy's unload does not unmap it and every cycle reuses the
    loaded copy: it separates what an instance costs from what loading the library costs."""
    import ctypes

    from fmpy import extract

    params = start_values(info, controller)
    unzipdir = None
    pin = None
    if kind == "slave":
        unzipdir = extract(str(info.path))
        cycle = make_slave_cycle(info, unzipdir, steps, params)
    elif kind == "simulate":
        cycle = make_simulate_cycle(info, steps, params)
    elif kind == "instantiate":
        unzipdir = extract(str(info.path))
        cycle = make_instantiate_cycle(info, unzipdir)
    else:
        raise ValueError(f"kind must be 'slave', 'simulate' or 'instantiate', got {kind!r}")
    if keep_loaded:
        if unzipdir is None:
            raise ValueError("keep_loaded needs a shared extraction (kind slave or instantiate)")
        so = Path(unzipdir) / "binaries" / "linux64" / f"{info.md.coSimulation.modelIdentifier}.so"
        pin = ctypes.CDLL(str(so))
    rss: list[int] = []
    error = None
    t0 = time.monotonic()
    try:
        for k in range(cycles):
            try:
                cycle()
            except Exception as e:  # noqa: BLE001 - report which cycle failed and how
                error = f"cycle {k}: {type(e).__name__}: {e}"
                break
            if on_cycle is not None:
                on_cycle(k)
            gc.collect()
            rss.append(rss_kib())
    finally:
        if pin is not None:
            from fmpy import freeLibrary

            freeLibrary(pin._handle)
        if unzipdir is not None:
            shutil.rmtree(unzipdir, ignore_errors=True)
    seconds = time.monotonic() - t0
    measurable = len(rss) >= 4
    return SoakResult(
        fmu=info.md.coSimulation.modelIdentifier,
        kind=kind,
        keep_loaded=keep_loaded,
        cycles=len(rss),
        steps=steps,
        seconds=seconds,
        rss_first_kib=rss[0] if rss else 0,
        rss_second_window_median_kib=float(statistics.median(rss[window(len(rss)):2 * window(len(rss))]))
        if measurable else float("nan"),
        rss_last_window_median_kib=float(statistics.median(rss[-window(len(rss)):])) if rss else 0.0,
        rss_max_kib=max(rss) if rss else 0,
        growth_kib=growth_kib(rss) if measurable else float("nan"),
        limit_kib=GROWTH_LIMIT_KIB[kind] if limit_kib is None else limit_kib,
        slope_bytes_per_cycle=slope_bytes_per_cycle(rss) if measurable else float("nan"),
        error=error if error or measurable else f"only {len(rss)} cycles: cannot measure growth",
        rss_kib=rss,
    )
