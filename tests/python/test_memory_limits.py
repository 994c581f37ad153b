"""Memory per input is bounded (issue 14 item 2): a path whose resampling would need more than
``control::path::MAX_SAMPLES`` (400,000 samples at 0.25 m, 100 km) is refused at
``fmi2ExitInitializationMode`` with ``fmi2Error`` naming the size and the limit, before anything
is allocated — checked in a subprocess under ``ulimit -v`` (400 MiB; the process itself peaks at
≈ 180 MiB with the default path), where the first release aborted the host process (SIGABRT in
``SpeedProfile::new``: a 3-point CSV of 1e6 m took 663 MB).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

LIMIT_KIB = 400 * 1024

PROBE = r"""
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi1 import FMICallException
fmu, path = sys.argv[1], sys.argv[2]
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
messages = []
def log(component, instance, status, category, message):
    messages.append(message.decode())
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="ctrl")
s.instantiate(loggingOn=False, callbacks=None)
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.setInteger([vr["controller"]], [3])
s.setString([vr["path"]], [path])
try:
    s.exitInitializationMode()
    print("RESULT OK")
except FMICallException as e:
    print("RESULT STATUS", e.status)
"""


def _run_limited(controller_fmu: Path, csv: Path) -> subprocess.CompletedProcess[str]:
    cmd = f"ulimit -v {LIMIT_KIB}; exec {sys.executable} -c \"$PROBE\" {controller_fmu} {csv}"
    return subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=300,
                          env={"PROBE": PROBE, "PATH": "/usr/bin:/bin"})


@pytest.mark.parametrize("points", [
    [(0, 0), (500_000, 1), (1_000_000, 0)],        # 1e6 m: 4e6 samples
    [(0, 0), (1e150, 1), (2e150, 0)],               # finite, astronomically long
])
def test_a_path_too_long_is_an_error_not_an_abort(controller_fmu: Path, tmp_path: Path,
                                                   points: list[tuple[float, float]]) -> None:
    csv = tmp_path / "long.csv"
    csv.write_text("x,y\n" + "".join(f"{x!r},{y!r}\n" for x, y in points))
    proc = _run_limited(controller_fmu, csv)
    assert proc.returncode == 0, f"the host process died ({proc.returncode}): {proc.stderr[-2000:]}"
    assert "RESULT STATUS 3" in proc.stdout, proc.stdout + proc.stderr
    out = proc.stdout + proc.stderr
    assert "more than the limit of 400000 samples" in out, out


def test_the_default_path_runs_under_the_same_limit(controller_fmu: Path) -> None:
    proc = _run_limited(controller_fmu, Path("dlc"))
    assert proc.returncode == 0 and "RESULT OK" in proc.stdout, proc.stdout + proc.stderr
