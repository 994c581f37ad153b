"""Report generation from recorded runs (synthetic trajectories, no FMU needed)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from fmpy.util import write_csv

from pathfmu import report
from pathfmu.metrics import compute_metrics
from pathfmu.scenario import resolve_scenario

COLS = ("X", "Y", "psi", "vx", "vy", "r", "ax", "ay", "delta", "beta", "util_max", "delta_cmd",
        "Fx_cmd", "e_y", "e_psi", "s", "kappa", "vx_ref", "delta_ffw", "delta_fb", "m_hat", "w5_hat")


def _synthetic(scale: float, n: int = 300) -> np.ndarray:
    """A straight-path run with errors proportional to ``scale``."""
    d = np.zeros(n, dtype=[("time", np.float64)] + [(c, np.float64) for c in COLS])
    t = np.arange(n) * 0.01
    d["time"] = t
    d["vx"] = 25.0 + 0.1 * scale * np.sin(t)
    d["vx_ref"] = 25.0
    d["X"] = 25.0 * t
    d["e_y"] = 0.2 * scale * np.sin(2 * t)
    d["Y"] = d["e_y"]
    d["e_psi"] = 0.01 * scale * np.cos(2 * t)
    d["psi"] = d["e_psi"]
    d["s"] = 50.0 + d["X"]
    d["m_hat"] = 1200.0
    return d


def _write_run(results: Path, name: str, controller: int, data: np.ndarray) -> None:
    sc = resolve_scenario(name).with_overrides(controller=controller)
    summary = {"scenario": sc.to_dict(), "metrics": compute_metrics(data).to_dict(), "error": None,
               "fmus": {"plant": {"guid": "{p}"}, "controller": {"guid": "{c}"}},
               "plant_parameters": {"m": 1410.0, "Iz": 1964.0, "lf": 1.06, "lr": 1.85, "model": 2,
                                    "steer_delay": 0.05},
               "controller_parameters": {"m_nom": 1200.0, "Iz_nom": 1081.0, "lf": 1.06, "lr": 1.85,
                                         "Cf0": 160000.0, "Cr0": 103500.0, "C_unc": 0.3,
                                         "m_min": 1200.0, "m_max": 1600.0, "gamma_factor": 1.3,
                                         "path": name},
               "controller_log": []}
    write_csv(str(results / f"{name}_ctrl{controller}.csv"), data)
    (results / f"{name}_ctrl{controller}.json").write_text(json.dumps(summary))


def test_reference_path_points_undo_the_offset() -> None:
    d = np.zeros(3, dtype=[(c, np.float64) for c in ("X", "Y", "psi", "e_y", "e_psi")])
    # vehicle 1 m left of a path heading +x; then 1 m left of a path heading +y (at x = 5)
    d["X"], d["Y"], d["psi"], d["e_y"], d["e_psi"] = [0, 4, 4], [1, 3, 3], [0, math.pi / 2, 0.6], [1, 1, 1], [0, 0, 0.6 - math.pi / 2]
    x, y = report.reference_path_points(d)
    np.testing.assert_allclose(x, [0, 5, 5], atol=1e-12)
    np.testing.assert_allclose(y, [0, 3, 3], atol=1e-12)


def test_report_tables_ratios_and_figures(tmp_path: Path) -> None:
    _write_run(tmp_path, "dlc", 1, _synthetic(0.5))
    _write_run(tmp_path, "dlc", 2, _synthetic(1.0))
    path = report.build_report(tmp_path, measure_stiffness=False)
    text = path.read_text()
    assert "44.32 %" in text and "65.74 %" in text and "47.59 %" in text
    # errors scale by 0.5 exactly, so every measured ratio is 50 %
    assert text.count("| pathfmu (measured) | 50 % | 50 % | 50 % |") == 1
    for stem in ("curvature", "tracking", "dynamics", "inputs", "trajectory"):
        png = tmp_path / "figures" / f"dlc_{stem}.png"
        assert png.is_file() and png.stat().st_size > 5000
        assert f"figures/dlc_{stem}.png" in text
    assert "`gamma_factor`" in text
    assert "+17.5 %" in text  # plant mass 1410 vs 1200 nominal


def test_report_without_runs_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        report.build_report(tmp_path, measure_stiffness=False)


def test_ratio_pct() -> None:
    assert report.ratio_pct(1.0, 4.0) == 25.0
    assert report.ratio_pct(1.0, 0.0) is None


def test_scheduled_gain_hits_the_vertices() -> None:
    cp = {"vx_min": 5.0, "vx_max": 30.0, "gamma_star": 1.0}
    for i in range(1, 5):
        for j, x in enumerate(("ey", "epsi", "vy", "r")):
            cp[f"K{i}_{x}"] = 10.0 * i + j
    K = report.scheduled_gain(cp, np.array([5.0, 30.0, 12.0]))
    np.testing.assert_allclose(K[0], [10, 11, 12, 13])  # (vx_min, 1/vx_min) -> K1
    np.testing.assert_allclose(K[1], [40, 41, 42, 43])  # (vx_max, 1/vx_max) -> K4
    # in between: a convex combination (weights sum to one)
    assert 10 < K[2][0] < 40
    cp["gamma_star"] = 0.0
    assert report.scheduled_gain(cp, np.array([10.0])) is None
