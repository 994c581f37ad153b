"""PNG figures of the sweep report: max|e_y| histograms and ECDFs, failure-rate maps."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from pathfmu.sweep.report import THRESHOLDS, Results, axis, completed, map_cells, max_ey_completed, slug


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _by_case(res: Results) -> dict[tuple[str, str], dict[int, list[dict[str, Any]]]]:
    out: dict[tuple[str, str], dict[int, list[dict[str, Any]]]] = {}
    for (scenario, variant, controller), rows in res.groups().items():
        out.setdefault((scenario, variant), {})[controller] = rows
    return out


def _case_title(scenario: str, variant: str) -> str:
    return scenario + (f", variant {variant}" if variant else "")


def _case_stem(scenario: str, variant: str) -> str:
    return slug(scenario) + (f"_{slug(variant)}" if variant else "")


def distribution_figures(res: Results, fig_dir: Path) -> list[tuple[str, Path]]:
    """Per (scenario, variant): histogram and ECDF of max|e_y| per controller; (caption, path) pairs."""
    plt = _plt()
    fig_dir.mkdir(parents=True, exist_ok=True)
    out = []
    for (scenario, variant), ctrls in _by_case(res).items():
        all_ey = np.concatenate([max_ey_completed(rows) for rows in ctrls.values()])
        hi = float(np.max(all_ey)) if all_ey.size else 1.0
        edges = np.linspace(0.0, max(hi, THRESHOLDS[-1]) * 1.02, 31)

        fig, ax = plt.subplots(figsize=(7, 3.8))
        for c, rows in ctrls.items():
            ey = max_ey_completed(rows)
            ax.hist(ey, bins=edges, histtype="step", linewidth=1.5,
                    label=f"controller {c} ({ey.size} of {len(rows)} completed)")
        for t in THRESHOLDS:
            ax.axvline(t, color="0.6", linestyle=":", linewidth=1)
        ax.set_xlabel("max |e_y| over the run [m]")
        ax.set_ylabel("runs")
        ax.set_title(f"{_case_title(scenario, variant)}: distribution of max |e_y|")
        ax.legend(fontsize=8)
        path = fig_dir / f"hist_{_case_stem(scenario, variant)}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        out.append((f"{_case_title(scenario, variant)}: histogram of max|e_y| (completed runs)", path))

        fig, ax = plt.subplots(figsize=(7, 3.8))
        for c, rows in ctrls.items():
            ey = np.sort(max_ey_completed(rows))
            frac = np.arange(1, ey.size + 1) / len(rows)
            ax.step(np.concatenate([[0.0], ey]), np.concatenate([[0.0], frac]), where="post",
                    label=f"controller {c}")
        for t in THRESHOLDS:
            ax.axvline(t, color="0.6", linestyle=":", linewidth=1)
        ax.set_ylim(0, 1.02)
        ax.set_xlabel("max |e_y| over the run [m]")
        ax.set_ylabel("share of all runs with max |e_y| ≤ x")
        ax.set_title(f"{_case_title(scenario, variant)}: ECDF (runs that did not complete never count)")
        ax.legend(fontsize=8)
        path = fig_dir / f"ecdf_{_case_stem(scenario, variant)}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        out.append((f"{_case_title(scenario, variant)}: ECDF of max|e_y| over all runs "
                    "(a curve ends below 1 by the share of runs that did not complete)", path))
    return out


def failure_maps(res: Results, pairs: Sequence[tuple[str, str]], bins: int, failed: Any, what: str,
                 fig_dir: Path) -> list[tuple[str, Path]]:
    """Per parameter pair and (scenario, variant): failure rate per cell, one panel per controller."""
    plt = _plt()
    fig_dir.mkdir(parents=True, exist_ok=True)
    out = []
    for a, b in pairs:
        values_a, edges_a = axis(res, a, bins)
        values_b, edges_b = axis(res, b, bins)
        for (scenario, variant), ctrls in _by_case(res).items():
            fig, axes = plt.subplots(1, len(ctrls), figsize=(3.6 * len(ctrls) + 1.6, 3.8), squeeze=False,
                                     sharey=True, layout="constrained")
            image = None
            for ax, (c, rows) in zip(axes[0], ctrls.items()):
                fails, runs = map_cells(rows, a, b, values_a, values_b, edges_a, edges_b, failed)
                rate = np.where(runs > 0, fails / np.maximum(runs, 1), np.nan)
                image = ax.imshow(rate, origin="lower", cmap="RdYlGn_r", vmin=0.0, vmax=1.0, aspect="auto")
                for i in range(rate.shape[0]):
                    for j in range(rate.shape[1]):
                        if runs[i, j]:
                            ax.text(j, i, f"{fails[i, j]}/{runs[i, j]}", ha="center", va="center", fontsize=7)
                ax.set_xticks(range(len(values_b)), [_tick(v) for v in values_b], rotation=45, fontsize=7)
                ax.set_yticks(range(len(values_a)), [_tick(v) for v in values_a], fontsize=7)
                ax.set_xlabel(b)
                if ax is axes[0][0]:
                    ax.set_ylabel(a)
                ax.set_title(f"controller {c}", fontsize=9)
            if image is not None:
                fig.colorbar(image, ax=list(axes[0]), label=f"share {what}")
            fig.suptitle(f"{_case_title(scenario, variant)}: runs {what} (failed/runs per cell)", fontsize=10)
            path = fig_dir / f"failmap_{_case_stem(scenario, variant)}_{slug(a)}__{slug(b)}.png"
            fig.savefig(path, dpi=100, bbox_inches="tight")
            plt.close(fig)
            out.append((f"{_case_title(scenario, variant)}: share of runs {what} over {a} and {b}", path))
    return out


def _tick(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


__all__ = ["distribution_figures", "failure_maps", "completed"]
