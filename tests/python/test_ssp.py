"""The shipped SSPs (scenarios/ssp/dlc, scenarios/ssp/ramp) and two SSP masters: fmpy.ssp and libcosim.

Every test runs once per SSP (ids ``[dlc]``, ``[ramp]``) except the pinned zero start of the
unchanged ``simulate_ssp`` (DLC only: it cannot set the ramp's String ``path``); each SSP is
compared with the scenario file of the same name (``scripts/scenarios/<name>.toml``). Three
test names still say ``dlc``: they are kept so that existing selections keep working, and run
for both SSPs.

Both SSP masters are Jacobi-type (see ``pathfmu.ssp`` and docs/scenarios.md,
"Masters"), so they are compared with the scenario runner's ``coupling = "jacobi"`` mode:

* fmpy.ssp (its components and connections, outputs transferred once after initialization)
  makes the same FMI calls with the same arguments as the runner: trajectories must be equal to
  the last bit;
* libcosim passes step sizes h_k = t_{k+1} − t_k computed from integer nanoseconds, which differ
  from 0.01 in the last bits; the closed loop is stable, so this round-off stays at round-off
  level (measured: at most 1.6e-13 relative on the DLC, Fx_cmd; 2.4e-13 on the ramp, e_y). The
  tolerance is 1e-9 × (1 + max |x|) per signal: more than three orders of magnitude above the
  measured round-off, far below the one-step delay that separates Jacobi from Gauss–Seidel
  (max |ΔY| ≈ 8e-3 m in both, against a bound of 4.4e-9 m on the DLC, 1.5e-7 m on the ramp),
  so a master that coupled differently would fail.

Against the default Gauss–Seidel runner the Jacobi masters differ by one communication step of
delay; that difference must be non-zero (else the coupling order documented is wrong) and stay
within max |ΔY| ≤ 0.05 m (5 % of the 1 m corridor) and |ΔRMS e_y| ≤ 0.01 m.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

from pathfmu import fmu as pf
from pathfmu import ssp as ps
from pathfmu import ssp_libcosim as lc
from pathfmu.metrics import compute_metrics
from pathfmu.run import run_scenario
from pathfmu.scenario import resolve_scenario

COUPLED = ("X", "Y", "psi", "vx", "vy", "r", "delta_cmd", "Fx_cmd")
COMPARED = (*COUPLED, "e_y", "e_psi", "vx_ref", "s", "delta", "beta", "util_max", "ax")
LIBCOSIM_REL_TOL = 1e-9
GS_MAX_DY = 0.05  # m
GS_MAX_D_RMS_EY = 0.01  # m

SCENARIOS = ("dlc", "ramp")
"""The shipped SSPs: scenarios/ssp/<name>/SystemStructure.ssd encodes scripts/scenarios/<name>.toml."""

COVERS = {
    "dlc": ("X", 200.0, "the run covers the double lane change"),
    "ramp": ("s", 300.0, "the run covers the arc and the exit clothoid (which ends at s = 250.7 m)"),
}
"""Per SSP: (signal, lower bound of its last value, what that shows)."""


@pytest.fixture(scope="module", params=SCENARIOS)
def name(request: pytest.FixtureRequest) -> str:
    """The SSP under test (and the scenario file of the same name)."""
    return request.param


@pytest.fixture(scope="module")
def ssp(name: str, tmp_path_factory: pytest.TempPathFactory, plant_fmu: Path, controller_fmu: Path) -> Path:
    """target/ssp/<name>.ssp built from the FMUs under test (in a temporary directory)."""
    return ps.build_ssp(name, fmu_dir=plant_fmu.parent, out_dir=tmp_path_factory.mktemp("ssp"))


@pytest.fixture(scope="module")
def scenario(name: str):
    """scripts/scenarios/<name>.toml, the scenario the SSP encodes."""
    return resolve_scenario(name)


@pytest.fixture(scope="module")
def runner_jacobi(scenario, plant_fmu: Path) -> np.ndarray:
    """The scenario runner (fmpy FMU2Slave loop) in its Jacobi mode."""
    rec = run_scenario(scenario.with_overrides(coupling="jacobi"), fmu_dir=plant_fmu.parent)
    assert rec.result.error is None
    return rec.result.data


@pytest.fixture(scope="module")
def runner_gs(scenario, plant_fmu: Path) -> np.ndarray:
    """The scenario runner in its default Gauss–Seidel mode."""
    rec = run_scenario(scenario, fmu_dir=plant_fmu.parent)
    assert rec.result.error is None
    return rec.result.data


@pytest.fixture(scope="module")
def fmpy_ssp(ssp: Path) -> np.ndarray:
    """fmpy.ssp run of the SSP (outputs transferred after initialization)."""
    return ps.run_fmpy_ssp(ssp)


def _libcosim_or_skip() -> None:
    reason = lc.libcosim_available()
    if reason is not None:
        pytest.skip(f"libcosimpy is not usable here ({reason}); install it to run the libcosim master")


@pytest.fixture(scope="module")
def libcosim(ssp: Path) -> lc.LibcosimRun:
    """libcosim run of the SSP, reading back the bound parameters."""
    _libcosim_or_skip()
    report = [(ps.PLANT, n) for n in ("model", "m", "vx0", "tyre_lky", "mu", "grade")]
    report += [(ps.CONTROLLER, n) for n in ("controller", "path", "v_cruise", "mu_est", "m_nom", "Iz_nom")]
    return lc.run_libcosim(ssp, report_parameters=report)


# --- the system structure -------------------------------------------------------------------

def test_ssd_validates_against_the_ssp_schema(name: str) -> None:
    from lxml import etree
    from fmpy.ssp.ssd import validate_tree

    validate_tree(etree.parse(str(ps.ssd_path(name))).getroot(), "SystemStructureDescription.xsd")


def test_ssp_archive_loads_in_fmpy(ssp: Path) -> None:
    from fmpy.ssp.ssd import read_ssd

    with zipfile.ZipFile(ssp) as zf:
        assert sorted(zf.namelist()) == ["SystemStructure.ssd", "resources/PathController.fmu",
                                         "resources/VehiclePlant.fmu"]
    ssd = read_ssd(str(ssp), validate=True)
    assert [c.name for c in ssd.system.elements] == [ps.PLANT, ps.CONTROLLER]
    assert len(ssd.system.connections) == 8


def test_the_eight_connections(name: str) -> None:
    expected = {(ps.PLANT, n, ps.CONTROLLER, n) for n in ("X", "Y", "psi", "vx", "vy", "r")}
    expected |= {(ps.CONTROLLER, n, ps.PLANT, n) for n in ("delta_cmd", "Fx_cmd")}
    got = ps.connections(ps.ssd_path(name))
    assert len(got) == 8 and set(got) == expected


def test_connectors_match_the_fmus(name: str, plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    """Every connector names a variable of the same causality and type in its FMU."""
    ssd = ps.ssd_path(name)
    for comp, info in ((ps.PLANT, plant_info), (ps.CONTROLLER, controller_info)):
        for kind in ("input", "output"):
            for name in ps.connectors(ssd, comp, kind):
                var = info.variables.get(name)
                assert var is not None, f"{comp}.{name} is not a variable of {info.md.modelName}"
                assert var.causality == kind, f"{comp}.{name}: connector {kind}, variable {var.causality}"


def test_bindings_are_the_dlc_scenario(name: str, scenario, plant_info: pf.FmuInfo,
                                       controller_info: pf.FmuInfo) -> None:
    """The SSD's parameter values are those of scripts/scenarios/<name>.toml, and exist in the FMUs."""
    ssd = ps.ssd_path(name)
    got = {(b.component, b.name): b.value for b in ps.bindings(ssd)}
    plant = dict(scenario.plant)
    assert len(scenario.mu) == 1 and len(scenario.grade) == 1, "the SSP encodes a constant road"
    plant["mu"], plant["grade"] = scenario.mu[0][1], scenario.grade[0][1]
    ctrl = scenario.controller_start_values()
    # the controller's inputs start at the plant's initial state (see the SSD's comment)
    ctrl.update({"X": plant["X0"], "Y": plant["Y0"], "psi": plant["psi0"], "vx": plant["vx0"], "vy": 0.0, "r": 0.0})
    expected = {(ps.PLANT, k): v for k, v in plant.items()} | {(ps.CONTROLLER, k): v for k, v in ctrl.items()}
    assert got == expected
    for comp, var_name in got:
        info = plant_info if comp == ps.PLANT else controller_info
        var = info.variables.get(var_name)
        assert var is not None and var.causality in ("parameter", "input") and var.initial in (None, "exact", "approx"), \
            f"{comp}.{var_name} cannot be bound (SSP 1.0: FMI 2.0 variables with initial exact/approx)"
    exp = ps.experiment(ssd)
    assert exp.step == scenario.step and exp.start == 0.0
    assert exp.stop < scenario.duration


def test_stop_time_is_before_the_path_end(ssp: Path, scenario, runner_jacobi: np.ndarray,
                                          runner_gs: np.ndarray) -> None:
    """The runner stops where the controller reports the path's end; the SSP must stop no later.

    A fixed-time master that steps past that point gets fmi2Discard and fails.
    """
    exp = ps.experiment(ssp)
    for label, data in (("jacobi", runner_jacobi), ("gauss-seidel", runner_gs)):
        assert len(data) < scenario.n_steps, f"runner ({label}) did not reach the path's end before {scenario.duration} s"
        assert exp.n_steps <= len(data), \
            f"SSP stop time {exp.stop} s is after the path's end, reported at {len(data) * exp.step:.2f} s ({label})"


# --- fmpy.ssp -------------------------------------------------------------------------------

def _covers(name: str, data: np.ndarray) -> None:
    signal, bound, what = COVERS[name]
    assert data[signal][-1] > bound, f"{what}: {signal} = {data[signal][-1]:.1f} at the end, needs > {bound}"


def test_fmpy_ssp_dlc_stays_in_the_corridor(name: str, fmpy_ssp: np.ndarray, ssp: Path) -> None:
    exp = ps.experiment(ssp)
    assert len(fmpy_ssp) == exp.n_steps
    m = compute_metrics(fmpy_ssp, corridor=1.0)
    assert m.finite, "NaN or infinity in the fmpy.ssp run"
    assert m.max_ey <= 1.0, f"max |e_y| = {m.max_ey:.3f} m leaves the 1 m corridor"
    _covers(name, fmpy_ssp)


def test_fmpy_ssp_equals_runner_jacobi_bit_for_bit(fmpy_ssp: np.ndarray, runner_jacobi: np.ndarray) -> None:
    d = ps.compare(fmpy_ssp, runner_jacobi, COMPARED, h=0.01)
    assert d.rows == len(fmpy_ssp)
    bad = {k: v for k, v in d.max_abs.items() if v != 0.0}
    assert not bad, f"fmpy.ssp differs from the runner's Jacobi mode: {bad}"


def test_jacobi_vs_gauss_seidel_is_one_step_of_delay(fmpy_ssp: np.ndarray, runner_gs: np.ndarray) -> None:
    d = ps.compare(fmpy_ssp, runner_gs, ("Y",), h=0.01)
    assert d.max_abs["Y"] > 0.0, "a Jacobi master identical to Gauss-Seidel: the coupling order is not what is documented"
    assert d.max_abs["Y"] <= GS_MAX_DY, f"max |dY| = {d.max_abs['Y']:.4f} m vs Gauss-Seidel"
    assert d.rms_ey_diff <= GS_MAX_D_RMS_EY, f"RMS e_y {d.rms_ey_a:.4f} vs {d.rms_ey_b:.4f} m"


def _strings_simulate_ssp_cannot_apply(ssp: Path, controller_info: pf.FmuInfo) -> list[str]:
    """String bindings that differ from the FMU's start value (all of them are controller ones)."""
    out = []
    for b in ps.string_bindings(ssp):
        assert b.component == ps.CONTROLLER, f"{b.component}.{b.name}: unexpected String binding"
        if controller_info.variables[b.name].start != b.value:
            out.append(f"{b.component}.{b.name}")
    return out


@pytest.mark.parametrize("name", ["dlc"], indirect=True)
def test_plain_simulate_ssp_starts_connectors_at_zero(ssp: Path, fmpy_ssp: np.ndarray, scenario,
                                                      controller_info: pf.FmuInfo) -> None:
    """fmpy.ssp's own simulate_ssp gives the controller vx = 0 in the first step (documented).

    If this fails, fmpy.ssp's initialization changed: update docs/scenarios.md ("Masters") and
    pathfmu.ssp.run_fmpy_ssp. Only for the DLC: simulate_ssp cannot run the ramp at all (its
    ``path`` "ramp" is a String, see the next test).
    """
    assert not _strings_simulate_ssp_cannot_apply(ssp, controller_info)
    plain = ps.run_fmpy_ssp(ssp, initial_transfer=False)
    assert plain["vx_ref"][0] < 1.0, "speed reference after the first step, started from vx = 0"
    vx0 = scenario.plant["vx0"]
    assert fmpy_ssp["vx_ref"][0] > vx0 - 1.0, f"with outputs transferred, the reference starts at {vx0} m/s"


def test_plain_simulate_ssp_cannot_set_strings(ssp: Path, controller_info: pf.FmuInfo) -> None:
    """fmpy.ssp (0.3.32) sets no String variables; an SSP whose String bindings differ from the
    FMU's start values (the ramp's path) is refused for simulate_ssp instead of run on another path.

    If the first assertion fails, fmpy.ssp learned String variables: update docs/scenarios.md
    ("Masters") and pathfmu.ssp (fmpy_parameter_set, _instantiate_fmu2).
    """
    from types import SimpleNamespace

    from fmpy.ssp.simulation import set_value

    var = controller_info.variables["path"]
    with pytest.raises(Exception, match="Unsupported type: String"):
        set_value(SimpleNamespace(variables={"path": var}, fmu=None), "path", "ramp")
    unsettable = _strings_simulate_ssp_cannot_apply(ssp, controller_info)
    if unsettable:
        with pytest.raises(ps.SspError, match="cannot set String"):
            ps.fmpy_parameter_set(ssp)
    else:
        assert all(p.type != "String" for p in ps.fmpy_parameter_set(ssp).parameters)


# --- libcosim -------------------------------------------------------------------------------

def test_libcosim_applies_the_bindings(libcosim: lc.LibcosimRun, scenario) -> None:
    """libcosim only logs a warning for a binding it cannot apply: read the values back."""
    got = libcosim.parameters
    assert got["controller.path"] == scenario.controller_params["path"]
    for k in ("model", "m", "vx0", "tyre_lky"):
        assert got[f"plant.{k}"] == scenario.plant[k], f"plant.{k}"
    assert got["plant.mu"] == scenario.mu[0][1] and got["plant.grade"] == scenario.grade[0][1]
    for k in ("v_cruise", "mu_est", "m_nom", "Iz_nom"):
        assert got[f"controller.{k}"] == scenario.controller_params[k], f"controller.{k}"
    assert got["controller.controller"] == scenario.controller


def test_libcosim_dlc_stays_in_the_corridor(name: str, libcosim: lc.LibcosimRun, ssp: Path) -> None:
    assert libcosim.completed_steps == ps.experiment(ssp).n_steps
    m = compute_metrics(libcosim.data, corridor=1.0)
    assert m.finite, "NaN or infinity in the libcosim run"
    assert m.max_ey <= 1.0, f"max |e_y| = {m.max_ey:.3f} m leaves the 1 m corridor"
    _covers(name, libcosim.data)


def test_libcosim_matches_runner_jacobi(libcosim: lc.LibcosimRun, runner_jacobi: np.ndarray) -> None:
    data = libcosim.data
    d = ps.compare(data, runner_jacobi, COMPARED, h=0.01)
    assert d.rows == len(data)
    for name, diff in d.max_abs.items():
        bound = LIBCOSIM_REL_TOL * (1.0 + float(np.max(np.abs(data[name]))))
        assert diff <= bound, f"{name}: max |libcosim - runner jacobi| = {diff:.3e} > {bound:.3e}"


def test_libcosim_vs_gauss_seidel_is_one_step_of_delay(libcosim: lc.LibcosimRun, runner_gs: np.ndarray) -> None:
    d = ps.compare(libcosim.data, runner_gs, ("Y",), h=0.01)
    assert d.max_abs["Y"] > 0.0
    assert d.max_abs["Y"] <= GS_MAX_DY, f"max |dY| = {d.max_abs['Y']:.4f} m vs Gauss-Seidel"
    assert d.rms_ey_diff <= GS_MAX_D_RMS_EY
