#!/usr/bin/env python3
"""Thin wrapper, kept for one release: `python -m pathfmu.make_reference` (the same options)."""

import sys

try:
    from pathfmu.make_reference import main
except ImportError:
    print("make_reference.py: the pathfmu package is not installed in this Python: run "
          "`bash scripts/setup.sh` and use .venv/bin/python", file=sys.stderr)
    sys.exit(4)

print("note: scripts/make_reference.py is kept for one release; use `python -m pathfmu.make_reference`",
      file=sys.stderr)
sys.exit(main())
