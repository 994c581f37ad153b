#!/usr/bin/env python3
"""Package pathfmu's SSP: ``scenarios/ssp/<name>/SystemStructure.ssd`` + both FMUs → ``target/ssp/<name>.ssp``.

The .ssd is reviewed and kept in git; the .fmu files are build products (``cargo xtask fmu``),
so the archive is too. Run with the project's venv::

    .venv/bin/python scripts/make_ssp.py              # target/ssp/dlc.ssp from target/fmu/*.fmu
    .venv/bin/python scripts/make_ssp.py ramp         # target/ssp/ramp.ssp
    .venv/bin/python scripts/make_ssp.py --fmu-dir DIR --out DIR
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

import pathfmu_fmu as pf
import pathfmu_ssp as ps


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; exit code 2 when the SSD or an FMU is missing."""
    parser = argparse.ArgumentParser(prog="make_ssp.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("name", nargs="?", default="dlc", help="system structure in scenarios/ssp/ (default %(default)s)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--out", type=Path, default=ps.SSP_OUT_DIR, help="output directory (default %(default)s)")
    args = parser.parse_args(argv)
    try:
        path = ps.build_ssp(args.name, fmu_dir=args.fmu_dir, out_dir=args.out)
    except (ps.SspError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
