"""The sweep report: Markdown tables and PNG figures from a sweep's results (``pathfmu report``).

Groups are (scenario, variant, controller). Definitions (``docs/sweeps.md``):

- *completed*: status ``ok`` (reached the path end or the duration, finite outputs);
- *settled*: completed and :attr:`pathfmu.metrics.Metrics.settled`;
- *≤ 0.15 / 0.3 / 0.5 m*: completed with max|e_y| at most that, as a share of all runs of the group;
- median, p95 (linear interpolation between order statistics) and worst max|e_y| over the
  completed runs;
- *failed* (the failure-rate maps): not settled (default), or not completed
  (``--failure incomplete``), or not completed or max|e_y| above X m (``--failure X``);
- worst runs: the runs that did not complete first, then by max|e_y|, each with the
  ``pathfmu run`` command that replays it alone.

Every e_y figure is the one recorded: from the plant's X, Y against the path geometry
(``ey_source`` = ``geometry``, :mod:`pathfmu.sweep.worker`) or the controller's e_y;
:func:`ey_source_note` says which, for how many runs, and the largest ``max_ey_diff``.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pyarrow.parquet as pq

from pathfmu.errors import UsageError
from pathfmu.sweep.store import PLAN, read_results

THRESHOLDS = (0.15, 0.3, 0.5)
"""max|e_y| levels of the summary table [m]."""
TIMINGS = ("t_instantiate", "t_init", "t_synthesis", "t_stepping", "t_close", "t_total", "cpu_total")
"""The per-run timings of the cost table."""
MAX_CATEGORIES = 12
"""A map axis with at most this many distinct values uses them as its cells; else --bins bins."""

Group = tuple[str, str, int]


@dataclass
class Results:
    """The rows of a sweep as Python dicts, and what is known about the plan."""

    rows: list[dict[str, Any]]
    params: list[str]
    """Parameter columns (``section.key``) in spec order."""
    planned: int | None
    source: Path

    def groups(self) -> dict[Group, list[dict[str, Any]]]:
        """Rows by (scenario, variant, controller), sorted."""
        out: dict[Group, list[dict[str, Any]]] = {}
        for r in self.rows:
            out.setdefault((r["scenario"], r["variant"] or "", int(r["controller"])), []).append(r)
        return dict(sorted(out.items()))


def load(path: str | Path) -> Results:
    """Read a sweep directory (restricted to its plan when it has one) or a results Parquet file."""
    path = Path(path)
    table = read_results(path)
    planned = None
    if path.is_dir() and (path / PLAN).is_file():
        ids = set(pq.read_table(path / PLAN, columns=["run_id"]).column("run_id").to_pylist())
        planned = len(ids)
        rows = [r for r in table.to_pylist() if r["run_id"] in ids]
    else:
        rows = table.to_pylist()
    if not rows:
        raise UsageError(f"{path} holds no results of its plan")
    params = [n for n in table.column_names if n.count(".") == 1 and n.split(".")[0] in
              ("scenario", "road", "plant", "controller", "var")]
    return Results(rows=rows, params=params, planned=planned, source=path)


def completed(r: dict[str, Any]) -> bool:
    """Status ok."""
    return r["status"] == "ok"


def is_settled(r: dict[str, Any]) -> bool:
    """Completed and settled."""
    return completed(r) and bool(r.get("settled"))


def failure_test(spec: str) -> tuple[str, Any]:
    """``--failure`` → (description, predicate over a row)."""
    if spec == "unsettled":
        return "not settled", lambda r: not is_settled(r)
    if spec == "incomplete":
        return "not completed", lambda r: not completed(r)
    try:
        limit = float(spec)
    except ValueError:
        raise UsageError(f"--failure must be unsettled, incomplete or a max|e_y| in m, got {spec!r}") from None
    if not (math.isfinite(limit) and limit > 0):
        raise UsageError(f"--failure limit must be a positive number of metres, got {spec!r}")
    return (f"not completed or max|e_y| > {limit:g} m",
            lambda r: not completed(r) or r.get("max_ey") is None or r["max_ey"] > limit)


def max_ey_completed(rows: Sequence[dict[str, Any]]) -> np.ndarray:
    """max|e_y| of the completed rows."""
    return np.array([r["max_ey"] for r in rows if completed(r) and r.get("max_ey") is not None], dtype=float)


def _pct(k: int, n: int) -> str:
    return f"{100.0 * k / n:.1f} %" if n else "–"


def _m(x: float) -> str:
    return f"{x:.3f}" if math.isfinite(x) else "–"


def _label(group: Group, with_variant: bool) -> list[str]:
    scenario, variant, controller = group
    return [scenario, *([variant or "–"] if with_variant else []), str(controller)]


def summary_table(res: Results) -> str:
    """The per-group summary (Markdown)."""
    groups = res.groups()
    variants = any(g[1] for g in groups)
    head = ["scenario", *(["variant"] if variants else []), "controller", "runs", "completed", "settled",
            *[f"≤ {t:g} m" for t in THRESHOLDS], "median max\\|e_y\\| [m]", "p95 [m]", "worst [m]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for group, rows in groups.items():
        n = len(rows)
        ey = max_ey_completed(rows)
        n_ok = sum(completed(r) for r in rows)
        cells = [*_label(group, variants), str(n), f"{n_ok} ({_pct(n_ok, n)})",
                 f"{sum(is_settled(r) for r in rows)} ({_pct(sum(is_settled(r) for r in rows), n)})",
                 *[_pct(int(np.sum(ey <= t)), n) for t in THRESHOLDS],
                 _m(float(np.median(ey))) if ey.size else "–",
                 _m(float(np.percentile(ey, 95))) if ey.size else "–",
                 _m(float(np.max(ey))) if ey.size else "–"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def status_table(res: Results) -> str:
    """Runs per status and group, and the most frequent error texts (Markdown)."""
    groups = res.groups()
    statuses = sorted({r["status"] for r in res.rows})
    variants = any(g[1] for g in groups)
    head = ["scenario", *(["variant"] if variants else []), "controller", *statuses, "retried"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for group, rows in groups.items():
        c = Counter(r["status"] for r in rows)
        retried = sum(1 for r in rows if (r.get("attempts") or 1) > 1)
        lines.append("| " + " | ".join([*_label(group, variants), *[str(c[s]) for s in statuses], str(retried)]) + " |")
    errors = Counter(_short_error(r["error"]) for r in res.rows if r["status"] != "ok" and r.get("error"))
    if errors:
        lines += ["", "Most frequent errors:", ""]
        lines += [f"- {n} × `{text}`" for text, n in errors.most_common(5)]
    return "\n".join(lines)


def _short_error(text: str, limit: int = 240) -> str:
    text = re.sub(r"tcp://[0-9.:]+", "tcp://…", " ".join(str(text).split())).replace("`", "'")
    return text if len(text) <= limit else text[:limit - 1] + "…"


def varying_params(res: Results) -> list[str]:
    """The parameter columns that take more than one value."""
    return [p for p in res.params if len({repr(r.get(p)) for r in res.rows}) > 1]


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return "–" if value is None else str(value)


def worst_runs(res: Results, k: int) -> str:
    """The ``k`` worst runs of every group with their replay commands (Markdown)."""
    params = varying_params(res)
    out = []
    for group, rows in res.groups().items():
        ranked = sorted(rows, key=_severity)
        scenario, variant, controller = group
        title = f"{scenario}, controller {controller}" + (f", variant {variant}" if variant else "")
        head = ["run", "status", "max\\|e_y\\| [m]", "settled", *params]
        out += [f"**{title}**", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in ranked[:k]:
            cells = [f"`{r['run_id']}`", r["status"], _fmt(r.get("max_ey")), "yes" if is_settled(r) else "no",
                     *[_fmt(r.get(p)) for p in params]]
            out.append("| " + " | ".join(cells) + " |")
        out += ["", "Replay each alone:", "", "```sh"]
        out += [f"{r['replay']}   # {r['run_id']}" for r in ranked[:k]]
        out += ["```", ""]
    return "\n".join(out)


def _severity(r: dict[str, Any]) -> tuple[bool, float]:
    """Sort key, worst first: not completed, then the largest max|e_y|."""
    ey = r.get("max_ey")
    return completed(r), -(ey if ey is not None else math.inf)


def cost_table(res: Results) -> str:
    """Median per-run timings per controller, and the workers' one-time extraction (Markdown)."""
    by_ctrl: dict[int, list[dict[str, Any]]] = {}
    for r in res.rows:
        if r.get("t_total") is not None:
            by_ctrl.setdefault(int(r["controller"]), []).append(r)
    head = ["controller", "runs", *[f"{t} [ms]" for t in TIMINGS]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c, rows in sorted(by_ctrl.items()):
        cells = [str(c), str(len(rows))]
        for t in TIMINGS:
            v = np.array([r[t] for r in rows if r.get(t) is not None], dtype=float)
            cells.append(f"{1e3 * np.median(v):.1f}" if v.size else "–")
        lines.append("| " + " | ".join(cells) + " |")
    per_worker = {(r.get("host"), r.get("pid")): r.get("worker_extract_s") for r in res.rows
                  if r.get("worker_extract_s") is not None}
    if per_worker:
        v = np.array(list(per_worker.values()), dtype=float)
        lines += ["", f"Extraction of both FMUs, once per worker process: median {1e3 * np.median(v):.0f} ms over "
                      f"{len(v)} worker process(es)."]
    return "\n".join(lines)


def map_cells(rows: Sequence[dict[str, Any]], a: str, b: str, values_a: Sequence[Any], values_b: Sequence[Any],
              edges_a: np.ndarray | None, edges_b: np.ndarray | None, failed: Any) -> tuple[np.ndarray, np.ndarray]:
    """(failures, runs) per cell, shape (len(axis a), len(axis b))."""
    na = len(values_a) if edges_a is None else len(edges_a) - 1
    nb = len(values_b) if edges_b is None else len(edges_b) - 1
    fails, runs = np.zeros((na, nb), dtype=int), np.zeros((na, nb), dtype=int)
    for r in rows:
        i, j = _cell(r.get(a), values_a, edges_a), _cell(r.get(b), values_b, edges_b)
        if i is None or j is None:
            continue
        runs[i, j] += 1
        fails[i, j] += bool(failed(r))
    return fails, runs


def _cell(value: Any, values: Sequence[Any], edges: np.ndarray | None) -> int | None:
    if value is None:
        return None
    if edges is None:
        return list(values).index(value) if value in values else None
    i = int(np.searchsorted(edges, value, side="right")) - 1
    return min(max(i, 0), len(edges) - 2)


def axis(res: Results, name: str, bins: int) -> tuple[list[Any], np.ndarray | None]:
    """The cells of one map axis: (distinct values, None) or (bin labels, bin edges)."""
    if name not in res.params:
        raise UsageError(f"--map: {name!r} is not a parameter of this sweep; parameters: {res.params}")
    values = sorted({r.get(name) for r in res.rows if r.get(name) is not None}, key=lambda v: (str(type(v)), v))
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
    if len(values) <= MAX_CATEGORIES or not numeric:
        return values, None
    edges = np.linspace(float(values[0]), float(values[-1]), bins + 1)
    return [f"{edges[i]:.4g}–{edges[i + 1]:.4g}" for i in range(bins)], edges


def map_tables(res: Results, a: str, b: str, bins: int, failed: Any) -> str:
    """Failure counts per cell as Markdown tables, one per group."""
    values_a, edges_a = axis(res, a, bins)
    values_b, edges_b = axis(res, b, bins)
    out = []
    for group, rows in res.groups().items():
        fails, runs = map_cells(rows, a, b, values_a, values_b, edges_a, edges_b, failed)
        scenario, variant, controller = group
        out += [f"*{scenario}, controller {controller}" + (f", variant {variant}" if variant else "") + "*", "",
                "| " + f"{a} \\\\ {b} | " + " | ".join(_fmt(v) for v in values_b) + " |",
                "|" + "---|" * (len(values_b) + 1)]
        for i, va in enumerate(values_a):
            cells = [f"{fails[i, j]}/{runs[i, j]}" if runs[i, j] else "–" for j in range(len(values_b))]
            out.append(f"| {_fmt(va)} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def ey_source_note(res: Results) -> str:
    """One sentence: where the runs' e_y figures come from (``ey_source``; runs recorded before
    the column existed count as the controller's) and the largest geometric − controller gap."""
    made = [r for r in res.rows if r.get("max_ey") is not None]
    geo = [r for r in made if r.get("ey_source") == "geometry"]
    ctrl = len(made) - len(geo)
    parts = []
    if geo:
        diffs = [r["max_ey_diff"] for r in geo if r.get("max_ey_diff") is not None]
        worst = f"; largest max|e_y,geometry − e_y,controller| {max(diffs):.1e} m" if diffs else ""
        parts.append(f"{len(geo)} run(s) have every e_y figure (max|e_y|, corridor, settled) from the plant's "
                     f"X, Y against the path geometry{worst}")
    if ctrl:
        parts.append(f"{ctrl} run(s) from PathController's own e_y output (no path geometry, or recorded "
                     "before the geometric e_y; column ey_source)")
    return ("Lateral error: " + "; ".join(parts) + ".") if parts else ""


def slug(text: str) -> str:
    """A file-name-safe form of ``text``."""
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_") or "x"


def write_report(res: Results, out_dir: Path, maps: Sequence[tuple[str, str]] = (), bins: int = 5,
                 worst: int = 5, failure: str = "unsettled") -> Path:
    """Write ``out_dir/report.md`` and ``out_dir/figures/*.png``; returns the report's path."""
    from pathfmu.sweep.figures import distribution_figures, failure_maps

    if bins < 1:
        raise UsageError(f"--bins must be >= 1, got {bins}")
    if worst < 0:
        raise UsageError(f"--worst must be >= 0, got {worst}")
    what, failed = failure_test(failure)
    for a, b in maps:
        axis(res, a, bins), axis(res, b, bins)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig_dir = out_dir / "figures"
    sweeps = sorted({r["sweep"] for r in res.rows})
    builds = sorted({(r.get("plant_sha256"), r.get("controller_sha256")) for r in res.rows if r.get("plant_sha256")})
    planned = f" of {res.planned} planned" if res.planned is not None else ""
    lines = [f"# Sweep report: {', '.join(sweeps)}", "",
             f"Made with `pathfmu report {res.source}`: {len(res.rows)} recorded runs{planned}. "
             "Definitions: docs/sweeps.md (completed = status ok; settled = completed and, over the last 2 s, "
             "max|e_y| ≤ 0.05 m with fewer than 3 steering reversals of ≥ 0.1°; percentages are of all runs "
             "of the row; median/p95/worst over the completed runs).", ""]
    note = ey_source_note(res)
    if note:
        lines += [note, ""]
    if len(builds) > 1:
        lines += [f"**Note: these runs were made with {len(builds)} different FMU builds** "
                  "(columns plant_sha256, controller_sha256).", ""]
    lines += ["## Summary", "", summary_table(res), "", "## Outcomes", "", status_table(res), ""]
    lines += ["## Distribution of max|e_y|", ""]
    for caption, path in distribution_figures(res, fig_dir):
        lines += [f"![{caption}](figures/{path.name})", "", f"*{caption}*", ""]
    if maps:
        lines += [f"## Failure-rate maps (failed = {what})", ""]
        for caption, path in failure_maps(res, maps, bins, failed, what, fig_dir):
            lines += [f"![{caption}](figures/{path.name})", "", f"*{caption}*", ""]
        for a, b in maps:
            lines += [f"Failed/runs over {a} (rows) and {b} (columns):", "", map_tables(res, a, b, bins, failed)]
    if worst:
        lines += [f"## The {worst} worst runs of each controller", "",
                  "Not completed first, then by max|e_y|; each command reruns that run alone with `pathfmu run` "
                  "(the same scenario and values, so the same result).", "", worst_runs(res, worst)]
    lines += ["## Cost of a run", "", "Medians of the per-run wall-clock timings measured on the workers "
              "(`cpu_total`: the task thread's CPU time); see docs/sweeps.md for what each one covers.", "",
              cost_table(res), ""]
    path = out_dir / "report.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path
