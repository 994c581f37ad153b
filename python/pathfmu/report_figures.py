"""Figures of the paper-reproduction report: the paper's Figs 8–12 (DLC) and 13–17 (ramp)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pathfmu.report_runs import COLORS, Run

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
