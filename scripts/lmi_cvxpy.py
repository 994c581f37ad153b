#!/usr/bin/env python3
"""Independent cvxpy + Clarabel formulation of pathfmu's VertexExact LMI synthesis.

Cross-check for control/src/lmi (issue 4): the same design model (paper eq. 13 with errata 4-8)
and the same exact vertex LMIs (errata 11), written here directly in the *full* bounded-real-lemma
form (13x13 blocks before dropping zero-weight disturbance columns) rather than the reduced 8x8
form the Rust code solves, so the Schur-complement manipulations are checked as well.

    python scripts/lmi_cvxpy.py [--params JSON_OR_FILE] [--step2]   -> prints a JSON result
    python scripts/lmi_cvxpy.py --bench [--repeat N]                 -> timing table vs Rust

Parameters (JSON object, all optional; same keys as control/examples/lmi_json.rs): controller
(1 or 2), m_min, m_max, iz_min, iz_max, lf, lr, cf0, cr0, c_unc, vx_min, vx_max, gamma_factor,
w_weights (5), z_weights (3), u_weight, tie_stiffness. The design defaults are the FMU's: the start
values that PathController declares (modelDescription/golden/PathController.xml, generated from
the Rust ControllerParams defaults); controller 2 fixes m = m_nom and Iz = Iz_nom as the FMU does.
"""
import argparse
import itertools
import json
import os
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import numpy as np

MARGIN = 1e-7
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODEL_DESCRIPTION = os.path.join(REPO, "modelDescription", "golden", "PathController.xml")
# Key here (and in lmi_json) -> PathController parameter whose start value is the default.
FMU_PARAMETERS = dict(
    m_min="m_min", m_max="m_max", iz_min="Iz_min", iz_max="Iz_max", lf="lf", lr="lr",
    cf0="Cf0", cr0="Cr0", c_unc="C_unc", vx_min="vx_min", vx_max="vx_max",
    gamma_factor="gamma_factor", m_nom="m_nom", iz_nom="Iz_nom",
)
# Library defaults of SynthesisOptions (not FMU parameters).
OPTION_DEFAULTS = dict(
    w_weights=[1.0, 0.0, 1.0, 1.0, 0.0], z_weights=[1.0, 1.0, 0.1], u_weight=1.0,
    tie_stiffness=False,
)


def fmu_defaults(path=MODEL_DESCRIPTION):
    """The design parameters' start values as PathController declares them."""
    root = ET.parse(path).getroot()
    start = {v.get("name"): v.find("Real").get("start")
             for v in root.iter("ScalarVariable") if v.find("Real") is not None}
    return {key: float(start[name]) for key, name in FMU_PARAMETERS.items()}


def load_params(arg):
    """Defaults (the FMU's controller-1 design) updated by a JSON object or file; key
    `controller` = 2 selects the FMU's controller-2 design (m = m_nom, Iz = Iz_nom) before the
    other keys apply."""
    given = {}
    if arg:
        text = open(arg).read() if os.path.isfile(arg) else arg
        given = json.loads(text)
    p = fmu_defaults() | dict(OPTION_DEFAULTS)
    controller = given.pop("controller", 1)
    if controller == 2:
        p.update(m_min=p["m_nom"], m_max=p["m_nom"], iz_min=p["iz_nom"], iz_max=p["iz_nom"])
    elif controller != 1:
        raise ValueError(f"controller = {controller} must be 1 or 2")
    p.update(given)
    return p


def plant(p, vx, w, cf, cr, a, b):
    """A, B1, B2 of eq. (13) at (vx, 1/vx = w) with errata 4 and 7."""
    lf, lr = p["lf"], p["lr"]
    A = np.array([
        [0, vx, 1, 0],
        [0, 0, 0, 1],
        [0, 0, -(cf + cr) * a * w, -vx - (cf * lf - cr * lr) * a * w],
        [0, 0, (cr * lr - cf * lf) * b * w, -(cf * lf**2 + cr * lr**2) * b * w],
    ], dtype=float)
    B1 = np.array([[0], [0], [cf * a], [cf * lf * b]], dtype=float)
    B2 = np.zeros((4, 5))
    B2[0, 0] = 1
    B2[1, 1] = -vx
    B2[2, 2] = 1
    B2[3, 3] = 1
    B2[:, 4:5] = B1
    return A, B1, B2


def vertex_set(p):
    c = p["c_unc"]
    ends = lambda lo, hi: sorted({lo, hi})
    corners = list(itertools.product(
        ends(p["cf0"] * (1 - c), p["cf0"] * (1 + c)),
        ends(p["cr0"] * (1 - c), p["cr0"] * (1 + c)),
        ends(1 / p["m_max"], 1 / p["m_min"]),
        ends(1 / p["iz_max"], 1 / p["iz_min"]),
    ))
    if p["tie_stiffness"] and c > 0:
        corners = [k for k in corners if (k[0] > p["cf0"]) == (k[1] > p["cr0"])]
    v0, v1 = p["vx_min"], p["vx_max"]
    speeds = [(v0, 1 / v0), (v0, 1 / v1), (v1, 1 / v0), (v1, 1 / v1)]
    return speeds, corners


def perf(p):
    rows = []
    for j, wz in enumerate(p["z_weights"]):
        if wz != 0:
            r = np.zeros(4)
            r[j] = wz
            rows.append((r, 0.0))
    if p["u_weight"] != 0:
        rows.append((np.zeros(4), p["u_weight"]))
    C = np.array([r for r, _ in rows])
    D = np.array([[d] for _, d in rows])
    return C, D


def build(p, cp, gamma2=None):
    """Variables and constraints of step 1 (gamma2 None: minimise γ²) or step 2 (fixed γ²)."""
    speeds, corners = vertex_set(p)
    C, D = perf(p)
    W = np.diag(p["w_weights"])
    nz, nw = C.shape[0], 5
    Q = cp.Variable((4, 4), symmetric=True)
    H = [cp.Variable((1, 4)) for _ in range(4)]
    g2 = cp.Variable() if gamma2 is None else gamma2
    cons = [Q >> MARGIN * np.eye(4)]
    n = 4 + nw + nz
    for i, (vx, w) in enumerate(speeds):
        for (cf, cr, a, b) in corners:
            A, B1, B2 = plant(p, vx, w, cf, cr, a, b)
            B2w = B2 @ W
            T = A @ Q + B1 @ H[i]
            Z = C @ Q + D @ H[i]
            M = cp.bmat([
                [T + T.T, B2w, Z.T],
                [B2w.T, -g2 * np.eye(nw), np.zeros((nw, nz))],
                [Z, np.zeros((nz, nw)), -np.eye(nz)],
            ])
            cons.append(0.5 * (M + M.T) << -MARGIN * np.eye(n))
    return Q, H, g2, cons, len(speeds) * len(corners)


def solve(p, step2=False):
    import cvxpy as cp
    t0 = time.perf_counter()
    Q, H, g2, cons, nlmi = build(p, cp)
    prob = cp.Problem(cp.Minimize(g2), cons)
    prob.solve(solver=cp.CLARABEL)
    t1 = time.perf_counter()
    out = dict(status=prob.status, gamma_star=float(np.sqrt(g2.value)), n_lmi=nlmi,
               solve_time_s=t1 - t0, solver_time_s=prob.solver_stats.solve_time)
    if step2:
        gamma = p["gamma_factor"] * out["gamma_star"]
        Q, H, _, cons, _ = build(p, cp, gamma2=gamma**2)
        t = cp.Variable()
        for Hi in H:
            cons.append(cp.bmat([[cp.reshape(t, (1, 1), order="F"), Hi], [Hi.T, Q]]) >> 0)
        prob2 = cp.Problem(cp.Minimize(t), cons)
        prob2.solve(solver=cp.CLARABEL)
        Qi = np.linalg.inv(Q.value)
        out.update(step2_status=prob2.status, gamma=gamma,
                   K=[(Hi.value @ Qi).ravel().tolist() for Hi in H],
                   total_time_s=time.perf_counter() - t0)
    return out


def rust_example():
    """Path of the release build of control/examples/lmi_json.rs.

    `cargo build` runs every time (a no-op when up to date) so a stale binary is never used;
    set LMI_NO_BUILD=1 to use an existing binary as is."""
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(REPO, "target"))
    exe = os.path.join(target, "release", "examples", "lmi_json")
    if not os.environ.get("LMI_NO_BUILD"):
        subprocess.run(["cargo", "build", "--release", "-p", "control", "--example", "lmi_json"],
                       cwd=REPO, check=True)
    return exe


def bench(repeat):
    p = load_params(None)
    py1, py2 = [], []
    for _ in range(repeat):
        r = solve(p, step2=True)
        py1.append(r["solve_time_s"])
        py2.append(r["total_time_s"])
    exe = rust_example()
    rs = json.loads(subprocess.run([exe, json.dumps({"repeat": max(repeat, 10)})],
                                   capture_output=True, text=True, check=True).stdout)
    med = lambda v: float(np.median(v))
    rows = [
        ("cvxpy+Clarabel, step 1 (min γ², build+solve)", med(py1)),
        ("cvxpy+Clarabel, steps 1+2 (build+solve)", med(py2)),
        ("Rust synthesize (steps 1+2 + verification), median", rs["time_median_s"]),
        ("Rust synthesize, min", rs["time_min_s"]),
    ]
    print(f"{'what':58s} {'time [ms]':>10s}")
    for name, t in rows:
        print(f"{name:58s} {1e3 * t:10.1f}")
    print(f"{'speed-up (cvxpy steps 1+2 / Rust median)':58s} {med(py2) / rs['time_median_s']:10.1f}x")
    print(f"gamma* cvxpy {r['gamma_star']:.6f}  Rust {rs['gamma_star']:.6f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--params", help="JSON object or path of a JSON file")
    ap.add_argument("--step2", action="store_true", help="also solve the gain-energy step")
    ap.add_argument("--bench", action="store_true", help="print a timing table against Rust")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    if a.bench:
        bench(a.repeat)
        return 0
    print(json.dumps(solve(load_params(a.params), step2=a.step2)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
