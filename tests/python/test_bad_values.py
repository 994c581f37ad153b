"""Bad values at the FMU level, through fmpy's ``FMU2Slave`` (issue 6, item 2).

For both FMUs, every Real input and every Real parameter is set to NaN, +-inf and huge values;
every parameter with a declared range is set just beyond it; parameter sets that are each in range
but inconsistent together are initialised; value references that do not exist or have another
type are used; and the controller's ``path`` string is pointed at broken CSV files. The contract
(README "Behaviour on bad input"):

- a rejected ``fmi2Set*`` returns ``fmi2Error`` (fmpy raises ``FMICallException`` with status 3),
  logs a message naming the variable, and changes nothing: the value reads back unchanged and the
  instance carries on exactly as an instance that never saw the bad call;
- an invalid or inconsistent parameter set, a broken path file or an infeasible synthesis fails at
  ``fmi2ExitInitializationMode`` with ``fmi2Error`` and the reason in the log; after ``fmi2Reset``
  the instance initialises and steps exactly like a fresh one;
- nothing ever returns ``fmi2Fatal`` (a panic caught at the boundary) for a bad *value*.

Whatever a test finds that neither errors cleanly nor is documented is a bug of the FMU, not of
the test: such cases are listed in the failure message with the FMU, variable, value and outcome.
"""

from __future__ import annotations

import ctypes
import math
import shutil
import sys
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np
import pytest
from fmpy import extract
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2String, fmi2ValueReference

from pathfmu import fmu as pf

H = 0.01
N_STEPS = 10
ERROR, FATAL, DISCARD = 3, 4, 2

PLANT_INPUTS = {"delta_cmd": 0.02, "Fx_cmd": 300.0, "mu": 1.0, "grade": 0.0}
CTRL_INPUTS = {"X": 0.0, "Y": 0.0, "psi": 0.0, "vx": 20.0, "vy": 0.0, "r": 0.0}
PLANT_WATCH = ["X", "Y", "psi", "vx", "vy", "r", "delta", "Fx", "util_max"]
CTRL_WATCH = ["delta_cmd", "Fx_cmd", "e_y", "e_psi", "s", "vx_ref", "delta_fb", "m_hat"]

NON_FINITE = (math.nan, math.inf, -math.inf)
HUGE = (1e300, -1e300, sys.float_info.max, -sys.float_info.max)


# --- fixtures and helpers ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def plant_dir(plant_info: pf.FmuInfo) -> Iterator[str]:
    """One extraction of VehiclePlant.fmu shared by the module's instances."""
    d = extract(str(plant_info.path))
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def controller_dir(controller_info: pf.FmuInfo) -> Iterator[str]:
    """One extraction of PathController.fmu shared by the module's instances."""
    d = extract(str(controller_info.path))
    yield d
    shutil.rmtree(d, ignore_errors=True)


class Fmu:
    """One FMU under test: its description, extraction, inputs and watched outputs."""

    def __init__(self, info: pf.FmuInfo, unzipdir: str) -> None:
        self.info = info
        self.unzipdir = unzipdir
        self.name = info.md.coSimulation.modelIdentifier
        self.is_plant = self.name == pf.PLANT_NAME
        self.inputs = dict(PLANT_INPUTS if self.is_plant else CTRL_INPUTS)
        self.watch = PLANT_WATCH if self.is_plant else CTRL_WATCH
        self.vars = info.variables

    def slave(self, log_discards: bool = False) -> tuple[pf.Slave, pf.LogCapture]:
        """A new instance and its log. Errors are always logged; ``log_discards`` also enables
        the warning and discard categories (off by default, as loggingOn is false)."""
        log = pf.LogCapture(max_messages=100_000)
        slave = pf.Slave(self.info, log=log, unzipdir=self.unzipdir)
        if log_discards:
            slave.raw.setDebugLogging(True, ["logStatusWarning", "logStatusDiscard"])
        return slave, log

    def reals(self, causality: str) -> list[Any]:
        return [v for v in self.info.md.modelVariables
                if v.causality == causality and v.type == "Real"]

    def run(self, slave: pf.Slave, n: int = N_STEPS, t0: float = 0.0) -> np.ndarray:
        """``n`` steps from ``t0`` with the nominal inputs; the watched outputs after each."""
        rows = []
        for k in range(n):
            slave.set(self.inputs)
            slave.do_step(t0 + k * H, H)
            rows.append(slave.get_reals(self.watch))
        return np.array(rows)


@pytest.fixture(scope="module", params=(pf.PLANT_NAME, pf.CONTROLLER_NAME))
def fmu(request: pytest.FixtureRequest) -> Fmu:
    """Each FMU in turn."""
    if request.param == pf.PLANT_NAME:
        return Fmu(request.getfixturevalue("plant_info"), request.getfixturevalue("plant_dir"))
    return Fmu(request.getfixturevalue("controller_info"),
               request.getfixturevalue("controller_dir"))


@pytest.fixture(scope="module")
def controller(controller_info: pf.FmuInfo, controller_dir: str) -> Fmu:
    """PathController.fmu."""
    return Fmu(controller_info, controller_dir)


@pytest.fixture(scope="module")
def plant(plant_info: pf.FmuInfo, plant_dir: str) -> Fmu:
    """VehiclePlant.fmu."""
    return Fmu(plant_info, plant_dir)


@pytest.fixture(scope="module")
def reference(fmu: Fmu) -> np.ndarray:
    """Watched outputs of a clean instance: start values, nominal inputs, N_STEPS steps."""
    slave, _ = fmu.slave()
    with slave:
        slave.initialize({}, 0.0, None, init_inputs=fmu.inputs)
        out = fmu.run(slave)
    assert np.all(np.isfinite(out))
    return out


@pytest.fixture(scope="module")
def controller_reference(controller: Fmu) -> np.ndarray:
    """Watched outputs of a clean PathController instance (as ``reference``)."""
    slave, _ = controller.slave()
    with slave:
        slave.initialize({}, 0.0, None, init_inputs=controller.inputs)
        return controller.run(slave)


def _errors(log: pf.LogCapture, since: int) -> list[str]:
    return [text for label, _, text in log.messages[since:] if label == "ERROR"]


def expect_error(log: pf.LogCapture, call: Callable[[], Any], *needles: str) -> str | None:
    """Run ``call``; return None if it raised fmi2Error with a logged message containing every
    needle, else a description of what happened instead."""
    since = len(log.messages)
    try:
        call()
    except FMICallException as e:
        errs = _errors(log, since)
        if e.status != ERROR:
            return f"status {e.status} instead of fmi2Error; log {errs}"
        if not any(all(n in m for n in needles) for m in errs):
            return f"fmi2Error but no logged message containing {needles}: {errs}"
        return None
    return "accepted (fmi2OK)"


def _real(slave: pf.Slave, name: str) -> float:
    return slave.get([name])[name]


# --- non-finite and huge Real values -----------------------------------------------------------
def _bad_real_values(var: Any) -> list[float]:
    values = list(NON_FINITE)
    if var.min is not None or var.max is not None:
        values += list(HUGE)
    return values


def _needle(x: float) -> str:
    return "must be finite" if not math.isfinite(x) else "outside its declared range"


def test_non_finite_and_huge_reals_are_rejected_before_initialization(fmu: Fmu,
                                                                      reference: np.ndarray) -> None:
    """NaN, +-inf on every Real input and parameter, and huge values on every one with a declared
    range, are each an fmi2Error naming the variable, in the instantiated state and again in
    initialization mode; nothing changes (values read back as their start values, which is
    possible from initialization mode on), so the run afterwards is exactly the clean one."""
    variables = fmu.reals("input") + fmu.reals("parameter")
    slave, log = fmu.slave()
    bad: list[str] = []
    checked = 0
    with slave:
        for phase in ("instantiated", "initialization mode"):
            if phase == "initialization mode":
                slave.raw.setupExperiment(startTime=0.0)
                slave.raw.enterInitializationMode()
            for var in variables:
                for x in _bad_real_values(var):
                    problem = expect_error(log, lambda: slave.set({var.name: x}),
                                           f"'{var.name}'", _needle(x))
                    checked += 1
                    if problem:
                        bad.append(f"{fmu.name}.{var.name} = {x!r} ({phase}): {problem}")
                    if phase == "initialization mode" and _real(slave, var.name) != pf.parse_start(var):
                        bad.append(f"{fmu.name}.{var.name} = {x!r}: value changed to "
                                   f"{_real(slave, var.name)}")
            if phase == "instantiated":
                slave.raw.setupExperiment(startTime=0.0)
                slave.raw.enterInitializationMode()
                for var in variables:
                    if _real(slave, var.name) != pf.parse_start(var):
                        bad.append(f"{fmu.name}.{var.name}: changed to {_real(slave, var.name)} "
                                   "by rejected calls in the instantiated state")
                slave.raw.reset()
        assert not bad, "\n".join(bad)
        assert checked >= 2 * 3 * len(variables)
        slave.set(fmu.inputs)
        slave.raw.exitInitializationMode()
        np.testing.assert_array_equal(fmu.run(slave), reference)


def test_non_finite_and_huge_inputs_are_rejected_while_stepping(fmu: Fmu,
                                                                reference: np.ndarray) -> None:
    """The same values on every input between steps (step-complete state): fmi2Error, the input
    keeps its value, and the run continues bit-identically to the clean one."""
    slave, log = fmu.slave()
    bad: list[str] = []
    with slave:
        slave.initialize({}, 0.0, None, init_inputs=fmu.inputs)
        rows = []
        for k in range(N_STEPS):
            slave.set(fmu.inputs)
            for var in fmu.reals("input"):
                for x in _bad_real_values(var):
                    problem = expect_error(log, lambda: slave.set({var.name: x}), f"'{var.name}'",
                                           _needle(x))
                    if problem:
                        bad.append(f"{fmu.name}.{var.name} = {x!r} at step {k}: {problem}")
                    if _real(slave, var.name) != fmu.inputs[var.name]:
                        bad.append(f"{fmu.name}.{var.name} = {x!r}: value changed")
            slave.do_step(k * H, H)
            rows.append(slave.get_reals(fmu.watch))
        assert not bad, "\n".join(bad)
        np.testing.assert_array_equal(np.array(rows), reference)


def test_a_rejected_array_changes_none_of_its_values(fmu: Fmu) -> None:
    """fmi2SetReal with a valid value then a NaN: the whole call is rejected, the valid value is
    not applied either."""
    first, second = fmu.reals("input")[:2]
    slave, log = fmu.slave()
    with slave:
        slave.raw.setupExperiment(startTime=0.0)
        slave.raw.enterInitializationMode()
        before = _real(slave, first.name)
        new = before + 0.001
        problem = expect_error(
            log, lambda: slave.raw.setReal([first.valueReference, second.valueReference],
                                           [new, math.nan]), f"'{second.name}'", "must be finite")
        assert problem is None, problem
        assert _real(slave, first.name) == before
        slave.raw.setReal([first.valueReference], [new])  # the valid value alone is accepted
        assert _real(slave, first.name) == new


def test_subnormal_inputs_are_accepted_and_give_finite_outputs(fmu: Fmu) -> None:
    """Subnormal values are legal Reals: every input whose range contains them accepts them, and
    the step is computed with finite outputs."""
    tiny = (5e-324, -5e-324, 2.2250738585072014e-308 / 3)
    slave, _ = fmu.slave()
    with slave:
        slave.initialize({}, 0.0, None, init_inputs=fmu.inputs)
        t = 0.0
        used = 0
        for var in fmu.reals("input"):
            for x in tiny:
                if (var.min is not None and x < float(var.min)) or \
                        (var.max is not None and x > float(var.max)):
                    continue
                slave.set(fmu.inputs)
                slave.set({var.name: x})
                assert _real(slave, var.name) == x
                slave.do_step(t, H)
                t += H
                used += 1
                out = slave.get_reals(fmu.watch)
                assert all(math.isfinite(v) for v in out), (var.name, x, out)
        assert used >= 3


# --- huge values on the controller's inputs (declared without a range) -------------------------
CTRL_UNRANGED_HUGE = (1e300, -1e300, sys.float_info.max, 1e30, -1e30)


def _huge_input_outcomes(controller: Fmu, kind: int, names: list[str]) -> list[str]:
    """Drive each of ``names`` to each huge value in step-complete state and classify the result.

    Acceptable: fmi2Error at set; fmi2Discard/fmi2Error from the step (with a message); or fmi2OK
    with every output finite and the commands inside their documented limits. Returns the
    unacceptable outcomes."""
    bad: list[str] = []
    outs = [v.name for v in controller.info.md.modelVariables
            if v.causality == "output" and v.type == "Real"]

    def fresh() -> tuple[pf.Slave, pf.LogCapture]:
        s, lg = controller.slave(log_discards=True)
        s.initialize({"controller": kind}, 0.0, None, init_inputs=controller.inputs)
        return s, lg

    slave, log = fresh()
    limits = slave.get(["delta_max", "Fx_min", "Fx_max"])
    t = 0.0
    try:
        for name in names:
            for x in CTRL_UNRANGED_HUGE:
                slave.set(controller.inputs)
                since = len(log.messages)
                try:
                    slave.set({name: x})
                except FMICallException as e:
                    if e.status != ERROR or not _errors(log, since):
                        bad.append(f"controller {kind}: {name} = {x!r}: set status {e.status}")
                    continue
                try:
                    slave.do_step(t, H)
                    t += H
                except FMICallException as e:
                    msgs = [m for lbl, _, m in log.messages[since:] if lbl in ("ERROR", "DISCARD",
                                                                                "FATAL", "WARNING")]
                    if e.status not in (DISCARD, ERROR) or not msgs:
                        bad.append(f"PathController (controller {kind}): input {name} = {x!r}: "
                                   f"fmi2DoStep returned status {e.status}; log {msgs}")
                    slave.close()
                    slave, log = fresh()
                    t = 0.0
                    continue
                o = dict(zip(outs, slave.get_reals(outs)))
                nonfinite = [n for n, v in o.items() if not math.isfinite(v)]
                if nonfinite:
                    bad.append(f"controller {kind}: {name} = {x!r}: fmi2OK with non-finite {nonfinite}")
                elif abs(o["delta_cmd"]) > limits["delta_max"] or \
                        not limits["Fx_min"] <= o["Fx_cmd"] <= limits["Fx_max"]:
                    bad.append(f"controller {kind}: {name} = {x!r}: commands outside their limits "
                               f"delta_cmd={o['delta_cmd']} Fx_cmd={o['Fx_cmd']}")
    finally:
        slave.close()
    return bad


@pytest.mark.parametrize("kind", (1, 2, 3, 4, 5))
def test_huge_position_heading_and_rate_inputs_never_fail_silently(controller: Fmu, kind: int) -> None:
    """X, Y, psi, vy, r to huge finite values: rejected at set time by the declared ranges, or the
    step must error/discard with a message, or give finite commands inside their limits."""
    bad = _huge_input_outcomes(controller, kind, ["X", "Y", "psi", "vy", "r"])
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("kind", (3, 4, 5))
def test_huge_speed_input_never_fails_silently(controller: Fmu, kind: int) -> None:
    """vx to huge values (its declared range rejects them at set time): same contract as the other inputs."""
    bad = _huge_input_outcomes(controller, kind, ["vx"])
    assert not bad, "\n".join(bad)


# --- declared ranges ---------------------------------------------------------------------------
def _ranged_parameters(fmu: Fmu) -> list[Any]:
    return [v for v in fmu.info.md.modelVariables
            if v.causality == "parameter" and v.type in ("Real", "Integer")
            and (v.min is not None or v.max is not None)]


def test_parameters_beyond_their_declared_range_are_rejected(fmu: Fmu, reference: np.ndarray) -> None:
    """In initialization mode, every parameter set to the next value beyond its declared min or
    max is an fmi2Error (not a clamp); the bounds themselves are accepted; afterwards, with the
    start values restored, the instance initialises to exactly the clean trajectory."""
    params = _ranged_parameters(fmu)
    assert len(params) >= (30 if fmu.is_plant else 40)
    slave, log = fmu.slave()
    bad: list[str] = []
    with slave:
        slave.raw.setupExperiment(startTime=0.0)
        slave.raw.enterInitializationMode()
        for var in params:
            start = pf.parse_start(var)
            if var.type == "Real":
                beyond = []
                if var.max is not None:
                    beyond.append(math.nextafter(float(var.max), math.inf))
                if var.min is not None:
                    beyond.append(math.nextafter(float(var.min), -math.inf))
                bounds = [float(b) for b in (var.min, var.max) if b is not None]
            else:
                beyond = [int(var.max) + 1, int(var.min) - 1, 2**31 - 1, -(2**31)]
                beyond = [b for b in beyond if not int(var.min) <= b <= int(var.max)]
                bounds = [int(var.min), int(var.max)]
            for x in beyond:
                problem = expect_error(log, lambda: slave.set({var.name: x}), f"'{var.name}'",
                                       "outside its declared range")
                if problem:
                    bad.append(f"{fmu.name}.{var.name} = {x!r} (range [{var.min}, {var.max}]): {problem}")
                if slave.get([var.name])[var.name] != start:
                    bad.append(f"{fmu.name}.{var.name} = {x!r}: value changed")
            for b in bounds:
                try:
                    slave.set({var.name: b})
                except FMICallException as e:
                    bad.append(f"{fmu.name}.{var.name} = bound {b!r}: rejected with status {e.status}")
            slave.set({var.name: start})
        assert not bad, "\n".join(bad)
        slave.set(fmu.inputs)
        slave.raw.exitInitializationMode()
        np.testing.assert_array_equal(fmu.run(slave), reference)


# --- inconsistent parameter sets ---------------------------------------------------------------
INCONSISTENT = {
    pf.CONTROLLER_NAME: [
        ({"m_min": 1700.0, "m_max": 1600.0}, "m_min"),
        ({"Iz_min": 2000.0, "Iz_max": 1900.0}, "Iz_min"),
        ({"vx_min": 30.0, "vx_max": 30.0}, "vx_max"),
        ({"vx_min": 40.0, "vx_max": 30.0}, "vx_max"),
    ],
    pf.PLANT_NAME: [
        ({"dt_max": 0.01, "tau_load": 0.005}, "tau_load"),
    ],
}


def test_inconsistent_parameter_sets_fail_at_exit_initialization_and_reset_recovers(
        fmu: Fmu, reference: np.ndarray) -> None:
    """Each value in range, the set inconsistent: fmi2ExitInitializationMode is an fmi2Error whose
    message names the parameter; after fmi2Reset the instance runs exactly like a fresh one."""
    slave, log = fmu.slave()
    with slave:
        for params, culprit in INCONSISTENT[fmu.name]:
            slave.enter_initialization(params, 0.0, None)
            slave.set(fmu.inputs)
            problem = expect_error(log, slave.exit_initialization, culprit)
            assert problem is None, f"{fmu.name} {params}: {problem}"
            # the instance is in the error state now: stepping is refused ...
            with pytest.raises(FMICallException):
                slave.do_step(0.0, H)
            slave.raw.reset()
        # ... and after the last reset it is as good as new
        slave.initialize({}, 0.0, None, init_inputs=fmu.inputs)
        np.testing.assert_array_equal(fmu.run(slave), reference)


# --- wrong value references and wrong types ----------------------------------------------------
def test_wrong_value_references_and_types_are_errors(fmu: Fmu, reference: np.ndarray) -> None:
    """Unknown value references and value references of another type, for get and set: fmi2Error
    with a message; afterwards the instance runs exactly like a fresh one."""
    md = fmu.info.md
    n = len(md.modelVariables)
    real_in = fmu.reals("input")[0].valueReference
    integer = next(v for v in md.modelVariables if v.type == "Integer").valueReference
    boolean = next((v for v in md.modelVariables if v.type == "Boolean"), None)
    string = next((v for v in md.modelVariables if v.type == "String"), None)
    slave, log = fmu.slave()
    f = slave.raw
    cases: list[tuple[str, Callable[[], Any], str]] = []
    for vr in (n, n + 1000, 2**31, 2**32 - 1):
        cases += [
            (f"getReal({vr})", lambda vr=vr: f.getReal([vr]), "unknown value reference"),
            (f"setReal({vr})", lambda vr=vr: f.setReal([vr], [1.0]), "unknown value reference"),
            (f"getInteger({vr})", lambda vr=vr: f.getInteger([vr]), "unknown value reference"),
            (f"setInteger({vr})", lambda vr=vr: f.setInteger([vr], [1]), "unknown value reference"),
            (f"getBoolean({vr})", lambda vr=vr: f.getBoolean([vr]), "unknown value reference"),
            (f"setBoolean({vr})", lambda vr=vr: f.setBoolean([vr], [True]), "unknown value reference"),
            (f"getString({vr})", lambda vr=vr: f.getString([vr]), "unknown value reference"),
            (f"setString({vr})", lambda vr=vr: f.setString([vr], ["x"]), "unknown value reference"),
        ]
    cases += [
        ("setInteger(Real vr)", lambda: f.setInteger([real_in], [1]), "not a Integer"),
        ("getInteger(Real vr)", lambda: f.getInteger([real_in]), "not a Integer"),
        ("setBoolean(Real vr)", lambda: f.setBoolean([real_in], [True]), "not a Boolean"),
        ("setString(Real vr)", lambda: f.setString([real_in], ["1.0"]), "not a String"),
        ("getString(Real vr)", lambda: f.getString([real_in]), "not a String"),
        ("setReal(Integer vr)", lambda: f.setReal([integer], [1.0]), "not a Real"),
        ("getReal(Integer vr)", lambda: f.getReal([integer]), "not a Real"),
        ("getReal(valid, unknown)", lambda: f.getReal([real_in, n]), "unknown value reference"),
    ]
    if boolean is not None:
        cases.append(("setReal(Boolean vr)", lambda: f.setReal([boolean.valueReference], [1.0]),
                      "not a Real"))
    if string is not None:
        cases.append(("setReal(String vr)", lambda: f.setReal([string.valueReference], [1.0]),
                      "not a Real"))
        cases.append(("getInteger(String vr)", lambda: f.getInteger([string.valueReference]),
                      "not a Integer"))
    with slave:
        bad = []
        # fmi2Get* is not allowed before initialization mode (FMI 2.0 section 4.2.4), so the
        # instantiated state sees only the set calls
        for label, call, needle in cases:
            if label.startswith("set"):
                problem = expect_error(log, call, needle)
                if problem:
                    bad.append(f"{fmu.name} {label} (instantiated): {problem}")
        slave.raw.setupExperiment(startTime=0.0)
        slave.raw.enterInitializationMode()
        for label, call, needle in cases:
            problem = expect_error(log, call, needle)
            if problem:
                bad.append(f"{fmu.name} {label} (initialization mode): {problem}")
        slave.set(fmu.inputs)
        slave.raw.exitInitializationMode()
        rows = []
        for k in range(N_STEPS):  # the same calls again between steps
            for label, call, needle in cases:
                problem = expect_error(log, call, needle)
                if problem:
                    bad.append(f"{fmu.name} {label} at step {k}: {problem}")
            slave.set(fmu.inputs)
            slave.do_step(k * H, H)
            rows.append(slave.get_reals(fmu.watch))
        assert not bad, "\n".join(bad)
        np.testing.assert_array_equal(np.array(rows), reference)


# --- strings: non-UTF-8, huge, and the path CSV file -------------------------------------------
def _set_raw_string(slave: pf.Slave, vr: int, raw: bytes) -> None:
    f = slave.raw
    vrs = (fmi2ValueReference * 1)(vr)
    vals = (fmi2String * 1)(ctypes.c_char_p(raw))
    f.fmi2SetString(f.component, vrs, 1, vals)


def test_non_utf8_and_huge_strings_are_rejected(controller: Fmu) -> None:
    path = controller.vars["path"]
    slave, log = controller.slave()
    with slave:
        slave.raw.setupExperiment(startTime=0.0)
        slave.raw.enterInitializationMode()
        start = slave.get(["path"])["path"]
        for raw, needle in ((b"dl\xff\xfec", "UTF-8"), (b"x" * ((1 << 16) + 1), "bytes long")):
            problem = expect_error(log, lambda: _set_raw_string(slave, path.valueReference, raw),
                                   needle)
            assert problem is None, f"PathController path = {raw[:8]!r}... ({len(raw)} B): {problem}"
            assert slave.get(["path"])["path"] == start
        slave.set({"path": "x" * (1 << 16)})  # exactly at the documented limit: accepted
        assert len(slave.get(["path"])["path"]) == 1 << 16


def _csv(tmp: Path, name: str, text: str) -> str:
    p = tmp / name
    p.write_text(text)
    return str(p)


def _loop_path(n: int = 400) -> list[tuple[float, float]]:
    """A curtate-free prolate trochoid: straight-ish, then one loop that crosses its own track,
    then on. Consecutive chords turn by far less than 90 degrees (the CSV reader's limit)."""
    pts = []
    for k in range(n):
        t = -3.0 + 12.0 * k / (n - 1)
        pts.append((5.0 * t - 12.0 * math.sin(t), 12.0 - 12.0 * math.cos(t)))
    return pts


def _self_crossing_arcs(pts: list[tuple[float, float]]) -> int:
    """Number of pairs of non-adjacent chords that intersect (the test data must have some)."""
    def cross(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    count = 0
    for i in range(len(pts) - 1):
        for j in range(i + 2, len(pts) - 1):
            p, q, r, s = pts[i], pts[i + 1], pts[j], pts[j + 1]
            if cross(p, q, r) * cross(p, q, s) < 0 and cross(r, s, p) * cross(r, s, q) < 0:
                count += 1
    return count


BAD_PATHS = [
    # (case, file name or None for a missing file, CSV text, message fragment)
    ("missing", None, "", "cannot read CSV file"),
    ("empty", "empty.csv", "", "no header line"),
    ("header only", "header.csv", "x,y\n", "too short"),
    ("no header", "noheader.csv", "0,0\n10,0\n20,0\n", "no header line"),
    ("non-numeric", "text.csv", "x,y\n0,0\n10,abc\n20,0\n", "not a finite number: 'abc'"),
    ("nan field", "nan.csv", "x,y\n0,0\nnan,0\n20,0\n", "not a finite number"),
    ("one point", "one.csv", "x,y\n0,0\n", "too short"),
    ("duplicated", "dup.csv", "x,y\n0,0\n10,0\n10,0\n20,0\n", "repeats the previous point"),
    ("reversing", "rev.csv", "x,y\n0,0\n10,0\n5,0\n", "reverses (turn > 90°) at line/index 3"),
]


def test_broken_path_files_fail_at_exit_initialization_with_the_reason(controller: Fmu,
                                                                       tmp_path: Path) -> None:
    """Each broken path file: fmi2ExitInitializationMode is an fmi2Error whose logged message says
    what is wrong; after fmi2Reset a valid CSV path initialises and runs."""
    slave, log = controller.slave()
    bad = []
    with slave:
        for case, name, text, needle in BAD_PATHS:
            spec = str(tmp_path / "does_not_exist.csv") if name is None else _csv(tmp_path, name, text)
            slave.enter_initialization({"path": spec}, 0.0, None)
            slave.set(controller.inputs)
            problem = expect_error(log, slave.exit_initialization, "path", needle)
            if problem:
                bad.append(f"PathController path = {case} file: {problem}")
            slave.raw.reset()
        for spec in ("", "   "):
            slave.enter_initialization({"path": spec}, 0.0, None)
            problem = expect_error(log, slave.exit_initialization, "empty path specification")
            if problem:
                bad.append(f"PathController path = {spec!r}: {problem}")
            slave.raw.reset()
        assert not bad, "\n".join(bad)
        good = _csv(tmp_path, "good.csv", "x,y\n" + "".join(f"{5.0 * k},0\n" for k in range(41)))
        slave.initialize({"path": good}, 0.0, None, init_inputs=controller.inputs)
        out = controller.run(slave)
        assert np.all(np.isfinite(out))
        s = out[:, CTRL_WATCH.index("s")]
        assert np.all(np.diff(s) == 0.0)  # inputs held at the origin: the projection stays put
        assert abs(out[-1, CTRL_WATCH.index("e_y")]) < 1e-9


def test_self_intersecting_path_is_accepted_and_followed_through_the_crossing(
        controller: Fmu, tmp_path: Path) -> None:
    """A path that crosses itself is accepted (documented: the projection is a warm-started local
    search, ``Path::project_near``, so it cannot jump to the other branch). Driving the measured
    position exactly along the path through the crossing, s must increase steadily with e_y ~ 0."""
    pts = _loop_path()
    assert _self_crossing_arcs(pts) >= 1
    spec = _csv(tmp_path, "loop.csv", "x,y\n" + "".join(f"{x!r},{y!r}\n" for x, y in pts))
    # arc length and heading of the points (chords), to feed as measurements
    seg = [math.hypot(pts[k + 1][0] - pts[k][0], pts[k + 1][1] - pts[k][1]) for k in range(len(pts) - 1)]
    heading = [math.atan2(pts[k + 1][1] - pts[k][1], pts[k + 1][0] - pts[k][0])
               for k in range(len(pts) - 1)]
    slave, log = controller.slave()
    with slave:
        slave.enter_initialization({"path": spec, "controller": 3}, 0.0, None)
        slave.set(controller.inputs)
        slave.exit_initialization()
        s_prev, t = -1.0, 0.0
        arc = 0.0
        unwrapped = np.unwrap(heading)
        for k in range(1, len(pts) - 2):
            arc += seg[k - 1]
            v = seg[k] / H  # the measured position advances one chord per step
            slave.set({"X": pts[k][0], "Y": pts[k][1], "psi": float(unwrapped[k]), "vx": v,
                       "vy": 0.0, "r": 0.0})
            slave.do_step(t, H)
            t += H
            o = slave.get(["s", "e_y"])
            assert o["s"] > s_prev, f"s went back from {s_prev} to {o['s']} at point {k}"
            assert abs(o["s"] - arc) < 0.05 * arc + 0.5, (k, o["s"], arc)
            assert abs(o["e_y"]) < 0.05, (k, o["e_y"])
            s_prev = o["s"]


def test_paper_theorem_1_as_printed_is_reported_infeasible(
        controller: Fmu, controller_reference: np.ndarray) -> None:
    """formulation = 2 (the paper's Theorem 1 as printed, eq. 28) is infeasible for the paper's
    uncertainty set: fmi2ExitInitializationMode is an fmi2Error saying so; fmi2Reset recovers.
    (The formulation is that of the paper's design, lateral_design = 1.)"""
    slave, log = controller.slave()
    with slave:
        slave.enter_initialization({"formulation": 2, "lateral_design": 1}, 0.0, None)
        slave.set(controller.inputs)
        problem = expect_error(log, slave.exit_initialization, "infeasible")
        assert problem is None, f"PathController formulation = 2: {problem}"
        slave.raw.reset()
        slave.initialize({}, 0.0, None, init_inputs=controller.inputs)
        np.testing.assert_array_equal(controller.run(slave), controller_reference)
