"""pathfmu's SSP run by libcosim (``libcosimpy``), in the scenario runner's row convention.

libcosim (``fixed_step_algorithm``) applies the parameter bindings before
fmi2EnterInitializationMode, iterates output → input transfers inside initialization mode,
leaves initialization and transfers once more; time is integer nanoseconds (see
:mod:`pathfmu.ssp` for what that means for the comparison with the other masters).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from pathfmu.ssp import CONTROLLER, PLANT, SspError, column_name, connectors, experiment, output_columns, relabel

def libcosim_available() -> str | None:
    """None when libcosimpy imports and its libcosimc loads, else the reason it does not."""
    try:
        from libcosimpy import CosimExecution  # noqa: F401
        from libcosimpy._internal import libcosimc

        libcosimc()
    except Exception as exc:  # noqa: BLE001 - any import/load failure is the reason to report
        return f"{type(exc).__name__}: {exc}"
    return None


@dataclass
class LibcosimRun:
    """A libcosim run: trajectories (runner convention) and the parameter values it reported."""

    data: np.ndarray
    parameters: dict[str, float | int | str]
    completed_steps: int


def run_libcosim(ssp: Path, stop_time: float | None = None,
                 report_parameters: Sequence[tuple[str, str]] = (),
                 progress: Callable[[int, int], None] | None = None) -> LibcosimRun:
    """Run the SSP with libcosim (``CosimExecution.from_ssp_file``), one step at a time.

    libcosim reads the SSD itself (components, connections, parameter bindings, and the step
    size from the ``osp:FixedStepAlgorithm`` annotation). After each step a last-value observer
    gives y(t_{k+1}) and the controller outputs that drive the next step: row k is labelled
    t0 + (k+1)·h. ``report_parameters`` lists (component, variable) values (Real, Integer or String) to read back
    after the run, e.g. to check that the bindings were applied (libcosim only logs a warning
    when a binding does not match a variable). ``progress(k, n)`` is called after each step.
    """
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    exp = experiment(ssp)
    stop = exp.stop if stop_time is None else stop_time
    n = int(round((stop - exp.start) / exp.step))
    execution = CosimExecution.from_ssp_file(str(ssp))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    index = {c: execution.slave_index_from_instance_name(c) for c in (PLANT, CONTROLLER)}
    refs: dict[str, dict[str, tuple[int, int]]] = {}
    for comp, i in index.items():
        refs[comp] = {v.name.decode(): (v.reference, v.type) for v in execution.slave_variables(i)}
    plant_out = connectors(ssp, PLANT, "output")
    columns = output_columns(ssp)
    real_type = CosimVariableType.REAL.value
    per_comp: dict[str, tuple[list[str], list[int], list[str], list[int]]] = {}
    for comp in (PLANT, CONTROLLER):
        names = [c for cc, c in columns if cc == comp]
        reals = [c for c in names if refs[comp][c][1] == real_type]
        bools = [c for c in names if refs[comp][c][1] != real_type]
        per_comp[comp] = (reals, [refs[comp][c][0] for c in reals], bools, [refs[comp][c][0] for c in bools])
    rows: dict[str, list[float]] = {column_name(comp, c, plant_out): [] for comp, c in columns}
    done = 0
    for _ in range(n):
        if not execution.step():
            break
        done += 1
        if progress is not None:
            progress(done, n)
        for comp, (reals, rvr, bools, bvr) in per_comp.items():
            for c, v in zip(reals, observer.last_real_values(index[comp], rvr)):
                rows[column_name(comp, c, plant_out)].append(v)
            if bools:
                for c, v in zip(bools, observer.last_boolean_values(index[comp], bvr)):
                    rows[column_name(comp, c, plant_out)].append(float(v))
    if done == 0:
        raise SspError("libcosim failed in its first step (initialization or fmi2DoStep)")
    params: dict[str, float | int | str] = {}
    for comp, name in report_parameters:
        ref, kind = refs[comp][name]
        if kind == CosimVariableType.STRING.value:
            params[f"{comp}.{name}"] = observer.last_string_values(index[comp], [ref])[0].decode()
            continue
        read = observer.last_real_values if kind == real_type else observer.last_integer_values
        params[f"{comp}.{name}"] = read(index[comp], [ref])[0]
    execution.stop()
    return LibcosimRun(data=relabel(rows, exp.start, exp.step), parameters=params, completed_steps=done)
