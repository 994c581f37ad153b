"""Independent conformance checks of the packaged FMUs (issue 6, item 8), by tools that share no
code with pathfmu (``fmpy validate`` is in test_validate.py):

- ``xmllint`` validates each ``modelDescription.xml`` against the FMI 2.0 XSD (the schema files
  that ship inside the fmpy package);
- ``fmutool -check`` (fmu-manipulation-toolbox) runs its generic (XSD) and semantic checks
  (causality/variability/initial combinations, start values, ModelStructure);
- ``fmucontainer`` (fmu-manipulation-toolbox) wires both FMUs into one container FMU, which fmpy
  validates and simulates; the sequential container must reproduce, bit for bit, a Gauss-Seidel
  loop driven directly through fmpy with the container's initialization order.

Each check also runs on a deliberately broken copy, so that a tool that silently accepts anything
would fail the test. fmu-manipulation-toolbox is not in requirements.txt yet: its tests skip
(with the reason) when it is not installed.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from pathfmu import fmu as pf

FMUS = (pf.PLANT_NAME, pf.CONTROLLER_NAME)
XSD = Path(fmpy.__file__).resolve().parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"
BIN = Path(sys.executable).parent
H = 0.01
CONTAINER_SECONDS = 3.0

LINKS = [("PathController", n, "VehiclePlant", n) for n in ("delta_cmd", "Fx_cmd")] + \
        [("VehiclePlant", n, "PathController", n) for n in ("X", "Y", "psi", "vx", "vy", "r")]
CONTAINER_OUTPUTS = [("VehiclePlant", n) for n in ("X", "Y", "psi", "vx", "vy", "r")] + \
                    [("PathController", n) for n in ("delta_cmd", "Fx_cmd", "e_y", "s")]


@pytest.fixture(scope="module", params=FMUS)
def fmu(request: pytest.FixtureRequest) -> Path:
    """Each packaged FMU in turn."""
    return request.getfixturevalue("plant_fmu" if request.param == pf.PLANT_NAME else "controller_fmu")


def _tool(name: str) -> str:
    """An executable: from the venv's bin directory (fmutool, fmucontainer) or the PATH."""
    local = BIN / name
    if local.is_file():
        return str(local)
    found = shutil.which(name)
    if found is None:
        if os.environ.get("CI") and name == "xmllint":
            pytest.fail("xmllint is missing on CI: scripts/setup.sh installs libxml2-utils")
        pytest.skip(f"{name} is not installed")
    return found


def _needs_toolbox() -> None:
    if importlib.util.find_spec("fmu_manipulation_toolbox") is None:
        pytest.skip("fmu-manipulation-toolbox is not installed (not in requirements.txt)")


def _model_description(fmu_path: Path) -> str:
    with zipfile.ZipFile(fmu_path) as z:
        return z.read("modelDescription.xml").decode("utf-8")


def _with_model_description(fmu_path: Path, xml: str, out: Path) -> Path:
    """A copy of the FMU with its modelDescription.xml replaced."""
    with zipfile.ZipFile(fmu_path) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = xml.encode("utf-8") if item.filename == "modelDescription.xml" else src.read(item)
            dst.writestr(item, data)
    return out


def _replace_once(text: str, old: str, new: str) -> str:
    assert old in text, f"mutation target {old!r} not found"
    return text.replace(old, new, 1)


# --- xmllint against the FMI 2.0 XSD -----------------------------------------------------------
def _xmllint(xml_file: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([_tool("xmllint"), "--noout", "--schema", str(XSD), str(xml_file)],
                          capture_output=True, text=True, timeout=120)


def test_fmi2_schema_ships_with_fmpy() -> None:
    assert XSD.is_file(), XSD
    for part in ("fmi2ScalarVariable.xsd", "fmi2Type.xsd", "fmi2Unit.xsd",
                 "fmi2VariableDependency.xsd", "fmi2AttributeGroups.xsd"):
        assert (XSD.parent / part).is_file(), part


def test_model_description_validates_against_the_fmi2_xsd(fmu: Path, tmp_path: Path) -> None:
    xml = tmp_path / "modelDescription.xml"
    xml.write_text(_model_description(fmu), encoding="utf-8")
    proc = _xmllint(xml)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"{xml} validates" in proc.stderr


def test_xmllint_rejects_a_broken_model_description(fmu: Path, tmp_path: Path) -> None:
    """Negative control: an enumeration value the XSD does not allow."""
    xml = tmp_path / "broken.xml"
    xml.write_text(_replace_once(_model_description(fmu), 'causality="output"', 'causality="outputs"'),
                   encoding="utf-8")
    proc = _xmllint(xml)
    assert proc.returncode != 0
    assert "fails to validate" in proc.stderr and "outputs" in proc.stderr


# --- fmutool -check ----------------------------------------------------------------------------
def _fmutool_check(fmu_path: Path) -> subprocess.CompletedProcess[str]:
    _needs_toolbox()
    return subprocess.run([_tool("fmutool"), "-input", str(fmu_path), "-check"],
                          capture_output=True, text=True, timeout=300, cwd=fmu_path.parent)


def test_fmutool_check_reports_no_error(fmu: Path, tmp_path: Path) -> None:
    copy = shutil.copy(fmu, tmp_path / fmu.name)  # fmutool runs in the file's directory
    proc = _fmutool_check(Path(copy))
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "This FMU seems to be compliant with FMI-2.0." in out
    assert "No semantic error against the FMI-2 standard." in out
    assert "ERROR" not in out and "WARNING" not in out, out


def test_fmutool_check_finds_a_semantic_error(plant_fmu: Path, tmp_path: Path) -> None:
    """Negative control: a fixed parameter with initial="calculated" passes the XSD but breaks
    FMI 2.0 section 2.2.7."""
    xml = _model_description(plant_fmu)
    at = xml.index('name="m" valueReference=')
    end = xml.index(">", at)
    head = xml[at:end]
    broken = xml[:at] + head.replace('initial="exact"', 'initial="calculated"') + xml[end:]
    assert broken != xml
    bad = _with_model_description(plant_fmu, broken, tmp_path / "VehiclePlant.fmu")
    proc = _fmutool_check(bad)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out
    assert "Variable 'm': initial='calculated' is not allowed" in out
    assert "semantic error(s) against the FMI-2 standard" in out


# --- fmucontainer: both FMUs in one container FMU, run by fmpy ---------------------------------
def _container(plant_fmu: Path, controller_fmu: Path, work: Path, name: str,
               sequential: bool) -> Path:
    """Build ``<name>.fmu`` from both FMUs with fmucontainer (step 0.01 s)."""
    _needs_toolbox()
    work.mkdir(parents=True, exist_ok=True)
    shutil.copy(plant_fmu, work / plant_fmu.name)
    shutil.copy(controller_fmu, work / controller_fmu.name)
    rows = ["rule;from_fmu;from_port;to_fmu;to_port",
            "FMU;PathController.fmu;;;", "FMU;VehiclePlant.fmu;;;"]
    rows += [f"LINK;{a}.fmu;{pa};{b}.fmu;{pb}" for a, pa, b, pb in LINKS]
    rows += [f"OUTPUT;{a}.fmu;{p};;{p}" for a, p in CONTAINER_OUTPUTS]
    (work / f"{name}.csv").write_text("\n".join(rows) + "\n")
    cmd = [_tool("fmucontainer"), "-container", f"{name}.csv:{H}", "-fmu-directory", str(work),
           "-no-auto-output"]
    if sequential:
        cmd.append("-sequential")
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=work)
    out = work / f"{name}.fmu"
    assert proc.returncode == 0 and out.is_file(), proc.stdout + proc.stderr
    return out


@pytest.fixture(scope="module")
def sequential_container(plant_fmu: Path, controller_fmu: Path,
                         tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Container FMU that steps the controller, then the plant (Gauss-Seidel)."""
    return _container(plant_fmu, controller_fmu, tmp_path_factory.mktemp("container"),
                      "loop_sequential", sequential=True)


def _simulate(container: Path) -> np.ndarray:
    names = [p for _, p in CONTAINER_OUTPUTS]
    return simulate_fmu(str(container), stop_time=CONTAINER_SECONDS, output_interval=H,
                        output=names)


def test_container_fmu_validates_in_fmpy(sequential_container: Path) -> None:
    assert validate_fmu(str(sequential_container)) == []
    md = fmpy.read_model_description(str(sequential_container))
    assert md.fmiVersion == "2.0" and md.coSimulation is not None
    names = {v.name for v in md.modelVariables if v.causality == "output"}
    assert {p for _, p in CONTAINER_OUTPUTS} <= names


def _reference_gauss_seidel(directory: Path, n: int) -> dict[str, np.ndarray]:
    """Gauss-Seidel loop through fmpy with the container's initialization order, recorded at
    t_0 ... t_n as the container reports: every output's current value at each point.

    Initialization (what fmucontainer does, and warns about): the controller first, with its
    inputs at their start values; then the plant, with the controller's initial outputs as its
    command inputs (they preset the actuator histories) and the road inputs at their start
    values. (pathfmu.cosim initialises the plant first, with zero commands, so it is not the
    same run.) Each step: the controller gets y(t_k) and steps, then the plant gets u_k and steps.
    """
    plant_info = pf.load_info(pf.require_fmu(pf.PLANT_NAME, directory))
    ctrl_info = pf.load_info(pf.require_fmu(pf.CONTROLLER_NAME, directory))
    y_names = [n for a, n, _, _ in LINKS if a == pf.PLANT_NAME]
    u_names = [n for a, n, _, _ in LINKS if a == pf.CONTROLLER_NAME]
    rec: dict[str, list[float]] = {p: [] for _, p in CONTAINER_OUTPUTS}

    with pf.Slave(plant_info) as plant, pf.Slave(ctrl_info) as ctrl:
        def record() -> None:
            for fmu_name, port in CONTAINER_OUTPUTS:
                rec[port].append((plant if fmu_name == pf.PLANT_NAME else ctrl).get([port])[port])

        ctrl.initialize({}, 0.0, None)
        road = {v: pf.parse_start(plant_info.variables[v]) for v in ("mu", "grade")}
        plant.initialize({}, 0.0, None, init_inputs={**ctrl.get(u_names), **road})
        record()
        for k in range(n):
            ctrl.set(plant.get(y_names))
            ctrl.do_step(k * H, H)
            plant.set(ctrl.get(u_names))
            plant.do_step(k * H, H)
            record()
    return {p: np.array(v) for p, v in rec.items()}


def test_sequential_container_reproduces_a_gauss_seidel_loop(sequential_container: Path) -> None:
    """fmpy runs the container for 3 s of the default scenario (double lane change, start values
    of both FMUs): every exposed output equals, bit for bit, a Gauss-Seidel loop driven directly
    through fmpy with the same initialization order (see _reference_gauss_seidel)."""
    result = _simulate(sequential_container)
    n = int(round(CONTAINER_SECONDS / H))
    assert len(result) == n + 1
    np.testing.assert_allclose(result["time"], np.arange(n + 1) * H, rtol=0, atol=1e-9)
    ref = _reference_gauss_seidel(sequential_container.parent, n)
    for _, port in CONTAINER_OUTPUTS:
        np.testing.assert_array_equal(result[port], ref[port], err_msg=port)
    assert np.all(np.isfinite(result["e_y"])) and np.max(np.abs(result["e_y"])) < 0.5
    assert result["X"][-1] > 50.0  # it drove: about 20-25 m/s for 3 s


def test_parallel_container_runs_and_follows_the_path(plant_fmu: Path, controller_fmu: Path,
                                                      tmp_path: Path) -> None:
    """The default (parallel, i.e. Jacobi) container also runs in fmpy and stays on the path; it
    is not bit-identical to pathfmu.cosim's Jacobi loop because fmucontainer initialises the
    controller before the plant's outputs reach it (it warns about the loop)."""
    container = _container(plant_fmu, controller_fmu, tmp_path, "loop_parallel", sequential=False)
    result = _simulate(container)
    assert len(result) == int(round(CONTAINER_SECONDS / H)) + 1
    for _, port in CONTAINER_OUTPUTS:
        assert np.all(np.isfinite(result[port])), port
    assert np.max(np.abs(result["e_y"])) < 0.5
    assert np.all(np.diff(result["X"]) > 0.0)
