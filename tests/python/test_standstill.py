"""PathController with its inputs left at their start values (vx = 0, a vehicle that never
moves; issue 14 item 6): the speed loop's adaptation is frozen below 0.5 m/s
(``control::longitudinal::rbf_smc::V_ADAPT_MIN``), so the mass estimate stays at ``m_nom``
instead of climbing to the band's top (1920 kg = 1.2 m_max in the first release). The integral
of the speed error still acts (bounded by ``int_max`` and ``Fx_max``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu


def test_mass_estimate_does_not_wind_up_at_standstill(controller_fmu: Path) -> None:
    md = read_model_description(str(controller_fmu))
    start = {v.name: v.start for v in md.modelVariables}
    m_nom, fx_max = float(start["m_nom"]), float(start["Fx_max"])
    res = simulate_fmu(str(controller_fmu), stop_time=20.0, start_values={"controller": 3},
                       output=["m_hat", "w5_hat", "Fx_cmd", "vx_ref"])
    # m_hat = 1/tau_hat, tau_hat the normalised-basis sum of equal weights: m_nom to rounding.
    assert np.all(np.abs(res["m_hat"] - m_nom) < 1e-9 * m_nom), \
        f"m_hat from {res['m_hat'].min()} to {res['m_hat'].max()} kg"
    assert np.all(res["w5_hat"] == 0.0)
    # The integral of e_x is not frozen (a vehicle that should start and does not, e.g. held
    # uphill, needs it): Fx_cmd grows with it, inside the force limit and the int_max clamp.
    assert np.all(np.isfinite(res["Fx_cmd"])) and np.all(res["Fx_cmd"] <= fx_max)
