"""FMI 2.0 lifecycle through fmpy's low-level API: GUID check, call sequence, reset, instances."""

from __future__ import annotations

import shutil
from typing import Iterator

import numpy as np
import pytest
from fmpy import extract
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from pathfmu import fmu as pf

H = 0.01
STRAIGHT = {"X": 0.0, "Y": 0.0, "psi": 0.0, "vx": 20.0, "vy": 0.0, "r": 0.0}


@pytest.fixture(scope="module", params=(pf.PLANT_NAME, pf.CONTROLLER_NAME))
def fmu_info(request: pytest.FixtureRequest) -> pf.FmuInfo:
    """Model description of each FMU in turn."""
    return request.getfixturevalue("plant_info" if request.param == pf.PLANT_NAME else "controller_info")


@pytest.fixture()
def unzipdir(fmu_info: pf.FmuInfo) -> Iterator[str]:
    """A fresh extraction of the FMU, removed afterwards."""
    d = extract(str(fmu_info.path))
    yield d
    shutil.rmtree(d, ignore_errors=True)


def _raw(info: pf.FmuInfo, unzipdir: str, guid: str | None = None, name: str = "inst") -> FMU2Slave:
    return FMU2Slave(guid=guid or info.md.guid, unzipDirectory=unzipdir,
                     modelIdentifier=info.md.coSimulation.modelIdentifier, instanceName=name)


def _inputs(info: pf.FmuInfo) -> dict[str, float]:
    if info.md.coSimulation.modelIdentifier == pf.PLANT_NAME:
        return {"delta_cmd": 0.02, "Fx_cmd": 300.0, "mu": 1.0, "grade": 0.0}
    return dict(STRAIGHT)


def _watch(info: pf.FmuInfo) -> list[str]:
    if info.md.coSimulation.modelIdentifier == pf.PLANT_NAME:
        return ["X", "Y", "psi", "vx", "vy", "r"]
    return ["delta_cmd", "Fx_cmd", "e_y", "s", "vx_ref"]


def _simulate(slave: pf.Slave, info: pf.FmuInfo, n: int, start: dict | None = None) -> np.ndarray:
    slave.initialize(start or {}, 0.0, None, init_inputs=_inputs(info))
    names = _watch(info)
    rows = []
    for k in range(n):
        slave.do_step(k * H, H)
        rows.append(slave.get_reals(names))
    return np.array(rows)


def test_wrong_guid_fails_to_instantiate(fmu_info: pf.FmuInfo, unzipdir: str) -> None:
    fmu = _raw(fmu_info, unzipdir, guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate()
    fmu.freeLibrary()


def test_right_guid_instantiates(fmu_info: pf.FmuInfo, unzipdir: str) -> None:
    fmu = _raw(fmu_info, unzipdir)
    fmu.instantiate()
    fmu.freeInstance()


def test_do_step_before_initialization_is_an_error(fmu_info: pf.FmuInfo, unzipdir: str) -> None:
    fmu = _raw(fmu_info, unzipdir)
    fmu.instantiate()
    try:
        with pytest.raises(FMICallException):
            fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    finally:
        fmu.freeInstance()


def test_exit_without_enter_is_an_error(fmu_info: pf.FmuInfo, unzipdir: str) -> None:
    fmu = _raw(fmu_info, unzipdir)
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        with pytest.raises(FMICallException):
            fmu.exitInitializationMode()
    finally:
        fmu.freeInstance()


def test_setting_an_output_after_initialization_is_an_error(fmu_info: pf.FmuInfo) -> None:
    output = _watch(fmu_info)[0]
    with pf.Slave(fmu_info) as slave:
        slave.initialize({}, 0.0, None, init_inputs=_inputs(fmu_info))
        with pytest.raises(FMICallException):
            slave.set({output: 1.0})


def test_wrong_communication_point_is_an_error(fmu_info: pf.FmuInfo) -> None:
    with pf.Slave(fmu_info) as slave:
        slave.initialize({}, 0.0, None, init_inputs=_inputs(fmu_info))
        slave.do_step(0.0, H)
        with pytest.raises(FMICallException):
            slave.do_step(0.5, H)  # the FMU is at t = 0.01


def test_reset_loop_reproduces_the_first_run(fmu_info: pf.FmuInfo) -> None:
    with pf.Slave(fmu_info) as slave:
        first = _simulate(slave, fmu_info, 20)
        assert np.all(np.isfinite(first))
        for _ in range(20):
            slave.raw.reset()
            again = _simulate(slave, fmu_info, 20)
            np.testing.assert_array_equal(again, first)


def test_two_instances_are_independent(fmu_info: pf.FmuInfo, unzipdir: str) -> None:
    is_plant = fmu_info.md.coSimulation.modelIdentifier == pf.PLANT_NAME
    start_a = {"vx0": 10.0} if is_plant else {"v_cruise": 10.0}
    start_b = {"vx0": 20.0} if is_plant else {"v_cruise": 20.0}
    with pf.Slave(fmu_info, instance_name="solo") as solo:
        ref_a = _simulate(solo, fmu_info, 30, start_a)
    # both instances from one extraction: the same shared library, so global state would show
    with pf.Slave(fmu_info, instance_name="a", unzipdir=unzipdir) as a, \
            pf.Slave(fmu_info, instance_name="b", unzipdir=unzipdir) as b:
        a.initialize(start_a, 0.0, None, init_inputs=_inputs(fmu_info))
        b.initialize(start_b, 0.0, None, init_inputs=_inputs(fmu_info))
        names = _watch(fmu_info)
        rows_a, rows_b = [], []
        for k in range(30):  # interleaved stepping
            a.do_step(k * H, H)
            b.do_step(k * H, H)
            rows_a.append(a.get_reals(names))
            rows_b.append(b.get_reals(names))
    np.testing.assert_array_equal(np.array(rows_a), ref_a)
    assert not np.array_equal(np.array(rows_a), np.array(rows_b))
