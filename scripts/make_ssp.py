#!/usr/bin/env python3
"""Thin wrapper, kept for one release: `pathfmu ssp build` (the same options; see `pathfmu --help`)."""

import sys

try:
    from pathfmu.cli import wrapper_main
except ImportError:
    print("make_ssp.py: the pathfmu package is not installed in this Python: run `bash scripts/setup.sh` "
          "and use .venv/bin/python or .venv/bin/pathfmu", file=sys.stderr)
    sys.exit(4)

wrapper_main(["ssp", "build"], "make_ssp.py")
