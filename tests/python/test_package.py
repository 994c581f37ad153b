"""The pathfmu package: installed editable from this checkout, no sys.path manipulation anywhere,
scripts/ holds only shell entry points and thin wrappers, and a wheel built from pyproject.toml
carries the scenario files and SSDs so that an install outside the checkout finds them."""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

import pathfmu
from pathfmu import paths
from pathfmu.scenario import SCENARIO_DIR, named_scenarios

REPO = Path(__file__).resolve().parents[2]


def test_the_package_is_this_checkouts() -> None:
    assert Path(pathfmu.__file__).resolve().parent == REPO / "python" / "pathfmu"
    assert paths.REPO_ROOT == REPO
    assert SCENARIO_DIR == REPO / "scripts" / "scenarios"
    assert {"dlc", "ramp"} <= set(named_scenarios())
    assert (paths.ssp_source_dir() / "ramp" / "SystemStructure.ssd").is_file()


def _python_files() -> list[Path]:
    return sorted([*(REPO / "python").rglob("*.py"), *(REPO / "tests" / "python").rglob("*.py"),
                   *(REPO / "scripts").glob("*.py")])


def test_nothing_changes_sys_path_or_imports_files_by_path() -> None:
    bad = []
    for path in _python_files():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Attribute):
                continue
            sys_path = isinstance(node.value, ast.Attribute) and node.value.attr == "path" \
                and getattr(node.value.value, "id", None) == "sys" and node.attr in ("insert", "append", "extend")
            if sys_path or node.attr == "spec_from_file_location":
                bad.append(f"{path.relative_to(REPO)}:{node.lineno}")
    assert not bad, bad


def test_scripts_holds_shell_entry_points_and_thin_wrappers_only() -> None:
    scripts = REPO / "scripts"
    assert {p.name for p in scripts.glob("*.sh")} >= {"setup.sh", "main.sh", "test.sh", "valgrind_check.sh"}
    for path in scripts.glob("*.py"):
        text = path.read_text(encoding="utf-8")
        tree = ast.parse(text)
        defs = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.ClassDef))]
        assert not defs, f"{path.name} defines {[d.name for d in defs]}: package code belongs in python/pathfmu"
        assert len(text.splitlines()) <= 20, f"{path.name} is more than a thin wrapper"
        assert re.search(r"from pathfmu(\.\w+)* import", text), path.name
        assert "kept for one release" in text, path.name


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A wheel of this checkout, built offline with the pinned setuptools (from a copy of what
    pyproject.toml packages, so that the build leaves nothing in the checkout)."""
    src, out = tmp_path_factory.mktemp("src"), tmp_path_factory.mktemp("wheel")
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
    for part in ("python", "scripts/scenarios", "scenarios/ssp"):
        shutil.copytree(REPO / part, src / part, ignore=ignore)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, src / name)
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-build-isolation", "--no-index", "--no-deps",
                           "--disable-pip-version-check", "-q", "-w", str(out), str(src)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (whl,) = out.glob("pathfmu-*.whl")
    return whl


def test_wheel_carries_the_package_the_cli_and_the_data(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as zf:
        names = set(zf.namelist())
        entry_points = next(zf.read(n).decode() for n in names if n.endswith("entry_points.txt"))
    for module in ("pathfmu/cli.py", "pathfmu/fastloop.py", "pathfmu/commands/run.py", "pathfmu/commands/ssp.py"):
        assert module in names, module
    data = {n.split(".data/data/", 1)[1] for n in names if ".data/data/" in n}
    assert {f"share/pathfmu/scenarios/{p.name}" for p in (REPO / "scripts" / "scenarios").glob("*.toml")} <= data
    assert {"share/pathfmu/ssp/dlc/SystemStructure.ssd", "share/pathfmu/ssp/ramp/SystemStructure.ssd"} <= data
    assert "pathfmu = pathfmu.cli:main" in entry_points


def test_an_install_outside_the_checkout_finds_the_installed_scenarios(wheel: Path, tmp_path: Path) -> None:
    """A fresh venv that sees this venv's dependencies (not its editable pathfmu), the wheel
    installed into it, run from a directory that is no checkout."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=300)
    python = venv / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    # a plain path line: this venv's packages, without processing its .pth files (the editable pathfmu)
    Path(site, "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    proc = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-index",
                           "--no-deps", "--disable-pip-version-check", str(wheel)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = subprocess.run([str(python), "-c", "import pathfmu, pathfmu.paths as p; print(pathfmu.__file__); "
                            "print(p.REPO_ROOT); print(p.scenario_dir())"],
                           capture_output=True, text=True, cwd=elsewhere, timeout=120)
    assert where.returncode == 0, where.stderr
    module, root, scenarios = where.stdout.split("\n")[:3]
    assert module.startswith(str(venv)) and root == "None"
    assert Path(scenarios) == venv / "share" / "pathfmu" / "scenarios"
    listed = subprocess.run([str(venv / "bin" / "pathfmu"), "run", "--list"], capture_output=True, text=True,
                            cwd=elsewhere, timeout=120)
    assert listed.returncode == 0, listed.stderr
    assert listed.stdout.split()[0] == "dlc" and "ramp" in listed.stdout
