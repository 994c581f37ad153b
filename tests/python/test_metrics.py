"""Metric definitions on synthetic trajectories with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathfmu.metrics import compute_metrics, max_rate, rms

COLUMNS = ("time", "vx", "vx_ref", "e_y", "e_psi", "beta", "util_max", "delta", "delta_cmd", "ax", "s")


def _data(n: int = 1001, h: float = 0.01, **cols: np.ndarray) -> np.ndarray:
    d = np.zeros(n, dtype=[(c, np.float64) for c in COLUMNS])
    d["time"] = np.arange(n) * h
    for name, values in cols.items():
        d[name] = values
    return d


def test_rms_of_sine_and_constant() -> None:
    t = np.arange(100000) / 100000.0
    assert rms(np.sin(2 * np.pi * t)) == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert rms(np.full(10, -3.0)) == 3.0


def test_errors_rms_and_max() -> None:
    n = 1000
    t = np.arange(n) * 0.01
    d = _data(n, vx=25.0 + 0.2 * np.sin(2 * np.pi * t), vx_ref=np.full(n, 25.0),
              e_y=np.where(t < 5, 0.5, -0.5), e_psi=np.full(n, 0.01))
    m = compute_metrics(d)
    assert m.rms_ev == pytest.approx(0.2 / math.sqrt(2), rel=1e-3)
    assert m.max_ev == pytest.approx(0.2, rel=1e-3)
    assert m.rms_ey == pytest.approx(0.5) and m.max_ey == pytest.approx(0.5)
    assert m.rms_epsi == pytest.approx(0.01)
    assert m.corridor_pass and m.finite
    assert m.duration == pytest.approx(10.0)


def test_corridor_fails_just_outside() -> None:
    d = _data(100, e_y=np.r_[np.zeros(99), 1.0001])
    assert not compute_metrics(d, corridor=1.0).corridor_pass
    assert compute_metrics(d, corridor=1.001).corridor_pass


def test_steering_rate_and_jerk_from_ramps() -> None:
    n, h = 200, 0.01
    t = np.arange(n) * h
    d = _data(n, h, delta=0.1 * t, ax=np.where(t < 1.0, 0.0, 2.0 * (t - 1.0)), delta_cmd=-0.3 * np.ones(n))
    m = compute_metrics(d)
    assert m.max_steer_rate == pytest.approx(0.1, rel=1e-9)
    assert m.max_jerk == pytest.approx(2.0, rel=1e-6)
    assert m.max_delta == pytest.approx(0.1 * t[-1])
    assert m.max_delta_cmd == pytest.approx(0.3)


def test_nan_fails_finite_and_corridor() -> None:
    d = _data(50)
    d["beta"][10] = np.nan
    m = compute_metrics(d)
    assert not m.finite and not m.corridor_pass


def test_util_from_wheels_when_no_util_max() -> None:
    n = 10
    dtype = [(c, np.float64) for c in COLUMNS if c != "util_max"] + [(f"util_{w}", np.float64) for w in ("fl", "fr", "rl", "rr")]
    d = np.zeros(n, dtype=dtype)
    d["time"] = np.arange(n) * 0.01
    d["util_rr"][3] = 0.7
    d["util_fl"][5] = 0.4
    assert compute_metrics(d).max_util == pytest.approx(0.7)


def test_missing_column_is_named() -> None:
    d = np.zeros(5, dtype=[("time", np.float64), ("vx", np.float64)])
    with pytest.raises(KeyError, match="vx_ref"):
        compute_metrics(d)


def test_max_rate_short_input() -> None:
    assert max_rate(np.array([1.0]), 0.01) == 0.0
