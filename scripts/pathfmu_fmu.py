"""Locate pathfmu's packaged FMUs and drive one FMI 2.0 Co-Simulation instance by variable name.

This module is the only place that talks to fmpy's low-level ``FMU2Slave`` API. Everything above
it (the coupling loop, the scenario runner, the tests) uses :class:`Slave`, which exposes
``set`` / ``get`` / ``do_step`` by variable *name* and converts Python values to the FMI type
declared in ``modelDescription.xml`` (Real, Integer, Boolean, String).
"""

from __future__ import annotations

import os
import shutil
import sys
import weakref
from ctypes import byref
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy import calloc, free
from fmpy.model_description import ModelDescription, ModelVariable

REPO_ROOT = Path(__file__).resolve().parent.parent
"""Root of the pathfmu repository (the parent of ``scripts/``)."""

PLANT_NAME = "VehiclePlant"
CONTROLLER_NAME = "PathController"


def fmu_dir() -> Path:
    """Directory holding the packaged FMUs: ``$PATHFMU_FMU_DIR`` or ``<repo>/target/fmu``."""
    env = os.environ.get("PATHFMU_FMU_DIR")
    return Path(env) if env else REPO_ROOT / "target" / "fmu"


def fmu_path(model_identifier: str, directory: Path | None = None) -> Path:
    """Path of ``<model_identifier>.fmu`` in ``directory`` (default :func:`fmu_dir`)."""
    return (directory or fmu_dir()) / f"{model_identifier}.fmu"


def require_fmu(model_identifier: str, directory: Path | None = None) -> Path:
    """Like :func:`fmu_path` but raise a helpful ``FileNotFoundError`` when the file is missing."""
    path = fmu_path(model_identifier, directory)
    if not path.is_file():
        raise FileNotFoundError(
            f"{path} does not exist; build the FMUs first with `cargo xtask fmu` in {REPO_ROOT}"
        )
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


STATUS_LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")


class LogCapture:
    """Collects one instance's log messages (and optionally echoes them).

    fmpy's native logger proxy (which formats the FMU's printf-style messages) keeps **one**
    process-wide Python logger (a static ``s_logger`` in ``fmpy/logging``). Registering a
    short-lived callback there leaves a dangling pointer once it is garbage-collected, and the
    next message from any FMU in the process crashes it. So all instances share one immortal
    router (:func:`_router_callbacks`) and are told apart by ``componentEnvironment``; this
    object only receives the messages of its own instance.
    """

    def __init__(self, echo: bool = False, max_messages: int = 1000) -> None:
        self.messages: list[tuple[str, str, str]] = []
        self.echo = echo
        self.max_messages = max_messages
        self.dropped = 0
        self.callbacks = _router_callbacks(self)

    def receive(self, instance: str, status: int, category: str, text: str) -> None:
        """Store one message (called by the router)."""
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        if len(self.messages) < self.max_messages or status >= 3:
            self.messages.append((label, category, text))
        else:
            self.dropped += 1
        if self.echo or status >= 3:
            print(f"[{label}] {instance}: {text}", file=sys.stderr)

    def lines(self) -> list[str]:
        """Captured messages as ``[LABEL] category: text`` lines."""
        return [f"[{label}] {cat}: {text}" for label, cat, text in self.messages]


class _LogRouter:
    """The single, never-freed logger behind fmpy's native proxy (see :class:`LogCapture`)."""

    def __init__(self) -> None:
        self.sinks: "weakref.WeakValueDictionary[int, LogCapture]" = weakref.WeakValueDictionary()
        self.next_key = 1
        self.c_logger = fmi2CallbackLoggerTYPE(self._log)
        template = fmi2CallbackFunctions()
        template.logger = self.c_logger
        template.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        template.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.proxied = False
        try:
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(byref(template))  # replaces template.logger by the native proxy
            self.proxied = True
        except Exception:  # noqa: BLE001 - without the proxy the raw format string arrives
            pass
        self.template = template

    def _log(self, env: Any, instance: bytes, status: int, category: bytes, message: bytes) -> None:
        name = instance.decode("utf-8", "replace") if instance else ""
        text = message.decode("utf-8", "replace") if message else ""
        cat = category.decode("utf-8", "replace") if category else ""
        sink = self.sinks.get(int(env)) if env else None
        if sink is not None:
            sink.receive(name, status, cat, text)
        else:  # an instance created with fmpy's default callbacks: print as fmpy does
            label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
            print(f"[{label}] {text}")

    def callbacks_for(self, sink: LogCapture) -> fmi2CallbackFunctions:
        key = self.next_key
        self.next_key += 1
        self.sinks[key] = sink
        cb = fmi2CallbackFunctions()
        cb.logger = self.template.logger
        cb.allocateMemory = self.template.allocateMemory
        cb.freeMemory = self.template.freeMemory
        cb.componentEnvironment = key
        return cb


_ROUTER: list[_LogRouter] = []  # process-wide on purpose: mirrors fmpy's native s_logger


def _router_callbacks(sink: LogCapture) -> fmi2CallbackFunctions:
    if not _ROUTER:
        _ROUTER.append(_LogRouter())
    return _ROUTER[0].callbacks_for(sink)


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
