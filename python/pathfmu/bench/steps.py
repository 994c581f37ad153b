"""Rows 4 and 5 of ``pathfmu bench``: the plant's and the controllers' cost per 10 ms step, in
this thread's CPU time of a release Rust binary timing whole passes (control's ``step_cost``
example; it alternates the variants itself). No FMI call is in the timing: this is the model's
own cost, what an importer pays on top of its call overhead."""

from __future__ import annotations

import subprocess

from pathfmu import cargo
from pathfmu.bench.settings import Settings
from pathfmu.bench.table import Row, failed_row, median, met, minmed
from pathfmu.errors import ToolError

PLANT = (
    ("4a", "plant_model_2",
     "plant step, model 2 (two-track, MF 5.2), 10 ms, default settings: 1 ms explicit midpoint substeps "
     "(`integrator` = 2)", 12.0),
    ("4b", "plant_model_1", "plant step, model 1 (single-track), 10 ms, default settings (1 ms midpoint substeps)",
     None),
    ("4c", "plant_model_2_rk4",
     "plant step, model 2, 10 ms, 1 ms classical RK4 substeps (`integrator` = 1, issue 3's method)", None),
)
"""(row, variant of step_cost, label, issue target [µs] or None). Issue 12's target is for the
default settings (row 4a); row 4c is the RK4 that was the default before it."""
CONTROLLERS = tuple(
    (f"5{'abcde'[k - 1]}", f"controller_{k}",
     f"controller step, controller {k}" + (" (MPC, blocked QP)" if k == 5 else ""),
     200.0 if k == 5 else 2.0)
    for k in range(1, 6)
)
"""Row 5: controllers 1–4 (target 2 µs) and 5 (MPC, target 200 µs)."""


def measure(s: Settings) -> dict[str, tuple[list[float], list[float]]]:
    """Per variant: the thread CPU and the wall µs per step of each round."""
    exe = cargo.release_binary("control", "step_cost", build=s.build)
    try:
        out = subprocess.run([str(exe), str(s.step_rounds), str(s.plant_steps)], capture_output=True,
                             text=True, check=True, timeout=3600).stdout
    except subprocess.CalledProcessError as exc:
        raise ToolError(f"{exe} failed (exit {exc.returncode}): {exc.stderr.strip()[-300:]}") from exc
    samples: dict[str, tuple[list[float], list[float]]] = {}
    for line in out.splitlines():
        word, name, cpu, wall = line.split()
        if word == "sample":
            c, w = samples.setdefault(name, ([], []))
            c.append(float(cpu))
            w.append(float(wall))
    return samples


def step_rows(s: Settings) -> list[Row]:
    """Rows 4 and 5; all fail together when the binary cannot be built or run."""
    variants = PLANT + CONTROLLERS
    try:
        samples = measure(s)
    except Exception as exc:  # noqa: BLE001 - a failed measurement is rows saying so
        return [failed_row(key, label, exc) for key, _, label, _ in variants]
    rows = []
    for key, name, label, target in variants:
        if name not in samples:
            rows.append(failed_row(key, label, RuntimeError(f"step_cost printed no sample of {name}")))
            continue
        cpu, wall = samples[name]
        digits = 1 if median(cpu) >= 10 else 2
        row = Row(key, label, minmed(cpu, "µs thread CPU", digits=digits),
                  comparison=f"wall clock of the same passes: {minmed(wall, 'µs', digits=digits)}")
        if name == "plant_model_2" and "plant_model_2_rk4" in samples:
            # the same passes of RK4 (row 4c), alternating with these: the speed-up of the method
            rk4 = samples["plant_model_2_rk4"][0]
            row.ratio = f"{median(rk4) / median(cpu):.2f}× faster than 4c (RK4), medians"
        if target is not None:
            row.target = f"≤ {target:g} µs"
            ok = median(cpu) <= target
            row.met = met(ok, "" if ok else f"median {median(cpu):.{digits}f} µs > {target:g} µs")
        rows.append(row)
    return rows
