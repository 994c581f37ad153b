"""Cross-check of the Rust LMI synthesis (control/src/lmi, VertexExact) against an independent
cvxpy + Clarabel formulation (pathfmu.lmi_cvxpy): the same γ* within a relative 1e-3, for the
FMU's default designs of controllers 1 and 2 and two variants of them. Each case checks first
that both sides got the same design parameters (the Rust example echoes its own).

The Rust side solves the reduced 8x8 form (γ² moved onto the output block, zero-weight
disturbance columns dropped, problem scaling, errata 13); the Python side solves the full
13x13 bounded-real-lemma blocks in physical units, so agreement checks the algebra as well.
Tolerance: both solvers stop at ~1e-8 gaps, but the Rust LMIs are strict by a margin in scaled
units and the problem's γ-optimum is flat (errata 12); observed differences are ~2e-5 relative.
"""
import importlib
import json
import subprocess

import numpy as np
import pytest

GAMMA_RTOL = 1e-3


def _load_script():
    return importlib.import_module("pathfmu.lmi_cvxpy")


@pytest.fixture(scope="session")
def lmi_cvxpy():
    pytest.importorskip("cvxpy")
    return _load_script()


@pytest.fixture(scope="session")
def rust_exe(lmi_cvxpy):
    return lmi_cvxpy.rust_example()


def run_rust(exe, params):
    out = subprocess.run([exe, json.dumps(params)], capture_output=True, text=True, check=True, timeout=120)
    return json.loads(out.stdout)


CASES = {
    "default": {},
    "controller2": {"controller": 2},
    "tied_stiffness_narrow_speed": {"tie_stiffness": True, "vx_min": 10.0, "vx_max": 25.0},
    "other_vehicle": {"m_min": 1500.0, "m_max": 2100.0, "iz_min": 2200.0, "iz_max": 3300.0,
                      "lf": 1.3, "lr": 1.6, "cf0": 1.2e5, "cr0": 1.3e5, "c_unc": 0.2},
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_gamma_star_agrees_with_cvxpy(name, lmi_cvxpy, rust_exe):
    params = CASES[name]
    rs = run_rust(rust_exe, params)
    assert rs["ok"], rs
    p = lmi_cvxpy.load_params(json.dumps(params))
    # Both sides solve the same design: the FMU's defaults with the case's overrides.
    assert {k: p[k] for k in rs["design"]} == rs["design"], (p, rs["design"])
    py = lmi_cvxpy.solve(p)
    # Unscaled physical units (deliberately, to stay independent) can end "optimal_inaccurate".
    assert py["status"] in ("optimal", "optimal_inaccurate"), py
    assert abs(rs["gamma_star"] - py["gamma_star"]) <= GAMMA_RTOL * py["gamma_star"], (rs["gamma_star"], py["gamma_star"])
    # The Rust result is verified a posteriori (negative margins).
    assert rs["lmi_max_eig"] < 0 and rs["closed_loop_max_re"] < 0


def test_default_gains_agree_with_cvxpy_step2(lmi_cvxpy, rust_exe):
    rs = run_rust(rust_exe, {})
    p = lmi_cvxpy.load_params(None)
    assert {k: p[k] for k in rs["design"]} == rs["design"], (p, rs["design"])
    py = lmi_cvxpy.solve(p, step2=True)
    assert py["step2_status"] == "optimal", py
    k_rs, k_py = np.array(rs["K"]), np.array(py["K"])
    scale = np.abs(k_py).max()
    assert np.abs(k_rs - k_py).max() <= 0.02 * scale, (k_rs, k_py)
