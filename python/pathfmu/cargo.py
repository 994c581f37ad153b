"""Release builds of the checkout's Rust helper binaries (cargo examples and bins), for the
commands that run them: ``pathfmu lmi-crosscheck`` (control's ``lmi_json``) and ``pathfmu bench``
(control's ``step_cost``, master's ``pathfmu-master`` and ``make_batch``)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

from pathfmu import paths
from pathfmu.errors import ToolError


def target_dir() -> Path | None:
    """cargo's target directory: ``$CARGO_TARGET_DIR`` or ``<repo>/target`` (None outside a checkout)."""
    if paths.REPO_ROOT is None:
        return None
    return Path(os.environ.get("CARGO_TARGET_DIR", os.path.join(paths.REPO_ROOT, "target")))


def release_binary(package: str, name: str, kind: str = "example", build: bool = True,
                   no_checkout: str | None = None, missing_hint: str = "", quiet_if_built: bool = False) -> Path:
    """Path of the release build of ``package``'s ``kind`` ("example" or "bin") ``name``.

    With ``build`` cargo builds it first (a no-op when it is up to date), so a stale binary is
    never used; without, the binary is used as it is. :class:`~pathfmu.errors.ToolError` when
    there is no checkout (``no_checkout`` is then the message), no cargo, the build fails, or the
    binary does not exist (``missing_hint`` appended in parentheses). ``quiet_if_built``: when the
    binary is already there, cargo runs with ``--quiet`` (its up-to-date check prints nothing
    into a command's output; errors still show); a first build shows its progress."""
    what = f"{package}'s {name} {kind}"
    target = target_dir()
    if target is None:
        raise ToolError(no_checkout or f"{name} needs a pathfmu checkout (cargo builds {what})")
    sub = ("release", "examples", name) if kind == "example" else ("release", name)
    exe = target.joinpath(*sub)
    if build:
        if shutil.which("cargo") is None:
            raise ToolError(f"cargo is not on PATH (needed to build {what})")
        try:
            quiet = ["--quiet"] if quiet_if_built and exe.is_file() else []
            subprocess.run(["cargo", "build", "--release", *quiet, "-p", package, f"--{kind}", name],
                           cwd=paths.REPO_ROOT, check=True)
        except subprocess.CalledProcessError as exc:
            raise ToolError(f"cargo build of the {name} {kind} failed (exit {exc.returncode})") from exc
    if not exe.is_file():
        raise ToolError(f"{exe} does not exist" + (f" ({missing_hint})" if missing_hint else ""))
    return exe
