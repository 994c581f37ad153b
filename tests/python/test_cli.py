"""The `pathfmu` command line: subcommands and their help, exit codes, one-line errors, the thin
wrappers in scripts/ (kept for one release)."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from pathfmu import cli
from pathfmu import fmu as pf
from pathfmu.errors import EXIT_CODES

REPO = Path(__file__).resolve().parents[2]
PATHFMU = Path(sys.executable).with_name("pathfmu")
TODAY = {"run", "main", "ssp", "validate", "soak", "lmi-crosscheck", "bench-runner", "bench"}
"""The subcommands for what exists today (sweep, report and leaderboard come with their work)."""


def _pathfmu(*args: str, cwd: Path | None = None, timeout: int = 600) -> subprocess.CompletedProcess[str]:
    assert PATHFMU.is_file(), f"the pathfmu console script is missing beside {sys.executable} (scripts/setup.sh)"
    return subprocess.run([str(PATHFMU), *args], capture_output=True, text=True, timeout=timeout, cwd=cwd)


def _one_line_error(proc: subprocess.CompletedProcess[str], command: str) -> str:
    """The stderr of a user error: one line ``pathfmu <command>: error: ...``, no traceback."""
    assert "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"pathfmu {command}: error: "), lines[0]
    return lines[0]


def test_every_subcommand_of_today_is_there() -> None:
    assert TODAY <= {m.NAME for m in cli.commands()}


@pytest.mark.parametrize("name", sorted(TODAY))
def test_subcommand_help_has_examples_and_exit_codes(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main([name, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert f"usage: pathfmu {name}" in out
    assert "examples:" in out and f"pathfmu {name}" in out.split("examples:")[1]
    assert "exit codes: 0 success; 1 " in out


def test_top_level_help_lists_subcommands_and_every_exit_code() -> None:
    proc = _pathfmu("--help")
    assert proc.returncode == 0
    for name in TODAY:
        assert name in proc.stdout
    for code, meaning in EXIT_CODES.items():
        assert f"{code:<3d} {meaning}" in proc.stdout


def test_python_dash_m_and_version() -> None:
    proc = subprocess.run([sys.executable, "-m", "pathfmu", "--version"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("pathfmu ")


def test_usage_errors_exit_2_with_one_line() -> None:
    proc = _pathfmu("run", "no_such_scenario")
    assert proc.returncode == 2
    assert "no_such_scenario" in _one_line_error(proc, "run")
    proc = _pathfmu("run", "dlc", "--set", "plant.m")
    assert proc.returncode == 2
    assert "section.key=value" in _one_line_error(proc, "run")
    proc = _pathfmu("ssp", "build", "no_such_ssp")
    assert proc.returncode == 2
    assert "known: ['dlc', 'ramp']" in _one_line_error(proc, "ssp")
    proc = _pathfmu("run", "--controller", "one")  # argparse's own usage error
    assert proc.returncode == 2 and "invalid int value" in proc.stderr


def test_missing_fmu_exits_3(tmp_path: Path) -> None:
    proc = _pathfmu("run", "dlc", "--fmu-dir", str(tmp_path))
    assert proc.returncode == 3
    assert "cargo xtask fmu" in _one_line_error(proc, "run")
    proc = _pathfmu("validate", str(tmp_path / "Nothing.fmu"))
    assert proc.returncode == 3
    _one_line_error(proc, "validate")


def test_fmu_error_in_initialization_exits_3_with_the_fmus_reason(plant_fmu: Path, controller_fmu: Path,
                                                                 tmp_path: Path) -> None:
    # vx_min > vx_max: a rule of the LQR's speed range (controller 3 reads it; m_min > m_max,
    # which only controller 1's robust box orders, would be accepted here)
    proc = _pathfmu("run", "dlc", "--controller", "3", "--set", "controller.vx_min=40", "--set",
                    "controller.vx_max=35", "--fmu-dir", str(plant_fmu.parent), "--out", str(tmp_path))
    assert proc.returncode == 3
    line = _one_line_error(proc, "run")
    assert "fmi2ExitInitializationMode failed with status 3 (error)" in line and "vx_max" in line


def test_run_that_leaves_its_corridor_exits_1(plant_fmu: Path, controller_fmu: Path, tmp_path: Path) -> None:
    proc = _pathfmu("run", "dlc", "--controller", "3", "--duration", "2", "--corridor", "0.001",
                    "--fmu-dir", str(plant_fmu.parent), "--out", str(tmp_path))
    assert proc.returncode == 1, proc.stderr
    assert "corridor +-0.001 m: FAIL" in proc.stdout
    assert json.loads((tmp_path / "dlc_ctrl3.json").read_text())["metrics"]["corridor_pass"] is False


def test_run_stopped_by_an_fmu_error_exits_1_with_the_reason(plant_fmu: Path, controller_fmu: Path,
                                                            tmp_path: Path) -> None:
    proc = _pathfmu("run", "dlc", "--controller", "3", "--set", "scenario.stop_at_path_end=false",
                    "--set", "controller.path_end_mode=2", "--duration", "10.2", "--fmu-dir", str(plant_fmu.parent), "--out", str(tmp_path))
    assert proc.returncode == 1
    assert "run stopped early: step 1003" in proc.stderr and "fmi2DoStep failed with status 2 (discard)" in proc.stderr
    summary = json.loads((tmp_path / "dlc_ctrl3.json").read_text())
    assert summary["completed_steps"] == 1003 and summary["error"]


def test_progress_bar_only_when_asked_or_on_a_terminal(plant_fmu: Path, controller_fmu: Path, tmp_path: Path) -> None:
    args = ("run", "dlc", "--controller", "3", "--duration", "0.5", "--fmu-dir", str(plant_fmu.parent),
            "--out", str(tmp_path))
    quiet = _pathfmu(*args)  # stderr is a pipe: no bar
    assert quiet.returncode == 0 and "%" not in quiet.stderr
    forced = _pathfmu(*args, "--progress", "on")
    assert forced.returncode == 0 and forced.stderr.rstrip().endswith("100%")


def test_internal_errors_print_the_traceback_and_exit_70(monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    from pathfmu.commands import run as run_command

    def broken(args: object) -> int:
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(run_command, "execute", broken)
    assert cli.main(["run"]) == 70
    err = capsys.readouterr().err
    assert "Traceback" in err and "pathfmu run: internal error: ZeroDivisionError: a bug" in err

    def interrupted(args: object) -> int:
        raise KeyboardInterrupt

    monkeypatch.setattr(run_command, "execute", interrupted)
    assert cli.main(["run"]) == 130


def test_validate_passes_both_fmus(plant_fmu: Path, controller_fmu: Path) -> None:
    proc = _pathfmu("validate", "--fmu-dir", str(plant_fmu.parent))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for check in ("fmpy", "structure", "contract", "symbols", "libraries", "smoke"):
        assert proc.stdout.count(f"  {check}: ok") == 2, proc.stdout
    assert proc.stdout.rstrip().endswith("no problems found")


def _copy_with(fmu: Path, out: Path, replace: dict[str, bytes | None]) -> Path:
    """A copy of the FMU with members replaced (None: left out)."""
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            if item.filename in replace:
                if replace[item.filename] is not None:
                    dst.writestr(item, replace[item.filename])
            else:
                dst.writestr(item, src.read(item))
    return out


def test_validate_finds_a_broken_contract_and_a_missing_binary(plant_fmu: Path, tmp_path: Path) -> None:
    with zipfile.ZipFile(plant_fmu) as zf:
        xml = zf.read("modelDescription.xml").decode()
    assert 'name="delta_cmd"' in xml
    renamed = _copy_with(plant_fmu, tmp_path / "VehiclePlant.fmu",
                         {"modelDescription.xml": xml.replace('name="delta_cmd"', 'name="steer_cmd"').encode()})
    proc = _pathfmu("validate", str(renamed), "--no-smoke")
    assert proc.returncode == 1
    assert "contract: FAIL: no variable 'delta_cmd'" in proc.stdout and "smoke: skipped" in proc.stdout
    (tmp_path / "nobin").mkdir()
    nobin = _copy_with(plant_fmu, tmp_path / "nobin" / "VehiclePlant.fmu",
                       {f"binaries/linux64/{pf.PLANT_NAME}.so": None})
    proc = _pathfmu("validate", str(nobin))
    assert proc.returncode == 1
    assert f"structure: FAIL: binaries/linux64/{pf.PLANT_NAME}.so is missing" in proc.stdout
    assert "smoke: FAIL" in proc.stdout


def test_validate_refuses_a_file_that_is_no_fmu(tmp_path: Path) -> None:
    bogus = tmp_path / "Bogus.fmu"
    bogus.write_text("not a zip archive")
    proc = _pathfmu("validate", str(bogus))
    assert proc.returncode == 3
    assert "cannot be read as an FMU" in _one_line_error(proc, "validate")


# --- the thin wrappers in scripts/ --------------------------------------------------------------

def _wrapper(name: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(REPO / "scripts" / name), *args], capture_output=True,
                          text=True, timeout=600)


def test_wrapper_pathfmu_run_forwards_to_the_cli() -> None:
    proc = _wrapper("pathfmu_run.py", "--list")
    assert proc.returncode == 0
    assert proc.stdout.split()[0] == "dlc" and "ramp" in proc.stdout
    assert "kept for one release; use `pathfmu run`" in proc.stderr


def test_wrapper_make_ssp_builds_the_archive(plant_fmu: Path, controller_fmu: Path, tmp_path: Path) -> None:
    proc = _wrapper("make_ssp.py", "ramp", "--fmu-dir", str(plant_fmu.parent), "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    with zipfile.ZipFile(tmp_path / "ramp.ssp") as zf:
        assert {"SystemStructure.ssd", "resources/VehiclePlant.fmu", "resources/PathController.fmu"} <= set(zf.namelist())


@pytest.mark.parametrize("name, subcommand", [
    ("pathfmu_main.py", "main"), ("pathfmu_ssp.py", "ssp run"), ("pathfmu_report.py", "main"),
    ("soak.py", "soak"), ("lmi_cvxpy.py", "lmi-crosscheck"),
])
def test_every_wrapper_shows_its_subcommands_help(name: str, subcommand: str) -> None:
    proc = _wrapper(name, "--help")
    assert proc.returncode == 0, proc.stderr
    assert f"usage: pathfmu {subcommand}" in proc.stdout


def test_wrapper_make_reference_runs_the_module() -> None:
    proc = _wrapper("make_reference.py", "--help")
    assert proc.returncode == 0 and "usage: python -m pathfmu.make_reference" in proc.stdout


def test_report_only_without_runs_is_a_usage_error(tmp_path: Path) -> None:
    proc = _pathfmu("main", "--report-only", "--results", str(tmp_path), "--no-stiffness")
    assert proc.returncode == 2
    assert "run `pathfmu main` first" in _one_line_error(proc, "main")
