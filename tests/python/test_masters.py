"""Two FMI masters, one result: the Rust master (`pathfmu-master`, the `fmi` crate's importer)
and the fmpy low-level loop (`pathfmu run`) run the same scenario files with the same
Gauss-Seidel call order on the same binaries, so their trajectories must agree to the last bit."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def _master_binary() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("debug", "release"):
        exe = target / profile / "pathfmu-master"
        if exe.is_file():
            return exe
    pytest.fail(f"pathfmu-master not built under {target} (scripts/test.sh builds it with `cargo build -p master`)")


def _read(path: Path) -> dict[str, np.ndarray]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.mark.parametrize("scenario,controller", [("dlc", 1), ("ramp", 2)])
def test_rust_master_agrees_with_fmpy(tmp_path: Path, plant_fmu: Path, controller_fmu: Path, scenario: str, controller: int) -> None:
    fmu_dir = plant_fmu.parent
    toml = REPO / "scripts" / "scenarios" / f"{scenario}.toml"
    rust_csv = tmp_path / "rust.csv"
    subprocess.run([str(_master_binary()), str(toml), "--fmu-dir", str(fmu_dir), "--controller", str(controller), "--out", str(rust_csv)], check=True, capture_output=True, text=True)
    subprocess.run([str(Path(sys.executable).with_name("pathfmu")), "run", str(toml), "--controller", str(controller), "--fmu-dir", str(fmu_dir), "--out", str(tmp_path / "py"), "--progress", "off"], check=True, capture_output=True, text=True)
    py_csv = next((tmp_path / "py").glob("*.csv"))
    rust, py = _read(rust_csv), _read(py_csv)
    assert len(rust["time"]) == len(py["time"]), "same number of communication points"
    assert len(rust["time"]) > 100
    for name in ["time", "X", "Y", "psi", "vx", "vy", "r", "delta_cmd", "Fx_cmd", "e_y", "vx_ref", "m_hat"]:
        assert np.array_equal(rust[name], py[name]), f"{name}: max difference {np.max(np.abs(rust[name] - py[name]))}"
