"""The lateral designs a run selects besides the controller number.

PathController's default (``lateral_design = 2``, ``lqr_actuator = true``) is the
actuator-aware design of docs/controller.md §7; the paper's design (the robust LMI state
feedback of Sect. 3 as corrected by the errata, and the plain LQR baseline) stays selectable by
two parameters. Every place that reproduces the paper names it through :data:`PAPER`, so the
paper's rows do not change when the default does.
"""

from __future__ import annotations

from pathfmu.run import apply_sets
from pathfmu.scenario import Scenario

PAPER: tuple[str, ...] = (
    "controller.lateral_design=1",
    "controller.lqr_actuator=false",
    "controller.sf_v=0.95",
    "controller.lmi_solver=1",
)
"""``--set`` overrides that select the paper's design (controllers 1 and 2), the plain LQR (3),
the paper's speed safety factor (eq. 53: 0.95; the FMU's default is 0.9, docs/controller.md §2.2)
and clarabel as the LMI solver the paper-reproduction figures and reference CSVs were made with
(the FMU's default is the native solver, the same figures to the printed digits, docs/performance.md)."""

DESIGNS: dict[str, tuple[str, ...]] = {"default": (), "paper": PAPER}
"""Design name → ``--set`` overrides."""


def with_design(scenario: Scenario, design: str) -> Scenario:
    """``scenario`` with ``design``'s overrides applied (``default``: unchanged)."""
    try:
        sets = DESIGNS[design]
    except KeyError:
        raise ValueError(f"unknown design {design!r} (one of {', '.join(DESIGNS)})") from None
    return apply_sets(scenario, sets)
