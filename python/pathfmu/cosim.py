"""Fixed-step coupling of PathController and VehiclePlant (the co-simulation master).

Coupling schemes (``Scenario.coupling``), with communication points t_k = t0 + k·h:

``gauss-seidel`` (default)
    At t_k the controller gets the plant's outputs y(t_k), steps t_k → t_k+h (computing the
    commands u_k from y(t_k)), then the plant gets u_k and steps t_k → t_k+h with u_k held.
    The command applied on [t_k, t_k+h) therefore depends on the measurement at t_k: no delay
    beyond the controller's sample-and-hold (the plant's own actuator dead time comes on top).

``jacobi``
    At t_k both FMUs exchange the outputs they hold (plant y(t_k); controller u_{k-1} computed
    from y(t_{k-1})) and both step in parallel. The command applied on [t_k, t_k+h) is one
    communication step older than in Gauss–Seidel: one extra step of delay.

Recording: row k of the result (k = 0 … N−1, N = round(duration/h)) holds the plant's outputs
at t_k and the controller outputs that drive the plant on [t_k, t_k+h). With Gauss–Seidel those
controller outputs (commands and diagnostics such as e_y, vx_ref) are computed from y(t_k).

Initialization: the plant is initialized first (its start values, road inputs at t0 and zero
commands); the controller gets y(t0) as inputs inside its initialization mode, so its
exit-initialization (gain synthesis, speed profile) sees the real initial state.

The loop is written against the small :class:`CoSimSlave` protocol so that it can be exercised
with plain-Python stand-ins in unit tests; :class:`pathfmu.fmu.Slave` implements it for FMUs.
For two ``Slave`` instances :func:`run_coupled` runs the same calls through bare ctypes
(:mod:`pathfmu.fastloop`: bit-identical results, a fraction of the Python time per step).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Protocol, Sequence

import numpy as np

from pathfmu.scenario import Scenario, schedule_value

PLANT_TO_CONTROLLER: tuple[str, ...] = ("X", "Y", "psi", "vx", "vy", "r")
"""Plant outputs wired to the controller inputs of the same names."""

CONTROLLER_TO_PLANT: tuple[str, ...] = ("delta_cmd", "Fx_cmd")
"""Controller outputs wired to the plant inputs of the same names."""

ROAD_INPUTS: tuple[str, ...] = ("mu", "grade")
"""Plant inputs driven by the scenario's road schedule."""

ProgressFn = Callable[[int, int], None]


class CoSimSlave(Protocol):
    """What the coupling loop needs from one co-simulation slave."""

    def enter_initialization(self, start_values: Mapping[str, Any], start_time: float,
                             stop_time: float | None) -> None:
        """Set start values, setupExperiment, enter initialization mode."""

    def exit_initialization(self) -> None:
        """Leave initialization mode."""

    def set(self, values: Mapping[str, Any]) -> None:
        """Set variables by name."""

    def get_reals(self, names: Sequence[str]) -> list[float]:
        """Real variable values by name."""

    def do_step(self, t: float, h: float) -> None:
        """Advance from communication point t by h."""

    # and, for ``run_coupled(stop_output=...)`` only: get(names) -> {name: value}


class CoSimError(RuntimeError):
    """The coupled run failed; the message says at which step and time."""


@dataclass(frozen=True)
class CoSimResult:
    """Recorded trajectories: ``data`` is a structured array with ``time`` first."""

    data: np.ndarray
    plant_outputs: tuple[str, ...]
    controller_outputs: tuple[str, ...]
    completed_steps: int
    error: str | None = None
    stopped: bool = False
    """True when the ``stop`` predicate ended the run before the scheduled duration."""

    def column(self, name: str) -> np.ndarray:
        """One recorded column."""
        return self.data[name]


LOOPS = ("auto", "fast", "generic")
"""``run_coupled(loop=...)``: auto = fast for two FMU slaves, generic otherwise."""


def ctrl_column_name(name: str, plant_outputs: Sequence[str]) -> str:
    """Record column of controller output ``name``: ``ctrl.<name>`` if a plant output has that name."""
    return name if name not in plant_outputs else f"ctrl.{name}"


def run_coupled(
    plant: CoSimSlave,
    controller: CoSimSlave,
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
    loop: str = "auto",
    marks: Callable[[str], None] | None = None,
) -> CoSimResult:
    """Run ``scenario`` with the coupling scheme it names and record the trajectories.

    ``plant_outputs`` / ``controller_outputs`` are the Real variables recorded each step; they
    must include :data:`PLANT_TO_CONTROLLER` and :data:`CONTROLLER_TO_PLANT` respectively.
    If a step raises and ``stop_on_error`` is false, the rows recorded so far are returned with
    ``error`` set (used to report a run that diverges instead of losing it). ``stop`` is asked
    after every step; when it returns true the run ends normally after that step (e.g. the
    controller reports the end of its path); ``stop_output`` names a Boolean controller output
    that does the same when it turns true (``stop`` or ``stop_output``, not both).

    ``loop``: "generic" runs the name-based loop below on any :class:`CoSimSlave`; "fast" the
    ctypes loop of :mod:`pathfmu.fastloop` (both slaves must be :class:`pathfmu.fmu.Slave`);
    "auto" (default) the fast one whenever it can. Both make the same FMI calls in the same
    order with the same values. ``marks`` (for benchmarks) is called with "loop_start" right
    before the first step and "loop_end" right after the last one.
    """
    if loop not in LOOPS:
        raise ValueError(f"loop must be one of {LOOPS}, got {loop!r}")
    if stop is not None and stop_output is not None:
        raise ValueError("pass stop or stop_output, not both")
    missing = [n for n in PLANT_TO_CONTROLLER if n not in plant_outputs]
    missing += [n for n in CONTROLLER_TO_PLANT if n not in controller_outputs]
    if missing:
        raise ValueError(f"recorded outputs must include the coupled variables {missing}")
    fast_ok = all(callable(getattr(s, "c_api", None)) for s in (plant, controller))
    if loop == "fast" and not fast_ok:
        raise ValueError("loop='fast' needs two pathfmu.fmu.Slave instances")
    if loop != "generic" and fast_ok:
        from pathfmu.fastloop import run_fast

        return run_fast(plant, controller, scenario, plant_outputs, controller_outputs, plant_start,
                        controller_start, t0=t0, progress=progress, stop_on_error=stop_on_error,
                        stop=stop, stop_output=stop_output, marks=marks)
    if stop_output is not None:
        name = stop_output
        stop = lambda: bool(controller.get([name])[name])  # type: ignore[attr-defined]  # noqa: E731
    h = scenario.step
    n = scenario.n_steps
    t_stop = t0 + n * h
    gauss_seidel = scenario.coupling == "gauss-seidel"

    plant_outputs = tuple(plant_outputs)
    controller_outputs = tuple(controller_outputs)
    ctrl_cols = [ctrl_column_name(c, plant_outputs) for c in controller_outputs]
    cols = ["time", *plant_outputs, *ctrl_cols]
    rows = np.full((n, len(cols)), np.nan)
    idx_p2c = [plant_outputs.index(nm) for nm in PLANT_TO_CONTROLLER]
    idx_c2p = [controller_outputs.index(nm) for nm in CONTROLLER_TO_PLANT]

    def road(t: float) -> dict[str, float]:
        return {"mu": schedule_value(scenario.mu, t), "grade": schedule_value(scenario.grade, t)}

    # --- initialization: plant first, controller sees y(t0) --------------------------------
    plant.enter_initialization(plant_start, t0, t_stop)
    plant.set({**road(t0), **{c: 0.0 for c in CONTROLLER_TO_PLANT}})
    plant.exit_initialization()
    y = plant.get_reals(plant_outputs)
    controller.enter_initialization(controller_start, t0, t_stop)
    controller.set({nm: y[i] for nm, i in zip(PLANT_TO_CONTROLLER, idx_p2c)})
    controller.exit_initialization()
    u = controller.get_reals(controller_outputs)

    error: str | None = None
    stopped = False
    k = 0
    if marks is not None:
        marks("loop_start")
    for k in range(n):
        t = t0 + k * h  # never accumulated
        try:
            y_meas = {nm: y[i] for nm, i in zip(PLANT_TO_CONTROLLER, idx_p2c)}
            if gauss_seidel:
                controller.set(y_meas)
                controller.do_step(t, h)
                u = controller.get_reals(controller_outputs)
                plant.set({**road(t), **{nm: u[i] for nm, i in zip(CONTROLLER_TO_PLANT, idx_c2p)}})
                rows[k] = [t, *y, *u]
                plant.do_step(t, h)
            else:
                plant.set({**road(t), **{nm: u[i] for nm, i in zip(CONTROLLER_TO_PLANT, idx_c2p)}})
                controller.set(y_meas)
                rows[k] = [t, *y, *u]
                plant.do_step(t, h)
                controller.do_step(t, h)
                u = controller.get_reals(controller_outputs)
            y = plant.get_reals(plant_outputs)
        except Exception as exc:  # noqa: BLE001 - re-raised or reported with the step
            error = f"step {k} (t = {t:.4f} s) failed: {type(exc).__name__}: {exc}"
            if stop_on_error:
                raise CoSimError(error) from exc
            break
        if not all(math.isfinite(v) for v in y):
            error = f"plant outputs became non-finite after step {k} (t = {t + h:.4f} s)"
            k += 1
            if stop_on_error:
                raise CoSimError(error)
            break
        if progress is not None:
            progress(k + 1, n)
        if stop is not None and stop():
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
    rows = rows[:completed]
    dtype = [(c, np.float64) for c in cols]
    data = np.zeros(len(rows), dtype=dtype)
    for j, c in enumerate(cols):
        data[c] = rows[:, j]
    return CoSimResult(
        data=data,
        plant_outputs=plant_outputs,
        controller_outputs=tuple(ctrl_cols),
        completed_steps=completed,
        error=error,
        stopped=stopped,
    )
