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
    "speed profile": ("v_cruise", "mu_est", "sf_v", "sf_ax", "ax_max", "drive_share"),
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


def make_figures(name: str, runs: dict[int, Run], fig_dir: Path) -> list[tuple[str, Path]]:
    """The paper's figure groups for one scenario; returns (caption, path) pairs."""
    plt = _plt()
    fig_dir.mkdir(parents=True, exist_ok=True)
    out: list[tuple[str, Path]] = []
    ctrls = sorted(runs)
    first = runs[ctrls[0]].data

    def save(fig: Any, stem: str, caption: str) -> None:
        path = fig_dir / f"{name}_{stem}.png"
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
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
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
    """The parameters both FMUs reported, grouped, for the first run of each scenario."""
    lines: list[str] = []
    for name, runs in runs_by_scenario.items():
        base = runs[min(runs)].summary
        cp, pp = base["controller_parameters"], base["plant_parameters"]
        sc = base["scenario"]
        lines += [f"### {name}", "",
                  f"Run settings: duration {sc['scenario']['duration']} s, communication step "
                  f"{sc['scenario']['step']} s (= controller sample time), coupling "
                  f"`{sc['scenario']['coupling']}`, road μ {sc['road']['mu']}, grade {sc['road']['grade']}.",
                  f"Scenario file overrides: plant {sc['plant']}, controller {sc['controller']}.", ""]
        for group, keys in CONTROLLER_KEYS.items():
            rows = _param_rows(cp, keys)
            if rows:
                lines += [f"PathController — {group}:", ""] + _md_table(["parameter", "value"], rows) + [""]
        gain_keys = [f"K{i}_{x}" for i in range(1, 5) for x in ("ey", "epsi", "vy", "r")]
        if all(k in cp for k in gain_keys) and 1 in runs:
            lines += ["Vertex gains of the lateral feedback (δ_fb = Σ h_i K_i [e_y, e_psi, v_y, r]ᵀ, "
                      "per controller as synthesised at initialization):", ""]
            rows = []
            for c in sorted(runs):
                cpc = runs[c].summary["controller_parameters"]
                for i in range(1, 5):
                    rows.append([f"{c}", f"K{i}", *[fmt(cpc[f"K{i}_{x}"], 5) for x in ("ey", "epsi", "vy", "r")],
                                 fmt(cpc.get("gamma_star"), 5), fmt(cpc.get("gamma"), 5)])
            lines += _md_table(["ctrl", "vertex", "e_y [rad/m]", "e_psi [rad/rad]", "v_y [rad·s/m]", "r [rad·s/rad]",
                                "γ*", "γ"], rows) + [""]
        listed = {k2 for ks in CONTROLLER_KEYS.values() for k2 in ks} | set(gain_keys)
        calc = [k for k in cp if k not in listed]
        if calc:
            lines += ["PathController — other parameters and calculated parameters (as reported after "
                      "initialization):", ""] + _md_table(["parameter", "value"], _param_rows(cp, calc)) + [""]
        for group, keys in PLANT_KEYS.items():
            rows = _param_rows(pp, keys)
            if rows:
                lines += [f"VehiclePlant — {group}:", ""] + _md_table(["parameter", "value"], rows) + [""]
        log = base.get("controller_log") or []
        if log:
            lines += ["Controller log at initialization (synthesis summary):", "", "```"] + log[:15] + ["```", ""]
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
- **Actuators.** Steering dead time, lag and rate limit decide how much feedback gain is usable
  (errata 14); the paper does not state CarSim's steering model.
- **Sampling and coupling.** Controller sample time = communication step; Gauss–Seidel coupling,
  so no extra delay beyond sample-and-hold (see docs/scenarios.md).
"""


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
        errors = [f"controller {c}: {r.summary['error']}" for c, r in sruns.items() if r.summary.get("error")]
        if errors:
            lines += ["Runs that stopped early: " + "; ".join(errors), ""]
        lines += [f"Figures (paper Figs {PAPER_FIGS.get(name, '–')}):", ""]
        for caption, path in make_figures(name, sruns, fig_dir):
            lines.append(f"- [{caption}](figures/{path.name})")
            lines.append(f"  ![{caption}](figures/{path.name})")
        lines.append("")
    stiffness = None
    if measure_stiffness and plant_fmu is not None and plant_fmu.is_file():
        pp = first["plant_parameters"]
        stiffness = measure_cornering_stiffness(plant_fmu, pp)
    lines += mismatch_section(runs, stiffness)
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
