"""Locate pathfmu's packaged FMUs and drive one FMI 2.0 Co-Simulation instance by variable name.

This module is the only place that talks to fmpy's low-level ``FMU2Slave`` API. Everything above
it (the coupling loop, the scenario runner, the tests) uses :class:`Slave`, which exposes
``set`` / ``get`` / ``do_step`` by variable *name* and converts Python values to the FMI type
declared in ``modelDescription.xml`` (Real, Integer, Boolean, String).
"""

from __future__ import annotations

import ctypes
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.model_description import ModelDescription, ModelVariable

from pathfmu import paths
from pathfmu.errors import FmuNotFoundError
from pathfmu.fmu_log import LogCapture

REPO_ROOT = paths.REPO_ROOT
"""Root of the pathfmu checkout (None outside one; see :mod:`pathfmu.paths`)."""

PLANT_NAME = "VehiclePlant"
CONTROLLER_NAME = "PathController"


def fmu_dir() -> Path:
    """Directory holding the packaged FMUs: ``$PATHFMU_FMU_DIR`` or ``<repo>/target/fmu``."""
    return paths.fmu_dir()


def fmu_path(model_identifier: str, directory: Path | None = None) -> Path:
    """Path of ``<model_identifier>.fmu`` in ``directory`` (default :func:`fmu_dir`)."""
    return Path(directory or fmu_dir()) / f"{model_identifier}.fmu"


def require_fmu(model_identifier: str, directory: Path | None = None) -> Path:
    """Like :func:`fmu_path` but raise :class:`~pathfmu.errors.FmuNotFoundError` (a
    ``FileNotFoundError``) that says how to build it when the file is missing."""
    path = fmu_path(model_identifier, directory)
    if not path.is_file():
        where = f" in {REPO_ROOT}" if REPO_ROOT is not None else ""
        raise FmuNotFoundError(f"{path} does not exist; build the FMUs first with `cargo xtask fmu`{where}")
    return path


def variable_map(md: ModelDescription) -> dict[str, ModelVariable]:
    """Model variables keyed by name."""
    return {v.name: v for v in md.modelVariables}


def convert_value(var: ModelVariable, value: Any) -> Any:
    """Convert ``value`` to the Python type fmpy expects for ``var``'s FMI type.

    Raises ``TypeError``/``ValueError`` with the variable name when the value does not fit.
    """
    kind = var.type
    if kind == "Real":
        if isinstance(value, bool):
            raise TypeError(f"{var.name} is Real, got a boolean {value!r}")
        return float(value)
    if kind in ("Integer", "Enumeration"):
        if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
            raise TypeError(f"{var.name} is {kind}, got {value!r}")
        return int(value)
    if kind == "Boolean":
        if isinstance(value, str):
            if value.lower() not in ("true", "false", "1", "0"):
                raise ValueError(f"{var.name} is Boolean, got {value!r}")
            return value.lower() in ("true", "1")
        return bool(value)
    if kind == "String":
        return str(value)
    raise TypeError(f"{var.name}: unsupported variable type {kind}")


def parse_start(var: ModelVariable) -> Any:
    """The declared start value of ``var`` as a Python value (``None`` when there is none)."""
    if var.start is None:
        return None
    return convert_value(var, var.start)


@dataclass(frozen=True)
class FmuInfo:
    """A packaged FMU: its file, model description and extracted directory."""

    path: Path
    md: ModelDescription

    @property
    def variables(self) -> dict[str, ModelVariable]:
        """Model variables keyed by name."""
        return variable_map(self.md)

    def names(self, causality: str, variability: str | None = None) -> list[str]:
        """Names of variables with this causality (and variability if given), in XML order."""
        return [
            v.name
            for v in self.md.modelVariables
            if v.causality == causality and (variability is None or v.variability == variability)
        ]

    def start_values(self, causalities: Iterable[str] = ("parameter", "input")) -> dict[str, Any]:
        """Declared start values of the variables with the given causalities."""
        wanted = set(causalities)
        return {
            v.name: parse_start(v)
            for v in self.md.modelVariables
            if v.causality in wanted and v.start is not None
        }


def load_info(path: Path) -> FmuInfo:
    """Read the model description of the FMU at ``path``."""
    return FmuInfo(path=Path(path), md=read_model_description(str(path)))


def controller_options(info: FmuInfo) -> list[int]:
    """The ``controller`` values a PathController FMU accepts, from the variable's min/max.

    Falls back to ``[1, 2]`` when the XML declares no range.
    """
    var = info.variables.get("controller")
    if var is None:
        return [1]
    lo = int(var.min) if var.min is not None else 1
    hi = int(var.max) if var.max is not None else 2
    return list(range(lo, hi + 1))


_PTR_ARGS = (ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)
"""Argument types of fmi2Get/SetReal and fmi2GetBoolean for :class:`CApi`: (component, vr*, nvr,
value*), every pointer an address (a Python int)."""


@dataclass(frozen=True)
class CApi:
    """Bare ctypes entry points of one instance, for hot loops (:mod:`pathfmu.fastloop`).

    Every function returns the ``fmi2Status`` as an int and takes the component and all
    pointers as integer addresses: the caller owns the buffers, passes ``component`` first and
    checks the status itself (fmpy's wrappers raise ``FMICallException`` for a status above
    ``fmi2Warning``; a hot loop has to do the same). Valid while the :class:`Slave` is open.
    """

    component: int
    """The ``fmi2Component`` address."""
    set_real: Any
    """``fmi2SetReal(c, vr*, nvr, value*)``."""
    get_real: Any
    """``fmi2GetReal(c, vr*, nvr, value*)``."""
    get_boolean: Any
    """``fmi2GetBoolean(c, vr*, nvr, value*)`` (values are C ints)."""
    do_step: Any
    """``fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)``."""


class Slave:
    """One FMI 2.0 Co-Simulation instance of a packaged FMU, addressed by variable name.

    Lifecycle: ``Slave(info)`` extracts and instantiates; :meth:`initialize` sets start values,
    runs setup/enter/exit initialization; :meth:`do_step` advances; :meth:`close` terminates and
    frees the instance and removes the extracted directory (unless the caller passed its own
    ``unzipdir``, e.g. to run several instances of one loaded library). Usable as a context manager.
    """

    def __init__(
        self,
        info: FmuInfo,
        instance_name: str | None = None,
        log: LogCapture | None = None,
        logging_on: bool = False,
        unzipdir: str | None = None,
    ) -> None:
        self.info = info
        self.log = log if log is not None else LogCapture()
        self._vars = info.variables
        # a shared, caller-owned extraction loads the same shared library for several instances
        self._owns_dir = unzipdir is None
        self._unzipdir = unzipdir if unzipdir is not None else extract(str(info.path))
        self._fmu = FMU2Slave(
            guid=info.md.guid,
            unzipDirectory=self._unzipdir,
            modelIdentifier=info.md.coSimulation.modelIdentifier,
            instanceName=instance_name or info.md.modelName,
        )
        self._fmu.instantiate(callbacks=self.log.callbacks, loggingOn=logging_on)
        self._closed = False
        self._terminated = False
        self._vr_cache: dict[tuple[str, ...], list[int]] = {}

    # --- context manager -------------------------------------------------------------------
    def __enter__(self) -> "Slave":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def raw(self) -> FMU2Slave:
        """The underlying fmpy ``FMU2Slave`` (for tests that need the bare API)."""
        return self._fmu

    def c_api(self) -> CApi:
        """This instance's :class:`CApi`: fresh ctypes function objects from its loaded library
        (fmpy's own, with its argument types and status checks, stay untouched)."""
        if self._closed:
            raise RuntimeError(f"{self.info.md.modelName}: the instance is closed")
        dll = self._fmu.dll

        def fn(name: str, argtypes: tuple[Any, ...]) -> Any:
            f = dll[name]  # a new function object each time (attribute access would share fmpy's)
            f.argtypes = argtypes
            f.restype = ctypes.c_int
            return f

        return CApi(
            component=int(getattr(self._fmu.component, "value", self._fmu.component)),
            set_real=fn("fmi2SetReal", _PTR_ARGS),
            get_real=fn("fmi2GetReal", _PTR_ARGS),
            get_boolean=fn("fmi2GetBoolean", _PTR_ARGS),
            do_step=fn("fmi2DoStep", (ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int)),
        )

    def errors(self) -> list[str]:
        """The instance's logged messages of status ``fmi2Error`` or ``fmi2Fatal``."""
        return self.log.errors()

    # --- variable access -------------------------------------------------------------------
    def _var(self, name: str) -> ModelVariable:
        try:
            return self._vars[name]
        except KeyError:
            raise KeyError(f"{self.info.md.modelName} has no variable {name!r}") from None

    def set(self, values: Mapping[str, Any]) -> None:
        """Set variables by name; values are converted to each variable's FMI type."""
        groups: dict[str, tuple[list[int], list[Any]]] = {}
        for name, value in values.items():
            var = self._var(name)
            vrs, vals = groups.setdefault(var.type, ([], []))
            vrs.append(var.valueReference)
            vals.append(convert_value(var, value))
        for kind, (vrs, vals) in groups.items():
            if kind == "Real":
                self._fmu.setReal(vrs, vals)
            elif kind in ("Integer", "Enumeration"):
                self._fmu.setInteger(vrs, vals)
            elif kind == "Boolean":
                self._fmu.setBoolean(vrs, vals)
            else:
                self._fmu.setString(vrs, vals)

    def get_reals(self, names: Sequence[str], vrs: Sequence[int] | None = None) -> list[float]:
        """Values of Real variables (pass precomputed ``vrs`` in hot loops)."""
        if vrs is None:
            key = tuple(names)
            vrs = self._vr_cache.get(key)
            if vrs is None:
                vrs = self._vr_cache[key] = self.value_references(names)
        return self._fmu.getReal(list(vrs))

    def value_references(self, names: Sequence[str]) -> list[int]:
        """Value references of ``names``."""
        return [self._var(n).valueReference for n in names]

    def set_reals_vr(self, vrs: Sequence[int], values: Sequence[float]) -> None:
        """Set Real variables by value reference (hot-loop variant of :meth:`set`)."""
        self._fmu.setReal(list(vrs), [float(v) for v in values])

    def get(self, names: Sequence[str]) -> dict[str, Any]:
        """Values of variables of any type, by name."""
        out: dict[str, Any] = {}
        for name in names:
            var = self._var(name)
            vr = [var.valueReference]
            if var.type == "Real":
                out[name] = self._fmu.getReal(vr)[0]
            elif var.type in ("Integer", "Enumeration"):
                out[name] = self._fmu.getInteger(vr)[0]
            elif var.type == "Boolean":
                out[name] = bool(self._fmu.getBoolean(vr)[0])
            else:
                raw = self._fmu.getString(vr)[0]
                out[name] = raw.decode("utf-8") if isinstance(raw, bytes) else raw
        return out

    # --- lifecycle -------------------------------------------------------------------------
    def initialize(
        self,
        start_values: Mapping[str, Any],
        start_time: float = 0.0,
        stop_time: float | None = None,
        init_inputs: Mapping[str, Any] | None = None,
    ) -> None:
        """Set start values, then setupExperiment / enter / (init_inputs) / exit initialization."""
        self.enter_initialization(start_values, start_time, stop_time)
        if init_inputs:
            self.set(init_inputs)
        self.exit_initialization()

    def enter_initialization(self, start_values: Mapping[str, Any], start_time: float,
                             stop_time: float | None) -> None:
        """First half of :meth:`initialize`: start values, setupExperiment, enter init mode."""
        if start_values:
            self.set(start_values)
        self._fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        self._fmu.enterInitializationMode()

    def exit_initialization(self) -> None:
        """Second half of :meth:`initialize`."""
        self._fmu.exitInitializationMode()

    def do_step(self, t: float, h: float) -> None:
        """fmi2DoStep from communication point ``t`` with step ``h``."""
        self._fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self) -> None:
        """Terminate (if possible), free the instance and delete the extracted files."""
        if self._closed:
            return
        self._closed = True
        try:
            if not self._terminated:
                try:
                    self._fmu.terminate()
                except Exception:  # noqa: BLE001 - an errored instance may refuse terminate
                    pass
            self._fmu.freeInstance()
        finally:
            if self._owns_dir:
                shutil.rmtree(self._unzipdir, ignore_errors=True)
