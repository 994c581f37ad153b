"""Writes the test fixtures of the `opendrive` crate into opendrive/tests/data/ (committed, so the
Rust tests need no Python):

- ``sg_*.xodr``: OpenDRIVE files written by an independent tool, PyPI ``scenariogeneration``
  (pinned in requirements.txt). It places each geometry after the previous one with its own
  computations (pyclothoids for spirals, scipy quadrature for the paramPoly3 length), so the
  x, y, hdg it writes at every joint are independent reference values for our reader.
- ``clothoid_fresnel.csv``: positions on clothoids from the Fresnel integrals of scipy
  (``scipy.special.fresnel``), the closed form the reader's numerical integration is tested against.

Run: .venv/bin/python -m pathfmu.make_xodr_fixtures   (deterministic: the header date is fixed)
"""

import csv
import math
import re
from pathlib import Path

import numpy as np
from scenariogeneration import xodr
from scipy.integrate import quad
from scipy.special import fresnel

from .paths import repo_root

OUT = repo_root() / "opendrive" / "tests" / "data"
DATE = "2025-01-01T00:00:00"


def write(od: xodr.OpenDrive, name: str) -> None:
    path = OUT / name
    od.write_xml(str(path))
    text = path.read_text()
    text = re.sub(r'date="[^"]*"', f'date="{DATE}"', text, count=1)
    path.write_text(text)
    print(f"wrote {path}")


def mixed_geometry_road() -> None:
    """Line, clothoid 0 → 1/50, arc R = 50 (45°), clothoid 1/50 → −1/100 (through an inflection),
    paramPoly3 (normalized), two 3.5 m lanes each way; OpenDRIVE 1.5 (the tool's default)."""
    geoms = [
        xodr.Line(50.0),
        xodr.Spiral(0.0, 1.0 / 50.0, length=30.0),
        xodr.Arc(1.0 / 50.0, angle=math.pi / 4.0),
        xodr.Spiral(1.0 / 50.0, -1.0 / 100.0, length=40.0),
        xodr.ParamPoly3(0.0, 30.0, 0.0, 0.0, 0.0, 0.0, 2.0, -1.0, prange="normalized"),
        xodr.Line(20.0),
    ]
    road = xodr.create_road(geoms, id=1, left_lanes=2, right_lanes=2, lane_width=3.5)
    od = xodr.OpenDrive("sg_road")
    od.add_road(road)
    od.adjust_roads_and_lanes()
    write(od, "sg_road.xodr")


def cubic_step(a0: float, a1: float, length: float) -> tuple:
    """Cubic from a0 to a1 over `length` with zero slope at both ends (C¹ joins)."""
    d = a1 - a0
    return (a0, 0.0, 3.0 * d / length**2, -2.0 * d / length**3)


def offset_road() -> None:
    """Lane offsets and widths that vary: laneOffset 0 → 0.5 m over s = 30…80 m (cubic), lane −1
    narrowing 3.5 → 3.0 m over sOffset 40…80 m, a second lane section at s = 120 m; on a line, an
    arc R = 80 m (left) and a clothoid; OpenDRIVE 1.6."""
    pv = xodr.PlanView(0.0, 0.0, 0.0)
    pv.add_geometry(xodr.Line(40.0))
    pv.add_geometry(xodr.Arc(1.0 / 80.0, length=60.0))
    pv.add_geometry(xodr.Spiral(1.0 / 80.0, 0.0, length=40.0))
    pv.add_geometry(xodr.Line(60.0))

    lanes = xodr.Lanes()
    lanes.add_laneoffset(xodr.LaneOffset(0.0, 0.0, 0.0, 0.0, 0.0))
    lanes.add_laneoffset(xodr.LaneOffset(30.0, *cubic_step(0.0, 0.5, 50.0)))
    lanes.add_laneoffset(xodr.LaneOffset(80.0, 0.5, 0.0, 0.0, 0.0))

    def section(s: float, first_section: bool) -> xodr.LaneSection:
        ls = xodr.LaneSection(s, xodr.standard_lane())
        r1 = xodr.Lane(a=3.5 if first_section else 3.0)
        if first_section:
            r1.add_lane_width(*cubic_step(3.5, 3.0, 40.0), soffset=40.0)
            r1.add_lane_width(3.0, 0.0, 0.0, 0.0, soffset=80.0)
        ls.add_right_lane(r1)
        ls.add_right_lane(xodr.Lane(a=3.5))
        ls.add_left_lane(xodr.Lane(a=3.25))
        return ls

    lanes.add_lanesection(section(0.0, True))
    lanes.add_lanesection(section(120.0, False))
    road = xodr.Road(2, pv, lanes)
    od = xodr.OpenDrive("sg_offset", revMinor="6")
    od.add_road(road)
    od.adjust_roads_and_lanes()
    write(od, "sg_offset.xodr")


def left_hand_traffic_road() -> None:
    """rule="LHT": line, arc R = 60 m right, line; one 3.0 m lane each way; OpenDRIVE 1.7."""
    pv = xodr.PlanView(100.0, -20.0, 1.0)
    for g in [xodr.Line(30.0), xodr.Arc(-1.0 / 60.0, length=50.0), xodr.Line(30.0)]:
        pv.add_geometry(g)
    lanes = xodr.Lanes()
    ls = xodr.LaneSection(0.0, xodr.standard_lane())
    ls.add_left_lane(xodr.Lane(a=3.0))
    ls.add_right_lane(xodr.Lane(a=3.0))
    lanes.add_lanesection(ls)
    od = xodr.OpenDrive("sg_lht", revMinor="7")
    od.add_road(xodr.Road(5, pv, lanes, rule=xodr.TrafficRule.LHT))
    od.adjust_roads_and_lanes()
    write(od, "sg_lht.xodr")


def junction_roads() -> None:
    """A connecting road of junction 1 written first, then two ordinary roads: the default road
    must skip the connecting road."""
    od = xodr.OpenDrive("sg_junction")
    conn = xodr.create_road(xodr.Arc(1.0 / 20.0, length=15.0), id=100, left_lanes=1,
                            right_lanes=1, road_type=1)
    conn.planview.set_start_point(0.0, 0.0, 0.0)
    a = xodr.create_road(xodr.Line(80.0), id=10, left_lanes=1, right_lanes=2)
    a.planview.set_start_point(0.0, 50.0, 0.0)
    b = xodr.create_road([xodr.Line(20.0), xodr.Arc(-1.0 / 40.0, length=30.0)], id=11,
                         left_lanes=1, right_lanes=1)
    b.planview.set_start_point(0.0, 100.0, 0.0)
    for r in (conn, a, b):
        od.add_road(r)
    od.adjust_roads_and_lanes()
    write(od, "sg_junction.xodr")


def arc_length_param_poly3() -> None:
    """A paramPoly3 with pRange="arcLength" close to a circle of curvature 0.005 1/m
    (u = p − k²p³/6, v = kp²/2): its true arc length (scipy quad) differs from p_max = 40 m by
    ≈ k⁴L⁵/40 = 1.6 mm, within the reader's 1 cm tolerance; the length written is p_max."""
    k, length = 0.005, 40.0
    au, bu, cu, du = 0.0, 1.0, 0.0, -k * k / 6.0
    av, bv, cv, dv = 0.0, 0.0, k / 2.0, 0.0
    speed = lambda p: math.hypot(bu + 2 * cu * p + 3 * du * p * p, bv + 2 * cv * p + 3 * dv * p * p)
    arc = quad(speed, 0.0, length, epsabs=1e-13, epsrel=1e-13)[0]
    print(f"arcLength paramPoly3: p_max {length} m, true arc length {arc:.9f} m")
    geoms = [xodr.Line(10.0),
             xodr.ParamPoly3(au, bu, cu, du, av, bv, cv, dv, prange="arcLength", length=length),
             xodr.Line(10.0)]
    road = xodr.create_road(geoms, id=3, left_lanes=1, right_lanes=1, lane_width=3.0)
    od = xodr.OpenDrive("sg_arclength", revMinor="6")
    od.add_road(road)
    od.adjust_roads_and_lanes()
    write(od, "sg_arclength.xodr")


# Clothoids (x0, y0, hdg, curvStart, curvEnd, length): a transition from a line, a transition
# back, one through an inflection, a steep short one and a nearly circular long one.
CLOTHOIDS = [
    (0.0, 0.0, 0.0, 0.0, 1.0 / 30.0, 40.0),
    (12.5, -7.0, 0.3, 1.0 / 45.0, 0.0, 40.0),
    (-3.0, 4.0, -2.5, -1.0 / 60.0, 1.0 / 80.0, 120.0),
    (0.0, 0.0, 1.0, 0.1, 0.9, 5.0),
    (100.0, 200.0, 3.0, 1.0 / 500.0, 1.0 / 400.0, 300.0),
]


def clothoid_point(x0, y0, hdg, k0, k1, length, u):
    """Position, heading and curvature at arc length u from the Fresnel integrals: with
    c = (k1 − k0)/L and w = u + k0/c, θ = φ0 + c·w²/2 (φ0 = hdg − k0²/(2c)), and
    ∫exp(iθ)du = exp(iφ0)·√(π/|c|)·[C(t) ± i·S(t)] with t = w·√(|c|/π) (scipy's C, S use πt²/2)."""
    c = (k1 - k0) / length
    phi0 = hdg - k0 * k0 / (2.0 * c)
    scale = math.sqrt(math.pi / abs(c))
    t0, t1 = (k0 / c) / scale, (u + k0 / c) / scale
    (s0, c0), (s1, c1) = fresnel(t0), fresnel(t1)
    sign = 1.0 if c > 0 else -1.0
    z = complex(math.cos(phi0), math.sin(phi0)) * scale * complex(c1 - c0, sign * (s1 - s0))
    theta = hdg + k0 * u + 0.5 * c * u * u
    return x0 + z.real, y0 + z.imag, theta, k0 + c * u


def clothoid_table() -> None:
    path = OUT / "clothoid_fresnel.csv"
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "x0", "y0", "hdg", "curv_start", "curv_end", "length", "u", "x", "y",
                    "theta", "kappa"])
        for i, (x0, y0, hdg, k0, k1, length) in enumerate(CLOTHOIDS):
            for u in np.linspace(0.0, length, 17):
                x, y, th, ka = clothoid_point(x0, y0, hdg, k0, k1, length, float(u))
                w.writerow([i, x0, y0, hdg, repr(k0), repr(k1), length, repr(float(u)), repr(x),
                            repr(y), repr(th), repr(ka)])
    print(f"wrote {path}")


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    mixed_geometry_road()
    offset_road()
    left_hand_traffic_road()
    junction_roads()
    arc_length_param_poly3()
    clothoid_table()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
