"""Writes the long mixed road of the scenario suite (issue 10, item 1) as OpenDRIVE:
fmu-controller/resources/mixed_road.xodr (shipped in PathController.fmu's resources/).

Written with PyPI scenariogeneration (pinned in requirements.txt); deterministic (fixed date).
Run: .venv/bin/python -m pathfmu.make_mixed_road

Where the numbers come from
---------------------------
- Cross-section: two 3.5 m driving lanes each way (a rural dual-lane road; 3.5 m is the usual
  lane width of such roads), no laneOffset. The controller's default lane is the rightmost
  driving lane, −2, whose centre is 5.25 m right of the reference line; lane −1 is 1.75 m right.
- Radii: 500, 250, 120, 60 and 30 m, left and right, spanning the R 30–500 m of the issue. With
  the controller's curvature speed limit v_max = sf_v·√(μ g R) (eq. 53, the paper's sf_v = 0.95; the
  FMU's default is 0.9, which lowers every v_max below by 5 %) they give the
  speed-relevant features below (v_max printed for μ = 1.0 and 0.5, g = 9.81 m/s²); at a cruise
  speed of 25 m/s, R ≤ 60 m (μ = 1) and R ≤ 120 m (μ = 0.5) force braking before the curve and
  acceleration after it.
- Transitions: clothoids with parameter A = √(R·L) = R/√2, i.e. L = R/2, inside the usual road
  design range R/3 ≤ A ≤ R. At 25 m/s the rate of change of lateral acceleration along such a
  transition is v³/(R·L) = 2v³/R² (printed below).
- Straights: 200 m run-in (the vehicle settles before the first curve), 150–250 m between curve
  groups: enough to brake from 25 m/s to the next curve's v_max, or to accelerate back, at the
  profile's comfort cap of 3 m/s² ((25² − 16.3²)/(2·3) ≈ 60 m for the hairpin), and a 200 m
  run-out.
- An S-curve (R 120 m left, then right) joined by one clothoid through the inflection (curvature
  +1/120 → −1/120 over 120 m), and a hairpin (R 30 m, 120° of arc) as the hardest feature.
"""

import math
import re
from pathlib import Path

from scenariogeneration import xodr

from .paths import repo_root

OUT = repo_root() / "fmu-controller" / "resources" / "mixed_road.xodr"
LANE_WIDTH = 3.5  # m
G, SF_V, V_CRUISE = 9.81, 0.95, 25.0  # m/s², -, m/s

# (kind, length [m], curvature at start [1/m], curvature at end [1/m], what it is for)
def bend(radius: float, sign: float, arc_length: float, what: str) -> list:
    k = sign / radius
    trans = radius / 2.0  # A = R/√2
    return [
        ("clothoid", trans, 0.0, k, f"transition into {what}"),
        ("arc", arc_length, k, k, what),
        ("clothoid", trans, k, 0.0, f"transition out of {what}"),
    ]


LAYOUT = (
    [("line", 200.0, 0.0, 0.0, "run-in")]
    + bend(500.0, 1.0, 150.0, "R 500 m left (highway bend)")
    + [("line", 150.0, 0.0, 0.0, "straight")]
    + bend(250.0, -1.0, 200.0, "R 250 m right")
    + [("line", 100.0, 0.0, 0.0, "straight")]
    + [
        ("clothoid", 60.0, 0.0, 1.0 / 120.0, "transition into the S-curve"),
        ("arc", 120.0, 1.0 / 120.0, 1.0 / 120.0, "S-curve: R 120 m left"),
        ("clothoid", 120.0, 1.0 / 120.0, -1.0 / 120.0, "S-curve inflection"),
        ("arc", 120.0, -1.0 / 120.0, -1.0 / 120.0, "S-curve: R 120 m right"),
        ("clothoid", 60.0, -1.0 / 120.0, 0.0, "transition out of the S-curve"),
    ]
    + [("line", 150.0, 0.0, 0.0, "straight (braking for the hairpin)")]
    + bend(30.0, 1.0, 30.0 * 2.0 * math.pi / 3.0, "hairpin R 30 m left, 120° of arc")
    + [("line", 250.0, 0.0, 0.0, "straight (accelerating)")]
    + bend(60.0, -1.0, 90.0, "R 60 m right")
    + [("line", 200.0, 0.0, 0.0, "run-out")]
)


def v_max(curvature: float, mu: float) -> float:
    return math.inf if curvature == 0.0 else SF_V * math.sqrt(mu * G / abs(curvature))


def describe() -> str:
    """The layout as a table (also written into the file as a comment)."""
    lines = ["Layout (s = station of the reference line; v_max = 0.95·sqrt(mu·g·R)):",
             f"{'s [m]':>9} {'length':>8} {'curvature 1/m':>22} {'v_max mu=1':>11} "
             f"{'mu=0.5':>7}  feature"]
    s = 0.0
    for kind, length, k0, k1, what in LAYOUT:
        kmax = max(abs(k0), abs(k1))
        v1, v05 = v_max(kmax, 1.0), v_max(kmax, 0.5)
        fmt = lambda v: "-" if math.isinf(v) else f"{v:.1f}"
        extra = ""
        if kind == "clothoid" and k0 * k1 >= 0.0:
            radius = 1.0 / kmax
            v = min(V_CRUISE, v1)
            extra = f"; lateral jerk at {v:.1f} m/s: {v**3 / (radius * length):.2f} m/s^3"
        lines.append(f"{s:9.1f} {length:8.1f} {k0:+10.5f} -> {k1:+9.5f} {fmt(v1):>11} "
                     f"{fmt(v05):>7}  {kind}: {what}{extra}")
        s += length
    lines.append(f"total length {s:.1f} m")
    return "\n".join(lines)


def main() -> int:
    geoms = []
    for kind, length, k0, k1, _ in LAYOUT:
        if kind == "line":
            geoms.append(xodr.Line(length))
        elif kind == "arc":
            geoms.append(xodr.Arc(k0, length=length))
        else:
            geoms.append(xodr.Spiral(k0, k1, length=length))
    road = xodr.create_road(geoms, id=1, left_lanes=2, right_lanes=2, lane_width=LANE_WIDTH)
    od = xodr.OpenDrive("mixed_road", revMinor="7")
    od.add_road(road)
    od.adjust_roads_and_lanes()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    od.write_xml(str(OUT))
    text = OUT.read_text()
    text = re.sub(r'date="[^"]*"', 'date="2025-01-01T00:00:00"', text, count=1)
    table = describe()
    comment = ("<!-- pathfmu long mixed road, written by python -m pathfmu.make_mixed_road "
               "(see its docstring for where the numbers come from).\n" + table + "\n-->\n")
    text = text.replace("<OpenDRIVE>\n", "<OpenDRIVE>\n" + comment, 1)
    OUT.write_text(text)
    print(table)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
