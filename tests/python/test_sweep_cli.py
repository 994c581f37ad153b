"""`pathfmu sweep` and `pathfmu report` on the command line: help, dry run, one-line errors with
the exit codes of the CLI convention."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from pathfmu import cli

PATHFMU = Path(sys.executable).with_name("pathfmu")
SPEC = """
[sweep]
name = "cli"
scenarios = ["dlc"]
controllers = [3, 4]
draws = 3
seed = 1

[random]
"plant.m" = { dist = "uniform", low = 1300, high = 1500 }
"""


def _pathfmu(*args: str, timeout: int = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(PATHFMU), *args], capture_output=True, text=True, timeout=timeout)


def _one_line_error(stderr: str, command: str) -> str:
    assert "Traceback" not in stderr, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"pathfmu {command}: error: "), stderr
    return lines[0]


def _main(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    """``pathfmu ARGS`` in this process: (exit code, stderr)."""
    code = cli.main(list(args))
    return code, capsys.readouterr().err


@pytest.mark.parametrize("name", ["sweep", "report"])
def test_help_has_examples_and_exit_codes(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main([name, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert f"usage: pathfmu {name}" in out and "examples:" in out
    assert f"pathfmu {name}" in out.split("examples:")[1] and "exit codes: 0 success; 1 " in out


def test_dry_run_prints_the_plan(tmp_path: Path, plant_fmu: Path, controller_fmu: Path) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC, encoding="utf-8")
    proc = _pathfmu("sweep", str(spec), "--dry-run", "--out", str(tmp_path / "out"))
    assert proc.returncode == 0, proc.stderr
    assert "6 runs = 1 scenario(s) x 1 variant(s) x 1 grid point(s) x 3 draw(s) x 2 controller(s)" in proc.stdout
    assert proc.stdout.count("pathfmu run dlc --controller") == 6
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("text, message", [
    (SPEC.replace('"plant.m"', '"plant.mass"'), "'mass' is not a variable of VehiclePlant"),
    (SPEC.replace("seed = 1", ""), "seed must be an integer"),
    (SPEC.replace("[random]", "[random"), "cannot parse"),
])
def test_bad_specs_are_usage_errors(tmp_path: Path, text: str, message: str, plant_fmu: Path,
                                    controller_fmu: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(text, encoding="utf-8")
    code, err = _main(capsys, "sweep", str(spec), "--out", str(tmp_path / "out"))
    assert code == 2 and message in _one_line_error(err, "sweep")


def test_unreachable_scheduler_is_a_tool_error(tmp_path: Path, plant_fmu: Path, controller_fmu: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC, encoding="utf-8")
    code, err = _main(capsys, "sweep", str(spec), "--out", str(tmp_path / "out"), "--scheduler",
                      "tcp://127.0.0.1:9", "--connect-timeout", "1")
    assert code == 4 and "cannot reach the dask scheduler at tcp://127.0.0.1:9" in _one_line_error(err, "sweep")


def test_sweep_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = _main(capsys, "sweep", str(tmp_path / "missing.toml"))
    assert code == 2 and "does not exist" in _one_line_error(err, "sweep")
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC, encoding="utf-8")
    code, err = _main(capsys, "sweep", str(spec), "--workers", "2", "--scheduler", "tcp://127.0.0.1:9")
    assert code == 2 and "--workers starts a local cluster" in _one_line_error(err, "sweep")
    code, err = _main(capsys, "sweep", str(spec), "--fmu-dir", str(tmp_path))
    assert code == 3 and "cargo xtask fmu" in _one_line_error(err, "sweep")


def test_report_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = _main(capsys, "report", str(tmp_path / "nothing"))
    assert code == 2 and "does not exist" in _one_line_error(err, "report")
    code, err = _main(capsys, "report", str(tmp_path))
    assert code == 2 and "holds no sweep results" in _one_line_error(err, "report")
    with pytest.raises(SystemExit) as exc:
        cli.main(["report", str(tmp_path), "--map", "plant.m"])
    assert exc.value.code == 2 and "expected two parameters" in capsys.readouterr().err
