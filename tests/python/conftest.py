"""Shared fixtures: the scripts directory on sys.path and the packaged FMUs.

FMU fixtures skip (with the reason) only when the .fmu file does not exist; CI builds the FMUs
with ``cargo xtask fmu`` before running this suite, so there they always run.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = REPO_ROOT / "scripts"
if str(SCRIPTS) not in sys.path:
    sys.path.insert(0, str(SCRIPTS))

import pathfmu_fmu as pf  # noqa: E402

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
