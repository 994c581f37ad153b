"""Paper-reproduction report: RMS tables, ratios next to the paper's, design choices, figures.

Reads the runs written by ``pathfmu run`` / ``pathfmu main`` (``<results>/<scenario>_ctrl<N>
.csv`` + ``.json``) and writes ``<results>/report.md`` with PNG figures in ``<results>/figures/``
(the groups of the paper's Figs 8–12 for the DLC and 13–17 for the ramp). Every number in the
report comes from those files or from the FMUs' parameter values recorded in them.
``pathfmu main --report-only`` rebuilds it from existing runs.

Its parts: :mod:`pathfmu.report_runs` (reading the runs, formatting), :mod:`pathfmu.report_figures`,
:mod:`pathfmu.report_analysis`; this module assembles them (:func:`build_report`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

from pathfmu.report_analysis import (
    STATIC_EXPLANATION,
    feedback_analysis,
    findings,
    longitudinal_analysis,
    measure_cornering_stiffness,
    mismatch_section,
    scheduled_gain,
    sensitivity_section,
)
from pathfmu.report_figures import make_figures, reference_path_points
from pathfmu.report_runs import (
    CONTROLLER_KEYS,
    CONTROLLER_NAMES,
    PAPER_FIGS,
    PAPER_RATIOS,
    PLANT_KEYS,
    Run,
    fmt,
    load_runs,
    md_table,
    ratio_pct,
)

__all__ = [
    "build_report", "rms_table", "metrics_table", "verdicts", "design_choices",
    # the parts it is built from, importable from here too
    "Run", "load_runs", "fmt", "ratio_pct", "md_table", "make_figures", "reference_path_points",
    "scheduled_gain", "feedback_analysis", "longitudinal_analysis", "sensitivity_section",
    "mismatch_section", "measure_cornering_stiffness", "findings", "STATIC_EXPLANATION",
    "PAPER_RATIOS", "PAPER_FIGS", "CONTROLLER_NAMES", "CONTROLLER_KEYS", "PLANT_KEYS",
]

def rms_table(name: str, runs: dict[int, Run]) -> list[str]:
    """RMS of e_v, e_y, e_psi per controller, then ctrl1/ctrl2 next to the paper's ratios."""
    rows = []
    for c in sorted(runs):
        m = runs[c].metrics
        rows.append([f"controller {c}", fmt(m["rms_ev"]), fmt(m["rms_ey"]), fmt(m["rms_epsi"]),
                     fmt(math.degrees(m["rms_epsi"]) if m["rms_epsi"] is not None else None)])
    lines = md_table(["", "RMS e_v [m/s]", "RMS e_y [m]", "RMS e_psi [rad]", "RMS e_psi [deg]"], rows)
    if 1 in runs and 2 in runs:
        m1, m2 = runs[1].metrics, runs[2].metrics
        ours = [ratio_pct(m1[k], m2[k]) for k in ("rms_ev", "rms_ey", "rms_epsi")]
        paper = PAPER_RATIOS.get(name)
        lines += [""]
        lines += md_table(
            ["ctrl1 / ctrl2", "velocity error", "lateral error", "heading error"],
            [["pathfmu (measured)", *[f"{fmt(v, 4)} %" for v in ours]],
             ["paper (Table 2/3)", *([f"{v:.2f} %" for v in paper] if paper else ["–"] * 3)]],
        )
    return lines


def metrics_table(runs: dict[int, Run]) -> list[str]:
    """All metrics per controller."""
    rows = []
    for c in sorted(runs):
        m = runs[c].metrics
        deg = (lambda v: fmt(math.degrees(v)) if v is not None else "–")
        rows.append([
            str(c), fmt(m["max_ev"]), fmt(m["max_ey"]), deg(m["max_epsi"]), deg(m["max_beta"]),
            fmt(m["max_util"]), deg(m["max_delta"]), deg(m["max_steer_rate"]), fmt(m["max_jerk"]),
            "PASS" if m["corridor_pass"] else "FAIL", "yes" if m["finite"] else "NO",
        ])
    return md_table(
        ["ctrl", "max|e_v| [m/s]", "max|e_y| [m]", "max|e_psi| [deg]", "max|β| [deg]", "max util [-]",
         "max|δ| [deg]", "max δ rate [deg/s]", "max jerk [m/s³]", "±1 m corridor", "finite"],
        rows,
    )


def verdicts(name: str, runs: dict[int, Run]) -> list[str]:
    """Plain statements comparing our ratio with the paper's, per metric."""
    if not (1 in runs and 2 in runs) or name not in PAPER_RATIOS:
        return []
    m1, m2 = runs[1].metrics, runs[2].metrics
    lines = []
    for (key, label), paper in zip((("rms_ev", "velocity"), ("rms_ey", "lateral"), ("rms_epsi", "heading")),
                                   PAPER_RATIOS[name]):
        ours = ratio_pct(m1[key], m2[key])
        if ours is None:
            continue
        better = "smaller" if ours < 100 else "larger"
        agree = "same direction as the paper" if (ours < 100) == (paper < 100) else "opposite to the paper"
        lines.append(f"- {label} error: controller 1's RMS is {ours:.1f} % of controller 2's ({better}; "
                     f"paper {paper:.2f} %; {agree}).")
    return lines


def _param_rows(params: dict[str, Any], keys: Sequence[str]) -> list[list[str]]:
    return [[f"`{k}`", fmt(params[k], 6) if not isinstance(params[k], str) else f"`{params[k]}`"]
            for k in keys if k in params]


def design_choices(runs_by_scenario: dict[str, dict[int, Run]]) -> list[str]:
    """The parameters both FMUs reported, grouped; later scenarios list only what differs."""
    lines: list[str] = []
    first_cp: dict[str, Any] | None = None
    first_pp: dict[str, Any] | None = None
    first_name = ""
    for name, runs in runs_by_scenario.items():
        base = runs[min(runs)].summary
        cp, pp = base["controller_parameters"], base["plant_parameters"]
        sc = base["scenario"]
        lines += [f"### {name}", "",
                  f"Run settings: duration ≤ {sc['scenario']['duration']} s (the run ends at the path's end: "
                  f"`stop_at_path_end` = {sc['scenario'].get('stop_at_path_end')}), communication step "
                  f"{sc['scenario']['step']} s (= controller sample time), coupling "
                  f"`{sc['scenario']['coupling']}`, road μ {sc['road']['mu']}, grade {sc['road']['grade']} "
                  "(as [time, value] pairs).",
                  f"Scenario file values: plant {sc['plant']}, controller {sc['controller']}.", ""]
        if first_cp is not None and first_pp is not None:
            rows = [[f"PathController `{k}`", fmt(first_cp.get(k)), fmt(v)] for k, v in cp.items()
                    if first_cp.get(k) != v and not k.startswith("K") and k != "controller"]
            rows += [[f"VehiclePlant `{k}`", fmt(first_pp.get(k)), fmt(v)] for k, v in pp.items() if first_pp.get(k) != v]
            lines += [f"All other parameters as for {first_name}; these differ (controller 1's run):", ""]
            lines += md_table(["parameter", first_name, name], rows) + [""]
        else:
            first_cp, first_pp, first_name = cp, pp, name
            for group, keys in CONTROLLER_KEYS.items():
                rows = _param_rows(cp, keys)
                if rows:
                    lines += [f"PathController — {group}:", ""] + md_table(["parameter", "value"], rows) + [""]
            listed = {k2 for ks in CONTROLLER_KEYS.values() for k2 in ks}
            calc = [k for k in cp if k not in listed and not (k.startswith("K") and "_" in k)]
            if calc:
                lines += ["PathController — other parameters:", ""] + md_table(["parameter", "value"], _param_rows(cp, calc)) + [""]
            for group, keys in PLANT_KEYS.items():
                rows = _param_rows(pp, keys)
                if rows:
                    lines += [f"VehiclePlant — {group}:", ""] + md_table(["parameter", "value"], rows) + [""]
        gain_keys = [f"K{i}_{x}" for i in range(1, 5) for x in ("ey", "epsi", "vy", "r")]
        rows = []
        for c in sorted(runs):
            cpc = runs[c].summary["controller_parameters"]
            if not all(k in cpc for k in gain_keys) or not cpc.get("gamma_star"):
                continue  # controllers 3, 4 have no LMI gains
            for i in range(1, 5):
                rows.append([f"{c}", f"K{i}", *[fmt(cpc[f"K{i}_{x}"], 5) for x in ("ey", "epsi", "vy", "r")],
                             fmt(cpc.get("gamma_star"), 5), fmt(cpc.get("gamma"), 5)])
        if rows:
            lines += ["Vertex gains of the LMI feedback (δ_fb = Σ h_i(vx) K_i [e_y, e_psi, v_y, r]ᵀ; K1 (vx_min, "
                      "1/vx_min), K2 (vx_min, 1/vx_max), K3 (vx_max, 1/vx_min), K4 (vx_max, 1/vx_max)), as "
                      "synthesised at initialization:", ""]
            lines += md_table(["ctrl", "vertex", "e_y [rad/m]", "e_psi [rad/rad]", "v_y [rad·s/m]",
                                "r [rad·s/rad]", "γ*", "γ"], rows) + [""]
        for c in sorted(runs):
            log = [l for l in (runs[c].summary.get("controller_log") or []) if "ynthesis" in l]
            if log:
                lines += [f"Controller {c} synthesis log:", "", "```"] + log[:3] + ["```", ""]
    return lines


def default_design_section(results: Path) -> list[str]:
    """The FMU's default design beside the paper's rows (``results/default_design/``, written by
    :func:`pathfmu.paper.run_default`); nothing when those runs are absent."""
    runs = load_runs(results / "default_design")
    if not runs:
        return []
    lines = ["## PathController's default design beside the paper's", "",
             "The tables above are the paper's design (`lateral_design = 1`, `lqr_actuator = false`). "
             "PathController's default is the actuator-aware design of docs/controller.md §7 "
             "(controllers 1 and 2: `lateral_design = 2`; controller 3: the LQR made fair); the same "
             "scenarios with it (`results/default_design/`):", ""]
    for name, sruns in runs.items():
        lines += [f"### {name}", ""] + rms_table(name, sruns) + [""] + metrics_table(sruns) + [""]
    return lines


def build_report(results: Path, plant_fmu: Path | None = None, measure_stiffness: bool = True) -> Path:
    """Write ``results/report.md`` (and figures) from the runs in ``results``; returns its path."""
    runs = load_runs(results)
    if not runs:
        raise FileNotFoundError(f"no <scenario>_ctrl<N>.json/.csv runs in {results}; run `pathfmu main` first")
    fig_dir = results / "figures"
    lines = ["# pathfmu: paper Sect. 4 reproduction", "",
             "Generated by `pathfmu main` (`pathfmu.report`) from the runs in this directory "
             "(`<scenario>_ctrl<N>.csv/.json`, written by `pathfmu run`). "
             "RMS over the whole run; e_v = vx − vx_ref; e_y, e_psi from PathController's projection. "
             "Metric definitions: docs/scenarios.md.", ""]
    first = next(iter(next(iter(runs.values())).values())).summary
    lines += [f"FMUs: plant `{first['fmus']['plant']['guid']}`, controller `{first['fmus']['controller']['guid']}`.", ""]
    lines += ["Controllers: " + "; ".join(CONTROLLER_NAMES.get(c, str(c))
                                          for c in sorted({c for r in runs.values() for c in r})) + ".", ""]
    for name, sruns in runs.items():
        title = {"dlc": "Double lane change (paper Sect. 4.1, Table 2)",
                 "ramp": "Ramp (paper Sect. 4.2, Table 3)"}.get(name, name)
        lines += [f"## {title}", ""] + rms_table(name, sruns) + [""]
        lines += verdicts(name, sruns) + [""]
        lines += ["All metrics:", ""] + metrics_table(sruns) + [""]
        lines += feedback_analysis(name, sruns)
        lines += longitudinal_analysis(name, sruns, sruns[min(sruns)].summary["plant_parameters"].get("m"))
        errors = [f"controller {c}: {r.summary['error']}" for c, r in sruns.items() if r.summary.get("error")]
        if errors:
            lines += ["Runs that stopped early: " + "; ".join(errors), ""]
        pair = {c: r for c, r in sruns.items() if c in (1, 2)}
        lines += [f"Figures, controllers 1 and 2 as in the paper (paper Figs {PAPER_FIGS.get(name, '–')}):", ""]
        for caption, path in make_figures(name, pair or sruns, fig_dir):
            lines.append(f"- [{caption}](figures/{path.name})")
            lines.append(f"  ![{caption}](figures/{path.name})")
        lines.append("")
        if len(sruns) > len(pair) and pair:
            lines += [f"The same figures with all controllers ({', '.join(str(c) for c in sorted(sruns))}):", ""]
            for caption, path in make_figures(name, sruns, fig_dir, tag="all"):
                lines.append(f"- [{caption}](figures/{path.name})")
            lines.append("")
    stiffness = None
    if measure_stiffness and plant_fmu is not None and plant_fmu.is_file():
        pp = first["plant_parameters"]
        stiffness = measure_cornering_stiffness(plant_fmu, pp)
    lines += default_design_section(results)
    lines += findings(results, runs)
    lines += mismatch_section(runs, stiffness)
    lines += sensitivity_section(results, runs)
    lines += ["## Design choices that affect the numbers (values reported by the FMUs)", ""]
    lines += design_choices(runs)
    lines += [STATIC_EXPLANATION]
    path = results / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
