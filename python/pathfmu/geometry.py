"""The reference path as data, and the lateral error measured from the plant's X, Y against it.

The lateral error e_y that PathController outputs is its own projection onto the path. To check
it independently, this module measures the signed distance of the plant's recorded positions
(X, Y) to the centre line the controller follows:

- :func:`path_geometry` writes that centre line with control's ``path_samples`` example (release
  build through :func:`pathfmu.cargo.release_binary`), as CSV ``s,x,y,psi,kappa`` every
  :data:`SAMPLE_SPACING` = 0.05 m of arc length from the path's own interpolation. The ``path``
  value is resolved as the FMU resolves it: built-in names, then a relative file in
  PathController.fmu's ``resources/`` (extracted from the FMU), then the name as given; an
  OpenDRIVE road follows ``road_id`` and ``lane_id``.
- :func:`lateral_error` is the signed distance of each point to that polyline (nearest point on
  the nearest segment; chord error at most ds²·|κ|/8 = 1.0e-5 m for ds = 0.05 m and R = 30 m, the
  tightest built-in radius). Sign: positive left of the path (ISO 8855, the controller's
  convention, ``control/src/path/mod.rs``): e = t × (p − q) with t the path's unit tangent at the
  nearest point q. Beyond either end the path continues as its end tangent line, as the
  controller's does.

The search is **not** a global nearest point: a path that comes back near itself (the mixed
road's hairpin, the ramp's loop) would then jump to the other branch. The first point is
projected globally (as the controller does on its first step); every later point only onto the
segments within s_prev − :data:`WINDOW_BACK` … s_prev + :data:`WINDOW_AHEAD` + 2·|Δp| of the
previous point's arc length s_prev (|Δp| the distance moved since the previous sample).
:func:`project_points` computes exactly that in blocks of points with numpy (its docstring says
how, and why the result is the one-by-one result, :func:`project_points_sequential`).
"""

from __future__ import annotations

import functools
import subprocess
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pathfmu import cargo
from pathfmu.errors import ToolError

SAMPLE_SPACING = 0.05
"""Arc-length spacing of the written centre-line samples [m] (``path_samples --ds``)."""
WINDOW_BACK = 1.0
"""Arc length searched behind the previous point's projection [m] (the controller's PROJECTION_BACK)."""
WINDOW_AHEAD = 5.0
"""Fixed arc length searched ahead of it [m], plus twice the distance moved since the previous sample."""


@dataclass(frozen=True)
class PathGeometry:
    """The centre line as samples: arc length s, position x, y, unwrapped heading psi, curvature kappa."""

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    kappa: np.ndarray

    @classmethod
    def from_csv_text(cls, text: str) -> "PathGeometry":
        """Parse ``path_samples`` output (header ``s,x,y,psi,kappa``)."""
        lines = text.splitlines()
        if not lines or lines[0].strip() != "s,x,y,psi,kappa":
            raise ToolError(f"path_samples output must start with 's,x,y,psi,kappa', got {lines[:1]}")
        data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
        if data.shape[0] < 2 or data.shape[1] != 5:
            raise ToolError(f"path_samples wrote {data.shape[0]} rows of {data.shape[1]} columns; need >= 2 of 5")
        return cls(*(np.ascontiguousarray(data[:, j]) for j in range(5)))

    @classmethod
    def from_xy(cls, x, y) -> "PathGeometry":
        """A polyline through the points (x_i, y_i): s is the chord length, psi the chord heading
        (unwrapped, the last chord's repeated), kappa 0. For tests and hand-made paths."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape or x.ndim != 1 or x.size < 2:
            raise ValueError(f"x and y must be 1-D of equal length >= 2, got {x.shape} and {y.shape}")
        dx, dy = np.diff(x), np.diff(y)
        s = np.concatenate([[0.0], np.cumsum(np.hypot(dx, dy))])
        psi = np.unwrap(np.arctan2(dy, dx))
        return cls(s, x, y, np.concatenate([psi, psi[-1:]]), np.zeros_like(x))

    @functools.cached_property
    def segments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per segment i (from sample i to i + 1): start x, y, direction dx, dy and the divisor of
        the projection parameter (dx² + dy², 1 for a zero-length segment)."""
        dx, dy = np.diff(self.x), np.diff(self.y)
        l2 = dx * dx + dy * dy
        return self.x[:-1], self.y[:-1], dx, dy, np.where(l2 > 0, l2, 1.0)

    @property
    def length(self) -> float:
        """Path length [m]."""
        return float(self.s[-1])


def _project(g: PathGeometry, px: float, py: float, i0: int, i1: int) -> tuple[float, float]:
    """(signed distance, arc length) of (px, py) to segments i0 … i1 (inclusive) of ``g``."""
    last = g.s.size - 2
    ax, ay = g.x[i0:i1 + 1], g.y[i0:i1 + 1]
    dx, dy = g.x[i0 + 1:i1 + 2] - ax, g.y[i0 + 1:i1 + 2] - ay
    l2 = dx * dx + dy * dy
    u = ((px - ax) * dx + (py - ay) * dy) / np.where(l2 > 0, l2, 1.0)
    lo = np.zeros_like(u)
    hi = np.ones_like(u)
    if i0 == 0:
        lo[0] = -np.inf  # before the start: the start tangent line
    if i1 == last:
        hi[-1] = np.inf  # beyond the end: the end tangent line
    u = np.clip(u, lo, hi)
    qx, qy = ax + u * dx, ay + u * dy
    d2 = (px - qx) ** 2 + (py - qy) ** 2
    k = int(np.argmin(d2))
    i, uk = i0 + k, float(np.clip(u[k], 0.0, 1.0))
    psi = g.psi[i] + uk * (g.psi[i + 1] - g.psi[i])
    e = np.cos(psi) * (py - qy[k]) - np.sin(psi) * (px - qx[k])
    s = g.s[i] + float(u[k]) * (g.s[i + 1] - g.s[i])
    return float(e), float(s)


def lateral_error(g: PathGeometry, x, y, back: float = WINDOW_BACK, ahead: float = WINDOW_AHEAD) -> np.ndarray:
    """Signed distance [m] of each (x_k, y_k) to the polyline ``g`` (> 0 left of the path), with
    the windowed search of the module docstring (first point global, then near the previous s)."""
    return project_points(g, x, y, back, ahead)[0]


def _check_points(x, y, back: float, ahead: float) -> tuple[np.ndarray, np.ndarray]:
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"x and y must be 1-D of equal length, got {x.shape} and {y.shape}")
    if not (back >= 0 and ahead > 0):
        raise ValueError(f"window must have back >= 0 and ahead > 0 m, got {back}, {ahead}")
    return x, y


BLOCK = 256
"""Points projected together by :func:`project_points` (one guess of their windows, then fixed-point passes)."""
_MAX_PASSES = 8
"""Fixed-point passes over a block before the block is cut at its first unsettled point."""
_CELLS = 1 << 15
"""Largest (points × window segments) array one vectorised projection builds (2 MB per float array)."""


def _project_many(g: PathGeometry, px: np.ndarray, py: np.ndarray, i0: np.ndarray,
                  i1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_project` of every point (px_j, py_j) onto its own segments i0_j … i1_j at once:
    the same arithmetic element by element (so the same result), over a window array padded to
    the widest window (cells outside a point's window are never chosen)."""
    last = g.s.size - 2
    sx, sy, sdx, sdy, sden = g.segments
    e_out, s_out = np.empty(px.size), np.empty(px.size)
    width = i1 - i0 + 1
    start = 0
    while start < px.size:
        # as many points as keep points × widest window under _CELLS (at least one)
        w_max = np.maximum.accumulate(width[start:])
        n = max(int(np.searchsorted(w_max * np.arange(1, w_max.size + 1), _CELLS, side="right")), 1)
        sl = slice(start, start + n)
        w = int(w_max[n - 1])
        seg = np.minimum(i0[sl, None] + np.arange(w)[None, :], last)
        outside = seg > i1[sl, None]
        ax, ay, dx, dy, den = (np.take(a, seg) for a in (sx, sy, sdx, sdy, sden))
        qx_, qy_ = px[sl, None], py[sl, None]
        u = ((qx_ - ax) * dx + (qy_ - ay) * dy) / den
        # before the start / beyond the end the path is its end tangent line (as in _project: the
        # first / last segment is unclamped there exactly when it lies in the window)
        uc = np.clip(u, 0.0, 1.0)
        if i0[sl].min() == 0 or i1[sl].max() == last:
            free_lo, free_hi = seg == 0, seg == last
            uc = np.where(free_lo & free_hi, u, np.where(free_lo, np.minimum(u, 1.0),
                                                         np.where(free_hi, np.maximum(u, 0.0), uc)))
        u = uc
        qx, qy = ax + u * dx, ay + u * dy
        d2 = (qx_ - qx) ** 2 + (qy_ - qy) ** 2
        d2[outside] = np.inf
        k = np.argmin(d2, axis=1)
        rows = np.arange(n)
        i, uk = seg[rows, k], u[rows, k]
        uc = np.clip(uk, 0.0, 1.0)
        psi = g.psi[i] + uc * (g.psi[i + 1] - g.psi[i])
        e_out[sl] = np.cos(psi) * (py[sl] - qy[rows, k]) - np.sin(psi) * (px[sl] - qx[rows, k])
        s_out[sl] = g.s[i] + uk * (g.s[i + 1] - g.s[i])
        start += n
    return e_out, s_out


def _windows(g: PathGeometry, s_prev: np.ndarray, moved: np.ndarray, back: float,
             ahead: float) -> tuple[np.ndarray, np.ndarray]:
    """Segment windows i0 … i1 of the module docstring for previous arc lengths ``s_prev``."""
    last = g.s.size - 2
    i0 = np.maximum(np.searchsorted(g.s, s_prev - back, side="right") - 1, 0)
    i1 = np.minimum(np.searchsorted(g.s, s_prev + ahead + 2.0 * moved, side="left"), last)
    return np.minimum(i0, i1), i1


def project_points(g: PathGeometry, x, y, back: float = WINDOW_BACK,
                   ahead: float = WINDOW_AHEAD) -> tuple[np.ndarray, np.ndarray]:
    """(signed distance e_k, arc length s_k of the nearest point) of each (x_k, y_k), as
    :func:`lateral_error`; s_k is unclamped before the start and beyond the end (the tangent
    lines); a non-finite point gives NaN and leaves the window where it was.

    The same result as :func:`project_points_sequential` (the definition, one point after the
    other), computed a block of :data:`BLOCK` points at a time: every point's window needs the
    previous point's s, so the block starts from a guess of those (the last known s plus the
    distance moved), projects all its points at once (:func:`_project_many`), and repeats with
    the s just found, re-projecting only the points whose window changed with it. When no window
    changes, every point was projected in the window of the s its predecessor has, and the first
    point's predecessor is known: the block is exactly the sequential result. A block
    still changing after :data:`_MAX_PASSES` passes keeps the points before its first change
    (they are exact by the same argument) and the next block starts there."""
    x, y = _check_points(x, y, back, ahead)
    e_out, s_out = np.full(x.size, np.nan), np.full(x.size, np.nan)
    good = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    if good.size == 0:
        return e_out, s_out
    last = g.s.size - 2
    moved = np.zeros(x.size)
    moved[1:] = np.hypot(x[1:] - x[:-1], y[1:] - y[:-1])
    moved[~np.isfinite(moved)] = 0.0
    first = good[:1]
    e_out[first], s_out[first] = _project_many(g, x[first], y[first], np.zeros(1, dtype=np.intp),
                                               np.full(1, last, dtype=np.intp))
    s_known = float(s_out[first[0]])
    pos, rest = 0, good[1:]
    while pos < rest.size:
        blk = rest[pos:pos + BLOCK]
        bx, by, bm = x[blk], y[blk], moved[blk]
        s_prev = s_known + np.concatenate([[0.0], np.cumsum(bm[:-1])])  # guess of each predecessor's s
        s_prev[0] = s_known
        i0, i1 = _windows(g, s_prev, bm, back, ahead)
        e_b, s_b = _project_many(g, bx, by, i0, i1)
        done = blk.size
        for n_pass in range(_MAX_PASSES + 1):
            # a point's result depends on its predecessor's s only through its window
            j0, j1 = _windows(g, np.concatenate([[s_known], s_b[:-1]]), bm, back, ahead)
            changed = np.flatnonzero((j0 != i0) | (j1 != i1))
            if changed.size == 0:
                break
            if n_pass == _MAX_PASSES:
                done = int(changed[0])  # >= 1: the first point's window is that of the known s
                break
            i0[changed], i1[changed] = j0[changed], j1[changed]
            e_b[changed], s_b[changed] = _project_many(g, bx[changed], by[changed], i0[changed], i1[changed])
        e_out[blk[:done]], s_out[blk[:done]] = e_b[:done], s_b[:done]
        s_known = float(s_b[done - 1])
        pos += done
    return e_out, s_out


def project_points_sequential(g: PathGeometry, x, y, back: float = WINDOW_BACK,
                              ahead: float = WINDOW_AHEAD) -> tuple[np.ndarray, np.ndarray]:
    """:func:`project_points` written as the definition reads: one point after the other, each
    searched with :func:`_project` in the window of the previous one. The reference that the
    vectorised :func:`project_points` is tested against (about 60 µs per point)."""
    x, y = _check_points(x, y, back, ahead)
    e_out, s_out = np.full(x.size, np.nan), np.full(x.size, np.nan)
    last = g.s.size - 2
    s_prev = None
    for k in range(x.size):
        px, py = float(x[k]), float(y[k])
        if not (np.isfinite(px) and np.isfinite(py)):
            continue
        if s_prev is None:
            i0, i1 = 0, last
        else:
            moved = float(np.hypot(px - x[k - 1], py - y[k - 1])) if k > 0 else 0.0
            moved = moved if np.isfinite(moved) else 0.0
            i0 = max(int(np.searchsorted(g.s, s_prev - back, side="right")) - 1, 0)
            i1 = min(int(np.searchsorted(g.s, s_prev + ahead + 2.0 * moved, side="left")), last)
            i0 = min(i0, i1)
        e_out[k], s_out[k] = _project(g, px, py, i0, i1)
        s_prev = s_out[k]
    return e_out, s_out


@functools.lru_cache(maxsize=1)
def _samples_binary() -> str:
    return str(cargo.release_binary(
        "control", "path_samples",
        no_checkout="the geometric lateral error needs a pathfmu checkout (cargo builds control's path_samples example)",
        quiet_if_built=True))


def _resources(controller_fmu: Path, tmp: Path) -> Path:
    """PathController.fmu's ``resources/`` extracted into ``tmp``."""
    with zipfile.ZipFile(controller_fmu) as z:
        for name in z.namelist():
            if name.startswith("resources/") and not name.endswith("/"):
                z.extract(name, tmp)
    return tmp / "resources"


@functools.lru_cache(maxsize=16)
def _geometry_cached(path: str, road_id: str, lane_id: int, controller_fmu: str) -> PathGeometry:
    exe = _samples_binary()
    with tempfile.TemporaryDirectory(prefix="pathfmu-geom-") as tmp:
        args = [exe, path, "--road-id", road_id, "--lane-id", str(lane_id), "--ds", repr(SAMPLE_SPACING)]
        if controller_fmu:
            args += ["--resources", str(_resources(Path(controller_fmu), Path(tmp)))]
        proc = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if proc.returncode != 0:
        raise ToolError(proc.stderr.strip() or f"path_samples failed (exit {proc.returncode})")
    return PathGeometry.from_csv_text(proc.stdout)


def path_geometry(path: str, road_id: str = "", lane_id: int = 0, fmu_dir: Path | None = None,
                  controller_fmu: Path | None = None) -> PathGeometry:
    """The centre line PathController follows for the parameters ``path``, ``road_id``,
    ``lane_id`` (cached per value); :class:`~pathfmu.errors.ToolError` when it cannot be made.
    Relative files are looked up in the resources of ``controller_fmu`` (default
    PathController.fmu in ``fmu_dir``)."""
    from pathfmu import fmu as pf  # fmpy only when a geometry is made: metrics import this module

    fmu = Path(controller_fmu) if controller_fmu is not None else pf.fmu_path(pf.CONTROLLER_NAME, fmu_dir)
    return _geometry_cached(str(path), str(road_id), int(lane_id), str(fmu) if fmu.is_file() else "")


def path_key(controller_values: dict) -> tuple[str, str, int]:
    """(``path``, ``road_id``, ``lane_id``) of PathController parameter values (the FMU's
    defaults ``dlc``, ``""``, 0 for the ones not given): the arguments of :func:`path_geometry`."""
    return (str(controller_values.get("path", "dlc")), str(controller_values.get("road_id", "")),
            int(controller_values.get("lane_id", 0)))


def scenario_path_key(scenario, controller_info) -> tuple[str, str, int]:
    """:func:`path_key` of the values a scenario gives PathController (its ``[controller]``
    table over the FMU's declared start values ``controller_info``), before anything runs."""
    values = dict(controller_info.start_values(("parameter",)))
    values.update(scenario.controller_start_values())
    return path_key(values)


def run_geometry(controller_parameters: dict, fmu_dir: Path | None = None) -> PathGeometry:
    """:func:`path_geometry` of a run's PathController parameter values (as read back from the FMU)."""
    return path_geometry(*path_key(controller_parameters), fmu_dir)
