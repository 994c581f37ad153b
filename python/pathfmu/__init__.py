"""pathfmu's Python side: drive the PathController and VehiclePlant FMUs with fmpy.

Modules: :mod:`~pathfmu.fmu` (one FMU instance by variable name), :mod:`~pathfmu.scenario`
(scenario files), :mod:`~pathfmu.cosim` and :mod:`~pathfmu.fastloop` (the coupling loop),
:mod:`~pathfmu.run` (one scenario run with metrics and outputs), :mod:`~pathfmu.metrics`,
:mod:`~pathfmu.paper` and :mod:`~pathfmu.report` (the paper reproduction and its report),
:mod:`~pathfmu.ssp` (the SSPs with fmpy.ssp and libcosim), :mod:`~pathfmu.soak`,
:mod:`~pathfmu.lmi_cvxpy` (the cvxpy cross-check of the LMI synthesis),
:mod:`~pathfmu.bench_runner`. The command line is ``pathfmu`` (:mod:`pathfmu.cli`).
"""

__version__ = "0.1.0"
