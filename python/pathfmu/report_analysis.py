"""Analysis sections of the paper-reproduction report: the lateral feedback split into its
terms, the longitudinal loop, the sensitivity variants, the model mismatch (with the plant's
measured cornering stiffness) and the findings that rest on them. Every statement is computed
from the recorded runs (:mod:`pathfmu.report_runs`)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from pathfmu import fmu as pf
from pathfmu.report_runs import PAPER_RATIOS, Run, fmt, load_runs, md_table, ratio_pct

FEEDBACK_STATES = ("ey", "epsi", "vy", "r")
FEEDBACK_COLUMNS = ("e_y", "e_psi", "vy", "r")


def scheduled_gain(cp: dict[str, Any], vx: np.ndarray) -> np.ndarray | None:
    """K(vx) = Σ h_i K_i with the corrected weights of errata 8 (rows: samples, columns: states).

    Vertex order as the FMU declares it: K1 (vx_min, 1/vx_min), K2 (vx_min, 1/vx_max),
    K3 (vx_max, 1/vx_min), K4 (vx_max, 1/vx_max).
    """
    keys = [f"K{i}_{x}" for i in range(1, 5) for x in FEEDBACK_STATES]
    if not all(k in cp for k in keys) or not cp.get("gamma_star"):
        return None
    K = np.array([[cp[f"K{i}_{x}"] for x in FEEDBACK_STATES] for i in range(1, 5)])
    vmin, vmax = float(cp["vx_min"]), float(cp["vx_max"])
    v = np.clip(vx, vmin, vmax)
    g_min = (vmax - v) / (vmax - vmin)
    w_min = (1.0 / v - 1.0 / vmax) / (1.0 / vmin - 1.0 / vmax)
    H = np.stack([g_min * w_min, g_min * (1 - w_min), (1 - g_min) * w_min, (1 - g_min) * (1 - w_min)], axis=1)
    return H @ K


def feedback_analysis(name: str, runs: dict[int, Run]) -> list[str]:
    """Split δ_fb into its four state terms (validated against the recorded δ_fb)."""
    rows, steady = [], []
    for c in sorted(runs):
        d, cp = runs[c].data, runs[c].summary["controller_parameters"]
        Kv = scheduled_gain(cp, d["vx"])
        if Kv is None:
            continue
        X = np.stack([d[col] for col in FEEDBACK_COLUMNS], axis=1)
        terms = Kv * X
        err = float(np.max(np.abs(terms.sum(axis=1) - d["delta_fb"])))
        if err > 1e-9:
            rows.append([str(c), f"reconstruction off by {err:.2e} rad: skipped", "", "", "", ""])
            continue
        rms_terms = np.sqrt(np.mean(terms**2, axis=0))
        rows.append([str(c), *[fmt(math.degrees(v), 3) for v in rms_terms],
                     fmt(math.degrees(float(np.sqrt(np.mean(d["delta_fb"] ** 2)))), 3)])
        kmax = float(np.max(np.abs(d["kappa"])))
        arc = np.abs(d["kappa"]) >= 0.995 * kmax
        # a constant-curvature stretch of at least 2 s (the ramp's arc; the DLC has none)
        if kmax > 0 and np.sum(arc) * float(d["time"][1] - d["time"][0]) >= 2.0:
            mean_terms = np.mean(terms[arc], axis=0)
            steady.append([str(c), *[fmt(math.degrees(v), 3) for v in mean_terms],
                           fmt(math.degrees(float(np.mean(d["delta_fb"][arc]))), 3),
                           fmt(math.degrees(float(np.mean(d["delta_ffw"][arc]))), 3),
                           fmt(float(np.mean(d["e_y"][arc])), 3), fmt(math.degrees(float(np.mean(d["e_psi"][arc]))), 3)])
    if not rows:
        return []
    lines = [f"Lateral feedback of the LMI controllers on `{name}`, split into its terms K_j(vx)·x_j "
             "(K(vx) rebuilt from the reported vertex gains with the errata-8 weights; the sum matches the "
             "recorded `delta_fb` to < 1e-9 rad). RMS over the run, in degrees of road-wheel angle:", ""]
    lines += md_table(["ctrl", "K_ey·e_y", "K_epsi·e_psi", "K_vy·v_y", "K_r·r", "δ_fb"], rows) + [""]
    if steady:
        lines += ["Means on the constant-curvature arc (|κ| ≥ 99.5 % of its maximum), degrees unless stated. "
                  "In a steady turn v_y and r are not zero, so their feedback terms must be balanced by a "
                  "standing e_y and e_psi (errata 15); the larger the gains on r and v_y, the larger the "
                  "standing lateral error:", ""]
        lines += md_table(["ctrl", "K_ey·e_y", "K_epsi·e_psi", "K_vy·v_y", "K_r·r", "δ_fb", "δ_ffw",
                            "e_y [m]", "e_psi"], steady) + [""]
    return lines


def longitudinal_analysis(name: str, runs: dict[int, Run], true_mass: float | None) -> list[str]:
    """Mass estimate and speed-error bias per controller."""
    rows = []
    for c in sorted(runs):
        d = runs[c].data
        ev = d["vx"] - d["vx_ref"]
        rows.append([str(c), fmt(float(d["m_hat"][0]), 5), fmt(float(d["m_hat"][-1]), 5),
                     fmt(float(d["w5_hat"][-1]), 3), fmt(float(np.mean(ev)), 3),
                     fmt(float(np.max(np.abs(d["ax"]))) if "ax" in d.dtype.names else None, 3)])
    lines = [f"Longitudinal loop on `{name}` (true plant mass {fmt(true_mass)} kg; controller 2 keeps m_nom):", ""]
    lines += md_table(["ctrl", "m_hat start [kg]", "m_hat end [kg]", "w5_hat end [m/s²]", "mean e_v [m/s]",
                        "max |a_x| [m/s²]"], rows) + [""]
    return lines


def sensitivity_section(results: Path, base: dict[str, dict[int, Run]]) -> list[str]:
    """Ratios ctrl1/ctrl2 of the variants written by ``pathfmu main`` under results/sensitivity."""
    root = results / "sensitivity"
    if not root.is_dir():
        return []
    rows = []
    for vdir in sorted(p for p in root.iterdir() if p.is_dir()):
        meta_path = vdir / "variant.json"
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {"description": vdir.name}
        vruns = load_runs(vdir)
        for name in base:
            r1 = vruns.get(name, {}).get(1) or base[name].get(1)
            r2 = vruns.get(name, {}).get(2) or base[name].get(2)
            if r1 is None or r2 is None:
                continue
            ratios = [ratio_pct(r1.metrics[k], r2.metrics[k]) for k in ("rms_ev", "rms_ey", "rms_epsi")]
            rows.append([meta.get("description", vdir.name), name, *[f"{fmt(v, 4)} %" for v in ratios],
                         "PASS" if (r1.metrics["corridor_pass"] and r2.metrics["corridor_pass"]) else "FAIL"])
    if not rows:
        return []
    lines = ["## Sensitivity of the ratios to single design choices", "",
             "Each row changes one thing against the scenario files and reruns controllers 1 and 2 (a row that "
             "changes only controller 2 reuses the baseline controller 1 run). These are not tuning attempts: "
             "they show how much the ctrl1/ctrl2 ratios depend on choices the paper does not report.", ""]
    for name in reversed(list(base)):
        m1, m2 = base[name].get(1), base[name].get(2)
        if m1 and m2:
            ratios = [ratio_pct(m1.metrics[k], m2.metrics[k]) for k in ("rms_ev", "rms_ey", "rms_epsi")]
            rows.insert(0, ["baseline (the scenario files)", name, *[f"{fmt(v, 4)} %" for v in ratios],
                            "PASS" if (m1.metrics["corridor_pass"] and m2.metrics["corridor_pass"]) else "FAIL"])
    paper_rows = [["paper", n, *[f"{v:.2f} %" for v in PAPER_RATIOS[n]], "–"] for n in base if n in PAPER_RATIOS]
    lines += md_table(["variant", "scenario", "velocity", "lateral", "heading", "corridor (both)"], paper_rows + rows) + [""]
    return lines


def mismatch_section(runs_by_scenario: dict[str, dict[int, Run]], stiffness: list[dict[str, float]] | None) -> list[str]:
    """Mass, inertia and cornering-stiffness mismatch between the plant and the controller."""
    any_run = next(iter(next(iter(runs_by_scenario.values())).values())).summary
    cp, pp = any_run["controller_parameters"], any_run["plant_parameters"]
    lines = ["## Model mismatch (truth = VehiclePlant, belief = PathController)", ""]
    rows = []
    for label, pk, ck in (("mass [kg]", "m", "m_nom"), ("yaw inertia [kg·m²]", "Iz", "Iz_nom"),
                          ("lf [m]", "lf", "lf"), ("lr [m]", "lr", "lr")):
        if pk in pp and ck in cp:
            rows.append([label, fmt(pp[pk], 6), fmt(cp[ck], 6), f"{100 * (pp[pk] / cp[ck] - 1):+.1f} %"])
    lines += md_table(["quantity", "plant", "controller nominal", "plant vs nominal"], rows) + [""]
    outside = []
    for label, pk, lo, hi in (("mass", "m", "m_min", "m_max"), ("yaw inertia", "Iz", "Iz_min", "Iz_max")):
        if pk in pp and lo in cp and hi in cp and not (cp[lo] <= pp[pk] <= cp[hi]):
            outside.append(f"the plant's {label} {fmt(pp[pk])} lies **outside** controller 1's design interval "
                           f"[{fmt(cp[lo])}, {fmt(cp[hi])}]")
    if outside:
        lines += ["Note: " + "; ".join(outside) + " (the plant's default yaw inertia is the total-vehicle value; "
                  "controller 1's robustness certificate does not cover it). Kept as is: the scenario files do "
                  "not override the plant's inertia.", ""]
    if "m_min" in cp and "m_max" in cp:
        lines.append(f"Controller 1's robust design covers m ∈ [{fmt(cp['m_min'])}, {fmt(cp['m_max'])}] kg, "
                     f"Iz ∈ [{fmt(cp.get('Iz_min'))}, {fmt(cp.get('Iz_max'))}] kg·m², cornering stiffness "
                     f"±{100 * float(cp.get('C_unc', math.nan)):.0f} % around Cf0 = {fmt(cp.get('Cf0'))}, "
                     f"Cr0 = {fmt(cp.get('Cr0'))} N/rad; controller 2's design has only the ±C_unc "
                     "cornering-stiffness uncertainty at m_nom, Iz_nom.")
        lines.append("")
    if stiffness:
        lines += ["Cornering stiffness of the plant (`model` = 2, MF 5.2 tyres, with the scenario's "
                  f"`tyre_lky` = {fmt(pp.get('tyre_lky'))}) measured by steady "
                  "turns of VehiclePlant alone at 25 m/s, μ = 1 (axle force from the steady-state balance "
                  "F_yf = m·a_y·lr/L, F_yr = m·a_y·lf/L, divided by the mean slip angle of the axle's two "
                  "wheels), compared with the controller's nominal:", ""]
        rows = []
        for s in stiffness:
            rows.append([fmt(s["ay"], 3), fmt(s["Cf"], 5), f"{100 * (s['Cf'] / cp['Cf0'] - 1):+.1f} %",
                         fmt(s["Cr"], 5), f"{100 * (s['Cr'] / cp['Cr0'] - 1):+.1f} %"])
        lines += md_table(["a_y [m/s²]", "plant Cf [N/rad]", "vs Cf0", "plant Cr [N/rad]", "vs Cr0"], rows) + [""]
        cu = float(cp.get("C_unc", math.nan))
        beyond = [s for s in stiffness if abs(s["Cf"] / cp["Cf0"] - 1) > cu or abs(s["Cr"] / cp["Cr0"] - 1) > cu]
        if beyond:
            lines += [f"At a_y ≥ {fmt(min(b['ay'] for b in beyond), 3)} m/s² the effective stiffness leaves the "
                      f"±{100 * cu:.0f} % band of the robust designs.", ""]
    return lines


def measure_cornering_stiffness(plant_fmu: Path, plant_params: dict[str, Any],
                                deltas_deg: Sequence[float] = (0.25, 1.0, 2.0)) -> list[dict[str, float]]:
    """Effective axle cornering stiffness of the plant in steady turns at 25 m/s (see report)."""
    info = pf.load_info(plant_fmu)
    settable = set(info.names("parameter")) - {"X0", "Y0", "psi0", "vx0"}
    start = {k: v for k, v in plant_params.items() if k in settable}
    start["vx0"] = 25.0
    out = []
    names = ["vx", "ay", "alpha_fl", "alpha_fr", "alpha_rl", "alpha_rr", "r"]
    m, lf, lr = float(start["m"]), float(start["lf"]), float(start["lr"])
    L = lf + lr
    for d in deltas_deg:
        with pf.Slave(info, instance_name="stiffness") as plant:
            plant.initialize(start, 0.0, None, init_inputs={"delta_cmd": 0.0, "Fx_cmd": 0.0, "mu": 1.0, "grade": 0.0})
            h = 0.01
            for k in range(600):
                vx = plant.get_reals(["vx"])[0]
                # hold ~25 m/s against drag and rolling resistance with a simple P loop on Fx
                plant.set({"delta_cmd": math.radians(d), "Fx_cmd": 2000.0 * (25.0 - vx) + 400.0})
                plant.do_step(k * h, h)
            v = dict(zip(names, plant.get_reals(names)))
        ay = v["ay"]
        af = 0.5 * (abs(v["alpha_fl"]) + abs(v["alpha_fr"]))
        ar = 0.5 * (abs(v["alpha_rl"]) + abs(v["alpha_rr"]))
        out.append({"delta_deg": d, "ay": ay, "Cf": m * abs(ay) * lr / L / af, "Cr": m * abs(ay) * lf / L / ar})
    return out


STATIC_EXPLANATION = """\
## Why our numbers can differ from the paper's

- **Plant.** The paper's plant is CarSim's C-class model with experimental tyre data; ours is
  VehiclePlant's two-track model with PAC2002 MF 5.2 tyres, first-order relaxation, lagged load
  transfer and the actuator model listed above. Saturation, load transfer and the tyre's
  effective stiffness near the friction limit differ.
- **Paths.** The paper does not give its paths (Figs 8 and 13 are missing from our copy). Our
  `dlc` is the tanh double lane change of issue 4 (peak curvature ≈ 0.008 1/m); our `ramp` is a
  straight–clothoid–R 45 m arc–clothoid–straight highway exit. The error RMS values depend on the
  path and on the averaging window (our window: the whole run, see the durations above).
- **Gains.** The paper gives no gains, no γ, no SMC/RBF constants. Ours come from the corrected
  synthesis (errata 10–13: exact vertex LMIs, γ = γ_factor·γ*, minimum gain energy) and the
  defaults listed above; they were chosen before these runs and were not tuned toward the paper.
- **Corrections.** Several equations are implemented as corrected in ERRATA.md (speed weights,
  1/m and 1/Iz ranges, the SMC sign errors, τ̂ adaptation with F_x, the factor 2 in eq. 56, the
  magnitude saturations). Controller 2's reaching law uses the fair reading of eq. 58
  (`smc2_literal` = false: η, k_s scaled by the mass); the literal reading would weaken
  controller 2's speed loop ~1200× and inflate the velocity "improvement" (errata 21).
- **Actuators.** Steering dead time, lag and rate limit limit the usable feedback gain (errata 14);
  the paper does not state CarSim's steering model. The sensitivity table shows what removing
  them changes here.
- **Sampling and coupling.** Controller sample time = communication step; Gauss–Seidel coupling,
  so no extra delay beyond sample-and-hold (see docs/scenarios.md).
"""


def _variant_ratio(results: Path, key: str, name: str, base: dict[str, dict[int, Run]], metric: str) -> float | None:
    """ctrl1/ctrl2 ratio of ``metric`` in sensitivity variant ``key`` (baseline run where the variant has none)."""
    vdir = results / "sensitivity" / key
    vruns = load_runs(vdir).get(name, {}) if vdir.is_dir() else {}
    if not vruns:
        return None
    r1 = vruns.get(1) or base.get(name, {}).get(1)
    r2 = vruns.get(2) or base.get(name, {}).get(2)
    if r1 is None or r2 is None:
        return None
    return ratio_pct(r1.metrics[metric], r2.metrics[metric])


def findings(results: Path, runs: dict[str, dict[int, Run]]) -> list[str]:
    """Statements about the measured differences, each with the numbers it rests on."""
    lines = ["## What the measurements say", ""]
    for name, sruns in runs.items():
        if 1 not in sruns or 2 not in sruns:
            continue
        m1, m2 = sruns[1].metrics, sruns[2].metrics
        d1, d2 = sruns[1].data, sruns[2].data
        true_m = sruns[1].summary["plant_parameters"].get("m")
        lit = _variant_ratio(results, "smc2_literal", name, runs, "rms_ev")
        txt = (f"- **{name}, velocity:** RMS e_v is {fmt(m1['rms_ev'], 3)} m/s (ctrl 1) vs {fmt(m2['rms_ev'], 3)} m/s "
               f"(ctrl 2), ratio {fmt(ratio_pct(m1['rms_ev'], m2['rms_ev']), 3)} % (paper {PAPER_RATIOS[name][0]:.2f} %). "
               f"Controller 1's mass estimate moves from {fmt(float(d1['m_hat'][0]))} to {fmt(float(d1['m_hat'][-1]), 5)} kg "
               f"(true {fmt(true_m)} kg); controller 2 keeps {fmt(float(d2['m_hat'][-1]))} kg but its sliding surface "
               "contains ξ∫e_x, which removes most of the steady mass error, so both speed errors stay small.")
        if lit is not None:
            txt += (f" With eq. 58 read literally (reaching terms in N instead of scaled by the mass, errata 21) the "
                    f"ratio becomes {fmt(lit, 3)} %: velocity ratios of the order of the paper's appear only with that "
                    "reading, which we do not use by default because it makes controller 2's reaching law about "
                    "m_nom times weaker.")
        lines.append(txt)
        ideal = [_variant_ratio(results, "ideal_steering", name, runs, k) for k in ("rms_ey", "rms_epsi")]
        txt = (f"- **{name}, lateral/heading:** ratios {fmt(ratio_pct(m1['rms_ey'], m2['rms_ey']), 3)} % / "
               f"{fmt(ratio_pct(m1['rms_epsi'], m2['rms_epsi']), 3)} % (paper {PAPER_RATIOS[name][1]:.2f} % / "
               f"{PAPER_RATIOS[name][2]:.2f} %)"
               + (": controller 1 tracks worse than controller 2 on this plant." if m1["rms_ey"] > m2["rms_ey"]
                  else ": controller 1 tracks better laterally, as in the paper.")
               + " Controller 1's robust design (mass and inertia uncertainty on top of ±C_unc) gives larger "
               "feedback gains than controller 2's (vertex gains above), most visibly on the yaw rate r.")
        if all(v is not None for v in ideal):
            txt += (f" With an almost ideal steering actuator (no dead time, 1 ms lag, 10 rad/s rate limit) the ratios "
                    f"are {fmt(ideal[0], 3)} % / {fmt(ideal[1], 3)} %.")
        lines.append(txt)
        cp1 = sruns[1].summary["controller_parameters"]
        cp2 = sruns[2].summary["controller_parameters"]
        Kv1, Kv2 = scheduled_gain(cp1, d1["vx"]), scheduled_gain(cp2, d2["vx"])
        kmax = float(np.max(np.abs(d1["kappa"])))
        arc1 = np.abs(d1["kappa"]) >= 0.995 * kmax
        arc2 = np.abs(d2["kappa"]) >= 0.995 * kmax
        if Kv1 is not None and Kv2 is not None and np.sum(arc1) * float(d1["time"][1] - d1["time"][0]) >= 2.0:
            r_term1 = float(np.mean(Kv1[arc1, 3] * d1["r"][arc1]))
            r_term2 = float(np.mean(Kv2[arc2, 3] * d2["r"][arc2]))
            txt = (f"  On the constant-curvature arc controller 1 holds a standing e_y of "
                   f"{fmt(float(np.mean(d1['e_y'][arc1])), 3)} m against {fmt(float(np.mean(d2['e_y'][arc2])), 3)} m "
                   f"for controller 2. Both settle at about the same δ_fb ({fmt(math.degrees(float(np.mean(d1['delta_fb'][arc1]))), 3)}° "
                   f"vs {fmt(math.degrees(float(np.mean(d2['delta_fb'][arc2]))), 3)}°) on top of the same feedforward, but "
                   f"controller 1's yaw-rate term K_r·r is {fmt(math.degrees(r_term1), 3)}° against "
                   f"{fmt(math.degrees(r_term2), 3)}°, so larger e_y and e_psi terms must build up to balance it "
                   "(errata 15: feedback on raw v_y and r cannot vanish in a steady turn).")
            nomis = _variant_ratio(results, "no_stiffness_mismatch", name, runs, "rms_ey")
            if nomis is not None:
                txt += (f" Without the stiffness mismatch (tyre_lky = 1) the lateral ratio on {name} is "
                        f"{fmt(nomis, 3)} %.")
            lines.append(txt)
    lines.append("")
    return lines
