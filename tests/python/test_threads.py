"""Threads (issue 6, item 6): several instances of each FMU, created from one loaded library,
initialised and stepped concurrently on as many threads — as libcosim's thread pool does —
give bit for bit the results of the same instances run one after the other.

fmpy's calls go through ctypes, which releases the GIL for the duration of each FMI call, so
the instances really run at the same time. The instances differ (inputs, and for the controller
the design: controllers 1 and 2 alternate, so LMI syntheses of both designs overlap), and a
barrier lines their ``fmi2ExitInitializationMode`` calls up so the syntheses start together.
"""

from __future__ import annotations

import math
import struct
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from pathfmu import fmu as pf

N = 4
"""Instances (and threads) per FMU."""

STEPS = 300
"""Communication steps of 0.01 s per instance."""

H = 0.01


def plant_inputs(k: int, t: float) -> dict[str, float]:
    """Instance k: its own sine steer and force, μ 1."""
    return {"delta_cmd": 0.01 * (k + 1) * math.sin(2.0 * t), "Fx_cmd": 200.0 * (k + 1),
            "mu": 1.0, "grade": 0.0}


def controller_inputs(k: int, t: float) -> dict[str, float]:
    """Instance k: a measured pose moving along the path at 20 m/s with its own lateral offset."""
    return {"X": -50.0 + 20.0 * t, "Y": 0.05 * (k + 1) * math.sin(t), "psi": 0.0, "vx": 20.0,
            "vy": 0.0, "r": 0.0}


def run(info: pf.FmuInfo, unzipdir: Path, k: int, barrier: threading.Barrier | None) -> list[bytes]:
    """Instance k from start to end; every output at every step, as raw doubles."""
    from fmpy.fmi2 import FMU2Slave

    plant = info.md.coSimulation.modelIdentifier == pf.PLANT_NAME
    inputs = plant_inputs if plant else controller_inputs
    variables = info.variables
    names = list(inputs(k, 0.0))
    in_vrs = [variables[n].valueReference for n in names]
    out_vrs = [v.valueReference for v in info.md.modelVariables
               if v.causality == "output" and v.type == "Real"]
    fmu = FMU2Slave(guid=info.md.guid, unzipDirectory=str(unzipdir),
                    modelIdentifier=info.md.coSimulation.modelIdentifier, instanceName=f"thread{k}")
    fmu.instantiate(loggingOn=False)
    try:
        if not plant:
            fmu.setInteger([variables["controller"].valueReference], [1 + k % 2])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal(in_vrs, list(inputs(k, 0.0).values()))
        if barrier is not None:
            barrier.wait(timeout=60)
        fmu.exitInitializationMode()
        trace = [struct.pack(f"<{len(out_vrs)}d", *fmu.getReal(out_vrs))]
        for step in range(STEPS):
            t = step * H
            fmu.setReal(in_vrs, list(inputs(k, t).values()))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            trace.append(struct.pack(f"<{len(out_vrs)}d", *fmu.getReal(out_vrs)))
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return trace


@pytest.mark.parametrize("name", (pf.PLANT_NAME, pf.CONTROLLER_NAME))
def test_concurrent_instances_equal_sequential_runs(name: str, plant_info: pf.FmuInfo,
                                                    controller_info: pf.FmuInfo,
                                                    tmp_path: Path) -> None:
    from fmpy import extract

    info = plant_info if name == pf.PLANT_NAME else controller_info
    unzipdir = Path(extract(str(info.path), unzipdir=str(tmp_path / "fmu")))
    sequential = [run(info, unzipdir, k, None) for k in range(N)]
    assert all(len(s) == STEPS + 1 for s in sequential)
    assert len({s[-1] for s in sequential}) == N, "the instances must differ"
    barrier = threading.Barrier(N)
    with ThreadPoolExecutor(max_workers=N) as pool:
        concurrent = list(pool.map(lambda k: run(info, unzipdir, k, barrier), range(N)))
    for k in range(N):
        first = next((i for i, (a, b) in enumerate(zip(concurrent[k], sequential[k])) if a != b),
                     None)
        assert first is None, f"instance {k} differs from its sequential run from step {first}"
