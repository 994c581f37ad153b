"""pathfmu's SSP: build the archive and run it with two SSP masters (fmpy.ssp, libcosim).

The system structure lives in ``scenarios/ssp/<name>/SystemStructure.ssd`` (reviewed, in git);
:func:`build_ssp` zips it with the packaged FMUs into ``target/ssp/<name>.ssp`` (a build
product, like the FMUs). The two runners (:func:`run_fmpy_ssp` here, and
:func:`pathfmu.ssp_libcosim.run_libcosim`) return trajectories in the convention of the scenario
runner (:mod:`pathfmu.cosim`) so that they can be compared row by row with it:

    row j has time t_j = t0 + j·h, the plant outputs y(t_j) and the controller outputs that
    drive the plant on [t_j, t_j + h).

Both SSP masters are Jacobi-type: every communication step, all components step from t_k with
the inputs they received after the previous step, then the outputs are transferred. The
controller output that drives the plant on [t_k, t_k + h) was therefore computed from
y(t_{k-1}), as in the runner's ``coupling = "jacobi"``. They differ in initialization and time:

* **libcosim** (``fixed_step_algorithm``) applies the parameter bindings before
  fmi2EnterInitializationMode, iterates output → input transfers inside initialization mode,
  leaves initialization and transfers once more: the controller leaves initialization having
  seen y(t0) and the plant's first step uses the controller's post-initialization outputs, as in
  the runner. Time is integer nanoseconds; fmi2DoStep gets t_k = k·10⁷ ns / 10⁹ and
  h_k = t_{k+1} − t_k (a difference of doubles, not exactly 0.01), hence round-off differences.
* **fmpy.ssp** ``simulate_ssp`` (0.3.32) applies the parameter set passed to it between
  fmi2SetupExperiment and fmi2EnterInitializationMode, transfers nothing during or after
  initialization and starts every connector at 0.0: in the first step the controller sees
  X = Y = psi = vx = vy = r = 0 and the plant gets zero commands. For this closed loop that is
  fatal (the controller's speed reference starts from the first measured speed, 0 m/s, and the
  car brakes out of the manoeuvre), so :func:`run_fmpy_ssp` by default runs fmpy.ssp's own
  pieces with one transfer of the outputs after initialization (see there); the unchanged
  ``simulate_ssp`` stays available (``initial_transfer=False``) to show the effect. It sets no
  String variables (its ``set_value`` raises for them): :func:`fmpy_parameter_set` turns the
  SSD's other bindings into its parameter set; for ``simulate_ssp`` it checks that the String
  bindings it has to leave out equal the FMU's start values (true for the DLC's ``path`` "dlc",
  not for the ramp's "ramp": the unchanged ``simulate_ssp`` cannot run the ramp), and
  :func:`run_fmpy_ssp`'s loop sets them with fmi2SetString where fmpy.ssp sets the others.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from lxml import etree

from pathfmu import fmu as pf
from pathfmu import paths

SSP_SOURCE_DIR = paths.ssp_source_dir()
"""Directory of the reviewed system structures: ``<name>/SystemStructure.ssd``."""

SSP_OUT_DIR = paths.ssp_out_dir()
"""Where :func:`build_ssp` writes ``<name>.ssp`` by default."""

SSD_NAME = "SystemStructure.ssd"

NS = {
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

PLANT = "plant"
CONTROLLER = "controller"
"""Component names in pathfmu's SSDs."""


class SspError(RuntimeError):
    """The SSP cannot be built or run; the message says what and which value was seen."""


# --- the system structure -------------------------------------------------------------------

@dataclass(frozen=True)
class Binding:
    """One parameter binding value: component, variable name, SSV type and value."""

    component: str
    name: str
    type: str
    value: Any


@dataclass(frozen=True)
class Experiment:
    """The SSD's DefaultExperiment (start, stop) and the OSP fixed step size."""

    start: float
    stop: float
    step: float

    @property
    def n_steps(self) -> int:
        """Communication steps from start to stop: round((stop - start) / step)."""
        return int(round((self.stop - self.start) / self.step))


def ssd_path(name: str = "dlc") -> Path:
    """The reviewed ``SystemStructure.ssd`` of the SSP ``name``."""
    return SSP_SOURCE_DIR / name / SSD_NAME


def _ssd_root(source: Path) -> etree._Element:
    """The SSD's root element, from an ``.ssd`` file or from the ``.ssp`` archive."""
    source = Path(source)
    if source.suffix == ".ssp":
        with zipfile.ZipFile(source) as zf:
            return etree.fromstring(zf.read(SSD_NAME))
    return etree.parse(str(source)).getroot()


def _convert(kind: str, text: str) -> Any:
    if kind == "Real":
        return float(text)
    if kind == "Integer":
        return int(text)
    if kind == "Boolean":
        if text not in ("true", "false", "1", "0"):
            raise SspError(f"Boolean parameter value must be true/false/1/0, got {text!r}")
        return text in ("true", "1")
    return text


def bindings(source: Path) -> list[Binding]:
    """Every inline parameter binding of the SSD (``.ssd`` or ``.ssp``), in document order."""
    out = []
    root = _ssd_root(source)
    for comp in root.iterfind(".//ssd:Component", NS):
        for par in comp.iterfind("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                                 "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", NS):
            (typed,) = list(par)
            kind = etree.QName(typed).localname
            out.append(Binding(comp.get("name"), par.get("name"), kind, _convert(kind, typed.get("value"))))
    return out


def component_sources(source: Path) -> dict[str, str]:
    """Component name → ``source`` attribute (path of the FMU inside the SSP)."""
    return {c.get("name"): c.get("source") for c in _ssd_root(source).iterfind(".//ssd:Component", NS)}


def connections(source: Path) -> list[tuple[str, str, str, str]]:
    """(startElement, startConnector, endElement, endConnector) of every connection."""
    return [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
            for c in _ssd_root(source).iterfind("ssd:System/ssd:Connections/ssd:Connection", NS)]


def connectors(source: Path, component: str, kind: str | None = None) -> list[str]:
    """Connector names of one component (of one kind if given), in document order."""
    root = _ssd_root(source)
    comp = root.find(f".//ssd:Component[@name='{component}']", NS)
    if comp is None:
        raise SspError(f"no component {component!r} in the SSD")
    return [c.get("name") for c in comp.iterfind("ssd:Connectors/ssd:Connector", NS)
            if kind is None or c.get("kind") == kind]


def experiment(source: Path) -> Experiment:
    """DefaultExperiment start/stop and the ``osp:FixedStepAlgorithm`` baseStepSize."""
    root = _ssd_root(source)
    de = root.find("ssd:DefaultExperiment", NS)
    algo = root.find("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
    if de is None or de.get("stopTime") is None or algo is None:
        raise SspError("the SSD needs a DefaultExperiment with stopTime and an osp:FixedStepAlgorithm baseStepSize")
    return Experiment(float(de.get("startTime", "0")), float(de.get("stopTime")), float(algo.get("baseStepSize")))


# --- building the archive -------------------------------------------------------------------

def build_ssp(name: str = "dlc", fmu_dir: Path | None = None, out_dir: Path | None = None) -> Path:
    """Zip ``scenarios/ssp/<name>/SystemStructure.ssd`` and the FMUs it names into ``<out_dir>/<name>.ssp``.

    Each component source ``resources/<id>.fmu`` is taken from ``fmu_dir`` (default
    :func:`pathfmu.fmu.fmu_dir`). Returns the path of the archive.
    """
    ssd = ssd_path(name)
    if not ssd.is_file():
        raise SspError(f"{ssd} does not exist")
    out = (out_dir or SSP_OUT_DIR) / f"{name}.ssp"
    out.parent.mkdir(parents=True, exist_ok=True)
    files = {}
    for comp, src in component_sources(ssd).items():
        if not (src.startswith("resources/") and src.endswith(".fmu")):
            raise SspError(f"component {comp!r}: source must be resources/<id>.fmu, got {src!r}")
        files[src] = pf.require_fmu(Path(src).stem, fmu_dir)
    tmp = out.with_suffix(".ssp.tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.write(ssd, SSD_NAME)
        for arc, path in files.items():
            zf.write(path, arc)
    tmp.replace(out)
    return out


# --- fmpy.ssp -------------------------------------------------------------------------------

def string_bindings(source: Path) -> list[Binding]:
    """The SSD's String bindings: the ones fmpy.ssp (0.3.32) cannot set."""
    return [b for b in bindings(source) if b.type == "String"]


def fmpy_parameter_set(ssp: Path, check_strings: bool = True) -> Any:
    """The SSD's bindings as the ``fmpy.ssp.ssd.ParameterSet`` that ``simulate_ssp`` applies.

    fmpy.ssp names parameters ``<component>.<variable>`` and can set Real, Integer and Boolean
    variables only, so String bindings are left out. With ``check_strings`` (for
    ``simulate_ssp``, which has no other way to set them) each must equal the FMU's declared
    start value (then leaving it out changes nothing), otherwise :class:`SspError`; without it
    the caller sets them itself (:func:`run_fmpy_ssp`'s loop).
    """
    from fmpy import read_model_description
    from fmpy.ssp.ssd import Parameter, ParameterSet

    starts: dict[str, dict[str, Any]] = {}
    if check_strings:
        with tempfile.TemporaryDirectory() as tmp, zipfile.ZipFile(ssp) as zf:
            for comp, src in component_sources(ssp).items():
                fmu = Path(zf.extract(src, tmp))
                starts[comp] = {v.name: v.start for v in read_model_description(str(fmu)).modelVariables}
    pset = ParameterSet(name="bindings")
    for b in bindings(ssp):
        if b.type == "String":
            if not check_strings:
                continue
            declared = starts[b.component].get(b.name)
            if declared != b.value:
                raise SspError(f"fmpy.ssp cannot set String {b.component}.{b.name} = {b.value!r} "
                               f"(the FMU's start value is {declared!r})")
            continue
        value = {"Boolean": 1.0 if b.value else 0.0}.get(b.type, b.value)
        pset.parameters.append(Parameter(name=f"{b.component}.{b.name}", type=b.type, value=value))
    return pset


def relabel(rows: Mapping[str, np.ndarray], t0: float, h: float) -> np.ndarray:
    """A structured array with ``time`` = t0 + (k+1)·h first, then the given columns."""
    n = len(next(iter(rows.values())))
    cols = [("time", np.float64)] + [(name, np.float64) for name in rows]
    data = np.zeros(n, dtype=cols)
    data["time"] = t0 + (np.arange(n) + 1) * h
    for name, values in rows.items():
        data[name] = np.asarray(values, dtype=np.float64)
    return data


def output_columns(ssp: Path) -> list[tuple[str, str]]:
    """(component, connector) of every output connector: the recorded variables."""
    return [(comp, c) for comp in (PLANT, CONTROLLER) for c in connectors(ssp, comp, "output")]


def column_name(comp: str, name: str, plant_outputs: Sequence[str]) -> str:
    """Column names as in the runner's CSV (a controller output shadowing a plant one gets ``ctrl.``)."""
    return f"ctrl.{name}" if comp == CONTROLLER and name in plant_outputs else name


def run_fmpy_ssp(ssp: Path, stop_time: float | None = None, initial_transfer: bool = True,
                 progress: Callable[[int, int], None] | None = None) -> np.ndarray:
    """Run the SSP with fmpy.ssp; rows in the runner's convention (see the module docstring).

    ``initial_transfer=False`` calls ``fmpy.ssp.simulation.simulate_ssp`` unchanged: every
    connector starts at 0.0, so the first step runs the controller on X = ... = r = 0 and the
    plant on zero commands. ``initial_transfer=True`` (default) runs the same fmpy.ssp pieces —
    ``read_ssd``, ``get_connections``, ``instantiate_fmu``'s steps with its ``set_parameters``
    (parameter set applied before fmi2EnterInitializationMode), ``do_step``, ``free_fmu`` — in
    a loop that differs from ``simulate_ssp`` in three points only: after initialization every
    output connector takes its component's output and the connections are applied once (what
    libcosim and the runner do); t_k = t0 + k·h is computed, not accumulated; and the String
    bindings (``path``) are set with fmi2SetString right after ``set_parameters``
    (:func:`_instantiate_fmu2`, ``instantiate_fmu``'s FMI 2.0 branch plus that call). Both are
    Jacobi: every component steps from t_k with the connector values of the previous transfer.

    fmpy.ssp's row k holds the connector values *after* the step t_k → t_k + h, i.e. y(t_{k+1})
    and the controller outputs that drive the plant on [t_{k+1}, t_{k+2}): it is labelled
    t0 + (k+1)·h here. Stop time and step come from the SSD (:func:`experiment`). ``progress(k, n)``
    is called after each step of the loop (``initial_transfer`` only; ``simulate_ssp`` has none).
    """
    exp = experiment(ssp)
    stop = exp.stop if stop_time is None else stop_time
    n = int(round((stop - exp.start) / exp.step))
    plant_out = connectors(ssp, PLANT, "output")
    if initial_transfer:
        strings: dict[str, dict[str, str]] = {}
        for b in string_bindings(ssp):
            strings.setdefault(b.component, {})[b.name] = b.value
        raw = _fmpy_ssp_loop(ssp, exp.start, exp.step, n, fmpy_parameter_set(ssp, check_strings=False), strings,
                             progress)
    else:
        from fmpy.ssp.simulation import simulate_ssp

        pset = fmpy_parameter_set(ssp)
        # simulate_ssp accumulates time and loops while time < stop: stopping half a step early
        # makes it take exactly n steps.
        raw = simulate_ssp(str(ssp), start_time=exp.start, stop_time=exp.start + (n - 0.5) * exp.step,
                           step_size=exp.step, parameter_set=pset)
    rows = {column_name(comp, c, plant_out): raw[f"{comp}.{c}"] for comp, c in output_columns(ssp)}
    return relabel(rows, exp.start, exp.step)


def _instantiate_fmu2(component: Any, ssp_unzipdir: str, start_time: float, parameter_set: Any,
                      strings: Mapping[str, str]) -> None:
    """``fmpy.ssp.simulation.instantiate_fmu`` (0.3.32) for an FMI 2.0 FMU, plus String values.

    The same calls in the same order — extract, read the model description, instantiate,
    fmi2SetupExperiment(start), fmpy.ssp's ``set_parameters`` — then fmi2SetString for
    ``strings`` (variable name → value; fmpy.ssp's ``set_value`` raises for String), then
    fmi2EnterInitializationMode / fmi2ExitInitializationMode.
    """
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.ssp.simulation import set_parameters

    fmu_filename = os.path.join(ssp_unzipdir, component.source)
    component.unzipdir = extract(fmu_filename)
    md = read_model_description(fmu_filename, validate=False)
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        raise SspError(f"{component.source}: an FMI 2.0 co-simulation FMU is needed, "
                       f"got FMI {md.fmiVersion}, co-simulation {md.coSimulation is not None}")
    component.variables = {v.name: v for v in md.modelVariables}
    component.fmu = FMU2Slave(guid=md.guid, unzipDirectory=component.unzipdir,
                              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=component.name)
    component.fmu.instantiate()
    component.fmu.setupExperiment(startTime=start_time)
    set_parameters(component, parameter_set)
    if strings:
        component.fmu.setString([component.variables[k].valueReference for k in strings], list(strings.values()))
    component.fmu.enterInitializationMode()
    component.fmu.exitInitializationMode()


def _fmpy_ssp_loop(ssp: Path, t0: float, h: float, n: int, pset: Any,
                   strings: Mapping[str, Mapping[str, str]],
                   progress: Callable[[int, int], None] | None = None) -> dict[str, np.ndarray]:
    """fmpy.ssp's components and connections, with outputs transferred after initialization.

    ``strings``: component → {variable: value}, the String bindings set at instantiation.
    """
    from fmpy import extract
    from fmpy.ssp.simulation import add_path, do_step, free_fmu, get_value
    from fmpy.ssp.ssd import find_components, find_connectors, get_connections, read_ssd

    ssd = read_ssd(str(ssp))
    add_path(ssd.system)
    components = find_components(ssd.system)
    all_connectors = find_connectors(ssd.system)
    links = get_connections(ssd.system)  # a flat system: no connector chains through sub-systems
    unzipdir = extract(str(ssp))
    try:
        for connector in all_connectors:
            connector.value = 0.0
        for comp in components:
            _instantiate_fmu2(comp, unzipdir, t0, pset, strings.get(comp.name, {}))
        for comp in components:
            for connector in comp.connectors:
                if connector.kind == "output":
                    connector.value = get_value(comp, connector.name)
        for start, end in links:
            end.value = start.value
        rows = np.zeros((n, len(all_connectors)))
        try:
            for k in range(n):
                t = t0 + k * h
                for comp in components:
                    do_step(comp, t, h)
                for start, end in links:
                    end.value = start.value
                rows[k] = [float(c.value) for c in all_connectors]
                if progress is not None:
                    progress(k + 1, n)
        finally:
            for comp in components:
                free_fmu(comp)
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    return {c.path: rows[:, j] for j, c in enumerate(all_connectors)}


# --- comparing masters ----------------------------------------------------------------------

@dataclass(frozen=True)
class Difference:
    """Differences of one run from a reference run over the rows both have (same t_k)."""

    rows: int
    max_abs: dict[str, float]
    rms_ey_a: float
    rms_ey_b: float

    @property
    def rms_ey_diff(self) -> float:
        """|RMS e_y(a) − RMS e_y(b)| [m]."""
        return abs(self.rms_ey_a - self.rms_ey_b)


def compare(a: np.ndarray, b: np.ndarray, names: Sequence[str], h: float) -> Difference:
    """Max |a − b| per column over the common communication points, and both RMS e_y there."""
    ka = np.rint(a["time"] / h).astype(int)
    kb = np.rint(b["time"] / h).astype(int)
    common, ia, ib = np.intersect1d(ka, kb, return_indices=True)
    if common.size == 0:
        raise SspError("the two runs have no communication point in common")
    diffs = {n: float(np.max(np.abs(np.asarray(a[n], float)[ia] - np.asarray(b[n], float)[ib]))) for n in names}
    rms = lambda x: float(math.sqrt(np.mean(np.square(np.asarray(x, float)))))  # noqa: E731
    return Difference(rows=int(common.size), max_abs=diffs, rms_ey_a=rms(a["e_y"][ia]), rms_ey_b=rms(b["e_y"][ib]))
