"""Parameter sweeps and Monte Carlo studies of the two FMUs on dask.distributed.

``pathfmu sweep SPEC.toml`` (:mod:`pathfmu.commands.sweep`) and ``pathfmu report``
(:mod:`pathfmu.commands.report`); the spec format and the results are documented in
``docs/sweeps.md``. The modules:

- :mod:`~pathfmu.sweep.spec` — the spec file: base scenarios, controllers, fixed values, grid,
  seeded random draws, derived expressions, variants;
- :mod:`~pathfmu.sweep.expr` — the small expression language of derived parameters (no ``eval``);
- :mod:`~pathfmu.sweep.plan` — the expansion into runs, their ids and replay commands;
- :mod:`~pathfmu.sweep.worker` — the worker side: FMUs extracted once per worker, one
  instrumented run per task, every outcome a result row;
- :mod:`~pathfmu.sweep.store` — the results directory (Parquet parts, compaction, resume);
- :mod:`~pathfmu.sweep.engine` — the client side on dask.distributed (cluster, retries of runs
  whose worker died, incremental writing);
- :mod:`~pathfmu.sweep.report` and :mod:`~pathfmu.sweep.figures` — tables and plots of the
  results.
"""
