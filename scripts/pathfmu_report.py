#!/usr/bin/env python3
"""Paper-reproduction report: RMS tables, ratios next to the paper's, design choices, figures.

Reads the runs written by ``pathfmu_run.py`` / ``pathfmu_main.py`` (``<results>/<scenario>_ctrl<N>
.csv`` + ``.json``) and writes ``<results>/report.md`` with PNG figures in ``<results>/figures/``
(the groups of the paper's Figs 8–12 for the DLC and 13–17 for the ramp). Every number in the
report comes from those files or from the FMUs' parameter values recorded in them.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from fmpy.util import read_csv

import pathfmu_fmu as pf

PAPER_RATIOS: dict[str, tuple[float, float, float]] = {
    "dlc": (44.32, 65.74, 47.59),   # Table 2: velocity, lateral, heading error RMS ctrl1/ctrl2 [%]
    "ramp": (12.21, 69.82, 90.42),  # Table 3
}
PAPER_FIGS = {"dlc": "8–12", "ramp": "13–17"}
CONTROLLER_NAMES = {
    1: "1: paper's integrated controller (LMI robust FB + RBF-NN adaptive SMC)",
    2: "2: paper's comparison (Cf/Cr-only robust FB + eq. 58 SMC)",
    3: "3: LQR + curvature feedforward",
    4: "4: Stanley + feedforward",
}
COLORS = {1: "C0", 2: "C1", 3: "C2", 4: "C3"}

# Parameters that shape the numbers, grouped for the report (names as in the FMUs' XML).
CONTROLLER_KEYS = {
    "design model": ("m_nom", "Iz_nom", "lf", "lr", "Cf0", "Cr0", "C_unc", "m_min", "m_max",
                     "Iz_min", "Iz_max", "vx_min", "vx_max"),
    "synthesis": ("formulation", "gamma_factor", "gamma_star", "gamma", "synthesis_time",
                  "synthesis_iterations", "lmi_max_eig", "closed_loop_max_re"),
    "feedforward and limits": ("t_preview", "S_delta", "delta_max", "h_g", "track"),
    "speed profile": ("v_cruise", "mu_est", "sf_v", "sf_ax", "ax_max", "drive_share", "profile_smoothing"),
    "longitudinal SMC / RBF": ("xi", "eta", "k_s", "phi", "int_max", "sigma_w", "sigma_m",
                               "rbf_step_e", "rbf_step_i", "rbf_width", "dead_zone", "leakage",
                               "w_max", "smc2_literal", "Fx_max", "Fx_min"),
    "baselines": ("lqr_q_ey", "lqr_q_epsi", "lqr_q_vy", "lqr_q_r", "lqr_r", "k_stanley", "k_soft", "k_yaw"),
}
PLANT_KEYS = {
    "vehicle": ("model", "m", "Iz", "lf", "lr", "h_cg", "track_f", "track_r", "Cf", "Cr"),
    "actuators": ("steer_delay", "steer_tau", "steer_rate_max", "steer_max", "fx_delay", "fx_tau"),
    "tyres (MF 5.2 scale factors)": ("tyre_lky", "tyre_lkx", "tyre_lmuy", "tyre_lmux"),
    "integration and resistances": ("dt_max", "tau_load", "roll_share_f", "drive_share_f", "CdA", "f_roll"),
}


@dataclass
class Run:
    """One recorded run: its JSON summary and trajectories."""

    scenario: str
    controller: int
    summary: dict[str, Any]
    data: np.ndarray

    @property
    def metrics(self) -> dict[str, Any]:
        """The metrics section of the summary."""
        return self.summary["metrics"]


def load_runs(results: Path, scenarios: Sequence[str] = ("dlc", "ramp")) -> dict[str, dict[int, Run]]:
    """All ``<scenario>_ctrl<N>`` runs present in ``results``."""
    runs: dict[str, dict[int, Run]] = {}
    for name in scenarios:
        for js in sorted(results.glob(f"{name}_ctrl*.json")):
            try:
                controller = int(js.stem.rsplit("ctrl", 1)[1])
            except ValueError:
                continue
            csv = js.with_suffix(".csv")
            if not csv.is_file():
                continue
            summary = json.loads(js.read_text(encoding="utf-8"))
            runs.setdefault(name, {})[controller] = Run(name, controller, summary, read_csv(str(csv)))
    return runs


def fmt(x: Any, digits: int = 4) -> str:
    """Compact number formatting for tables."""
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            return "–"
        if x != 0 and (abs(x) >= 1e5 or abs(x) < 1e-3):
            return f"{x:.{digits - 1}e}"
        return f"{x:.{digits}g}"
    return str(x)


def ratio_pct(a: float | None, b: float | None) -> float | None:
    """100·a/b, or None when undefined."""
    if a is None or b is None or b == 0:
        return None
    return 100.0 * a / b


# ----------------------------------------------------------------------------------------------
# path reconstruction and figures
# ----------------------------------------------------------------------------------------------
def reference_path_points(data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Reference-path points implied by the controller's errors at each sample.

    PathController defines e_y as the signed lateral offset of the CG from its projection (+ left
    of the path) and e_psi = psi − psi_d (wrapped); hence the projection is
    (X, Y) − e_y·(−sin psi_d, cos psi_d) with psi_d = psi − e_psi.
    """
    psi_d = data["psi"] - data["e_psi"]
    x = data["X"] + data["e_y"] * np.sin(psi_d)
    y = data["Y"] - data["e_y"] * np.cos(psi_d)
    return x, y


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def make_figures(name: str, runs: dict[int, Run], fig_dir: Path, tag: str = "") -> list[tuple[str, Path]]:
    """The paper's figure groups for one scenario; returns (caption, path) pairs.

    ``tag`` is inserted in the file names (``<name>_<tag>_<figure>.png``) to keep several
    controller selections apart.
    """
    plt = _plt()
    fig_dir.mkdir(parents=True, exist_ok=True)
    out: list[tuple[str, Path]] = []
    ctrls = sorted(runs)
    first = runs[ctrls[0]].data

    def save(fig: Any, stem: str, caption: str) -> None:
        path = fig_dir / (f"{name}_{tag}_{stem}.png" if tag else f"{name}_{stem}.png")
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        out.append((caption, path))

    def label(c: int) -> str:
        return f"controller {c}"

    # curvature of the path (Fig. 8 / 13)
    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(first["s"], first["kappa"], "k")
    ax.set_xlabel("station s [m]")
    ax.set_ylabel("path curvature κ [1/m]")
    ax.set_title(f"{name}: curvature of the reference path at the vehicle's projection")
    ax.grid(True)
    save(fig, "curvature", "Curvature of the required path (paper Fig. 8 / 13)")

    # tracking (Fig. 9 / 14)
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for c in ctrls:
        d = runs[c].data
        axes[0].plot(d["time"], d["vx"], color=COLORS.get(c), label=f"{label(c)} vx")
        axes[0].plot(d["time"], d["vx_ref"], color=COLORS.get(c), ls="--", lw=0.9, label=f"{label(c)} vx_ref")
        axes[1].plot(d["time"], d["e_y"], color=COLORS.get(c), label=label(c))
        axes[2].plot(d["time"], np.degrees(d["e_psi"]), color=COLORS.get(c), label=label(c))
    axes[0].set_ylabel("vx [m/s]")
    axes[0].set_title(f"{name}: a longitudinal velocity, b lateral error, c heading error")
    axes[1].set_ylabel("e_y [m]")
    axes[2].set_ylabel("e_psi [deg]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True)
    axes[0].legend(fontsize=7, ncol=2)
    axes[1].legend(fontsize=8)
    save(fig, "tracking", "Tracking performance: velocity, lateral error, heading error (paper Fig. 9 / 14)")

    # dynamics (Fig. 10 / 15)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for c in ctrls:
        d = runs[c].data
        axes[0].plot(d["time"], np.degrees(d["r"]), color=COLORS.get(c), label=label(c))
        axes[1].plot(d["time"], np.degrees(d["beta"]), color=COLORS.get(c), label=label(c))
    axes[0].set_ylabel("yaw rate r [deg/s]")
    axes[0].set_title(f"{name}: a yaw rate, b sideslip angle")
    axes[1].set_ylabel("sideslip β [deg]")
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True)
        ax.legend(fontsize=8)
    save(fig, "dynamics", "Dynamics responses: yaw rate and sideslip angle (paper Fig. 10 / 15)")

    # control inputs (Fig. 11 / 16)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for c in ctrls:
        d = runs[c].data
        axes[0].plot(d["time"], np.degrees(d["delta"]), color=COLORS.get(c), label=f"{label(c)} actual δ")
        axes[0].plot(d["time"], np.degrees(d["delta_cmd"]), color=COLORS.get(c), ls=":", lw=0.9,
                     label=f"{label(c)} command")
        axes[1].plot(d["time"], d["Fx_cmd"] / 1000.0, color=COLORS.get(c), label=label(c))
    axes[0].set_ylabel("road-wheel angle [deg]")
    axes[0].set_title(f"{name}: a steering angle, b longitudinal force command")
    axes[1].set_ylabel("Fx_cmd [kN]")
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True)
    axes[0].legend(fontsize=7, ncol=2)
    axes[1].legend(fontsize=8)
    save(fig, "inputs", "Control inputs: steering angle and longitudinal force (paper Fig. 11 / 16)")

    # global trajectory (Fig. 12 / 17)
    fig, ax = plt.subplots(figsize=(8, 4.5 if name == "dlc" else 7))
    px, py = reference_path_points(first)
    ax.plot(px, py, "k--", lw=1.2, label="reference path")
    for c in ctrls:
        d = runs[c].data
        ax.plot(d["X"], d["Y"], color=COLORS.get(c), label=label(c))
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    if name != "dlc":
        ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{name}: global trajectory")
    ax.grid(True)
    ax.legend(fontsize=8)
    save(fig, "trajectory", "Global trajectory (paper Fig. 12 / 17)")
    return out


# ----------------------------------------------------------------------------------------------
# markdown
# ----------------------------------------------------------------------------------------------
def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    def esc(cell: str) -> str:
        return cell.replace("|", "\\|")

    lines = ["| " + " | ".join(esc(h) for h in header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return lines


def rms_table(name: str, runs: dict[int, Run]) -> list[str]:
    """RMS of e_v, e_y, e_psi per controller, then ctrl1/ctrl2 next to the paper's ratios."""
    rows = []
    for c in sorted(runs):
        m = runs[c].metrics
        rows.append([f"controller {c}", fmt(m["rms_ev"]), fmt(m["rms_ey"]), fmt(m["rms_epsi"]),
                     fmt(math.degrees(m["rms_epsi"]) if m["rms_epsi"] is not None else None)])
    lines = _md_table(["", "RMS e_v [m/s]", "RMS e_y [m]", "RMS e_psi [rad]", "RMS e_psi [deg]"], rows)
    if 1 in runs and 2 in runs:
        m1, m2 = runs[1].metrics, runs[2].metrics
        ours = [ratio_pct(m1[k], m2[k]) for k in ("rms_ev", "rms_ey", "rms_epsi")]
        paper = PAPER_RATIOS.get(name)
        lines += [""]
        lines += _md_table(
            ["ctrl1 / ctrl2", "velocity error", "lateral error", "heading error"],
            [["pathfmu (measured)", *[f"{fmt(v, 4)} %" for v in ours]],
             ["paper (Table 2/3)", *([f"{v:.2f} %" for v in paper] if paper else ["–"] * 3)]],
        )
    return lines


def metrics_table(runs: dict[int, Run]) -> list[str]:
    """All metrics per controller."""
    rows = []
    for c in sorted(runs):
        m = runs[c].metrics
        deg = (lambda v: fmt(math.degrees(v)) if v is not None else "–")
        rows.append([
            str(c), fmt(m["max_ev"]), fmt(m["max_ey"]), deg(m["max_epsi"]), deg(m["max_beta"]),
            fmt(m["max_util"]), deg(m["max_delta"]), deg(m["max_steer_rate"]), fmt(m["max_jerk"]),
            "PASS" if m["corridor_pass"] else "FAIL", "yes" if m["finite"] else "NO",
        ])
    return _md_table(
        ["ctrl", "max|e_v| [m/s]", "max|e_y| [m]", "max|e_psi| [deg]", "max|β| [deg]", "max util [-]",
         "max|δ| [deg]", "max δ rate [deg/s]", "max jerk [m/s³]", "±1 m corridor", "finite"],
        rows,
    )


def verdicts(name: str, runs: dict[int, Run]) -> list[str]:
    """Plain statements comparing our ratio with the paper's, per metric."""
    if not (1 in runs and 2 in runs) or name not in PAPER_RATIOS:
        return []
    m1, m2 = runs[1].metrics, runs[2].metrics
    lines = []
    for (key, label), paper in zip((("rms_ev", "velocity"), ("rms_ey", "lateral"), ("rms_epsi", "heading")),
                                   PAPER_RATIOS[name]):
        ours = ratio_pct(m1[key], m2[key])
        if ours is None:
            continue
        better = "smaller" if ours < 100 else "larger"
        agree = "same direction as the paper" if (ours < 100) == (paper < 100) else "opposite to the paper"
        lines.append(f"- {label} error: controller 1's RMS is {ours:.1f} % of controller 2's ({better}; "
                     f"paper {paper:.2f} %; {agree}).")
    return lines


def _param_rows(params: dict[str, Any], keys: Sequence[str]) -> list[list[str]]:
    return [[f"`{k}`", fmt(params[k], 6) if not isinstance(params[k], str) else f"`{params[k]}`"]
            for k in keys if k in params]


def design_choices(runs_by_scenario: dict[str, dict[int, Run]]) -> list[str]:
    """The parameters both FMUs reported, grouped; later scenarios list only what differs."""
    lines: list[str] = []
    first_cp: dict[str, Any] | None = None
    first_pp: dict[str, Any] | None = None
    first_name = ""
    for name, runs in runs_by_scenario.items():
        base = runs[min(runs)].summary
        cp, pp = base["controller_parameters"], base["plant_parameters"]
        sc = base["scenario"]
        lines += [f"### {name}", "",
                  f"Run settings: duration ≤ {sc['scenario']['duration']} s (the run ends at the path's end: "
                  f"`stop_at_path_end` = {sc['scenario'].get('stop_at_path_end')}), communication step "
                  f"{sc['scenario']['step']} s (= controller sample time), coupling "
                  f"`{sc['scenario']['coupling']}`, road μ {sc['road']['mu']}, grade {sc['road']['grade']} "
                  "(as [time, value] pairs).",
                  f"Scenario file values: plant {sc['plant']}, controller {sc['controller']}.", ""]
        if first_cp is not None and first_pp is not None:
            rows = [[f"PathController `{k}`", fmt(first_cp.get(k)), fmt(v)] for k, v in cp.items()
                    if first_cp.get(k) != v and not k.startswith("K") and k != "controller"]
            rows += [[f"VehiclePlant `{k}`", fmt(first_pp.get(k)), fmt(v)] for k, v in pp.items() if first_pp.get(k) != v]
            lines += [f"All other parameters as for {first_name}; these differ (controller 1's run):", ""]
            lines += _md_table(["parameter", first_name, name], rows) + [""]
        else:
            first_cp, first_pp, first_name = cp, pp, name
            for group, keys in CONTROLLER_KEYS.items():
                rows = _param_rows(cp, keys)
                if rows:
                    lines += [f"PathController — {group}:", ""] + _md_table(["parameter", "value"], rows) + [""]
            listed = {k2 for ks in CONTROLLER_KEYS.values() for k2 in ks}
            calc = [k for k in cp if k not in listed and not (k.startswith("K") and "_" in k)]
            if calc:
                lines += ["PathController — other parameters:", ""] + _md_table(["parameter", "value"], _param_rows(cp, calc)) + [""]
            for group, keys in PLANT_KEYS.items():
                rows = _param_rows(pp, keys)
                if rows:
                    lines += [f"VehiclePlant — {group}:", ""] + _md_table(["parameter", "value"], rows) + [""]
        gain_keys = [f"K{i}_{x}" for i in range(1, 5) for x in ("ey", "epsi", "vy", "r")]
        rows = []
        for c in sorted(runs):
            cpc = runs[c].summary["controller_parameters"]
            if not all(k in cpc for k in gain_keys) or not cpc.get("gamma_star"):
                continue  # controllers 3, 4 have no LMI gains
            for i in range(1, 5):
                rows.append([f"{c}", f"K{i}", *[fmt(cpc[f"K{i}_{x}"], 5) for x in ("ey", "epsi", "vy", "r")],
                             fmt(cpc.get("gamma_star"), 5), fmt(cpc.get("gamma"), 5)])
        if rows:
            lines += ["Vertex gains of the LMI feedback (δ_fb = Σ h_i(vx) K_i [e_y, e_psi, v_y, r]ᵀ; K1 (vx_min, "
                      "1/vx_min), K2 (vx_min, 1/vx_max), K3 (vx_max, 1/vx_min), K4 (vx_max, 1/vx_max)), as "
                      "synthesised at initialization:", ""]
            lines += _md_table(["ctrl", "vertex", "e_y [rad/m]", "e_psi [rad/rad]", "v_y [rad·s/m]",
                                "r [rad·s/rad]", "γ*", "γ"], rows) + [""]
        for c in sorted(runs):
            log = [l for l in (runs[c].summary.get("controller_log") or []) if "ynthesis" in l]
            if log:
                lines += [f"Controller {c} synthesis log:", "", "```"] + log[:3] + ["```", ""]
    return lines


FEEDBACK_STATES = ("ey", "epsi", "vy", "r")
FEEDBACK_COLUMNS = ("e_y", "e_psi", "vy", "r")


def scheduled_gain(cp: dict[str, Any], vx: np.ndarray) -> np.ndarray | None:
    """K(vx) = Σ h_i K_i with the corrected weights of errata 8 (rows: samples, columns: states).

    Vertex order as the FMU declares it: K1 (vx_min, 1/vx_min), K2 (vx_min, 1/vx_max),
    K3 (vx_max, 1/vx_min), K4 (vx_max, 1/vx_max).
    """
    keys = [f"K{i}_{x}" for i in range(1, 5) for x in FEEDBACK_STATES]
    if not all(k in cp for k in keys) or not cp.get("gamma_star"):
        return None
    K = np.array([[cp[f"K{i}_{x}"] for x in FEEDBACK_STATES] for i in range(1, 5)])
    vmin, vmax = float(cp["vx_min"]), float(cp["vx_max"])
    v = np.clip(vx, vmin, vmax)
    g_min = (vmax - v) / (vmax - vmin)
    w_min = (1.0 / v - 1.0 / vmax) / (1.0 / vmin - 1.0 / vmax)
    H = np.stack([g_min * w_min, g_min * (1 - w_min), (1 - g_min) * w_min, (1 - g_min) * (1 - w_min)], axis=1)
    return H @ K


def feedback_analysis(name: str, runs: dict[int, Run]) -> list[str]:
    """Split δ_fb into its four state terms (validated against the recorded δ_fb)."""
    rows, steady = [], []
    for c in sorted(runs):
        d, cp = runs[c].data, runs[c].summary["controller_parameters"]
        Kv = scheduled_gain(cp, d["vx"])
        if Kv is None:
            continue
        X = np.stack([d[col] for col in FEEDBACK_COLUMNS], axis=1)
        terms = Kv * X
        err = float(np.max(np.abs(terms.sum(axis=1) - d["delta_fb"])))
        if err > 1e-9:
            rows.append([str(c), f"reconstruction off by {err:.2e} rad: skipped", "", "", "", ""])
            continue
        rms_terms = np.sqrt(np.mean(terms**2, axis=0))
        rows.append([str(c), *[fmt(math.degrees(v), 3) for v in rms_terms],
                     fmt(math.degrees(float(np.sqrt(np.mean(d["delta_fb"] ** 2)))), 3)])
        kmax = float(np.max(np.abs(d["kappa"])))
        arc = np.abs(d["kappa"]) >= 0.995 * kmax
        # a constant-curvature stretch of at least 2 s (the ramp's arc; the DLC has none)
        if kmax > 0 and np.sum(arc) * float(d["time"][1] - d["time"][0]) >= 2.0:
            mean_terms = np.mean(terms[arc], axis=0)
            steady.append([str(c), *[fmt(math.degrees(v), 3) for v in mean_terms],
                           fmt(math.degrees(float(np.mean(d["delta_fb"][arc]))), 3),
                           fmt(math.degrees(float(np.mean(d["delta_ffw"][arc]))), 3),
                           fmt(float(np.mean(d["e_y"][arc])), 3), fmt(math.degrees(float(np.mean(d["e_psi"][arc]))), 3)])
    if not rows:
        return []
    lines = [f"Lateral feedback of the LMI controllers on `{name}`, split into its terms K_j(vx)·x_j "
             "(K(vx) rebuilt from the reported vertex gains with the errata-8 weights; the sum matches the "
             "recorded `delta_fb` to < 1e-9 rad). RMS over the run, in degrees of road-wheel angle:", ""]
    lines += _md_table(["ctrl", "K_ey·e_y", "K_epsi·e_psi", "K_vy·v_y", "K_r·r", "δ_fb"], rows) + [""]
    if steady:
        lines += ["Means on the constant-curvature arc (|κ| ≥ 99.5 % of its maximum), degrees unless stated. "
                  "In a steady turn v_y and r are not zero, so their feedback terms must be balanced by a "
                  "standing e_y and e_psi (errata 15); the larger the gains on r and v_y, the larger the "
                  "standing lateral error:", ""]
        lines += _md_table(["ctrl", "K_ey·e_y", "K_epsi·e_psi", "K_vy·v_y", "K_r·r", "δ_fb", "δ_ffw",
                            "e_y [m]", "e_psi"], steady) + [""]
    return lines


def longitudinal_analysis(name: str, runs: dict[int, Run], true_mass: float | None) -> list[str]:
    """Mass estimate and speed-error bias per controller."""
    rows = []
    for c in sorted(runs):
        d = runs[c].data
        ev = d["vx"] - d["vx_ref"]
        rows.append([str(c), fmt(float(d["m_hat"][0]), 5), fmt(float(d["m_hat"][-1]), 5),
                     fmt(float(d["w5_hat"][-1]), 3), fmt(float(np.mean(ev)), 3),
                     fmt(float(np.max(np.abs(d["ax"]))) if "ax" in d.dtype.names else None, 3)])
    lines = [f"Longitudinal loop on `{name}` (true plant mass {fmt(true_mass)} kg; controller 2 keeps m_nom):", ""]
    lines += _md_table(["ctrl", "m_hat start [kg]", "m_hat end [kg]", "w5_hat end [m/s²]", "mean e_v [m/s]",
                        "max |a_x| [m/s²]"], rows) + [""]
    return lines


def sensitivity_section(results: Path, base: dict[str, dict[int, Run]]) -> list[str]:
    """Ratios ctrl1/ctrl2 of the variants written by ``pathfmu_main.py`` under results/sensitivity."""
    root = results / "sensitivity"
    if not root.is_dir():
        return []
    rows = []
    for vdir in sorted(p for p in root.iterdir() if p.is_dir()):
        meta_path = vdir / "variant.json"
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {"description": vdir.name}
        vruns = load_runs(vdir)
        for name in base:
            r1 = vruns.get(name, {}).get(1) or base[name].get(1)
            r2 = vruns.get(name, {}).get(2) or base[name].get(2)
            if r1 is None or r2 is None:
                continue
            ratios = [ratio_pct(r1.metrics[k], r2.metrics[k]) for k in ("rms_ev", "rms_ey", "rms_epsi")]
            rows.append([meta.get("description", vdir.name), name, *[f"{fmt(v, 4)} %" for v in ratios],
                         "PASS" if (r1.metrics["corridor_pass"] and r2.metrics["corridor_pass"]) else "FAIL"])
    if not rows:
        return []
    lines = ["## Sensitivity of the ratios to single design choices", "",
             "Each row changes one thing against the scenario files and reruns controllers 1 and 2 (a row that "
             "changes only controller 2 reuses the baseline controller 1 run). These are not tuning attempts: "
             "they show how much the ctrl1/ctrl2 ratios depend on choices the paper does not report.", ""]
    for name in reversed(list(base)):
        m1, m2 = base[name].get(1), base[name].get(2)
        if m1 and m2:
            ratios = [ratio_pct(m1.metrics[k], m2.metrics[k]) for k in ("rms_ev", "rms_ey", "rms_epsi")]
            rows.insert(0, ["baseline (the scenario files)", name, *[f"{fmt(v, 4)} %" for v in ratios],
                            "PASS" if (m1.metrics["corridor_pass"] and m2.metrics["corridor_pass"]) else "FAIL"])
    paper_rows = [["paper", n, *[f"{v:.2f} %" for v in PAPER_RATIOS[n]], "–"] for n in base if n in PAPER_RATIOS]
    lines += _md_table(["variant", "scenario", "velocity", "lateral", "heading", "corridor (both)"], paper_rows + rows) + [""]
    return lines


def mismatch_section(runs_by_scenario: dict[str, dict[int, Run]], stiffness: list[dict[str, float]] | None) -> list[str]:
    """Mass, inertia and cornering-stiffness mismatch between the plant and the controller."""
    any_run = next(iter(next(iter(runs_by_scenario.values())).values())).summary
    cp, pp = any_run["controller_parameters"], any_run["plant_parameters"]
    lines = ["## Model mismatch (truth = VehiclePlant, belief = PathController)", ""]
    rows = []
    for label, pk, ck in (("mass [kg]", "m", "m_nom"), ("yaw inertia [kg·m²]", "Iz", "Iz_nom"),
                          ("lf [m]", "lf", "lf"), ("lr [m]", "lr", "lr")):
        if pk in pp and ck in cp:
            rows.append([label, fmt(pp[pk], 6), fmt(cp[ck], 6), f"{100 * (pp[pk] / cp[ck] - 1):+.1f} %"])
    lines += _md_table(["quantity", "plant", "controller nominal", "plant vs nominal"], rows) + [""]
    outside = []
    for label, pk, lo, hi in (("mass", "m", "m_min", "m_max"), ("yaw inertia", "Iz", "Iz_min", "Iz_max")):
        if pk in pp and lo in cp and hi in cp and not (cp[lo] <= pp[pk] <= cp[hi]):
            outside.append(f"the plant's {label} {fmt(pp[pk])} lies **outside** controller 1's design interval "
                           f"[{fmt(cp[lo])}, {fmt(cp[hi])}]")
    if outside:
        lines += ["Note: " + "; ".join(outside) + " (the plant's default yaw inertia is the total-vehicle value; "
                  "controller 1's robustness certificate does not cover it). Kept as is: the scenario files do "
                  "not override the plant's inertia.", ""]
    if "m_min" in cp and "m_max" in cp:
        lines.append(f"Controller 1's robust design covers m ∈ [{fmt(cp['m_min'])}, {fmt(cp['m_max'])}] kg, "
                     f"Iz ∈ [{fmt(cp.get('Iz_min'))}, {fmt(cp.get('Iz_max'))}] kg·m², cornering stiffness "
                     f"±{100 * float(cp.get('C_unc', math.nan)):.0f} % around Cf0 = {fmt(cp.get('Cf0'))}, "
                     f"Cr0 = {fmt(cp.get('Cr0'))} N/rad; controller 2's design has only the ±C_unc "
                     "cornering-stiffness uncertainty at m_nom, Iz_nom.")
        lines.append("")
    if stiffness:
        lines += ["Cornering stiffness of the plant (`model` = 2, MF 5.2 tyres, with the scenario's "
                  f"`tyre_lky` = {fmt(pp.get('tyre_lky'))}) measured by steady "
                  "turns of VehiclePlant alone at 25 m/s, μ = 1 (axle force from the steady-state balance "
                  "F_yf = m·a_y·lr/L, F_yr = m·a_y·lf/L, divided by the mean slip angle of the axle's two "
                  "wheels), compared with the controller's nominal:", ""]
        rows = []
        for s in stiffness:
            rows.append([fmt(s["ay"], 3), fmt(s["Cf"], 5), f"{100 * (s['Cf'] / cp['Cf0'] - 1):+.1f} %",
                         fmt(s["Cr"], 5), f"{100 * (s['Cr'] / cp['Cr0'] - 1):+.1f} %"])
        lines += _md_table(["a_y [m/s²]", "plant Cf [N/rad]", "vs Cf0", "plant Cr [N/rad]", "vs Cr0"], rows) + [""]
        cu = float(cp.get("C_unc", math.nan))
        beyond = [s for s in stiffness if abs(s["Cf"] / cp["Cf0"] - 1) > cu or abs(s["Cr"] / cp["Cr0"] - 1) > cu]
        if beyond:
            lines += [f"At a_y ≥ {fmt(min(b['ay'] for b in beyond), 3)} m/s² the effective stiffness leaves the "
                      f"±{100 * cu:.0f} % band of the robust designs.", ""]
    return lines


def measure_cornering_stiffness(plant_fmu: Path, plant_params: dict[str, Any],
                                deltas_deg: Sequence[float] = (0.25, 1.0, 2.0)) -> list[dict[str, float]]:
    """Effective axle cornering stiffness of the plant in steady turns at 25 m/s (see report)."""
    info = pf.load_info(plant_fmu)
    settable = set(info.names("parameter")) - {"X0", "Y0", "psi0", "vx0"}
    start = {k: v for k, v in plant_params.items() if k in settable}
    start["vx0"] = 25.0
    out = []
    names = ["vx", "ay", "alpha_fl", "alpha_fr", "alpha_rl", "alpha_rr", "r"]
    m, lf, lr = float(start["m"]), float(start["lf"]), float(start["lr"])
    L = lf + lr
    for d in deltas_deg:
        with pf.Slave(info, instance_name="stiffness") as plant:
            plant.initialize(start, 0.0, None, init_inputs={"delta_cmd": 0.0, "Fx_cmd": 0.0, "mu": 1.0, "grade": 0.0})
            h = 0.01
            for k in range(600):
                vx = plant.get_reals(["vx"])[0]
                # hold ~25 m/s against drag and rolling resistance with a simple P loop on Fx
                plant.set({"delta_cmd": math.radians(d), "Fx_cmd": 2000.0 * (25.0 - vx) + 400.0})
                plant.do_step(k * h, h)
            v = dict(zip(names, plant.get_reals(names)))
        ay = v["ay"]
        af = 0.5 * (abs(v["alpha_fl"]) + abs(v["alpha_fr"]))
        ar = 0.5 * (abs(v["alpha_rl"]) + abs(v["alpha_rr"]))
        out.append({"delta_deg": d, "ay": ay, "Cf": m * abs(ay) * lr / L / af, "Cr": m * abs(ay) * lf / L / ar})
    return out


STATIC_EXPLANATION = """\
## Why our numbers can differ from the paper's

- **Plant.** The paper's plant is CarSim's C-class model with experimental tyre data; ours is
  VehiclePlant's two-track model with PAC2002 MF 5.2 tyres, first-order relaxation, lagged load
  transfer and the actuator model listed above. Saturation, load transfer and the tyre's
  effective stiffness near the friction limit differ.
- **Paths.** The paper does not give its paths (Figs 8 and 13 are missing from our copy). Our
  `dlc` is the tanh double lane change of issue 4 (peak curvature ≈ 0.008 1/m); our `ramp` is a
  straight–clothoid–R 45 m arc–clothoid–straight highway exit. The error RMS values depend on the
  path and on the averaging window (our window: the whole run, see the durations above).
- **Gains.** The paper gives no gains, no γ, no SMC/RBF constants. Ours come from the corrected
  synthesis (errata 10–13: exact vertex LMIs, γ = γ_factor·γ*, minimum gain energy) and the
  defaults listed above; they were chosen before these runs and were not tuned toward the paper.
- **Corrections.** Several equations are implemented as corrected in ERRATA.md (speed weights,
  1/m and 1/Iz ranges, the SMC sign errors, τ̂ adaptation with F_x, the factor 2 in eq. 56, the
  magnitude saturations). Controller 2's reaching law uses the fair reading of eq. 58
  (`smc2_literal` = false: η, k_s scaled by the mass); the literal reading would weaken
  controller 2's speed loop ~1200× and inflate the velocity "improvement" (errata 21).
- **Actuators.** Steering dead time, lag and rate limit limit the usable feedback gain (errata 14);
  the paper does not state CarSim's steering model. The sensitivity table shows what removing
  them changes here.
- **Sampling and coupling.** Controller sample time = communication step; Gauss–Seidel coupling,
  so no extra delay beyond sample-and-hold (see docs/scenarios.md).
"""


def _variant_ratio(results: Path, key: str, name: str, base: dict[str, dict[int, Run]], metric: str) -> float | None:
    """ctrl1/ctrl2 ratio of ``metric`` in sensitivity variant ``key`` (baseline run where the variant has none)."""
    vdir = results / "sensitivity" / key
    vruns = load_runs(vdir).get(name, {}) if vdir.is_dir() else {}
    if not vruns:
        return None
    r1 = vruns.get(1) or base.get(name, {}).get(1)
    r2 = vruns.get(2) or base.get(name, {}).get(2)
    if r1 is None or r2 is None:
        return None
    return ratio_pct(r1.metrics[metric], r2.metrics[metric])


def findings(results: Path, runs: dict[str, dict[int, Run]]) -> list[str]:
    """Statements about the measured differences, each with the numbers it rests on."""
    lines = ["## What the measurements say", ""]
    for name, sruns in runs.items():
        if 1 not in sruns or 2 not in sruns:
            continue
        m1, m2 = sruns[1].metrics, sruns[2].metrics
        d1, d2 = sruns[1].data, sruns[2].data
        true_m = sruns[1].summary["plant_parameters"].get("m")
        lit = _variant_ratio(results, "smc2_literal", name, runs, "rms_ev")
        txt = (f"- **{name}, velocity:** RMS e_v is {fmt(m1['rms_ev'], 3)} m/s (ctrl 1) vs {fmt(m2['rms_ev'], 3)} m/s "
               f"(ctrl 2), ratio {fmt(ratio_pct(m1['rms_ev'], m2['rms_ev']), 3)} % (paper {PAPER_RATIOS[name][0]:.2f} %). "
               f"Controller 1's mass estimate moves from {fmt(float(d1['m_hat'][0]))} to {fmt(float(d1['m_hat'][-1]), 5)} kg "
               f"(true {fmt(true_m)} kg); controller 2 keeps {fmt(float(d2['m_hat'][-1]))} kg but its sliding surface "
               "contains ξ∫e_x, which removes most of the steady mass error, so both speed errors stay small.")
        if lit is not None:
            txt += (f" With eq. 58 read literally (reaching terms in N instead of scaled by the mass, errata 21) the "
                    f"ratio becomes {fmt(lit, 3)} %: velocity ratios of the order of the paper's appear only with that "
                    "reading, which we do not use by default because it makes controller 2's reaching law about "
                    "m_nom times weaker.")
        lines.append(txt)
        ideal = [_variant_ratio(results, "ideal_steering", name, runs, k) for k in ("rms_ey", "rms_epsi")]
        txt = (f"- **{name}, lateral/heading:** ratios {fmt(ratio_pct(m1['rms_ey'], m2['rms_ey']), 3)} % / "
               f"{fmt(ratio_pct(m1['rms_epsi'], m2['rms_epsi']), 3)} % (paper {PAPER_RATIOS[name][1]:.2f} % / "
               f"{PAPER_RATIOS[name][2]:.2f} %)"
               + (": controller 1 tracks worse than controller 2 on this plant." if m1["rms_ey"] > m2["rms_ey"]
                  else ": controller 1 tracks better laterally, as in the paper.")
               + " Controller 1's robust design (mass and inertia uncertainty on top of ±C_unc) gives larger "
               "feedback gains than controller 2's (vertex gains above), most visibly on the yaw rate r.")
        if all(v is not None for v in ideal):
            txt += (f" With an almost ideal steering actuator (no dead time, 1 ms lag, 10 rad/s rate limit) the ratios "
                    f"are {fmt(ideal[0], 3)} % / {fmt(ideal[1], 3)} %.")
        lines.append(txt)
        cp1 = sruns[1].summary["controller_parameters"]
        cp2 = sruns[2].summary["controller_parameters"]
        Kv1, Kv2 = scheduled_gain(cp1, d1["vx"]), scheduled_gain(cp2, d2["vx"])
        kmax = float(np.max(np.abs(d1["kappa"])))
        arc1 = np.abs(d1["kappa"]) >= 0.995 * kmax
        arc2 = np.abs(d2["kappa"]) >= 0.995 * kmax
        if Kv1 is not None and Kv2 is not None and np.sum(arc1) * float(d1["time"][1] - d1["time"][0]) >= 2.0:
            r_term1 = float(np.mean(Kv1[arc1, 3] * d1["r"][arc1]))
            r_term2 = float(np.mean(Kv2[arc2, 3] * d2["r"][arc2]))
            txt = (f"  On the constant-curvature arc controller 1 holds a standing e_y of "
                   f"{fmt(float(np.mean(d1['e_y'][arc1])), 3)} m against {fmt(float(np.mean(d2['e_y'][arc2])), 3)} m "
                   f"for controller 2. Both settle at about the same δ_fb ({fmt(math.degrees(float(np.mean(d1['delta_fb'][arc1]))), 3)}° "
                   f"vs {fmt(math.degrees(float(np.mean(d2['delta_fb'][arc2]))), 3)}°) on top of the same feedforward, but "
                   f"controller 1's yaw-rate term K_r·r is {fmt(math.degrees(r_term1), 3)}° against "
                   f"{fmt(math.degrees(r_term2), 3)}°, so larger e_y and e_psi terms must build up to balance it "
                   "(errata 15: feedback on raw v_y and r cannot vanish in a steady turn).")
            nomis = _variant_ratio(results, "no_stiffness_mismatch", name, runs, "rms_ey")
            if nomis is not None:
                txt += (f" Without the stiffness mismatch (tyre_lky = 1) the lateral ratio on {name} is "
                        f"{fmt(nomis, 3)} %.")
            lines.append(txt)
    lines.append("")
    return lines


def build_report(results: Path, plant_fmu: Path | None = None, measure_stiffness: bool = True) -> Path:
    """Write ``results/report.md`` (and figures) from the runs in ``results``; returns its path."""
    runs = load_runs(results)
    if not runs:
        raise FileNotFoundError(f"no <scenario>_ctrl<N>.json/.csv runs in {results}; run pathfmu_main.py first")
    fig_dir = results / "figures"
    lines = ["# pathfmu: paper Sect. 4 reproduction", "",
             "Generated by `scripts/pathfmu_report.py` from the runs in this directory "
             "(`<scenario>_ctrl<N>.csv/.json`, written by `scripts/pathfmu_run.py`). "
             "RMS over the whole run; e_v = vx − vx_ref; e_y, e_psi from PathController's projection. "
             "Metric definitions: docs/scenarios.md.", ""]
    first = next(iter(next(iter(runs.values())).values())).summary
    lines += [f"FMUs: plant `{first['fmus']['plant']['guid']}`, controller `{first['fmus']['controller']['guid']}`.", ""]
    lines += ["Controllers: " + "; ".join(CONTROLLER_NAMES.get(c, str(c))
                                          for c in sorted({c for r in runs.values() for c in r})) + ".", ""]
    for name, sruns in runs.items():
        title = {"dlc": "Double lane change (paper Sect. 4.1, Table 2)",
                 "ramp": "Ramp (paper Sect. 4.2, Table 3)"}.get(name, name)
        lines += [f"## {title}", ""] + rms_table(name, sruns) + [""]
        lines += verdicts(name, sruns) + [""]
        lines += ["All metrics:", ""] + metrics_table(sruns) + [""]
        lines += feedback_analysis(name, sruns)
        lines += longitudinal_analysis(name, sruns, sruns[min(sruns)].summary["plant_parameters"].get("m"))
        errors = [f"controller {c}: {r.summary['error']}" for c, r in sruns.items() if r.summary.get("error")]
        if errors:
            lines += ["Runs that stopped early: " + "; ".join(errors), ""]
        pair = {c: r for c, r in sruns.items() if c in (1, 2)}
        lines += [f"Figures, controllers 1 and 2 as in the paper (paper Figs {PAPER_FIGS.get(name, '–')}):", ""]
        for caption, path in make_figures(name, pair or sruns, fig_dir):
            lines.append(f"- [{caption}](figures/{path.name})")
            lines.append(f"  ![{caption}](figures/{path.name})")
        lines.append("")
        if len(sruns) > len(pair) and pair:
            lines += [f"The same figures with all controllers ({', '.join(str(c) for c in sorted(sruns))}):", ""]
            for caption, path in make_figures(name, sruns, fig_dir, tag="all"):
                lines.append(f"- [{caption}](figures/{path.name})")
            lines.append("")
    stiffness = None
    if measure_stiffness and plant_fmu is not None and plant_fmu.is_file():
        pp = first["plant_parameters"]
        stiffness = measure_cornering_stiffness(plant_fmu, pp)
    lines += findings(results, runs)
    lines += mismatch_section(runs, stiffness)
    lines += sensitivity_section(results, runs)
    lines += ["## Design choices that affect the numbers (values reported by the FMUs)", ""]
    lines += design_choices(runs)
    lines += [STATIC_EXPLANATION]
    path = results / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=pf.REPO_ROOT / "results",
                        help="directory with the runs; the report is written there (default %(default)s)")
    parser.add_argument("--no-stiffness", action="store_true",
                        help="skip measuring the plant's cornering stiffness (needs VehiclePlant.fmu)")
    args = parser.parse_args(argv)
    try:
        path = build_report(args.results, plant_fmu=pf.fmu_path(pf.PLANT_NAME),
                            measure_stiffness=not args.no_stiffness)
    except FileNotFoundError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
