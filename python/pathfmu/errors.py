"""pathfmu's error classes and the exit codes of the ``pathfmu`` command line.

Exit codes (every subcommand):

====  =========================================================================================
0     success
1     the work ran but failed its check: a run left its corridor or stopped early, a soak grew
      beyond its bound, validation found problems, a cross-check disagreed
2     usage error: bad command line, unknown or invalid scenario, malformed ``--set``
3     FMU error: an FMU is missing or unreadable, an FMI call failed (e.g. an infeasible LMI
      synthesis at initialization), an SSP cannot be built or run
4     a required external tool or optional dependency is missing or failed (cargo, nm, libcosim)
70    internal error (a bug in pathfmu: the traceback is printed)
130   interrupted (Ctrl-C)
====  =========================================================================================

A user error is printed as one line ``pathfmu <command>: error: <what>`` on stderr, with no
Python traceback.
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_USAGE = 2
EXIT_FMU = 3
EXIT_TOOL = 4
EXIT_INTERNAL = 70
EXIT_INTERRUPTED = 130

EXIT_CODES: dict[int, str] = {
    EXIT_OK: "success",
    EXIT_CHECK_FAILED: "the work ran but failed its check (corridor left, run stopped early, "
                       "soak growth over its bound, validation problems, cross-check disagreement)",
    EXIT_USAGE: "usage error (command line, scenario file, --set)",
    EXIT_FMU: "FMU error (FMU missing or unreadable, failed FMI call, SSP cannot be built or run)",
    EXIT_TOOL: "a required tool or optional dependency is missing or failed (cargo, nm, libcosim)",
    EXIT_INTERNAL: "internal error (a bug: traceback printed)",
    EXIT_INTERRUPTED: "interrupted",
}
"""Exit code → meaning, as printed by ``pathfmu --help``."""


class PathfmuError(Exception):
    """Base of the errors the command line reports as one line; ``exit_code`` says which."""

    exit_code = EXIT_CHECK_FAILED


class UsageError(PathfmuError):
    """The command line or an input file is wrong (exit code 2)."""

    exit_code = EXIT_USAGE


class FmuError(PathfmuError):
    """An FMU is missing or unreadable, or an FMI call failed (exit code 3)."""

    exit_code = EXIT_FMU


class FmuNotFoundError(FmuError, FileNotFoundError):
    """A packaged FMU file does not exist (also a ``FileNotFoundError``)."""


class ToolError(PathfmuError):
    """A required external tool or optional dependency is missing or failed (exit code 4)."""

    exit_code = EXIT_TOOL
