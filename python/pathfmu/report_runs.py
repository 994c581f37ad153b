"""The recorded runs of the paper-reproduction report and the helpers every report part shares.

A run is ``<results>/<scenario>_ctrl<N>.csv`` + ``.json`` (written by :mod:`pathfmu.run`);
:func:`load_runs` reads them; :func:`fmt`, :func:`ratio_pct` and :func:`md_table` format
numbers and markdown tables; the constants are the paper's figures and the parameter groups.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from fmpy.util import read_csv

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


def md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A markdown table (``|`` in cells escaped)."""
    def esc(cell: str) -> str:
        return cell.replace("|", "\\|")

    lines = ["| " + " | ".join(esc(h) for h in header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return lines
