"""Checks of a packaged FMU: fmpy's validation plus pathfmu's own (``pathfmu validate``).

:func:`validate` runs, in order:

``fmpy``
    ``fmpy.validation.validate_fmu``: the model description against the FMI 2.0 schema and
    fmpy's consistency rules (no problems allowed).
``structure``
    FMI 2.0, Co-Simulation, the model identifier equals the file's stem (as FMI requires) and
    ``binaries/linux64/<modelIdentifier>.so`` is in the archive.
``contract``
    for VehiclePlant and PathController, the coupling interface the runner, the SSPs and the
    Rust master rely on: names, causalities and types of the coupled inputs and outputs (the
    plant's road inputs ``mu``, ``grade``; the controller's ``path_end``, ``controller`` and
    ``path``). Not run for other FMUs.
``symbols``
    the binary exports exactly the 34 functions of the FMI 2.0 co-simulation API
    (``nm -D --defined-only``): none missing, nothing else.
``libraries``
    its direct dependencies (``readelf -d``, the NEEDED entries) are the C runtime only.
``smoke``
    instantiate, initialize with the declared defaults (the controller: straight running at
    20 m/s, so its LMI synthesis runs), one 10 ms ``fmi2DoStep``, terminate, free (skipped with
    ``smoke=False``).

Each check gives a :class:`Check` with status "ok", "fail" (with the problems) or "skipped"
(with the reason: a tool that is not installed, or a check that does not apply).
"""

from __future__ import annotations

import math
import shutil
import subprocess
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from pathfmu import fmu as pf

FMI2_CS_FUNCTIONS = frozenset("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split())
"""The 34 functions an FMI 2.0 co-simulation binary exports (the common API and the CS part)."""

C_RUNTIME = ("libc.so", "libm.so", "libgcc_s.so", "ld-linux", "libpthread.so", "libdl.so", "librt.so")
"""Shared libraries a packaged binary may depend on (as ``cargo xtask fmu`` checks)."""

CONTRACT: dict[str, tuple[tuple[str, str, str], ...]] = {
    pf.PLANT_NAME: (
        *((n, "input", "Real") for n in ("delta_cmd", "Fx_cmd", "mu", "grade")),
        *((n, "output", "Real") for n in ("X", "Y", "psi", "vx", "vy", "r")),
    ),
    pf.CONTROLLER_NAME: (
        *((n, "input", "Real") for n in ("X", "Y", "psi", "vx", "vy", "r")),
        *((n, "output", "Real") for n in ("delta_cmd", "Fx_cmd")),
        ("path_end", "output", "Boolean"),
        ("controller", "parameter", "Integer"),
        ("path", "parameter", "String"),
    ),
}
"""Per model identifier: (name, causality, type) of every variable the coupling relies on."""

SMOKE_INPUTS = {
    pf.PLANT_NAME: {"delta_cmd": 0.0, "Fx_cmd": 0.0, "mu": 1.0, "grade": 0.0},
    pf.CONTROLLER_NAME: {"X": 0.0, "Y": 0.0, "psi": 0.0, "vx": 20.0, "vy": 0.0, "r": 0.0},
}
"""Inputs set in initialization mode for the smoke run (straight running at 20 m/s)."""


@dataclass
class Check:
    """The result of one check of one FMU."""

    name: str
    status: str
    """"ok", "fail" or "skipped"."""
    problems: list[str] = field(default_factory=list)
    """What failed, or why the check was skipped."""

    def line(self) -> str:
        """``name: ok`` / ``name: FAIL: ...`` / ``name: skipped (...)``."""
        if self.status == "ok":
            return f"{self.name}: ok"
        if self.status == "skipped":
            return f"{self.name}: skipped ({'; '.join(self.problems)})"
        return f"{self.name}: FAIL: {'; '.join(self.problems)}"


def _check(name: str, problems: list[str]) -> Check:
    return Check(name, "fail" if problems else "ok", problems)


def check_fmpy(path: Path) -> Check:
    """fmpy's own validation of the model description."""
    from fmpy.validation import validate_fmu

    return _check("fmpy", [str(p) for p in validate_fmu(str(path))])


def check_structure(path: Path, info: pf.FmuInfo) -> Check:
    """FMI 2.0 co-simulation, identifier = file stem, the linux64 binary present."""
    problems = []
    md = info.md
    if md.fmiVersion != "2.0":
        problems.append(f"fmiVersion is {md.fmiVersion!r}, not 2.0")
    if md.coSimulation is None:
        return _check("structure", problems + ["no CoSimulation element"])
    ident = md.coSimulation.modelIdentifier
    if ident != path.stem:
        problems.append(f"modelIdentifier {ident!r} differs from the file name {path.name!r}")
    with zipfile.ZipFile(path) as zf:
        if f"binaries/linux64/{ident}.so" not in zf.namelist():
            problems.append(f"binaries/linux64/{ident}.so is missing")
    return _check("structure", problems)


def check_contract(info: pf.FmuInfo) -> Check:
    """The coupling interface of VehiclePlant / PathController (skipped for other FMUs)."""
    ident = info.md.coSimulation.modelIdentifier if info.md.coSimulation else info.md.modelName
    wanted = CONTRACT.get(ident)
    if wanted is None:
        return Check("contract", "skipped", [f"{ident} is not one of pathfmu's FMUs"])
    variables = info.variables
    problems = []
    for name, causality, kind in wanted:
        var = variables.get(name)
        if var is None:
            problems.append(f"no variable {name!r}")
        elif (var.causality, var.type) != (causality, kind):
            problems.append(f"{name} is {var.causality} {var.type}, expected {causality} {kind}")
    return _check("contract", problems)


def _tool(name: str) -> str | None:
    return shutil.which(name)


def check_symbols(so: Path) -> Check:
    """Exactly the 34 FMI 2.0 co-simulation functions are exported."""
    nm = _tool("nm")
    if nm is None:
        return Check("symbols", "skipped", ["nm is not installed (binutils)"])
    out = subprocess.run([nm, "-D", "--defined-only", str(so)], capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        return _check("symbols", [f"nm failed: {out.stderr.strip()}"])
    exported = {parts[2] for parts in (line.split() for line in out.stdout.splitlines()) if len(parts) >= 3}
    problems = []
    missing = sorted(FMI2_CS_FUNCTIONS - exported)
    extra = sorted(exported - FMI2_CS_FUNCTIONS)
    if missing:
        problems.append(f"missing {missing}")
    if extra:
        problems.append(f"exports more than the FMI API: {extra[:10]}{' …' if len(extra) > 10 else ''}")
    return _check("symbols", problems)


def check_libraries(so: Path) -> Check:
    """The direct dependencies (NEEDED) are the C runtime only."""
    readelf = _tool("readelf")
    if readelf is None:
        return Check("libraries", "skipped", ["readelf is not installed (binutils)"])
    out = subprocess.run([readelf, "-d", str(so)], capture_output=True, text=True, timeout=60)
    if out.returncode != 0:
        return _check("libraries", [f"readelf failed: {out.stderr.strip()}"])
    needed = [line.split("[", 1)[1].rstrip("]").strip() for line in out.stdout.splitlines()
              if "(NEEDED)" in line and "[" in line]
    bad = [lib for lib in needed if not any(lib.startswith(c) for c in C_RUNTIME)]
    return _check("libraries", [f"depends on {bad} (only the C runtime is allowed)"] if bad else [])


def check_smoke(info: pf.FmuInfo) -> Check:
    """Instantiate, initialize with defaults, one 10 ms step, terminate, free."""
    ident = info.md.coSimulation.modelIdentifier
    log = pf.LogCapture(echo_errors=False)
    try:
        with pf.Slave(info, instance_name="validate", log=log) as slave:
            slave.initialize({}, 0.0, None, init_inputs=SMOKE_INPUTS.get(ident))
            slave.do_step(0.0, 0.01)
            outputs = [v.name for v in info.md.modelVariables if v.causality == "output" and v.type == "Real"]
            bad = [n for n, x in zip(outputs, slave.get_reals(outputs)) if not math.isfinite(x)]
    except Exception as exc:  # noqa: BLE001 - any failure of the smoke run is the finding
        reasons = log.errors()
        return _check("smoke", [f"{type(exc).__name__}: {exc}" + (f" ({'; '.join(reasons)})" if reasons else "")])
    return _check("smoke", [f"non-finite outputs after one step: {bad}"] if bad else [])


def validate(path: Path, smoke: bool = True) -> list[Check]:
    """Every check of the FMU at ``path`` (see the module docstring), in order."""
    path = Path(path)
    info = pf.load_info(path)
    checks = [check_fmpy(path), check_structure(path, info)]
    if info.md.coSimulation is None:
        return checks
    checks.append(check_contract(info))
    ident = info.md.coSimulation.modelIdentifier
    with tempfile.TemporaryDirectory() as tmp, zipfile.ZipFile(path) as zf:
        member = f"binaries/linux64/{ident}.so"
        if member in zf.namelist():
            so = Path(zf.extract(member, tmp))
            checks += [check_symbols(so), check_libraries(so)]
        else:
            checks += [Check(n, "skipped", [f"no {member}"]) for n in ("symbols", "libraries")]
    checks.append(check_smoke(info) if smoke else Check("smoke", "skipped", ["--no-smoke"]))
    return checks
