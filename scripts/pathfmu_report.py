#!/usr/bin/env python3
"""Thin wrapper, kept for one release: `pathfmu main --report-only` (the same options; see `pathfmu --help`)."""

import sys

try:
    from pathfmu.cli import wrapper_main
except ImportError:
    print("pathfmu_report.py: the pathfmu package is not installed in this Python: run `bash scripts/setup.sh` "
          "and use .venv/bin/python or .venv/bin/pathfmu", file=sys.stderr)
    sys.exit(4)

wrapper_main(["main", "--report-only"], "pathfmu_report.py")
