"""The ``pathfmu`` command line: one entry point, one module per subcommand.

A subcommand is a module in :mod:`pathfmu.commands` that defines

- ``NAME`` — the subcommand as typed (``"run"``, ``"lmi-crosscheck"``, …);
- ``HELP`` — one line for ``pathfmu --help``;
- ``EXAMPLES`` — example invocations, one per line, shown under "examples:" in its ``--help``;
- ``EXIT_CHECK`` — what exit code 1 means for it;
- ``configure(parser)`` — adds its arguments to its ``argparse`` parser;
- ``execute(args) -> int`` — does the work and returns the exit code;

and optionally ``EPILOG`` (more help text before the examples). Its docstring is the
description in its ``--help``. :func:`commands` finds every such module, so adding a subcommand
is adding one module. Errors: a :class:`~pathfmu.errors.PathfmuError` (and the other user errors
listed in :func:`exit_code_of`) become one line on stderr and the exit code of
:mod:`pathfmu.errors`; anything else is a bug and prints its traceback (exit code 70).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
import traceback
from types import ModuleType
from typing import Sequence

from fmpy.fmi1 import FMICallException

import pathfmu
from pathfmu import commands as _commands_pkg
from pathfmu.errors import (
    EXIT_CODES,
    EXIT_FMU,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_USAGE,
    PathfmuError,
)

REQUIRED = ("NAME", "HELP", "EXAMPLES", "EXIT_CHECK", "configure", "execute")
"""What a module of :mod:`pathfmu.commands` must define to be a subcommand."""


def commands() -> list[ModuleType]:
    """The subcommand modules of :mod:`pathfmu.commands`, sorted by name.

    Raises ``TypeError`` naming the module and what it lacks if a module there is not a complete
    subcommand (a half-written command is a bug, not something to skip silently).
    """
    found = []
    for info in pkgutil.iter_modules(_commands_pkg.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{_commands_pkg.__name__}.{info.name}")
        missing = [a for a in REQUIRED if not hasattr(module, a)]
        if missing:
            raise TypeError(f"{module.__name__} is not a pathfmu subcommand: it lacks {missing}")
        found.append(module)
    names = [m.NAME for m in found]
    if len(set(names)) != len(names):
        raise TypeError(f"two subcommand modules share a NAME: {sorted(names)}")
    return sorted(found, key=lambda m: m.NAME)


def _exit_codes_text() -> str:
    return "\n".join(f"  {code:<3d} {meaning}" for code, meaning in EXIT_CODES.items())


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with one sub-parser per subcommand module."""
    mods = commands()
    parser = argparse.ArgumentParser(
        prog="pathfmu",
        description="pathfmu: run, check and benchmark the PathController and VehiclePlant FMUs "
                    "(FMI 2.0 co-simulation, driven through fmpy).",
        epilog="subcommands have their own help: pathfmu <subcommand> --help\n\n"
               "examples:\n" + "\n".join(f"  {m.EXAMPLES.strip().splitlines()[0]}" for m in mods)
               + "\n\nexit codes (every subcommand):\n" + _exit_codes_text(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"pathfmu {pathfmu.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="<subcommand>", required=True)
    for module in mods:
        epilog = getattr(module, "EPILOG", "").rstrip()
        examples = "\n".join(f"  {line.strip()}" for line in module.EXAMPLES.strip().splitlines())
        exit_text = (f"exit codes: 0 success; 1 {module.EXIT_CHECK}; 2 usage error; 3 FMU error; "
                     "4 missing tool (pathfmu --help lists them all)")
        p = sub.add_parser(
            module.NAME,
            help=module.HELP,
            description=(module.__doc__ or module.HELP).strip(),
            epilog=(epilog + "\n\n" if epilog else "") + "examples:\n" + examples + "\n\n" + exit_text,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        module.configure(p)
        p.set_defaults(_module=module)
    return parser


def exit_code_of(exc: BaseException) -> int | None:
    """The exit code of a user error, or None for an unexpected exception (a bug).

    User errors: :class:`~pathfmu.errors.PathfmuError` (its own code), a scenario error (2),
    an SSP error and a failed FMI call (3), a file named on the command line that does not
    exist (2).
    """
    from pathfmu.scenario import ScenarioError
    from pathfmu.ssp import SspError

    if isinstance(exc, PathfmuError):
        return exc.exit_code
    if isinstance(exc, ScenarioError):
        return EXIT_USAGE
    if isinstance(exc, (SspError, FMICallException)):
        return EXIT_FMU
    if isinstance(exc, FileNotFoundError):
        return EXIT_USAGE
    return None


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pathfmu`` console script; returns the exit code.

    ``--help`` and argparse's usage errors raise ``SystemExit`` (0 and 2) as usual.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    module = args._module
    prog = f"pathfmu {module.NAME}"
    try:
        return int(module.execute(args))
    except KeyboardInterrupt:
        print(f"\n{prog}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:  # noqa: BLE001 - user errors become one line, bugs a traceback
        code = exit_code_of(exc)
        if code is None:
            traceback.print_exc()
            print(f"{prog}: internal error: {type(exc).__name__}: {exc} (a bug in pathfmu; "
                  "the traceback is above)", file=sys.stderr)
            return EXIT_INTERNAL
        message = " ".join(str(exc).split())  # one line
        print(f"{prog}: error: {message}", file=sys.stderr)
        return code


def wrapper_main(subcommand: Sequence[str], old_name: str) -> None:
    """``sys.exit`` of ``pathfmu <subcommand...> <sys.argv[1:]>``, for the thin wrappers in
    ``scripts/`` kept for one release (``old_name`` is the wrapper's file, for the notice)."""
    print(f"note: scripts/{old_name} is kept for one release; use `pathfmu {' '.join(subcommand)}`",
          file=sys.stderr)
    sys.exit(main([*subcommand, *sys.argv[1:]]))
