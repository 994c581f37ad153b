#!/usr/bin/env python3
"""Thin wrapper, kept for one release: `pathfmu ssp run` (the same options; see `pathfmu --help`)."""

import sys

try:
    from pathfmu.cli import wrapper_main
except ImportError:
    print("pathfmu_ssp.py: the pathfmu package is not installed in this Python: run `bash scripts/setup.sh` "
          "and use .venv/bin/python or .venv/bin/pathfmu", file=sys.stderr)
    sys.exit(4)

wrapper_main(["ssp", "run"], "pathfmu_ssp.py")
