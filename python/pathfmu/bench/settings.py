"""How much ``pathfmu bench`` repeats each measurement (the full bench and ``--quick``), and
where it finds the FMUs and the Rust binaries."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

FULL_BATCH_RUNS = 1000
"""Runs of the batch row by default (issue 12's batch: 1,000 DLC runs in ≤ 60 s)."""
QUICK_BATCH_RUNS = 50
"""Runs of the batch row with ``--quick``."""


@dataclass(frozen=True)
class Settings:
    """Repetitions per row group and the inputs of a bench run."""

    synthesis_rounds: int = 5
    """Rounds of the synthesis variants (each round: every variant once, alternating)."""
    reuse_rounds: int = 5
    """Rounds of fresh / second instance / reset + re-initialisation."""
    unzip_rounds: int = 11
    """Extractions of each .fmu (alternating)."""
    step_rounds: int = 11
    """Rounds of the plant and controller step timings."""
    plant_steps: int = 20_000
    """Plant steps per timed pass."""
    master_rounds: int = 5
    """Rounds of the whole-run comparison (Rust master and fmpy runner, controllers 1 and 3)."""
    runner_rounds: int = 7
    """Rounds of the fmpy runner's own time (``pathfmu bench-runner``'s ``--repeat``)."""
    batch_runs: int = FULL_BATCH_RUNS
    """DLC runs of the batch row."""
    fmu_dir: Path | None = None
    """Directory of the packaged FMUs (default :func:`pathfmu.fmu.fmu_dir`)."""
    build: bool = True
    """Build the Rust binaries with cargo first (False: use them as they are)."""


FULL = Settings()
"""The full bench."""
QUICK = Settings(synthesis_rounds=2, reuse_rounds=2, unzip_rounds=3, step_rounds=3, plant_steps=2000,
                 master_rounds=2, runner_rounds=2, batch_runs=QUICK_BATCH_RUNS)
"""``--quick``: a smoke check of every row, few repetitions."""


def settings(quick: bool, batch_runs: int | None = None, fmu_dir: Path | None = None,
             build: bool = True) -> Settings:
    """:data:`FULL` or :data:`QUICK` with the command line's batch size, FMU directory and build choice."""
    base = QUICK if quick else FULL
    return replace(base, batch_runs=batch_runs or base.batch_runs, fmu_dir=fmu_dir, build=build)
