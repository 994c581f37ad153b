"""pathfmu.geometry: the signed distance to the path against closed forms (a line, a circle), the
windowed search on a hairpin whose branches come closer than the vehicle's offset, the path
samples written by control's path_samples example, and one real run through both FMUs where the
geometric e_y agrees with the controller's own."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pathfmu import geometry as geo
from pathfmu import leaderboard as lb
from pathfmu.errors import ToolError
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario


def _line(angle: float, length: float = 100.0, ds: float = 0.5) -> geo.PathGeometry:
    s = np.arange(0.0, length + ds / 2, ds)
    return geo.PathGeometry.from_xy(3.0 + s * math.cos(angle), -2.0 + s * math.sin(angle))


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.5])
def test_straight_line_offset_is_exact_with_left_positive(angle: float) -> None:
    g = _line(angle)
    t = np.array([math.cos(angle), math.sin(angle)])
    n = np.array([-t[1], t[0]])  # left normal
    s = np.linspace(-5.0, 110.0, 400)  # also before the start and beyond the end: the tangent lines
    offset = 1.3 * np.sin(s / 7.0)
    p = np.array([3.0, -2.0])[:, None] + t[:, None] * s + n[:, None] * offset
    e = geo.lateral_error(g, p[0], p[1])
    np.testing.assert_allclose(e, offset, atol=1e-12)
    assert np.any(e > 0.5) and np.any(e < -0.5)


def test_circle_distance_is_r_minus_R_positive_inside_a_left_turn() -> None:
    # Counter-clockwise circle of radius R (a left turn): left of the path is the inside.
    R, ds = 30.0, 0.05
    phi = np.arange(0.0, 1.9 * math.pi, ds / R)
    g = geo.PathGeometry.from_xy(R * np.sin(phi), R - R * np.cos(phi))  # starts at 0, 0 heading +x
    k = np.arange(3000)
    ang = 1.8 * math.pi * k / k.size
    r = R + 2.0 * np.sin(k / 150.0)  # both sides, up to 2 m off
    x, y = r * np.sin(ang), R - r * np.cos(ang)
    e = geo.lateral_error(g, x, y)
    # Polyline against circle: the chord sags by at most ds²/(8R) = 1.04e-5 m inside the circle.
    sag = ds ** 2 / (8 * R)
    np.testing.assert_allclose(e, R - r, atol=1.1 * sag)
    assert np.all(np.sign(e[np.abs(R - r) > sag]) == np.sign((R - r)[np.abs(R - r) > sag]))


def _hairpin(gap: float = 3.0, ds: float = 0.05) -> geo.PathGeometry:
    """Out along +x to x = 50 on y = 0, a left half circle of diameter ``gap``, back along −x on y = gap."""
    out = np.arange(0.0, 50.0, ds)
    phi = np.arange(0.0, math.pi, ds / (gap / 2))
    back = np.arange(50.0, -0.01, -ds)
    x = np.concatenate([out, 50.0 + gap / 2 * np.sin(phi), back])
    y = np.concatenate([np.zeros_like(out), gap / 2 - gap / 2 * np.cos(phi), np.full_like(back, gap)])
    return geo.PathGeometry.from_xy(x, y)


def test_hairpin_follows_the_branch_the_vehicle_is_on() -> None:
    g = _hairpin(gap=3.0)
    # The vehicle drifts 2 m left on the way out (closer to the return branch, 1 m away, than to
    # its own), comes back to 0.5 m right, drives round the hairpin 0.5 m outside it (radius 2 m)
    # and back 0.5 m right of the return branch (heading −x: right is +y, so y = 3.5).
    x_out = np.arange(0.0, 50.0, 0.25)
    y_out = np.interp(x_out, [0.0, 20.0, 35.0, 50.0], [0.0, 2.0, 2.0, -0.5])
    phi = np.arange(0.0, math.pi, 0.1)
    x_back = np.arange(50.0, 0.0, -0.25)
    x = np.concatenate([x_out, 50.0 + 2.0 * np.sin(phi), x_back])
    y = np.concatenate([y_out, 1.5 - 2.0 * np.cos(phi), np.full_like(x_back, 3.5)])
    e = geo.lateral_error(g, x, y)
    want = np.concatenate([y_out, np.full_like(phi, -0.5), np.full_like(x_back, -0.5)])
    # Exact on the straights; round the bend the chords of the 1.5 m half circle sag by up to
    # ds²/(8·1.5 m) = 2.1e-4 m.
    np.testing.assert_allclose(e, want, atol=2.5e-4)
    # The window matters: a global nearest point puts the 2 m drift on the return branch (+1 m:
    # below it is its left).
    e_global = geo.lateral_error(g, x, y, back=1e9, ahead=1e9)
    drifted = y_out > 1.5
    assert np.count_nonzero(drifted) > 50
    np.testing.assert_allclose(e_global[: x_out.size][drifted], 3.0 - y_out[drifted], atol=1e-9)


def test_bad_points_and_windows() -> None:
    g = _line(0.0)
    e = geo.lateral_error(g, [4.0, math.nan, 5.0], [-2.0, 0.0, -3.0])  # line y = -2
    assert math.isnan(e[1]) and e[2] == pytest.approx(-1.0)
    with pytest.raises(ValueError, match="equal length"):
        geo.lateral_error(g, [1.0, 2.0], [0.0])
    with pytest.raises(ValueError, match="window"):
        geo.lateral_error(g, [1.0], [0.0], ahead=0.0)


def test_path_samples_writes_the_controller_paths(controller_fmu: Path) -> None:
    dlc = geo.path_geometry("dlc", fmu_dir=controller_fmu.parent)
    assert np.max(np.diff(dlc.s)) <= geo.SAMPLE_SPACING + 1e-9
    # The DLC runs from X = -50 m to 250 m on y = 0 at both ends.
    assert (dlc.x[0], dlc.y[0], dlc.x[-1], dlc.y[-1]) == pytest.approx((-50.0, 0.0, 250.0, 0.0), abs=1e-5)
    # Consecutive samples are ds apart along a smooth curve: chord ≈ arc.
    chords = np.hypot(np.diff(dlc.x), np.diff(dlc.y))
    np.testing.assert_allclose(chords, np.diff(dlc.s), rtol=1e-4, atol=2e-6)
    road = geo.path_geometry("mixed_road.xodr", "", 0, fmu_dir=controller_fmu.parent)
    assert (road.x[0], road.y[0]) == pytest.approx((0.0, -5.25), abs=1e-5)  # lane -2's centre at the start
    assert 2800.0 < road.length < 2950.0
    with pytest.raises(ToolError, match="no_such_path"):
        geo.path_geometry("no_such_path.csv", fmu_dir=controller_fmu.parent)


def test_dlc_run_geometric_ey_agrees_with_the_controller(plant_fmu: Path, controller_fmu: Path) -> None:
    rec = run_scenario(resolve_scenario("dlc"), fmu_dir=plant_fmu.parent, echo_fmu_errors=False)
    g = geo.run_geometry(rec.controller_parameters, plant_fmu.parent)
    m, ey_diff = lb.geometric_metrics(rec, plant_fmu.parent)
    # Gauss-Seidel: row k's e_y is the controller's projection of row k's X, Y onto its Hermite
    # curve; the polyline of that curve's samples differs from it by the chord sag ds²·max|κ|/8,
    # and the written coordinates are rounded to 1e-6 m. Bound: sag + 1e-5 m = 1.2e-5 m here
    # (max |κ| of the DLC 8.0e-3 1/m, sag 2.5e-6 m; measured difference 2.75e-6 m).
    sag = geo.SAMPLE_SPACING ** 2 * float(np.max(np.abs(g.kappa))) / 8
    assert ey_diff <= sag + 1e-5, (ey_diff, sag)
    assert m.max_ey == pytest.approx(rec.metrics.max_ey, abs=sag + 1e-5)
    assert m.max_ey > 0.005  # the run does leave the path: the comparison is not of zeros
    assert m.settled == rec.metrics.settled


def test_user_csv_path_is_the_smoothed_curve_through_its_points(tmp_path: Path, controller_fmu: Path) -> None:
    # A quarter circle of radius 40 m given as points every 2 m: the controller resamples it into
    # a smooth curve through them, which path_samples writes, so every given point is on it.
    phi = np.linspace(0.0, math.pi / 2, 32)
    px, py = 40.0 * np.sin(phi), 40.0 - 40.0 * np.cos(phi)
    csv = tmp_path / "arc.csv"
    csv.write_text("x,y\n" + "".join(f"{a:.12f},{b:.12f}\n" for a, b in zip(px, py)))
    g = geo.path_geometry(str(csv), fmu_dir=controller_fmu.parent)
    assert g.length == pytest.approx(40.0 * math.pi / 2, rel=1e-5)
    # Bound 5e-5 m: the 0.05 m chords of a 40 m radius sag by 7.8e-6 m (measured 7.9e-6 m).
    e = geo.lateral_error(g, px, py)
    assert np.max(np.abs(e)) < 5e-5
    # 0.5 m inside the left turn is 0.5 m left of it.
    e_in = geo.lateral_error(g, 39.5 * np.sin(phi), 40.0 - 39.5 * np.cos(phi))
    np.testing.assert_allclose(e_in, 0.5, atol=5e-5)


def test_compute_metrics_refuses_an_ey_of_the_wrong_length(plant_fmu: Path, controller_fmu: Path) -> None:
    from pathfmu.metrics import compute_metrics

    rec = run_scenario(resolve_scenario("dlc").with_overrides(duration=0.5), fmu_dir=plant_fmu.parent,
                       echo_fmu_errors=False)
    with pytest.raises(ValueError, match="one value per recorded row"):
        compute_metrics(rec.result.data, ey=np.zeros(3))
