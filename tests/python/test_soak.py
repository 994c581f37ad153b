"""Soak and leaks (issue 6, item 5): many load → instantiate → run → free cycles through fmpy,
watching the RSS, and valgrind memcheck of a coupled scenario through both FMUs.

Counts: ``PATHFMU_SOAK_CYCLES`` cycles per FMU and kind (default 100, what CI runs; the documented
full run is ``pathfmu soak --cycles 1000``, see docs/reliability.md), and
``PATHFMU_VALGRIND_SECONDS`` simulated seconds of the double lane change under valgrind (default
1; the full run is ``bash scripts/valgrind_check.sh``). The growth measure and its bounds are
those of ``pathfmu.soak`` (median RSS of the last tenth of the cycles minus that of the second
tenth, after a ``gc.collect()`` per cycle).
"""

from __future__ import annotations

import mmap
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from pathfmu import fmu as pf
from pathfmu import soak

CYCLES = int(os.environ.get("PATHFMU_SOAK_CYCLES", "100"))
VALGRIND_SECONDS = os.environ.get("PATHFMU_VALGRIND_SECONDS", "1")
REPO = pf.REPO_ROOT

@pytest.fixture(scope="module")
def infos(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> dict[str, pf.FmuInfo]:
    """Both FMUs by model identifier."""
    return {pf.PLANT_NAME: plant_info, pf.CONTROLLER_NAME: controller_info}


RUNS = [(name, kind) for name in (pf.PLANT_NAME, pf.CONTROLLER_NAME) for kind in ("slave", "simulate")]


@pytest.fixture(scope="module", params=RUNS, ids=[f"{n}-{k}" for n, k in RUNS])
def soaked(request: pytest.FixtureRequest, infos: dict[str, pf.FmuInfo]) -> soak.SoakResult:
    """One soak run of CYCLES cycles (the controller with its default: controller 1, so every
    cycle includes the LMI synthesis)."""
    name, kind = request.param
    return soak.soak(infos[name], kind, CYCLES)


def test_soak_completes_every_cycle(soaked: soak.SoakResult) -> None:
    """No crash and no failed FMI call in any cycle; the outputs at each cycle's end are finite."""
    assert soaked.error is None, soaked.line()
    assert soaked.cycles == CYCLES, soaked.line()


def test_soak_rss_does_not_grow(soaked: soak.SoakResult) -> None:
    """The RSS growth over the run stays within the bound of pathfmu.soak: for ``simulate``
    (a new extraction, hence a new library copy, per call) this holds only because each unload
    really unmaps the library and frees what it allocated."""
    assert soaked.error is None, soaked.line()
    assert soaked.growth_kib <= soaked.limit_kib, soaked.line()


@pytest.mark.parametrize("name", (pf.PLANT_NAME, pf.CONTROLLER_NAME))
def test_cycles_with_the_library_held_loaded_do_not_grow(infos: dict[str, pf.FmuInfo],
                                                         name: str) -> None:
    """The same FMU2Slave cycles with one extra handle keeping the library mapped: the instances
    themselves (instantiate, initialise incl. synthesis, step, free) leave nothing behind, apart
    from what the library builds once per load."""
    r = soak.soak(infos[name], "slave", CYCLES, keep_loaded=True)
    assert r.error is None, r.line()
    assert r.growth_kib <= r.limit_kib, r.line()


def _mappings_under(directory: Path) -> list[str]:
    """Lines of /proc/self/maps whose file lies under ``directory``."""
    with open("/proc/self/maps", encoding="utf-8", errors="replace") as f:
        return [line.strip() for line in f if str(directory) in line]


def _thread_count() -> int:
    return len(os.listdir("/proc/self/task"))


@pytest.mark.parametrize("name", (pf.PLANT_NAME, pf.CONTROLLER_NAME))
def test_unload_unmaps_the_library_and_leaves_no_thread(infos: dict[str, pf.FmuInfo], name: str,
                                                          tmp_path: Path) -> None:
    """Load → instantiate → initialise (the controller's LMI synthesis included) → step → free →
    unload: while loaded the library is mapped from the extraction and has started no thread in
    the importer's process (the controller links the single-threaded OpenBLAS); after fmpy's
    unload (dlclose) nothing of it is mapped any more, and no thread is left."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    info = infos[name]
    unzipdir = Path(extract(str(info.path), unzipdir=str(tmp_path / "fmu")))
    threads = _thread_count()
    assert _mappings_under(unzipdir) == []
    fmu = FMU2Slave(guid=info.md.guid, unzipDirectory=str(unzipdir),
                    modelIdentifier=info.md.coSimulation.modelIdentifier, instanceName="unload")
    fmu.instantiate(loggingOn=False)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    ins = soak.inputs_of(info)
    fmu.setReal([info.variables[n].valueReference for n in ins], list(ins.values()))
    fmu.exitInitializationMode()
    for k in range(5):
        fmu.doStep(currentCommunicationPoint=k * 0.01, communicationStepSize=0.01)
    loaded = _mappings_under(unzipdir)
    assert any(line.endswith(".so") for line in loaded), loaded
    assert _thread_count() == threads
    fmu.terminate()
    fmu.freeInstance()  # fmpy: fmi2FreeInstance, then dlclose
    assert _mappings_under(unzipdir) == []
    assert _thread_count() == threads


def test_rss_measure_sees_a_deliberate_leak(plant_info: pf.FmuInfo) -> None:
    """Keep 64 KiB per cycle alive on top of clean (held-loaded) cycles: the growth measure must
    report it above the bound, else the soak tests above could not fail."""
    hoard: list[mmap.mmap] = []

    def leak(k: int) -> None:
        # fresh anonymous pages, each touched: resident for sure (a malloc'd block could reuse
        # memory that earlier tests freed and that is already resident)
        m = mmap.mmap(-1, 65536)
        m.write(b"\x5a" * 65536)
        hoard.append(m)

    cycles = max(CYCLES, 50)
    r = soak.soak(plant_info, "slave", cycles, steps=2, keep_loaded=True, on_cycle=leak)
    assert r.error is None
    expected = 64 * (cycles - 2 * soak.window(cycles))  # KiB between the two windows' middles
    assert r.growth_kib > r.limit_kib, r.line()
    assert r.growth_kib == pytest.approx(expected, rel=0.35), r.line()
    assert len(hoard) == cycles


def test_growth_measure_on_synthetic_traces() -> None:
    flat = [50_000 + (k * 7919) % 300 for k in range(1000)]  # noise, no trend
    assert abs(soak.growth_kib(flat)) <= 300
    assert abs(soak.slope_bytes_per_cycle(flat)) < 50.0
    leaky = [50_000 + 2 * k for k in range(1000)]  # 2 KiB per cycle
    assert soak.growth_kib(leaky) == pytest.approx(2 * 800, abs=2)
    assert soak.slope_bytes_per_cycle(leaky) == pytest.approx(2048.0)
    spike = flat[:]
    spike[950] = 10**6  # one outlier does not move a median
    assert soak.growth_kib(spike) == soak.growth_kib(flat)
    assert soak.window(100) == 10 and soak.window(1000) == 100 and soak.window(20) == 10
    with pytest.raises(ValueError):
        soak.growth_kib([1, 2, 3])


# --- valgrind ----------------------------------------------------------------------------------
def _master() -> Path | None:
    env = os.environ.get("PATHFMU_MASTER")
    if env:
        return Path(env)
    dirs = [Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") else []
    dirs.append(REPO / "target")
    for d in dirs:
        for profile in ("debug", "release"):
            p = d / profile / "pathfmu-master"
            if p.is_file():
                return p
    return None


def parse_memcheck(text: str) -> dict[str, int]:
    """The numbers of a memcheck summary: errors, bytes definitely/indirectly/possibly lost and
    suppressed, the
    number of definite/indirect loss records (each counts as one error with
    ``--errors-for-leak-kinds=definite,indirect``), and counts of invalid reads/writes/frees and
    uninitialised-value reports."""
    def bytes_of(kind: str) -> int:
        m = re.search(rf"{kind} lost: ([\d,]+) bytes", text)
        return int(m.group(1).replace(",", "")) if m else 0

    def bytes_of_suppressed() -> int:
        m = re.search(r"suppressed: ([\d,]+) bytes", text)
        return int(m.group(1).replace(",", "")) if m else 0

    m = re.search(r"ERROR SUMMARY: ([\d,]+) errors", text)
    if m is None:
        raise ValueError("no 'ERROR SUMMARY' in the valgrind output")
    return {
        "errors": int(m.group(1).replace(",", "")),
        "definitely": bytes_of("definitely"),
        "indirectly": bytes_of("indirectly"),
        "possibly": bytes_of("possibly"),
        "suppressed": bytes_of_suppressed(),
        "leak_records": len(re.findall(r"are (?:definitely|indirectly) lost in loss record", text)),
        "invalid": len(re.findall(r"Invalid (?:read|write|free)", text)),
        "uninitialised": len(re.findall(r"uninitialised", text)),
        "all_freed": int("All heap blocks were freed" in text),
    }


def test_parse_memcheck_reads_a_summary() -> None:
    clean = ("==1== HEAP SUMMARY:\n==1==     in use at exit: 0 bytes in 0 blocks\n"
             "==1== All heap blocks were freed -- no leaks are possible\n"
             "==1== ERROR SUMMARY: 0 errors from 0 contexts (suppressed: 0 from 0)\n")
    assert parse_memcheck(clean) == {"errors": 0, "definitely": 0, "indirectly": 0, "possibly": 0,
                                     "suppressed": 0, "leak_records": 0, "invalid": 0, "uninitialised": 0,
                                     "all_freed": 1}
    leaky = ("==1== Invalid read of size 8\n"
             "==1== 1,024 bytes in 2 blocks are definitely lost in loss record 2 of 2\n"
             "==1== 48 bytes in 1 blocks are indirectly lost in loss record 1 of 2\n"
             "==1==    definitely lost: 1,024 bytes in 2 blocks\n"
             "==1==    indirectly lost: 48 bytes in 1 blocks\n"
             "==1==         suppressed: 1,024 bytes in 1 blocks\n"
             "==1== ERROR SUMMARY: 3 errors from 3 contexts (suppressed: 0 from 0)\n")
    r = parse_memcheck(leaky)
    assert (r["errors"], r["definitely"], r["indirectly"], r["invalid"], r["leak_records"],
            r["suppressed"]) == (3, 1024, 48, 1, 2, 1024)
    with pytest.raises(ValueError):
        parse_memcheck("no summary")


@pytest.fixture(scope="module")
def memcheck(plant_fmu: Path, controller_fmu: Path,
             tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, int], str, str]:
    """scripts/valgrind_check.sh on PATHFMU_VALGRIND_SECONDS s of the DLC (controller 1, so the
    LMI synthesis runs under memcheck too): the parsed summary, the full log, the script's stdout."""
    if shutil.which("valgrind") is None:
        pytest.skip("valgrind is not installed")
    master = _master()
    if master is None:
        pytest.skip("pathfmu-master is not built (cargo build -p master)")
    log = tmp_path_factory.mktemp("memcheck") / "memcheck.log"
    proc = subprocess.run(
        ["bash", str(REPO / "scripts" / "valgrind_check.sh"), "--duration", VALGRIND_SECONDS,
         "--fmu-dir", str(plant_fmu.parent), "--master", str(master), "--log", str(log)],
        capture_output=True, text=True, timeout=3000)
    text = log.read_text() if log.is_file() else ""
    assert "ERROR SUMMARY" in text, proc.stdout + proc.stderr
    return parse_memcheck(text), text, proc.stdout


def test_valgrind_finds_no_invalid_access_and_the_run_completes(
        memcheck: tuple[dict[str, int], str, str]) -> None:
    """No invalid read, write or free, no use of uninitialised values, no error other than leak
    records; the master wrote the whole trajectory."""
    summary, text, out = memcheck
    assert summary["invalid"] == 0, text
    assert summary["uninitialised"] == 0, text
    assert summary["errors"] == summary["leak_records"], text
    rows = re.search(r"(\d+) trajectory rows written", out)
    assert rows and int(rows.group(1)) >= int(float(VALGRIND_SECONDS) / 0.01), out


def test_valgrind_finds_no_leak(memcheck: tuple[dict[str, int], str, str]) -> None:
    """0 bytes definitely and indirectly lost, hence no error at all, and nothing hidden by a
    suppression (valgrind_check.sh uses none; valgrind's defaults must not hide pathfmu's)."""
    summary, text, _ = memcheck
    assert summary["definitely"] == 0 and summary["indirectly"] == 0, text
    assert summary["errors"] == 0, text
    assert summary["suppressed"] == 0, text
