"""Supplementary Figures S1 (map building) and S2 (M-BOA against baselines).

Like :mod:`ite.figures.plots`, each function takes data and returns a matplotlib
Figure built without pyplot; the bars and their intervals are the ones Figures
5-7 draw (:func:`ite.figures.plots._grouped_bars`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ite.figures.plots import FELL_HATCH, VARIANT_COLOURS, VARIANT_LABELS, _group_values, _grouped_bars


def plot_map_progress(logs: dict[str, pd.DataFrame], unit: str = "m") -> Figure:
    """Figure S1: coverage, QD-score and best fitness against evaluations, one line per map.

    ``unit`` is the fitness's length unit, for the labels: the original
    fitness is a distance in it, the modified one eq 7 of lengths in it.
    """
    fig = Figure(figsize=(12, 3.8), layout="constrained")
    axes = fig.subplots(1, 3)
    for variant, log in logs.items():
        for ax, column in zip(axes, ("coverage", "qd_score", "best_fitness"), strict=True):
            ax.plot(
                log["evaluations"],
                log[column],
                color=VARIANT_COLOURS.get(variant),
                label=VARIANT_LABELS.get(variant, variant),
            )
    for ax, label in zip(
        axes,
        (
            "coverage (share of 15,625 cells)",
            f"QD-score (sum of fitness - offset; lengths in {unit})",
            f"best fitness (lengths in {unit})",
        ),
        strict=True,
    ):
        ax.set_xlabel("evaluations")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.suptitle("Figure S1. Map building progress")
    return fig


METHOD_COLOURS: dict[str, str] = {
    "mboa": "#404040",
    "none": "#c0c0c0",
    "map-best": "#9bbb59",
    "random-map": "#f79646",
}
METHOD_LABELS: dict[str, str] = {
    "mboa": "M-BOA",
    "none": "tripod, no adaptation",
    "map-best": "map's best, no learning",
    "random-map": "random elites",
}


def plot_baselines(results: pd.DataFrame, metric: str = "max_forward") -> Figure:
    """Figure S2: M-BOA against the baselines per damage, one panel per variant.

    ``results`` has the summary columns plus ``method`` (``mboa`` for the
    adaptation runs). Bars are means over the experiments, error bars the
    95 % bootstrap intervals of the means; a bar is hatched when the answer's gait fell (body on the
    ground) in at least one seed, since its distance then is not a walk.
    M-BOA is dark grey: blue and red mean the two fitness variants in every
    other figure.
    """
    variants = [v for v in ("original", "modified") if v in set(results["variant"])]
    methods = [m for m in METHOD_LABELS if m in set(results["method"])]
    damages = sorted(results["damage"].unique())
    fig = Figure(figsize=(6 * len(variants), 4.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(variants), sharey=True))
    for ax, variant in zip(axes, variants, strict=True):
        rows = results[results["variant"] == variant]
        series, fell = {}, {}
        for method in methods:
            part = rows[rows["method"] == method]
            series[method] = _group_values(part, metric, damages)
            fell[method] = (
                (~part.groupby("damage")["valid"].all()).reindex(damages).fillna(False).to_numpy(bool)
            )
        _grouped_bars(ax, damages, series, METHOD_COLOURS, METHOD_LABELS, hatched=fell, points=False)
        ax.set_title(f"{VARIANT_LABELS[variant]} map")
        ax.set_xlabel("damage")
    axes[0].set_ylabel(metric.replace("_", " ") + (" (m)" if metric != "iterations" else ""))
    # Below the panels, where it hides no bar. The methods' patches are drawn plain, whatever their first
    # bar was, and hatching gets an entry of its own: it means "fell", never a method.
    handles = [
        Patch(facecolor=METHOD_COLOURS[m], edgecolor="k", lw=0.5, label=METHOD_LABELS[m]) for m in methods
    ]
    handles.append(Patch(facecolor="white", edgecolor="k", lw=0.5, hatch=FELL_HATCH,
                         label="hatched: the answer fell in at least one seed"))  # fmt: skip
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=9)
    fig.suptitle(
        "Figure S2. M-BOA against baselines (bars: means, lines: 95 % bootstrap intervals of the means; "
        "hatched: the answer fell in some seed)"
    )
    return fig
