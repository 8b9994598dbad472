"""Figure S6, one map for every weight: maps extracted from Pareto maps against dedicated maps.

One column per reading, in the order of ``lambda`` (the original fitness
first, then eq 7 from no penalty up). The first panel is the map level
(``map_sources.csv``): per map seed, the share of the dedicated map's cells
the extracted map fills, and the extracted map's coverage and QD-score over
the dedicated one's, as dots, with their means joined. The second is what
the elites do: the median over each map's elites of ``y_T``, ``max_t y_t``
and the lateral variance, extracted over dedicated. The next three draw
those distributions themselves, as Figure S3 does for the dedicated maps:
per reading, a box from the first to the third quartile with its median,
extracted beside dedicated, each quartile averaged over the map seeds
(metres and m^2 whatever the reading's unit). The last three are
the adaptation level (``sources.csv``): each claim's measure, extracted /
dedicated, with its interval at the study's level (thin; ``level``, 95 % by
default) and 90 % interval (thick), coloured
by verdict, over the margin 0.8-1.25 shaded. A ratio of 1 is a dedicated
map's result.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import FuncFormatter

from ite.figures.panels import figure_legend
from ite.study.sources import MARGIN, reading_rows
from ite.study.sweep import lambda_text, point_label

#: One colour per verdict of ``sources.csv``.
SOURCE_COLOURS: dict[str, str] = {
    "as good": "#2e7d32",
    "undecided": "#9e9e9e",
    "worse": "#c62828",
    "better": "#1565c0",
}
#: The map-level measures of the first panel: column (or pair of columns) -> label and marker.
MAP_MEASURES: tuple[tuple[str, str, str], ...] = (
    ("shared_cells", "share of the dedicated map's cells filled", "o"),
    ("coverage", "coverage, extracted / dedicated", "s"),
    ("qd_score", "QD-score, extracted / dedicated", "^"),
)
#: The second panel: the median over each map's elites of the three measures, extracted / dedicated.
ELITE_MEASURES: tuple[tuple[str, str, str], ...] = (
    ("forward_distance_median", "elites' median y at 5 s, extracted / dedicated", "v"),
    ("max_forward_median", "elites' median max forward, extracted / dedicated", "D"),
    ("lateral_variance_median", "elites' median lateral variance, extracted / dedicated", "P"),
)
#: The distributions' panels: measure -> its axis label (the maps store the measures in metres).
DISTRIBUTIONS: tuple[tuple[str, str], ...] = (
    ("forward_distance", "elites' y at 5 s (m)"),
    ("max_forward", "elites' max forward (m)"),
    ("lateral_variance", "elites' lateral\nvariance (m^2)"),
)
#: Each side's colour in the distributions' panels.
SIDE_COLOURS: dict[str, str] = {"extracted": "#7b1fa2", "dedicated": "#607d8b"}
PANELS: tuple[tuple[str, str], ...] = (
    ("lateral_variance", "lateral variance,\nextracted / dedicated"),
    ("iterations", "trials,\nextracted / dedicated"),
    ("max_forward", "max distance forward,\nextracted / dedicated"),
)
#: What a ratio above 1 means for the extracted maps, per measure.
ABOVE: dict[str, str] = {
    "lateral_variance": "more lateral variance with extracted maps",
    "iterations": "more trials with extracted maps",
    "max_forward": "extracted maps walk farther",
}
INTERVAL_GID, MAP_GID, MARGIN_GID = "source-interval", "map-level", "margin"
DISTRIBUTION_GID = "elite-distribution"


def interval_level(sources: pd.DataFrame) -> str:
    """The thin intervals' level as a percentage, from ``sources.csv``'s ``level`` (95 % without rows)."""
    levels = sources["level"].drop_duplicates() if "level" in sources else pd.Series([0.95])
    if len(levels) > 1:
        raise ValueError(f"sources.csv mixes interval levels {sorted(levels)}; one figure draws one level")
    return f"{100 * float(levels.iloc[0]) if len(levels) else 95:g} %"


def readings(sources: pd.DataFrame, points: pd.DataFrame | None = None) -> list[tuple[str, str, str]]:
    """The figure's columns, in order: ``(label, scenario, arm)``, the original arm once, first, then
    each reading of eq 7 by ``lambda``, named as every page names a point (its unit, weights or no
    penalty, and its lambda) where ``points`` (``pareto_sweep.csv``) has it, else by its scenario."""
    columns = []
    original = sources[sources["arm"] == "original"]
    if len(original):
        columns.append(("original fitness", str(original["scenario"].iloc[0]), "original"))
    known = (
        {}
        if points is None
        else {row["scenario"]: row for _, row in points.drop_duplicates("scenario").iterrows()}
    )
    modified = list(dict.fromkeys(sources.loc[sources["arm"] == "modified", "scenario"]))
    for name in sorted(modified, key=lambda n: float(known[n]["penalty_weight"]) if n in known else math.inf):
        if name not in known:
            columns.append((name, name, "modified"))
            continue
        point = known[name]
        label = point_label(point)
        if float(point["penalty_weight"]) > 0:
            label += f"\n(lambda {lambda_text(float(point['penalty_weight']))})"
        columns.append((label, name, "modified"))
    return columns


def plot_sources(
    sources: pd.DataFrame, map_sources: pd.DataFrame, points: pd.DataFrame | None = None
) -> Figure:
    """Figure S6 from ``sources.csv``, ``map_sources.csv`` and ``pareto_sweep.csv``
    (:mod:`ite.study.sources`).

    Parameters
    ----------
    sources : pandas.DataFrame
        Per scenario of extracted maps, arm and measure: ``ratio``, ``ci_low``, ``ci_high``, ``eq_low``,
        ``eq_high`` and ``verdict``.
    map_sources : pandas.DataFrame
        Per extracted map: ``scenario``, ``arm``, ``map_seed``, ``penalty_weight`` and the measures of
        :func:`ite.study.map_comparison.compare_maps`.
    points : pandas.DataFrame, optional
        ``pareto_sweep.csv``: each reading's unit, weights and ``lambda``, which order and name the
        columns.
    """
    columns = readings(sources, points)
    x = np.arange(len(columns))
    fig = Figure(figsize=(max(8.5, 0.45 * len(columns) + 2.5), 18.5), layout="constrained")
    axes = fig.subplots(2 + len(DISTRIBUTIONS) + len(PANELS), 1, sharex=True)
    _map_panel(
        axes[0], map_sources, columns, MAP_MEASURES, "The maps themselves: dots per map seed, means joined"
    )
    _map_panel(
        axes[1], map_sources, columns, ELITE_MEASURES, "What their elites do: medians over each map's elites"
    )
    axes[1].set_yscale("log")
    axes[1].set_ylabel("elites,\nextracted / dedicated", fontsize=8)
    spread = axes[2 : 2 + len(DISTRIBUTIONS)]
    for ax, (measure, label) in zip(spread, DISTRIBUTIONS, strict=True):
        _distribution_panel(ax, map_sources, columns, measure, label)
    spread[0].set_title(
        "Their distributions: first quartile, median, third quartile, each averaged over the map seeds",
        fontsize=9,
        loc="left",
    )
    for ax, (metric, label) in zip(axes[-len(PANELS) :], PANELS, strict=True):
        low, high = MARGIN
        ax.axhspan(low, high, color="#9bbb59", alpha=0.25, gid=MARGIN_GID, label=f"margin ({low:g}-{high:g})")
        ax.axhline(1.0, color="black", lw=0.8)
        for k, (_, scenario, arm) in enumerate(columns):
            rows = sources[(sources["scenario"] == scenario) & (sources["arm"] == arm)]
            rows = rows[rows["metric"] == metric]
            if rows.empty:
                continue
            row = rows.iloc[0]
            colour = SOURCE_COLOURS.get(row["verdict"], "black")
            ax.plot([k, k], [row["ci_low"], row["ci_high"]], color=colour, lw=1.2, gid=INTERVAL_GID)
            ax.plot([k, k], [row["eq_low"], row["eq_high"]], color=colour, lw=4, gid=INTERVAL_GID)
            ax.scatter([k], [row["ratio"]], s=30, color=colour, edgecolor="black", zorder=5)
        ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=8)
        ax.text(0.99, 0.97, f"above 1: {ABOVE[metric]}", transform=ax.transAxes, ha="right", va="top",
                fontsize=7, color="#37474f")  # fmt: skip
        ax.grid(True, axis="y", alpha=0.3)
    for ax in [axes[1], *axes[-len(PANELS) :]]:
        # The ratio axes, after each set_yscale, which resets them: plain 0.8, 1, 2, not 8 x 10^-1.
        ax.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
        ax.yaxis.set_minor_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
        ax.tick_params(axis="y", which="minor", labelsize=7)
    bottom = axes[-1]
    bottom.set_xticks(x, [label for label, _, _ in columns], rotation=35, ha="right", fontsize=8)
    proxies = [
        Line2D([], [], ls="", marker="s", ms=6, color=colour, label=verdict)
        for verdict, colour in SOURCE_COLOURS.items()
    ]
    proxies += [
        Patch(facecolor=colour, alpha=0.5, edgecolor=colour, label=f"elites of the {side} maps")
        for side, colour in SIDE_COLOURS.items()
    ]
    proxies += [
        Line2D([], [], color="k", lw=1.2, label=f"{interval_level(sources)} interval, map level (Welch)"),
        Line2D([], [], color="k", lw=4, label="90 % interval, the equivalence test"),
    ]
    figure_legend(fig, axes, ncol=3, first=proxies)
    n_maps = int(sources["n_extracted"].max()) if len(sources) else 0
    fig.suptitle(
        "Figure S6: one map for every weight. Maps extracted from Pareto maps against dedicated maps\n"
        f"(the same map seeds, {n_maps} per reading; 1 is a dedicated map's result)",
        fontsize=9,
    )
    return fig


def _distribution_panel(
    ax, map_sources: pd.DataFrame, columns: list[tuple[str, str, str]], measure: str, label: str
) -> None:
    """Per column, a box from the first to the third quartile of ``measure`` over the elites and a line at
    its median, extracted left of dedicated, each averaged over the column's map seeds."""
    for k, (_, scenario, arm) in enumerate(columns):
        rows = reading_rows(map_sources, scenario, arm)
        for offset, (side, colour) in zip((-0.17, 0.17), SIDE_COLOURS.items(), strict=True):
            names = [f"{measure}_{q}_{side}" for q in ("q1", "median", "q3")]
            if rows.empty or not all(name in rows for name in names):
                continue  # a map_sources.csv from before the quartiles: no box to draw
            q1, median, q3 = (float(rows[name].mean()) for name in names)
            left = k + offset - 0.12
            ax.add_patch(Rectangle((left, q1), 0.24, q3 - q1, facecolor=colour, alpha=0.5, edgecolor=colour,
                                   gid=DISTRIBUTION_GID))  # fmt: skip
            ax.plot([left, left + 0.24], [median, median], color=colour, lw=1.5, gid=DISTRIBUTION_GID)
    if measure == "lateral_variance":
        ax.set_yscale("log")
    ax.autoscale_view()
    ax.set_ylabel(label, fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)


def _map_panel(
    ax, map_sources: pd.DataFrame, columns: list[tuple[str, str, str]], measures, title: str
) -> None:
    """Per map seed and column, each of ``measures`` (the share of cells, or a ratio extracted /
    dedicated); their means joined."""
    for column, label, marker in measures:
        means = []
        for k, (_, scenario, arm) in enumerate(columns):
            rows = reading_rows(map_sources, scenario, arm)
            if column == "shared_cells":
                values = rows["shared_cells"].to_numpy(float)
            else:
                values = (rows[f"{column}_extracted"] / rows[f"{column}_dedicated"]).to_numpy(float)
            offsets = np.linspace(-0.15, 0.15, len(values)) if len(values) > 1 else np.zeros(len(values))
            ax.scatter(k + offsets, values, s=10, marker=marker, color="#607d8b", alpha=0.7, gid=MAP_GID)
            means.append(float(np.mean(values)) if len(values) else math.nan)
        style = {"marker": marker, "color": "#37474f", "lw": 1, "ms": 5}
        # The original fitness is no point of eq 7: its mean stands alone, the readings of eq 7 joined.
        eq7 = [k for k, (_, _, arm) in enumerate(columns) if arm == "modified"]
        ax.plot(eq7, [means[k] for k in eq7], label=label, gid=MAP_GID, **style)
        alone = [k for k, (_, _, arm) in enumerate(columns) if arm == "original"]
        ax.plot(alone, [means[k] for k in alone], ls="", gid=MAP_GID, **style)
    ax.axhline(1.0, color="black", lw=0.8)
    ax.set_ylabel("map level,\nextracted against dedicated", fontsize=8)
    ax.set_title(title, fontsize=9, loc="left")
    ax.grid(True, axis="y", alpha=0.3)
