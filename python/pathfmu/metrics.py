"""Metrics of one closed-loop run, computed from the recorded trajectories.

Definitions (all over the whole recorded run, samples t_k = t0 + k·h, k = 0 … N−1):

- velocity error e_v = vx − vx_ref (plant vx, controller vx_ref); lateral error e_y and heading
  error e_psi as output by PathController (its projection onto the reference path); with the
  path geometry (:func:`geometric_metrics`, :mod:`pathfmu.geometry`) e_y is instead the signed
  distance of the plant's X, Y to that path, and every e_y figure (max, RMS, corridor, settled,
  max_ey_tail) uses it (``ey_source`` says which; ``max_ey_ctrl`` and ``max_ey_diff`` keep the
  controller's max |e_y| and the largest difference);
  RMS(x) = sqrt(mean(x_k²)), max = max |x_k|;
- max sideslip = max |beta| (plant output), max tyre utilisation = max of ``util_max``
  (|F|/(μ·Fz), the worst of the four wheels), max |delta| from the plant's *actual* road-wheel
  angle and max |delta_cmd| from the controller command;
- steering rate = first difference of the actual delta divided by h (road wheel, rad/s);
- longitudinal jerk = first difference of the plant's ax divided by h (m/s³);
- corridor: passed when max |e_y| <= corridor half-width (default 1 m);
- finite: every recorded value is finite (no NaN/inf);
- settled (:func:`settled`): over the *tail*, the last :data:`SETTLE_WINDOW` = 2 s of the
  recorded run (its last round(2 s / h) samples), max |e_y| <= :data:`SETTLE_EY` = 0.05 m and
  no sustained steering oscillation, and every recorded value finite. A run shorter than the
  window is not settled (its tail metrics are NaN / 0);
- sustained steering oscillation (:func:`steering_reversals`): the actual road-wheel angle
  delta reverses direction (the steering rate changes sign) at least
  :data:`OSC_MIN_REVERSALS` = 3 times in the tail, each reversal between two swings of at least
  :data:`OSC_AMPLITUDE` = 0.1 deg (peak to peak, about 1.5 deg at the steering wheel). Three
  reversals are one and a half cycles: more than one overshoot and return.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from pathfmu.geometry import PathGeometry, lateral_error


def rms(x: np.ndarray) -> float:
    """Root mean square; NaN for an empty array."""
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def max_abs(x: np.ndarray) -> float:
    """Maximum absolute value; NaN for an empty array."""
    x = np.asarray(x, dtype=float)
    return float(np.max(np.abs(x))) if x.size else math.nan


SETTLE_WINDOW = 2.0
"""Length of the tail over which "settled" is judged [s]."""
SETTLE_EY = 0.05
"""Largest |e_y| in the tail of a settled run [m]."""
OSC_AMPLITUDE = math.radians(0.1)
"""Smallest swing of the road-wheel angle that counts towards a steering reversal [rad]."""
OSC_MIN_REVERSALS = 3
"""Reversals of the steering direction in the tail that make a sustained oscillation."""


def steering_reversals(delta: np.ndarray, amplitude: float = OSC_AMPLITUDE) -> int:
    """Number of direction reversals of ``delta`` with swings of at least ``amplitude``.

    A hysteresis turning-point count: the signal's direction is established once it has moved
    ``amplitude`` away from its running minimum (rising) or maximum (falling); while rising the
    running maximum is tracked, and a fall of ``amplitude`` below it is one reversal (then the
    same with the roles swapped). So every counted reversal is a sign change of the steering
    rate that lies between two monotone swings of at least ``amplitude``; wiggles smaller than
    ``amplitude`` (numerical noise, a slow drift with ripple) count nothing.
    """
    if amplitude <= 0:
        raise ValueError(f"amplitude must be > 0, got {amplitude}")
    x = np.asarray(delta, dtype=float)
    if x.size < 2:
        return 0
    lo = hi = float(x[0])
    direction = 0
    extreme = 0.0
    count = 0
    for v in x[1:].tolist():
        if direction == 0:
            lo, hi = min(lo, v), max(hi, v)
            if v - lo >= amplitude:
                direction, extreme = 1, v
            elif hi - v >= amplitude:
                direction, extreme = -1, v
        elif direction > 0:
            if v > extreme:
                extreme = v
            elif extreme - v >= amplitude:
                count, direction, extreme = count + 1, -1, v
        else:
            if v < extreme:
                extreme = v
            elif v - extreme >= amplitude:
                count, direction, extreme = count + 1, 1, v
    return count


def tail(x: np.ndarray, h: float, window: float = SETTLE_WINDOW) -> np.ndarray | None:
    """The last round(window / h) samples of ``x``, or None when the run is shorter."""
    x = np.asarray(x, dtype=float)
    if not (math.isfinite(h) and h > 0):
        return None
    n = int(round(window / h))
    return x[-n:] if 0 < n <= x.size else None


def settled(ey_tail: np.ndarray | None, delta_tail: np.ndarray | None, finite: bool = True) -> bool:
    """The settled test of the module docstring on the tails of e_y and delta."""
    if ey_tail is None or delta_tail is None or not finite:
        return False
    return bool(max_abs(ey_tail) <= SETTLE_EY and steering_reversals(delta_tail) < OSC_MIN_REVERSALS)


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
    max_ey_tail: float
    """max |e_y| over the last :data:`SETTLE_WINDOW` seconds (NaN when the run is shorter)."""
    steer_reversals_tail: int
    """:func:`steering_reversals` of delta over the last :data:`SETTLE_WINDOW` seconds."""
    steer_oscillation: bool
    """``steer_reversals_tail >= OSC_MIN_REVERSALS``: a sustained steering oscillation."""
    settled: bool
    """See :func:`settled`."""
    max_ey_ctrl: float = math.nan
    """max |e_y| of PathController's own e_y output (the same as ``max_ey`` when ``ey_source``
    is ``controller``)."""
    max_ey_diff: float = math.nan
    """max |e_y − e_y,controller| over the run: how far the e_y of every e_y figure is from the
    controller's own (NaN when they are the same signal)."""
    ey_source: str = "controller"
    """Where the e_y of ``max_ey``, ``rms_ey``, ``corridor_pass``, ``max_ey_tail`` and ``settled``
    comes from: ``geometry`` (the plant's X, Y against the path, :mod:`pathfmu.geometry`) or
    ``controller`` (PathController's e_y output, when no path geometry could be made)."""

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


def compute_metrics(data: np.ndarray, corridor: float = 1.0, ey: np.ndarray | None = None,
                    ey_source: str = "geometry") -> Metrics:
    """Metrics of a recorded run (structured array with ``time`` and the contract's columns).

    ``ey``: the lateral error to use instead of the recorded ``e_y`` column (one value per row;
    :func:`geometric_metrics` passes the one measured from X, Y), named ``ey_source`` in the
    result; without it the metrics are of the controller's e_y (``ey_source`` ``controller``)."""
    if corridor <= 0:
        raise ValueError(f"corridor half-width must be > 0 m, got {corridor}")
    t = _col(data, "time")
    h = float(np.median(np.diff(t))) if t.size > 1 else math.nan
    ev = _col(data, "vx") - _col(data, "vx_ref")
    ey_ctrl = _col(data, "e_y")
    if ey is None:
        ey, ey_diff, ey_source = ey_ctrl, math.nan, "controller"
    else:
        ey = np.asarray(ey, dtype=float)
        if ey.shape != t.shape:
            raise ValueError(f"ey must have one value per recorded row ({t.size}), got shape {ey.shape}")
        ey_diff = max_abs(ey - ey_ctrl)
    epsi = _col(data, "e_psi")
    delta = _col(data, "delta")
    finite = all(bool(np.all(np.isfinite(np.asarray(data[n], dtype=float)))) for n in data.dtype.names)
    max_ey = max_abs(ey)
    util = _util(data)
    ey_tail, delta_tail = tail(ey, h), tail(delta, h)
    reversals = steering_reversals(delta_tail) if delta_tail is not None else 0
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
        max_ey_tail=max_abs(ey_tail) if ey_tail is not None else math.nan,
        steer_reversals_tail=reversals,
        steer_oscillation=reversals >= OSC_MIN_REVERSALS,
        settled=settled(ey_tail, delta_tail, finite),
        max_ey_ctrl=max_abs(ey_ctrl),
        max_ey_diff=ey_diff,
        ey_source=str(ey_source),
    )


def geometric_metrics(data: np.ndarray, geometry: PathGeometry, corridor: float = 1.0) -> tuple[Metrics, float]:
    """(:func:`compute_metrics` with e_y from the recorded X, Y against ``geometry``, max
    |e_y,geometry − e_y,controller| over the run). ``geometry`` is the path the controller
    followed (:func:`pathfmu.geometry.run_geometry`); e_y is
    :func:`pathfmu.geometry.lateral_error` (windowed nearest-segment search, left positive)."""
    ey_geo = lateral_error(geometry, _col(data, "X"), _col(data, "Y"))
    return compute_metrics(data, corridor, ey=ey_geo), max_abs(ey_geo - _col(data, "e_y"))
