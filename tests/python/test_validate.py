"""Every packaged FMU passes fmpy's validation, through the API and the command line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from pathfmu import fmu as pf

FMUS = (pf.PLANT_NAME, pf.CONTROLLER_NAME)


@pytest.fixture(scope="session", params=FMUS)
def fmu(request: pytest.FixtureRequest) -> Path:
    """Each packaged FMU in turn."""
    return request.getfixturevalue("plant_fmu" if request.param == pf.PLANT_NAME else "controller_fmu")


def test_validate_fmu_finds_no_problems(fmu: Path) -> None:
    assert validate_fmu(str(fmu)) == []


def _fmpy_script() -> str:
    script = Path(sys.executable).with_name("fmpy")
    assert script.is_file(), f"the fmpy console script is missing beside {sys.executable}"
    return str(script)


@pytest.mark.parametrize("cli", ("python -m fmpy", "fmpy"))
def test_validate_cli_exits_zero(fmu: Path, cli: str) -> None:
    # fmpy 0.3.32 has no fmpy.command_line module; `python -m fmpy` runs fmpy.cli
    cmd = [sys.executable, "-m", "fmpy"] if cli == "python -m fmpy" else [_fmpy_script()]
    proc = subprocess.run([*cmd, "validate", str(fmu)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "No problems found" in proc.stdout


def test_model_identifier_is_file_stem(fmu: Path) -> None:
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None
    assert md.coSimulation.modelIdentifier == fmu.stem


def test_plant_declares_the_contract(plant_info: pf.FmuInfo) -> None:
    v = plant_info.variables
    for name in ("delta_cmd", "Fx_cmd", "mu", "grade"):
        assert v[name].causality == "input", name
    for name in ("X", "Y", "psi", "vx", "vy", "r", "ax", "ay", "delta", "beta", "util_max",
                 "Fz_fl", "Fz_fr", "Fz_rl", "Fz_rr"):
        assert v[name].causality == "output", name
    for name in ("m", "Iz", "lf", "lr", "Cf", "Cr", "X0", "Y0", "psi0", "vx0", "model"):
        assert v[name].causality == "parameter", name
    assert v["model"].type == "Integer"


def test_controller_declares_the_contract(controller_info: pf.FmuInfo) -> None:
    v = controller_info.variables
    for name in ("X", "Y", "psi", "vx", "vy", "r"):
        assert v[name].causality == "input", name
    for name in ("delta_cmd", "Fx_cmd", "e_y", "e_psi", "s", "kappa", "vx_ref", "delta_ffw",
                 "delta_fb", "m_hat", "w5_hat", "S"):
        assert v[name].causality == "output", name
    for name in ("controller", "path", "v_cruise", "mu_est", "m_nom", "Iz_nom"):
        assert v[name].causality == "parameter", name
    assert v["controller"].type == "Integer" and v["path"].type == "String"
    assert {1, 2} <= set(pf.controller_options(controller_info))
