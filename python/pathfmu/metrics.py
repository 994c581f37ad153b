"""Metrics of one closed-loop run, computed from the recorded trajectories.

Definitions (all over the whole recorded run, samples t_k = t0 + k·h, k = 0 … N−1):

- velocity error e_v = vx − vx_ref (plant vx, controller vx_ref); lateral error e_y and heading
  error e_psi as output by PathController (its projection onto the reference path);
  RMS(x) = sqrt(mean(x_k²)), max = max |x_k|;
- max sideslip = max |beta| (plant output), max tyre utilisation = max of ``util_max``
  (|F|/(μ·Fz), the worst of the four wheels), max |delta| from the plant's *actual* road-wheel
  angle and max |delta_cmd| from the controller command;
- steering rate = first difference of the actual delta divided by h (road wheel, rad/s);
- longitudinal jerk = first difference of the plant's ax divided by h (m/s³);
- corridor: passed when max |e_y| <= corridor half-width (default 1 m);
- finite: every recorded value is finite (no NaN/inf).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np


def rms(x: np.ndarray) -> float:
    """Root mean square; NaN for an empty array."""
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def max_abs(x: np.ndarray) -> float:
    """Maximum absolute value; NaN for an empty array."""
    x = np.asarray(x, dtype=float)
    return float(np.max(np.abs(x))) if x.size else math.nan


def max_rate(x: np.ndarray, h: float) -> float:
    """Maximum |Δx/h| of consecutive samples; 0 for fewer than two samples."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return 0.0
    return float(np.max(np.abs(np.diff(x)))) / h


@dataclass(frozen=True)
class Metrics:
    """Scalar metrics of one run (SI units: m, rad, s, N)."""

    n_samples: int
    duration: float
    rms_ev: float
    max_ev: float
    rms_ey: float
    max_ey: float
    rms_epsi: float
    max_epsi: float
    max_beta: float
    max_util: float
    max_delta: float
    max_delta_cmd: float
    max_steer_rate: float
    max_jerk: float
    corridor: float
    corridor_pass: bool
    finite: bool
    s_final: float
    vx_min: float
    vx_max: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly dictionary (NaN becomes None)."""
        out = asdict(self)
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()}


def _col(data: np.ndarray, name: str) -> np.ndarray:
    if name not in data.dtype.names:
        raise KeyError(f"metrics need the recorded column {name!r}; have {list(data.dtype.names)}")
    return np.asarray(data[name], dtype=float)


def _util(data: np.ndarray) -> np.ndarray:
    names = data.dtype.names
    if "util_max" in names:
        return _col(data, "util_max")
    wheels = [n for n in ("util_fl", "util_fr", "util_rl", "util_rr") if n in names]
    if not wheels:
        return np.full(len(data), np.nan)
    return np.max(np.vstack([_col(data, n) for n in wheels]), axis=0)


def compute_metrics(data: np.ndarray, corridor: float = 1.0) -> Metrics:
    """Metrics of a recorded run (structured array with ``time`` and the contract's columns)."""
    if corridor <= 0:
        raise ValueError(f"corridor half-width must be > 0 m, got {corridor}")
    t = _col(data, "time")
    h = float(np.median(np.diff(t))) if t.size > 1 else math.nan
    ev = _col(data, "vx") - _col(data, "vx_ref")
    ey = _col(data, "e_y")
    epsi = _col(data, "e_psi")
    delta = _col(data, "delta")
    finite = all(bool(np.all(np.isfinite(np.asarray(data[n], dtype=float)))) for n in data.dtype.names)
    max_ey = max_abs(ey)
    util = _util(data)
    return Metrics(
        n_samples=int(t.size),
        duration=float(t[-1] - t[0] + h) if t.size > 1 else 0.0,
        rms_ev=rms(ev),
        max_ev=max_abs(ev),
        rms_ey=rms(ey),
        max_ey=max_ey,
        rms_epsi=rms(epsi),
        max_epsi=max_abs(epsi),
        max_beta=max_abs(_col(data, "beta")),
        max_util=float(np.nanmax(util)) if np.any(np.isfinite(util)) else math.nan,
        max_delta=max_abs(delta),
        max_delta_cmd=max_abs(_col(data, "delta_cmd")),
        max_steer_rate=max_rate(delta, h) if t.size > 1 else 0.0,
        max_jerk=max_rate(_col(data, "ax"), h) if t.size > 1 else 0.0,
        corridor=float(corridor),
        corridor_pass=bool(finite and math.isfinite(max_ey) and max_ey <= corridor),
        finite=finite,
        s_final=float(_col(data, "s")[-1]) if t.size else math.nan,
        vx_min=float(np.min(_col(data, "vx"))) if t.size else math.nan,
        vx_max=float(np.max(_col(data, "vx"))) if t.size else math.nan,
    )
