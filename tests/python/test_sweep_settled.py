"""The settled test and the steering-oscillation count of pathfmu.metrics on synthetic signals
with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathfmu.metrics import (
    OSC_AMPLITUDE,
    OSC_MIN_REVERSALS,
    SETTLE_EY,
    SETTLE_WINDOW,
    compute_metrics,
    steering_reversals,
    tail,
)

H = 0.01
COLUMNS = ("time", "vx", "vx_ref", "e_y", "e_psi", "beta", "util_max", "delta", "delta_cmd", "ax", "s")


def _run(n: int, **cols: np.ndarray) -> np.ndarray:
    d = np.zeros(n, dtype=[(c, np.float64) for c in COLUMNS])
    d["time"] = np.arange(n) * H
    for name, values in cols.items():
        d[name] = values
    return d


def test_sine_reversals_are_its_turning_points() -> None:
    t = np.arange(200) * H  # 2 s
    # 1 Hz: turning points at 0.25, 0.75, 1.25, 1.75 s, each between swings of 2 * amplitude
    assert steering_reversals(0.01 * np.sin(2 * np.pi * t)) == 4
    # 2.5 Hz: turning points at 0.1 + 0.2 k s, k = 0..9
    assert steering_reversals(0.01 * np.sin(2 * np.pi * 2.5 * t)) == 10
    # the same with an offset and a slow drift much smaller than the swing
    assert steering_reversals(0.2 + 0.001 * t + 0.01 * np.sin(2 * np.pi * t)) == 4


def test_swings_below_the_amplitude_count_nothing() -> None:
    t = np.arange(200) * H
    # 1 Hz, the peaks on samples: peak to peak 0.998 and 1.002 times the amplitude
    just_below = 0.499 * OSC_AMPLITUDE * np.sin(2 * np.pi * t)
    assert steering_reversals(just_below) == 0
    just_above = 0.501 * OSC_AMPLITUDE * np.sin(2 * np.pi * t)
    # the first rise (0 to the crest) is half a swing: the direction is set at the trough of
    # 0.75 s, then the turning points of 1.25 s and 1.75 s count
    assert steering_reversals(just_above) == 2
    rng = np.random.default_rng(1)
    assert steering_reversals(0.05 + 1e-5 * rng.standard_normal(200)) == 0


def test_monotone_and_single_overshoot_signals() -> None:
    t = np.arange(200) * H
    assert steering_reversals(0.02 * t) == 0
    assert steering_reversals(np.where(t < 1, 0.0, 0.03)) == 0
    assert steering_reversals(np.array([0.0])) == 0 and steering_reversals(np.array([])) == 0
    # one overshoot and return: up, back down below the start, flat
    overshoot = np.interp(t, [0, 0.5, 1.0, 2.0], [0.0, 0.02, -0.005, -0.005])
    assert steering_reversals(overshoot) == 1
    # a well-damped step response (zeta 0.7): one overshoot of 4.6 %, under the amplitude here
    wn, zeta = 2 * np.pi, 0.7
    wd = wn * math.sqrt(1 - zeta ** 2)
    step = 0.02 * (1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta ** 2) * np.sin(wd * t)))
    assert steering_reversals(step) == 0


def test_hysteresis_exactly_at_the_amplitude() -> None:
    a = 0.01
    zigzag = np.array([0.0, a, 0.0, a, 0.0])  # swings of exactly a count
    assert steering_reversals(zigzag, amplitude=a) == 3
    assert steering_reversals(zigzag * 0.999, amplitude=a) == 0
    with pytest.raises(ValueError):
        steering_reversals(zigzag, amplitude=0.0)


def test_tail_is_the_last_window() -> None:
    x = np.arange(1000.0)
    assert np.array_equal(tail(x, H), x[-int(round(SETTLE_WINDOW / H)):])
    assert tail(x[:150], H) is None
    assert tail(x, math.nan) is None
    assert len(tail(x, 0.002)) == 1000


def test_settled_run() -> None:
    n = 1000
    t = np.arange(n) * H
    ey = 0.5 * np.exp(-t)  # 0.5 m at the start, 0.5 e^-8 = 1.7e-4 m at 8 s
    delta = 0.02 * np.exp(-t)
    m = compute_metrics(_run(n, e_y=ey, delta=delta))
    assert m.settled and not m.steer_oscillation and m.steer_reversals_tail == 0
    assert m.max_ey_tail == pytest.approx(0.5 * math.exp(-8.0))
    assert m.max_ey == pytest.approx(0.5)


def test_lateral_error_in_the_tail_unsettles() -> None:
    n = 1000
    t = np.arange(n) * H
    ey = np.where(t < 8.0 - 1e-9, 0.0, SETTLE_EY * 1.2)  # only the last 2 s
    m = compute_metrics(_run(n, e_y=ey))
    assert not m.settled and m.max_ey_tail == pytest.approx(SETTLE_EY * 1.2)
    before = np.where(t < 7.99 - 1e-9, 1.0, 0.01)  # 1 m up to the sample before the tail
    m = compute_metrics(_run(n, e_y=before))
    assert m.settled and m.max_ey == 1.0 and m.max_ey_tail == 0.01


def test_limit_cycle_unsettles_even_with_a_small_lateral_error() -> None:
    n = 1000
    t = np.arange(n) * H
    cycle = np.where(t >= 6.0, 0.005 * np.sin(2 * np.pi * 1.5 * t), 0.0)  # 0.57 deg swing, 1.5 Hz
    m = compute_metrics(_run(n, e_y=np.full(n, 0.01), delta=cycle))
    assert m.steer_reversals_tail == 6 and m.steer_oscillation and not m.settled
    # the same cycle dying out before the tail leaves the run settled
    early = np.where(t < 5.0, 0.005 * np.sin(2 * np.pi * 1.5 * t), 0.0)
    m = compute_metrics(_run(n, e_y=np.full(n, 0.01), delta=early))
    assert m.steer_reversals_tail == 0 and m.settled


def test_two_reversals_are_not_sustained() -> None:
    n = 1000
    t = np.arange(n) * H
    bump = np.interp(t, [0, 8.2, 8.7, 9.2, 9.7, 10], [0, 0, 0.01, -0.01, 0.0, 0.0])  # inside the tail
    m = compute_metrics(_run(n, delta=bump))
    assert m.steer_reversals_tail == 2 < OSC_MIN_REVERSALS and m.settled


def test_short_or_non_finite_runs_are_not_settled() -> None:
    short = compute_metrics(_run(150))
    assert not short.settled and math.isnan(short.max_ey_tail) and short.steer_reversals_tail == 0
    ey = np.zeros(1000)
    ey[10] = np.nan
    assert not compute_metrics(_run(1000, e_y=ey)).settled
