"""The coupling loop's order, timing and error handling, with plain-Python stand-ins.

The stand-ins implement only the coupling contract (plant: X, Y, psi, vx, vy, r; controller:
delta_cmd, Fx_cmd): a point-mass plant vx' = Fx/m and a proportional speed controller whose
command is a known function of the measurement it saw, so the tests can tell which
measurement produced which command.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np
import pytest

from pathfmu import cosim
from pathfmu.scenario import Scenario

PLANT_OUT = ("X", "Y", "psi", "vx", "vy", "r")
CTRL_OUT = ("delta_cmd", "Fx_cmd", "seen_vx")


class PointMassPlant:
    """x' = vx, vx' = Fx/m (explicit Euler per step); records the inputs of every step."""

    def __init__(self, m: float = 1000.0, vx0: float = 10.0, blow_up_at: int | None = None) -> None:
        self.m, self.vx, self.x = m, vx0, 0.0
        self.inputs: dict[str, float] = {}
        self.steps: list[tuple[float, float, dict[str, float]]] = []
        self.blow_up_at = blow_up_at

    def enter_initialization(self, start_values: Mapping[str, Any], start_time: float,
                             stop_time: float | None) -> None:
        self.vx = float(start_values.get("vx0", self.vx))

    def exit_initialization(self) -> None:
        pass

    def set(self, values: Mapping[str, Any]) -> None:
        self.inputs.update({k: float(v) for k, v in values.items()})

    def get_reals(self, names: Sequence[str]) -> list[float]:
        state = {"X": self.x, "Y": 0.0, "psi": 0.0, "vx": self.vx, "vy": 0.0, "r": 0.0}
        return [state[n] for n in names]

    def do_step(self, t: float, h: float) -> None:
        if self.blow_up_at is not None and len(self.steps) == self.blow_up_at:
            self.vx = math.nan
        self.steps.append((t, h, dict(self.inputs)))
        self.x += h * self.vx
        self.vx += h * self.inputs["Fx_cmd"] / self.m


class SpeedController:
    """Fx = k (v_ref − vx_seen), computed in do_step from the inputs held at that time."""

    def __init__(self, v_ref: float = 12.0, k: float = 500.0, fail_at: int | None = None) -> None:
        self.v_ref, self.k = v_ref, k
        self.inputs: dict[str, float] = {}
        self.out = {"delta_cmd": 0.0, "Fx_cmd": 0.0, "seen_vx": math.nan}
        self.n = 0
        self.fail_at = fail_at

    def enter_initialization(self, start_values: Mapping[str, Any], start_time: float,
                             stop_time: float | None) -> None:
        self.v_ref = float(start_values.get("v_cruise", self.v_ref))

    def exit_initialization(self) -> None:
        self._update()

    def _update(self) -> None:
        vx = self.inputs["vx"]
        self.out = {"delta_cmd": 0.001 * vx, "Fx_cmd": self.k * (self.v_ref - vx), "seen_vx": vx}

    def set(self, values: Mapping[str, Any]) -> None:
        self.inputs.update({k: float(v) for k, v in values.items()})

    def get_reals(self, names: Sequence[str]) -> list[float]:
        return [self.out[n] for n in names]

    def do_step(self, t: float, h: float) -> None:
        if self.fail_at is not None and self.n == self.fail_at:
            raise RuntimeError("stand-in failure")
        self.n += 1
        self._update()


def _scenario(coupling: str = "gauss-seidel", duration: float = 1.0, step: float = 0.01) -> Scenario:
    return Scenario(name="standin", duration=duration, step=step, coupling=coupling,
                    mu=((0.0, 0.8), (0.5, 0.3)))


def _run(coupling: str, **kw: Any) -> tuple[cosim.CoSimResult, PointMassPlant, SpeedController]:
    plant, ctrl = PointMassPlant(**kw.pop("plant_kw", {})), SpeedController(**kw.pop("ctrl_kw", {}))
    res = cosim.run_coupled(plant, ctrl, _scenario(coupling, **kw), PLANT_OUT, CTRL_OUT,
                            plant_start={"vx0": 10.0}, controller_start={"v_cruise": 12.0})
    return res, plant, ctrl


def test_time_grid_is_t0_plus_k_h_and_n_rows() -> None:
    res, plant, _ = _run("gauss-seidel", duration=0.7, step=0.1)
    assert len(res.data) == 7 and res.completed_steps == 7 and not res.stopped
    np.testing.assert_array_equal(res.data["time"], np.arange(7) * 0.1)
    assert [s[0] for s in plant.steps] == [k * 0.1 for k in range(7)]
    assert all(s[1] == 0.1 for s in plant.steps)


def test_gauss_seidel_command_uses_measurement_at_same_time() -> None:
    res, plant, _ = _run("gauss-seidel")
    d = res.data
    np.testing.assert_allclose(d["seen_vx"], d["vx"], rtol=0, atol=0)
    np.testing.assert_allclose(d["Fx_cmd"], 500.0 * (12.0 - d["vx"]))
    # the plant stepped from t_k with exactly the recorded command of row k
    applied = np.array([s[2]["Fx_cmd"] for s in plant.steps])
    np.testing.assert_array_equal(applied, d["Fx_cmd"])


def test_jacobi_command_lags_one_step() -> None:
    res, plant, _ = _run("jacobi")
    d = res.data
    # row k's command was computed from the measurement of row k-1 (row 0: from y(t0) at init)
    np.testing.assert_array_equal(d["seen_vx"][1:], d["vx"][:-1])
    assert d["seen_vx"][0] == d["vx"][0]
    applied = np.array([s[2]["Fx_cmd"] for s in plant.steps])
    np.testing.assert_array_equal(applied, d["Fx_cmd"])


def test_gauss_seidel_matches_discrete_closed_loop() -> None:
    # e_{k+1} = (1 - h k/m) e_k with e_0 = 2 m/s, h k/m = 0.005; row k holds e_k
    res, _, _ = _run("gauss-seidel", duration=10.0)
    k = np.arange(len(res.data))
    np.testing.assert_allclose(12.0 - res.data["vx"], 2.0 * 0.995**k, rtol=1e-9)


def test_jacobi_converges_to_reference_speed() -> None:
    res, _, _ = _run("jacobi", duration=10.0)
    err = 12.0 - res.data["vx"]
    assert abs(err[-1]) < 0.01 * 2.0
    assert np.all(np.diff(err) <= 1e-12)  # this slow loop stays monotone despite the delay


def test_road_schedule_reaches_plant_inputs() -> None:
    _, plant, _ = _run("gauss-seidel")
    mus = [s[2]["mu"] for s in plant.steps]
    times = [s[0] for s in plant.steps]
    assert all(m == 0.8 for m, t in zip(mus, times) if t < 0.5 - 1e-9)
    assert all(m == 0.3 for m, t in zip(mus, times) if t >= 0.5 - 1e-9)


def test_failure_raises_with_step_and_time() -> None:
    with pytest.raises(cosim.CoSimError, match=r"step 3 \(t = 0\.0300 s\)"):
        _run("gauss-seidel", ctrl_kw={"fail_at": 3})


def test_failure_keeps_rows_when_not_stopping() -> None:
    plant, ctrl = PointMassPlant(), SpeedController(fail_at=5)
    res = cosim.run_coupled(plant, ctrl, _scenario(), PLANT_OUT, CTRL_OUT, {}, {}, stop_on_error=False)
    assert res.error is not None and "step 5" in res.error
    assert res.completed_steps == 5 and len(res.data) == 5
    assert np.all(np.isfinite(res.data["vx"]))


def test_non_finite_plant_output_is_an_error() -> None:
    with pytest.raises(cosim.CoSimError, match="non-finite"):
        _run("gauss-seidel", plant_kw={"blow_up_at": 4})


def test_missing_coupled_output_is_rejected() -> None:
    with pytest.raises(ValueError, match="Fx_cmd"):
        cosim.run_coupled(PointMassPlant(), SpeedController(), _scenario(), PLANT_OUT,
                          ("delta_cmd",), {}, {})


def test_progress_callback_reaches_n() -> None:
    seen: list[tuple[int, int]] = []
    cosim.run_coupled(PointMassPlant(), SpeedController(), _scenario(duration=0.1), PLANT_OUT,
                      CTRL_OUT, {}, {}, progress=lambda k, n: seen.append((k, n)))
    assert seen[-1] == (10, 10) and len(seen) == 10


def test_stop_predicate_ends_the_run_normally() -> None:
    plant, ctrl = PointMassPlant(), SpeedController()
    res = cosim.run_coupled(plant, ctrl, _scenario(), PLANT_OUT, CTRL_OUT, {}, {},
                            stop=lambda: plant.x >= 1.0)
    assert res.error is None and res.stopped
    # x reaches 1 m after the step that started at the last recorded row
    assert plant.x >= 1.0 and res.data["X"][-1] < 1.0
    assert res.completed_steps == len(res.data) == len(plant.steps)
