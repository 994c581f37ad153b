"""Independent cvxpy + Clarabel formulation of pathfmu's VertexExact LMI synthesis.

Cross-check for control/src/lmi (issue 4): the same design model (paper eq. 13 with errata 4-8)
and the same exact vertex LMIs (errata 11), written here directly in the *full* bounded-real-lemma
form (13x13 blocks before dropping zero-weight disturbance columns) rather than the reduced 8x8
form the Rust code solves, so the Schur-complement manipulations are checked as well.

    pathfmu lmi-crosscheck [--params JSON_OR_FILE] [--step2]    -> Rust vs cvxpy, γ* (and gains)
    pathfmu lmi-crosscheck --cvxpy-only [--params ...] [--step2] -> this module's result as JSON
    pathfmu lmi-crosscheck --bench [--repeat N]                  -> timing table vs Rust

(:mod:`pathfmu.commands.lmi_crosscheck`; ``scripts/lmi_cvxpy.py`` is a thin wrapper kept for one
release, with the old options.)

Parameters (JSON object, all optional; same keys as control/examples/lmi_json.rs): controller
(1 or 2), m_min, m_max, iz_min, iz_max, lf, lr, cf0, cr0, c_unc, vx_min, vx_max, gamma_factor,
w_weights (5), z_weights (3), u_weight, tie_stiffness. The design defaults are the FMU's: the start
values that PathController declares (modelDescription/golden/PathController.xml, generated from
the Rust ControllerParams defaults; outside a checkout the packaged PathController.fmu's
modelDescription.xml); controller 2 fixes m = m_nom and Iz = Iz_nom as the FMU does.
"""
import itertools
import json
import os
import subprocess
import time
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

from pathfmu import cargo
from pathfmu import fmu as pf
from pathfmu import paths
from pathfmu.errors import ToolError

MARGIN = 1e-7
GAMMA_RTOL = 1e-3
"""Agreement bound of γ* (relative), as in tests/python/test_lmi_crosscheck.py."""
GAIN_RTOL = 0.02
"""Agreement bound of the gains: max |ΔK| ≤ 2 % of max |K| (as in the test)."""
_GOLDEN = paths.golden_dir()
MODEL_DESCRIPTION = str(_GOLDEN / "PathController.xml") if _GOLDEN is not None else None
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


def fmu_defaults(path=None):
    """The design parameters' start values as PathController declares them (the golden XML of
    the checkout, else the packaged FMU's modelDescription.xml)."""
    path = path or MODEL_DESCRIPTION
    if path is not None:
        root = ET.parse(path).getroot()
    else:
        with zipfile.ZipFile(pf.require_fmu(pf.CONTROLLER_NAME)) as zf:
            root = ET.fromstring(zf.read("modelDescription.xml"))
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
    set LMI_NO_BUILD=1 to use an existing binary as is. :class:`~pathfmu.errors.ToolError` when
    there is no checkout, no cargo, or the build fails (:func:`pathfmu.cargo.release_binary`)."""
    exe = cargo.release_binary(
        "control", "lmi_json", build=not os.environ.get("LMI_NO_BUILD"),
        no_checkout="the Rust side of the cross-check needs a pathfmu checkout (cargo builds control's lmi_json example)",
        missing_hint="unset LMI_NO_BUILD to build it")
    return str(exe)


def run_rust(exe, params):
    """The Rust synthesis of ``params`` (same keys as :func:`load_params`) as a dict."""
    try:
        out = subprocess.run([exe, json.dumps(params)], capture_output=True, text=True, check=True, timeout=600)
    except subprocess.CalledProcessError as exc:
        raise ToolError(f"{exe} failed (exit {exc.returncode}): {exc.stderr.strip()[-300:]}") from exc
    return json.loads(out.stdout)


def crosscheck(given, step2=False):
    """Rust vs cvxpy on the design ``given`` (a dict of :func:`load_params` keys): γ* of both,
    their relative difference and (with ``step2``) the largest gain difference relative to the
    largest gain. ``ok`` when both solved, got the same design, and agree within
    :data:`GAMMA_RTOL` (and :data:`GAIN_RTOL`)."""
    rs = run_rust(rust_example(), given)
    p = load_params(json.dumps(given))
    same_design = {k: p[k] for k in rs.get("design", {})} == rs.get("design")
    py = solve(p, step2=step2)
    out = dict(rust_ok=bool(rs.get("ok")), same_design=same_design, cvxpy_status=py["status"],
               gamma_star_rust=rs.get("gamma_star"), gamma_star_cvxpy=py["gamma_star"],
               rust_lmi_max_eig=rs.get("lmi_max_eig"), rust_closed_loop_max_re=rs.get("closed_loop_max_re"))
    out["gamma_rel_diff"] = abs(out["gamma_star_rust"] - py["gamma_star"]) / py["gamma_star"] if rs.get("ok") else None
    ok = out["rust_ok"] and same_design and py["status"] in ("optimal", "optimal_inaccurate") \
        and out["gamma_rel_diff"] <= GAMMA_RTOL
    if step2 and out["rust_ok"]:
        k_rs, k_py = np.array(rs["K"]), np.array(py["K"])
        out["step2_status"] = py["step2_status"]
        out["gain_rel_diff"] = float(np.abs(k_rs - k_py).max() / np.abs(k_py).max())
        ok = ok and py["step2_status"] == "optimal" and out["gain_rel_diff"] <= GAIN_RTOL
    out["ok"] = bool(ok)
    return out


def bench(repeat, progress=None):
    """Print the timing table: cvxpy + Clarabel (median of ``repeat`` runs) against the Rust
    synthesis; ``progress(k, n)`` after each cvxpy run."""
    p = load_params(None)
    py1, py2 = [], []
    for _ in range(repeat):
        r = solve(p, step2=True)
        py1.append(r["solve_time_s"])
        py2.append(r["total_time_s"])
        if progress is not None:
            progress(len(py2), repeat)
    exe = rust_example()
    rs = run_rust(exe, {"repeat": max(repeat, 10)})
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
