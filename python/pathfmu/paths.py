"""Where pathfmu finds its data: the repository checkout or an installed data location.

The scenario files (``scripts/scenarios/*.toml``) and the SSP system structures
(``scenarios/ssp/<name>/SystemStructure.ssd``) are part of the repository. With the editable
install that ``scripts/setup.sh`` makes (``pip install -e .``) the package lives in
``<repo>/python/pathfmu`` and reads them from the checkout. A regular (wheel) install also
copies them to ``<prefix>/share/pathfmu/{scenarios,ssp}`` (``[tool.setuptools.data-files]`` in
``pyproject.toml``); they are used when no checkout is found.

Build products (``target/fmu/*.fmu``, ``target/ssp/*.ssp``) and run outputs (``results/``) live
in the checkout; without one they are looked up relative to the current directory.
``$PATHFMU_FMU_DIR`` overrides the FMU directory everywhere.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


def _looks_like_repo(path: Path) -> bool:
    return (path / "scripts" / "scenarios").is_dir() and (path / "Cargo.toml").is_file()


def _find_repo_root() -> Path | None:
    """The checkout holding this package (editable install), else the current directory if it is one."""
    here = Path(__file__).resolve().parent.parent.parent  # <repo>/python/pathfmu/paths.py
    for candidate in (here, Path.cwd()):
        if _looks_like_repo(candidate):
            return candidate
    return None


REPO_ROOT: Path | None = _find_repo_root()
"""Root of the pathfmu checkout, or None when the package runs outside one."""

DATA_PREFIX = Path(sys.prefix) / "share" / "pathfmu"
"""The installed data location of a non-editable install."""


def repo_root() -> Path:
    """The checkout, for generators that write into the source tree; an error outside one."""
    if REPO_ROOT is None:
        raise SystemExit("this command writes into a pathfmu checkout: run it from one "
                         "(an editable install, or the checkout as the current directory)")
    return REPO_ROOT


def _base() -> Path:
    return REPO_ROOT if REPO_ROOT is not None else Path.cwd()


def scenario_dir() -> Path:
    """Directory of the named scenario files: ``<repo>/scripts/scenarios`` or the installed copy."""
    if REPO_ROOT is not None:
        return REPO_ROOT / "scripts" / "scenarios"
    return DATA_PREFIX / "scenarios"


def ssp_source_dir() -> Path:
    """Directory of the reviewed SSP system structures: ``<repo>/scenarios/ssp`` or the installed copy."""
    if REPO_ROOT is not None:
        return REPO_ROOT / "scenarios" / "ssp"
    return DATA_PREFIX / "ssp"


def fmu_dir() -> Path:
    """Directory holding the packaged FMUs: ``$PATHFMU_FMU_DIR`` or ``<repo>/target/fmu``."""
    env = os.environ.get("PATHFMU_FMU_DIR")
    return Path(env) if env else _base() / "target" / "fmu"


def ssp_out_dir() -> Path:
    """Where SSP archives are built: ``<repo>/target/ssp``."""
    return _base() / "target" / "ssp"


def results_dir() -> Path:
    """Default output directory of runs and reports: ``<repo>/results``."""
    return _base() / "results"


def golden_dir() -> Path | None:
    """The reviewed golden modelDescription files (``<repo>/modelDescription/golden``), if present."""
    if REPO_ROOT is None:
        return None
    path = REPO_ROOT / "modelDescription" / "golden"
    return path if path.is_dir() else None


def reference_dir() -> Path:
    """The reviewed reference trajectories of the tests (``<repo>/tests/python/reference``)."""
    return _base() / "tests" / "python" / "reference"
