#!/usr/bin/env python3
"""Thin wrapper, kept for one release: `pathfmu lmi-crosscheck --cvxpy-only` (prints the cvxpy
result as JSON, as this script did), or with --bench `pathfmu lmi-crosscheck --bench`."""

import sys

try:
    from pathfmu.cli import wrapper_main
except ImportError:
    print("lmi_cvxpy.py: the pathfmu package is not installed in this Python: run `bash scripts/setup.sh` "
          "and use .venv/bin/python or .venv/bin/pathfmu", file=sys.stderr)
    sys.exit(4)

wrapper_main(["lmi-crosscheck"] if "--bench" in sys.argv[1:] else ["lmi-crosscheck", "--cvxpy-only"], "lmi_cvxpy.py")
