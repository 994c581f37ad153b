"""The fast ctypes coupling loop (pathfmu.fastloop) against the generic name-based loop
(pathfmu.cosim, loop="generic"): the same trajectories to the last bit, the same errors.

Two kinds of slaves:

- the plain-Python stand-ins of test_cosim_loop.py behind a C interface (ctypes callbacks that
  read and write the loop's buffers), so that every path of the fast loop — both couplings, the
  stop predicate, a failing step, a non-finite plant output, a record layout with copied
  coupling columns — runs with known dynamics and no FMU;
- the packaged FMUs, for the couplings, a road schedule, an FMU error ending the run and the
  path-end stop.
"""

from __future__ import annotations

import ctypes
import math
from typing import Any, Mapping, Sequence

import numpy as np
import pytest

from pathfmu import cosim
from pathfmu import fmu as pf
from pathfmu.run import apply_sets, run_scenario
from pathfmu.scenario import Scenario, resolve_scenario
from test_cosim_loop import CTRL_OUT, PLANT_OUT, PointMassPlant, SpeedController

_RW = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)
_STEP = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int)


class CStandIn:
    """A stand-in slave with the C interface of :class:`pathfmu.fmu.Slave` (value reference =
    index in ``names``); a Python exception in a call becomes the status fmi2Error."""

    def __init__(self, inner: Any, names: Sequence[str], flags: Mapping[str, Any] | None = None) -> None:
        self.inner, self.names = inner, list(names)
        self.flags = dict(flags or {})  # Boolean outputs: name -> callable returning bool
        self.calls: list[str] = []

    # the CoSimSlave protocol (what the generic loop uses)
    def enter_initialization(self, start_values: Mapping[str, Any], start_time: float, stop_time: float | None) -> None:
        self.inner.enter_initialization(start_values, start_time, stop_time)

    def exit_initialization(self) -> None:
        self.inner.exit_initialization()

    def set(self, values: Mapping[str, Any]) -> None:
        self.calls.append("set")
        self.inner.set(values)

    def get_reals(self, names: Sequence[str]) -> list[float]:
        self.calls.append("get")
        return self.inner.get_reals(names)

    def get(self, names: Sequence[str]) -> dict[str, Any]:
        return {n: self.flags[n]() for n in names}

    def do_step(self, t: float, h: float) -> None:
        self.calls.append("step")
        self.inner.do_step(t, h)

    # what the fast loop uses
    def value_references(self, names: Sequence[str]) -> list[int]:
        return [self.names.index(n) for n in names]

    def c_api(self) -> pf.CApi:
        def guard(fn: Any) -> Any:
            def call(*args: Any) -> int:
                try:
                    fn(*args)
                except Exception:  # noqa: BLE001 - a failing call is a status, as in an FMU
                    return 3
                return 0
            return call

        def set_real(c: int, vr: int, n: int, value: int) -> None:
            vrs, vals = (ctypes.c_uint * n).from_address(vr), (ctypes.c_double * n).from_address(value)
            self.set({self.names[vrs[i]]: vals[i] for i in range(n)})

        def get_real(c: int, vr: int, n: int, value: int) -> None:
            vrs, out = (ctypes.c_uint * n).from_address(vr), (ctypes.c_double * n).from_address(value)
            for i, v in enumerate(self.get_reals([self.names[vrs[i]] for i in range(n)])):
                out[i] = v

        def get_boolean(c: int, vr: int, n: int, value: int) -> None:
            vrs, out = (ctypes.c_uint * n).from_address(vr), (ctypes.c_int * n).from_address(value)
            for i in range(n):
                out[i] = int(bool(self.flags[self.names[vrs[i]]]()))

        self._keep = (_RW(guard(set_real)), _RW(guard(get_real)), _RW(guard(get_boolean)),
                      _STEP(guard(lambda c, t, h, flag: self.do_step(t, h))))
        return pf.CApi(1, *self._keep)


def _pair(plant_kw: dict | None = None, ctrl_kw: dict | None = None) -> tuple[CStandIn, CStandIn]:
    plant = PointMassPlant(**(plant_kw or {}))
    ctrl = SpeedController(**(ctrl_kw or {}))
    p = CStandIn(plant, ("delta_cmd", "Fx_cmd", "mu", "grade", *PLANT_OUT),
                 flags={"far": lambda: plant.x >= 1.0})
    c = CStandIn(ctrl, (*PLANT_OUT, *CTRL_OUT, "far"), flags={"far": lambda: plant.x >= 1.0})
    return p, c


def _scenario(coupling: str = "gauss-seidel", duration: float = 1.0) -> Scenario:
    return Scenario(name="standin", duration=duration, step=0.01, coupling=coupling,
                    mu=((0.0, 0.8), (0.5, 0.3)), grade=((0.0, 0.0), (0.25, 0.02)))


def _both(coupling: str = "gauss-seidel", plant_outputs: Sequence[str] = PLANT_OUT,
          ctrl_outputs: Sequence[str] = CTRL_OUT, **kw: Any) -> dict[str, tuple[cosim.CoSimResult, CStandIn, CStandIn]]:
    out = {}
    for loop in ("generic", "fast"):
        p, c = _pair(kw.get("plant_kw"), kw.get("ctrl_kw"))
        res = cosim.run_coupled(p, c, _scenario(coupling, kw.get("duration", 1.0)), plant_outputs, ctrl_outputs,
                                plant_start={"vx0": 10.0}, controller_start={"v_cruise": 12.0}, loop=loop,
                                stop_on_error=kw.get("stop_on_error", False), stop_output=kw.get("stop_output"))
        out[loop] = (res, p, c)
    return out


def _assert_identical(a: cosim.CoSimResult, b: cosim.CoSimResult) -> None:
    assert a.data.dtype == b.data.dtype
    assert len(a.data) == len(b.data) == a.completed_steps == b.completed_steps
    for name in a.data.dtype.names:
        np.testing.assert_array_equal(a.data[name], b.data[name], err_msg=name)
    assert (a.stopped, a.plant_outputs, a.controller_outputs) == (b.stopped, b.plant_outputs, b.controller_outputs)


@pytest.mark.parametrize("coupling", ["gauss-seidel", "jacobi"])
def test_standins_identical_and_same_call_order(coupling: str) -> None:
    runs = _both(coupling)
    (g, gp, gc), (f, fp, fc) = runs["generic"], runs["fast"]
    _assert_identical(g, f)
    assert g.error is None and f.error is None and len(f.data) == 100
    # the same calls in the same order on each slave
    assert gp.calls == fp.calls and gc.calls == fc.calls
    # the road schedule reached the plant identically (mu switches at 0.5 s, grade at 0.25 s)
    assert [s[2] for s in gp.inner.steps] == [s[2] for s in fp.inner.steps]
    assert fp.inner.steps[49][2]["mu"] == 0.8 and fp.inner.steps[50][2]["mu"] == 0.3
    assert fp.inner.steps[24][2]["grade"] == 0.0 and fp.inner.steps[25][2]["grade"] == 0.02


@pytest.mark.parametrize("coupling", ["gauss-seidel", "jacobi"])
def test_standins_with_copied_coupling_columns(coupling: str) -> None:
    """Recorded outputs whose coupled variables are not a contiguous run in coupling order: the
    fast loop asks for them a second time into hidden columns; the record is unchanged."""
    plant_outputs = tuple(reversed(PLANT_OUT))
    ctrl_outputs = ("seen_vx", "Fx_cmd", "delta_cmd")
    runs = _both(coupling, plant_outputs=plant_outputs, ctrl_outputs=ctrl_outputs)
    _assert_identical(runs["generic"][0], runs["fast"][0])
    np.testing.assert_allclose(runs["fast"][0].data["Fx_cmd"][:1], 500.0 * (12.0 - 10.0))


def test_standins_failing_step_ends_the_run_at_the_same_step() -> None:
    runs = _both(ctrl_kw={"fail_at": 5})
    (g, *_), (f, *_) = runs["generic"], runs["fast"]
    _assert_identical(g, f)
    assert g.completed_steps == 5
    # the stand-in raises in Python; through the C interface that is the status fmi2Error
    assert g.error.startswith("step 5 (t = 0.0500 s) failed: RuntimeError")
    assert f.error == "step 5 (t = 0.0500 s) failed: FMICallException: fmi2DoStep failed with status 3 (error)."


def test_standins_failing_step_raises_with_stop_on_error() -> None:
    p, c = _pair(ctrl_kw={"fail_at": 3})
    with pytest.raises(cosim.CoSimError, match=r"step 3 \(t = 0\.0300 s\) failed: FMICallException"):
        cosim.run_coupled(p, c, _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, loop="fast")


@pytest.mark.parametrize("stop_on_error", [False, True])
def test_standins_non_finite_plant_output(stop_on_error: bool) -> None:
    if stop_on_error:
        for loop in ("generic", "fast"):
            p, c = _pair(plant_kw={"blow_up_at": 4})
            with pytest.raises(cosim.CoSimError, match=r"non-finite after step 4 \(t = 0\.0500 s\)"):
                cosim.run_coupled(p, c, _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, loop=loop)
        return
    runs = _both(plant_kw={"blow_up_at": 4})
    (g, *_), (f, *_) = runs["generic"], runs["fast"]
    _assert_identical(g, f)
    assert g.error == f.error == "plant outputs became non-finite after step 4 (t = 0.0500 s)"
    assert f.completed_steps == 5 and np.all(np.isfinite(f.data["vx"]))


class _HugePlant(PointMassPlant):
    """Stands still at X = vx = 1.5e308: finite outputs whose sum overflows."""

    def __init__(self) -> None:
        super().__init__(vx0=1.5e308)
        self.x = 1.5e308

    def do_step(self, t: float, h: float) -> None:
        self.steps.append((t, h, dict(self.inputs)))


def test_standins_huge_finite_outputs_are_not_non_finite() -> None:
    """The fast finiteness check sums the row; a sum that overflows is checked value by value."""
    results = []
    for loop in ("generic", "fast"):
        plant, ctrl = _HugePlant(), SpeedController(k=0.0)
        p = CStandIn(plant, ("delta_cmd", "Fx_cmd", "mu", "grade", *PLANT_OUT))
        c = CStandIn(ctrl, (*PLANT_OUT, *CTRL_OUT))
        results.append(cosim.run_coupled(p, c, _scenario(duration=0.05), PLANT_OUT, CTRL_OUT, {}, {},
                                         loop=loop, stop_on_error=False))
    g, f = results
    assert math.isinf(float(f.data["X"][0]) + float(f.data["vx"][0]))
    assert g.error is None and f.error is None and f.completed_steps == 5
    _assert_identical(g, f)


def test_standins_stop_output_and_stop_predicate() -> None:
    runs = _both(stop_output="far")
    (g, *_), (f, *_) = runs["generic"], runs["fast"]
    _assert_identical(g, f)
    assert f.stopped and f.error is None and f.completed_steps < 100
    p, c = _pair()
    res = cosim.run_coupled(p, c, _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, loop="fast",
                            stop=lambda: p.inner.x >= 1.0)
    _assert_identical(res, f)


def test_progress_reaches_n_in_the_fast_loop() -> None:
    p, c = _pair()
    seen: list[tuple[int, int]] = []
    cosim.run_coupled(p, c, _scenario(duration=0.1), PLANT_OUT, CTRL_OUT, {}, {}, loop="fast",
                      progress=lambda k, n: seen.append((k, n)))
    assert seen == [(k, 10) for k in range(1, 11)]


def test_loop_argument_is_checked() -> None:
    with pytest.raises(ValueError, match="loop"):
        cosim.run_coupled(PointMassPlant(), SpeedController(), _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, loop="turbo")
    with pytest.raises(ValueError, match="Slave"):
        cosim.run_coupled(PointMassPlant(), SpeedController(), _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, loop="fast")
    p, c = _pair()
    with pytest.raises(ValueError, match="not both"):
        cosim.run_coupled(p, c, _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, stop=lambda: False, stop_output="far")


# --- the packaged FMUs ----------------------------------------------------------------------

def _runs(scenario: Scenario, plant_fmu: Any, controller_fmu: Any) -> tuple[Any, Any]:
    infos = dict(plant_info=pf.load_info(plant_fmu), controller_info=pf.load_info(controller_fmu))
    return (run_scenario(scenario, loop="generic", **infos), run_scenario(scenario, loop="auto", **infos))


FMU_CASES = {
    "dlc-ctrl1-gauss-seidel": ("dlc", 1, "gauss-seidel", []),
    "ramp-ctrl2-jacobi": ("ramp", 2, "jacobi", []),
    "dlc-ctrl4-road-schedule": ("dlc", 4, "gauss-seidel",
                                ["road.mu=[[0.0, 0.75], [2.0, 0.5]]", "road.grade=[[0.0, 0.0], [1.5, 0.03]]",
                                 "scenario.duration=4.0"]),
}


@pytest.mark.parametrize("case", sorted(FMU_CASES))
def test_fmus_fast_loop_is_bit_identical(case: str, plant_fmu: Any, controller_fmu: Any) -> None:
    name, controller, coupling, sets = FMU_CASES[case]
    sc = apply_sets(resolve_scenario(name), sets).with_overrides(controller=controller, coupling=coupling)
    generic, fast = _runs(sc, plant_fmu, controller_fmu)
    _assert_identical(generic.result, fast.result)
    assert generic.result.error is None and fast.result.error is None
    # stopped at the path's end exactly when fewer steps than scheduled were taken
    assert fast.result.stopped == (len(fast.result.data) < sc.n_steps)
    assert fast.result.stopped == (case != "dlc-ctrl4-road-schedule")
    assert fast.plant_parameters == generic.plant_parameters
    assert fast.controller_parameters["gamma"] == generic.controller_parameters["gamma"]


def test_fmus_error_ends_the_run_identically(plant_fmu: Any, controller_fmu: Any) -> None:
    """Past the path's end the controller with path_end_mode = 2 answers fmi2DoStep with
    fmi2Discard: both loops end the run at the same step with the same message and rows."""
    sc = apply_sets(resolve_scenario("dlc"), ["scenario.stop_at_path_end=false", "scenario.duration=10.2",
                                              "controller.path_end_mode=2"])
    generic, fast = _runs(sc.with_overrides(controller=3), plant_fmu, controller_fmu)
    _assert_identical(generic.result, fast.result)
    assert fast.result.error == generic.result.error
    assert "fmi2DoStep failed with status 2 (discard)" in fast.result.error
    assert fast.result.completed_steps == 1003  # the path's end, as with stop_at_path_end (test_ssp.py)
    assert not fast.result.stopped
