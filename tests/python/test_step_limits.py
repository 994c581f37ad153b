"""Bounded work per call and a path end that naive masters survive (issue 14 items 1 and 4),
through fmpy on the packaged FMUs.

- VehiclePlant: a communication step above ``h_max`` (default 1000 s) is ``fmi2Error`` at once,
  and ``fmpy.simulate_fmu`` with its default output interval works up to the stop time at which
  that interval first exceeds ``h_max`` (655,360 s: fmpy doubles the default experiment's
  0.01 s until at most 1000 intervals fill the run).
- PathController: ``fmpy.simulate_fmu`` with a stop time past the end of the path finishes
  (``path_end_mode`` = 1, the default) and brakes; with ``path_end_mode`` = 2 it raises on the
  ``fmi2Discard``, as the first release did.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

ERROR, DISCARD = 3, 2
H_MAX_DEFAULT = 1000.0
V = 20.0


def test_plant_refuses_a_step_above_h_max_at_once(plant_fmu: Path) -> None:
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(plant_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    h_max = next(v for v in md.modelVariables if v.name == "h_max")
    assert float(h_max.start) == H_MAX_DEFAULT and h_max.variability == "tunable"
    unzip = extract(str(plant_fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="plant")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.01)
    x = s.getReal([vr["X"]])[0]
    for h in (math.nextafter(H_MAX_DEFAULT, math.inf), 1e10, 1e17):
        with pytest.raises(FMICallException) as e:
            s.doStep(0.01, h)
        assert e.value.status == ERROR, h
    assert s.getReal([vr["X"]])[0] == x, "nothing changed"
    s.setReal([vr["h_max"]], [0.5])
    with pytest.raises(FMICallException):
        s.doStep(0.01, 0.75)
    s.doStep(0.01, 0.5)
    assert s.getReal([vr["X"]])[0] > x
    s.terminate()
    s.freeInstance()


def _first_interval(plant_fmu: Path, stop_time: float) -> float:
    """The first communication step ``simulate_fmu`` takes with its default output interval
    (the run is stopped after that step). The single-track model with 10 ms substeps keeps the
    step cheap (at most 1000 s: 10^5 substeps)."""
    seen: list[float] = []

    def first(time: float, recorder: object) -> bool:
        seen.append(time)
        return False

    simulate_fmu(str(plant_fmu), stop_time=stop_time, start_values={"model": 1, "dt_max": 0.01},
                 step_finished=first)
    return seen[0]


def test_simulate_fmu_default_interval_fits_h_max_up_to_655360_s(plant_fmu: Path) -> None:
    assert _first_interval(plant_fmu, 3600.0) == pytest.approx(0.01 * 2 ** 9)
    assert _first_interval(plant_fmu, 655_360.0) == pytest.approx(655.36)
    # One doubling further, the interval (1310.72 s) exceeds h_max: refused, not a long call.
    with pytest.raises(FMICallException) as e:
        _first_interval(plant_fmu, 655_361.0)
    assert e.value.status == ERROR


def _drive_past_the_end(seconds: float) -> np.ndarray:
    """A vehicle driving along y = 0 at 20 m/s from x = 0 (the DLC starts and ends on y = 0,
    heading 0), far past the DLC's end."""
    t = np.linspace(0.0, seconds, 11)
    sig = np.zeros(len(t), dtype=[("time", float), ("X", float), ("Y", float), ("psi", float),
                                  ("vx", float), ("vy", float), ("r", float)])
    sig["time"] = t
    sig["X"] = V * t
    sig["vx"] = V
    return sig


def test_simulate_fmu_past_the_path_end_finishes_and_brakes(controller_fmu: Path) -> None:
    res = simulate_fmu(str(controller_fmu), stop_time=30.0, input=_drive_past_the_end(30.0),
                       start_values={"controller": 3},
                       output=["path_end", "vx_ref", "ax_ref", "Fx_cmd", "e_y", "s"])
    assert res["time"][-1] == pytest.approx(30.0)
    end = np.flatnonzero(res["path_end"])
    assert end.size > 0, "the end of the path is reached"
    first = end[0]
    assert res["path_end"][first:].all(), "path_end stays true"
    s_end = res["s"][first]
    # The stop reference falls to 0 within v_L^2 / (2 a) past the end (a = 3 m/s2 with the
    # defaults, v_L <= 25 m/s: at most 104.2 m, 5.3 s at 20 m/s) and then stays 0.
    t_end = res["time"][first]
    later = res["time"] > t_end + (25.0 ** 2 / 6.0) / V + 0.1
    assert later.any()
    assert np.all(res["vx_ref"][later] == 0.0)
    assert np.all(res["ax_ref"][later] == 0.0)
    # The vehicle still moves at 20 m/s: the speed loop brakes (Fx_cmd at its negative limit).
    assert np.all(res["Fx_cmd"][later] < 0.0)
    assert np.all(np.abs(res["e_y"][first:]) < 1e-6), "on the end tangent y = 0"
    assert np.all(res["s"][first:] == s_end)


def test_path_end_mode_2_still_discards(controller_fmu: Path) -> None:
    """fmpy 0.3.32's simulate_fmu ends the run early on fmi2Discard with fmi2Terminated (at the
    path's end, not at the stop time); mode 1 runs to the stop time."""
    kw = dict(stop_time=30.0, input=_drive_past_the_end(30.0), output=["path_end"])
    two = simulate_fmu(str(controller_fmu), start_values={"controller": 3, "path_end_mode": 2}, **kw)
    one = simulate_fmu(str(controller_fmu), start_values={"controller": 3, "path_end_mode": 1}, **kw)
    assert one["time"][-1] == pytest.approx(30.0)
    assert two["time"][-1] < 15.0 and two["path_end"][-1]
    assert np.flatnonzero(two["path_end"])[0] == np.flatnonzero(one["path_end"])[0]


def _plain_loop(controller_fmu: Path, mode: int, seconds: float) -> float:
    """A plain fmpy loop (FMU2Slave, fixed 0.01 s steps, no status handling) on the vehicle of
    ``_drive_past_the_end``; returns the time reached."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(controller_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(controller_fmu)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ctrl")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr["controller"], vr["path_end_mode"]], [3, mode])
    s.exitInitializationMode()
    t, h = 0.0, 0.01
    try:
        while t < seconds - 1e-9:
            s.setReal([vr["X"], vr["vx"]], [V * t, V])
            s.doStep(t, h)
            t += h
    finally:
        s.terminate()
        s.freeInstance()
    return t


def test_a_plain_fmpy_loop_survives_the_path_end_in_mode_1_only(controller_fmu: Path) -> None:
    assert _plain_loop(controller_fmu, 1, 30.0) == pytest.approx(30.0)
    with pytest.raises(FMICallException) as e:
        _plain_loop(controller_fmu, 2, 30.0)
    assert e.value.status == DISCARD
