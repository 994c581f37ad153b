"""pathfmu.geometry.project_points (blocks of points projected at once, then fixed-point passes)
against project_points_sequential (the definition, one point after the other) on the centre line
of every shipped scenario, with a made-up drive along it that leaves the path on both sides,
stops, backs up a little and has missing samples; and the block cut of a block that does not
settle, forced on a hairpin."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pathfmu import fmu as pf
from pathfmu import geometry as geo
from pathfmu.scenario import SCENARIO_DIR, load_scenario

SHIPPED = sorted(p.stem for p in SCENARIO_DIR.glob("*.toml"))


def _drive(g: geo.PathGeometry, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, y, offset): points every 0.02 … 0.45 m of arc length from 3 m before the start to 3 m
    beyond the end, offset up to 1.2 m left and right of the centre line, with a standstill of 40
    samples, a 0.3 m reversal and a few NaN samples."""
    rng = np.random.default_rng(seed)
    steps = rng.uniform(0.02, 0.45, size=int((g.length + 6.0) / 0.2) + 50)
    steps[100:140] = 0.0  # standstill
    steps[200:203] = -0.1  # backs up 0.3 m
    s = -3.0 + np.cumsum(steps)
    s = s[s <= g.length + 3.0]
    offset = 0.9 * np.sin(s / 11.0) + 0.3 * np.sin(s / 3.7)
    x0 = np.interp(s, g.s, g.x)
    y0 = np.interp(s, g.s, g.y)
    psi = np.interp(s, g.s, g.psi)
    # beyond the ends: along the end tangent
    for end, sel in ((0, s < 0.0), (-1, s > g.length)):
        ds = s[sel] - g.s[end]
        x0[sel] = g.x[end] + ds * math.cos(g.psi[end])
        y0[sel] = g.y[end] + ds * math.sin(g.psi[end])
        psi[sel] = g.psi[end]
    x, y = x0 - offset * np.sin(psi), y0 + offset * np.cos(psi)
    bad = rng.choice(np.arange(5, s.size), size=6, replace=False)
    x[bad[:3]] = np.nan
    y[bad[3:]] = np.inf
    return x, y, offset


@pytest.mark.parametrize("name", SHIPPED)
def test_vectorised_equals_sequential_on_the_shipped_paths(name: str, controller_fmu: Path) -> None:
    key = geo.scenario_path_key(load_scenario(SCENARIO_DIR / f"{name}.toml"), pf.load_info(controller_fmu))
    g = geo.path_geometry(*key, fmu_dir=controller_fmu.parent)
    x, y, offset = _drive(g, seed=len(name))
    e_seq, s_seq = geo.project_points_sequential(g, x, y)
    e_vec, s_vec = geo.project_points(g, x, y)
    bad = ~(np.isfinite(x) & np.isfinite(y))
    assert np.all(np.isnan(e_vec[bad])) and np.all(np.isnan(s_vec[bad]))
    np.testing.assert_allclose(e_vec[~bad], e_seq[~bad], rtol=0, atol=1e-9)
    np.testing.assert_allclose(s_vec[~bad], s_seq[~bad], rtol=0, atol=1e-9)
    # Not a comparison of two wrong answers: the drive's offset is what is measured (the drive
    # is built on the linearly interpolated samples; bound 1e-3 m, far above rounding).
    assert np.max(np.abs(e_vec[~bad] - offset[~bad])) < 1e-3
    assert np.max(np.abs(offset)) > 0.9


def test_a_block_that_does_not_settle_is_cut_and_stays_exact(monkeypatch: pytest.MonkeyPatch) -> None:
    # Hairpin (out along y = 0, back along y = 3 m) driven 0.5 m right of it at 1 m per sample:
    # the guess of the windows (last s + distance moved) is off in the bend, so blocks need passes;
    # with no pass allowed every block is cut at its first unsettled point.
    out = np.arange(0.0, 50.0, 0.05)
    phi = np.arange(0.0, math.pi, 0.05 / 1.5)
    back = np.arange(50.0, -0.01, -0.05)
    g = geo.PathGeometry.from_xy(np.concatenate([out, 50.0 + 1.5 * np.sin(phi), back]),
                                 np.concatenate([np.zeros_like(out), 1.5 - 1.5 * np.cos(phi),
                                                 np.full_like(back, 3.0)]))
    t = np.arange(0.0, g.length, 1.0)
    x = np.interp(t, g.s, g.x)
    y = np.interp(t, g.s, g.y)
    psi = np.interp(t, g.s, g.psi)
    x, y = x + 0.5 * np.sin(psi), y - 0.5 * np.cos(psi)
    want = geo.project_points_sequential(g, x, y)
    calls = []
    real = geo._project_many
    monkeypatch.setattr(geo, "_project_many", lambda *a: calls.append(a[1].size) or real(*a))
    monkeypatch.setattr(geo, "_MAX_PASSES", 0)
    monkeypatch.setattr(geo, "BLOCK", 16)
    got = geo.project_points(g, x, y)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])
    assert len(calls) > 1 + math.ceil((x.size - 1) / 16)  # some block was cut
    np.testing.assert_allclose(want[0][:45], -0.5, atol=1e-9)  # right of the straight out
