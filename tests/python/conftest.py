"""Shared fixtures: the packaged FMUs (the tests import the installed ``pathfmu`` package).

FMU fixtures skip (with the reason) only when the .fmu file does not exist; CI builds the FMUs
with ``cargo xtask fmu`` before running this suite, so there they always run.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pathfmu import fmu as pf

REFERENCE_DIR = Path(__file__).resolve().parent / "reference"


def _fmu_or_skip(name: str) -> Path:
    path = pf.fmu_path(name)
    if not path.is_file():
        pytest.skip(f"{path} is missing: build the FMUs with `cargo xtask fmu` first")
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    """Path of the packaged VehiclePlant.fmu."""
    return _fmu_or_skip(pf.PLANT_NAME)


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    """Path of the packaged PathController.fmu."""
    return _fmu_or_skip(pf.CONTROLLER_NAME)


@pytest.fixture(scope="session")
def plant_info(plant_fmu: Path) -> pf.FmuInfo:
    """Model description of VehiclePlant.fmu."""
    return pf.load_info(plant_fmu)


@pytest.fixture(scope="session")
def controller_info(controller_fmu: Path) -> pf.FmuInfo:
    """Model description of PathController.fmu."""
    return pf.load_info(controller_fmu)


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """Directory of the reviewed reference CSVs."""
    return REFERENCE_DIR
