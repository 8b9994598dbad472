"""Figures of the robustness study: S3, what each fitness does to the map; S4, the claims per scenario.

Like :mod:`ite.figures.plots`, each function takes data and returns a matplotlib
Figure built without pyplot.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

from ite.figures.panels import VERDICT_COLOURS, figure_legend, label_sides
from ite.figures.plots import VARIANT_COLOURS, VARIANT_LABELS
from ite.settings import FitnessSettings, unit_label, units_per_metre
from ite.study.analysis import CLAIMS, EQUIVALENCE_BAND, FOUR_TIMES_BAND
from ite.study.sweep import point_name, scenario_names

#: Colour of a modified map built with other eq 7 weights than the study's base.
OTHER_WEIGHTS_COLOUR = "#8064a2"
#: How the paper's claim is drawn in Figure S4.
PAPER = {"color": "#9bbb59", "alpha": 0.25}


def _map_group(frame: pd.DataFrame, base_weights: tuple[float, float]) -> tuple[str, str, str]:
    """(unit, series label, colour) of a map, from its metadata; other weights than ``base_weights`` named."""
    attrs = frame.attrs
    variant, unit = attrs["fitness"], attrs["length_unit"]
    weights = attrs.get("fitness_weights", {})
    label, colour = VARIANT_LABELS.get(variant, variant), VARIANT_COLOURS.get(variant)
    own = (weights.get("w_distance"), weights.get("w_variance"))
    if variant == "modified" and own != tuple(float(w) for w in base_weights):
        label += f", weights {weights['w_distance']:g} / {weights['w_variance']:g}"
        colour = OTHER_WEIGHTS_COLOUR
    return unit, label, colour


def _per_decade(values: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Histogram of ``values`` over log-spaced ``edges`` as a density per decade.

    Each bin's share of the values divided by its width in log10 units, so
    that the steps integrate to 1 over log10 of the values and a hump sits
    where the values are. (A density per linear unit over log-spaced bins
    divides by widths that grow with the value, and moves every hump to the
    left.)
    """
    counts, _ = np.histogram(values, bins=edges)
    return counts / (max(len(values), 1) * np.diff(np.log10(edges)))


def _row_name(unit: str, base_weights: tuple[float, float]) -> str:
    """A row's reading of eq 7 by its one name (:func:`ite.study.sweep.point_name`), at the base weights."""
    scale = units_per_metre(unit)
    w_distance, w_variance = base_weights
    point = {"penalty_weight": scale * w_variance / w_distance, "on_curve": w_variance > 0,
             "unit_scale": scale, "length_unit": unit_label(unit)}  # fmt: skip
    return point_name(point)


#: gid of the text in each row that says how many maps and elites each series pools.
S3_COUNTS_GID = "counts"


def plot_map_measures(
    frames: Sequence[pd.DataFrame], base_weights: tuple[float, float] | None = None
) -> Figure:
    """Figure S3: the elites' lateral variance and maximum forward distance, original against modified.

    One row per length unit of the modified fitness, by eq 7's penalty
    weight, each named as every page names its point of the sweep
    (:func:`ite.study.sweep.point_name`); the left column is the lateral
    variance, the right one the maximum forward distance, each column on one
    x and one y scale so that rows compare. Each kind of map is pooled over
    its map seeds; the original maps, stored in metres and the same in every
    unit, are in every row, and the measures are in metres (the map files'
    ``lateral_variance`` and ``max_forward`` columns). Lateral variance
    spans orders of magnitude: it is binned evenly in log10 and drawn on a
    log axis as a density per decade (the share of the kind's elites per
    factor of 10), so that the area under each step line is 1 and its hump
    sits at the typical elite. The forward distances are binned evenly in
    metres, a density per metre. Dotted lines mark the medians. One legend,
    below the panels, names the kinds; each row says in its corner how many
    maps and elites each of its kinds pools.

    Parameters
    ----------
    frames : sequence of pandas.DataFrame
        Maps as :func:`ite.qd.maps.load_map` returns them.
    base_weights : (float, float), optional
        The study's base eq 7 weights ``(w_distance, w_variance)``: a
        modified map built with others is drawn apart, its weights in its
        label. By default the settings' defaults
        (:class:`ite.settings.FitnessSettings`).
    """
    if not frames:
        raise ValueError("plot_map_measures needs at least one map")
    if base_weights is None:
        defaults = FitnessSettings()
        base_weights = (defaults.w_distance, defaults.w_variance)
    groups: dict[str, dict[tuple[str, str], list[pd.DataFrame]]] = {}
    shared: dict[tuple[str, str], list[pd.DataFrame]] = {}
    for frame in frames:
        unit, label, colour = _map_group(frame, base_weights)
        if frame.attrs["fitness"] == "original":
            # Stored in metres, an original map serves every unit: it goes in every row.
            shared.setdefault((label, colour), []).append(frame)
            continue
        groups.setdefault(unit, {}).setdefault((label, colour), []).append(frame)
    if not groups:
        groups["m"] = {}
    # Top to bottom by units per metre, which is eq 7's penalty weight at the base weights.
    units = sorted(groups, key=units_per_metre)
    # Never wider than 1.6:1, so that a figure of one or two readings stays readable at a page's width.
    fig = Figure(figsize=(9.0, max(5.7, 1.0 + 1.9 * len(units))), layout="constrained")
    axes = fig.subplots(len(units), 2, squeeze=False, sharex="col", sharey="col")
    lateral = np.concatenate([f["lateral_variance"].to_numpy(float) for f in frames])
    positive = lateral[lateral > 0]
    low = max(float(positive.min()) if len(positive) else 1e-6, 1e-8)
    high = max(float(lateral.max()), low * 10)
    lateral_bins = np.geomspace(low, high, 40)
    forward = np.concatenate([f["max_forward"].to_numpy(float) for f in frames])
    forward_bins = np.linspace(min(0.0, float(forward.min())), float(forward.max()) + 1e-9, 40)
    peaks = np.zeros(2)
    for row, unit in enumerate(units):
        left, right = axes[row]
        counts = []
        for (label, colour), members in {**shared, **groups[unit]}.items():
            elites = pd.concat(members, ignore_index=True)
            counts.append(
                f"{label}: {len(members)} map{'s' if len(members) > 1 else ''}, {len(elites):,} elites"
            )
            values = np.clip(elites["lateral_variance"].to_numpy(float), low, None)
            per_decade = _per_decade(values, lateral_bins)
            left.stairs(per_decade, lateral_bins, color=colour, lw=1.6, label=label)
            left.axvline(np.median(values), color=colour, ls=":", lw=1)
            distances = elites["max_forward"].to_numpy(float)
            per_metre, _ = np.histogram(distances, bins=forward_bins, density=True)
            right.stairs(per_metre, forward_bins, color=colour, lw=1.6)
            peaks = np.maximum(peaks, [per_decade.max(initial=0), per_metre.max(initial=0)])
            right.axvline(np.median(distances), color=colour, ls=":", lw=1)
        left.set_title(f"eq 7 at {_row_name(unit, base_weights)}", fontsize=9, loc="left")
        # In the right panel's upper right, where the long tail of the distances leaves room.
        right.text(0.98, 0.95, "\n".join(counts), transform=right.transAxes, ha="right", va="top",
                   fontsize=6.5, color="#37474f", gid=S3_COUNTS_GID)  # fmt: skip
        left.set_xscale("log")
        left.set_ylabel("share per decade", fontsize=8)
        right.set_ylabel("share per m", fontsize=8)
        for ax in (left, right):
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
    # One y scale per column, set once every row is drawn, with room above the peaks for the counts.
    for column, peak in enumerate(peaks):
        axes[0, column].set_ylim(0, 1.45 * peak if peak > 0 else 1.0)
    axes[-1, 0].set_xlabel("lateral variance of an elite, mean x^2 (m^2; log scale)")
    axes[-1, 1].set_xlabel("maximum forward distance of an elite (m)")
    median = Line2D([], [], color="0.3", ls=":", lw=1, label="median")
    figure_legend(fig, axes[:, 0], ncol=4, last=[median])
    fig.suptitle(
        "Figure S3. What each fitness does to the map: the elites' lateral variance (left, density per\n"
        "decade) and maximum forward distance (right, density per m), one row per reading of eq 7",
        fontsize=10,
    )
    return fig


def _narrow_ticks(left: float, right: float, most: int = 10) -> np.ndarray | None:
    """Evenly stepped ticks for a log axis spanning less than a factor of 4, None for wider ones.

    Over so narrow a span a log axis has no tick between 1 and 2, so the
    ratios above 1 that matter here (1.1, 1.2, ...) would go unlabelled.
    """
    if right / left >= 4:
        return None
    for step in (0.05, 0.1, 0.2, 0.5):
        ticks = np.arange(np.ceil(left / step) * step, right, step)
        if len(ticks) <= most:
            return np.round(ticks, 2)
    return None


def _minor_label(value: float, dense: bool) -> str:
    leading = round(value / 10 ** np.floor(np.log10(value)))
    return f"{value:g}" if dense or leading in (2, 5) else ""


#: gid of the artists a test looks for.
S4_BAND_GID, S4_DOTS_GID, S4_GROUP_GID, S4_TOST_GID = "claim-band", "per-map", "group", "tost-interval"
#: The claims whose rule reads the 90 % interval (two one-sided tests against a band).
S4_TOST_METRICS: tuple[str, ...] = ("lateral_variance", "iterations")


def _scenario_groups(claims: pd.DataFrame, points: pd.DataFrame | None) -> list[tuple[str, list[str]]]:
    """("readings of eq 7", the sweep's scenarios by lambda) and ("other choices", the rest)."""
    scenarios = list(dict.fromkeys(claims["scenario"]))
    if points is None or points.empty:
        return [("scenarios", scenarios)]
    ordered = points.drop_duplicates("scenario").sort_values("penalty_weight")["scenario"]
    readings = [s for s in ordered if s in scenarios]
    others = [s for s in scenarios if s not in readings]
    return [
        (name, group) for name, group in (("readings of eq 7", readings), ("other choices", others)) if group
    ]


def plot_robustness(
    claims: pd.DataFrame, replicates: pd.DataFrame | None = None, points: pd.DataFrame | None = None
) -> Figure:
    """Figure S4: a forest plot, one panel per claim, one row per scenario, grouped.

    Each row is the map-level ratio original / modified with its 95 %
    interval (the map as the unit), its marker coloured by the claim's
    verdict (:data:`ite.figures.plots_sweep.VERDICT_COLOURS`), each map
    seed's ratio as a small dot; below it, in grey, the ratio of pooled
    means with its interval conditional on the maps. Rows are grouped: the
    readings of eq 7 (the points of the penalty-weight sweep, by ``lambda``)
    and the other choices, each point of the sweep by its one name
    (:func:`ite.study.sweep.point_name`). Each panel is titled with its
    claim in the paper's words, shades the claim's region (the band 3-5 of
    "four times", the equivalence margin 0.8-1.25 for the trials, the side
    where the modification walks farther) and says above the panel what
    each side of 1 means, each label on its own side. One legend serves the
    three panels.

    Parameters
    ----------
    claims : pandas.DataFrame
        :func:`ite.study.robustness.claims_table`'s first table.
    replicates : pandas.DataFrame, optional
        Its per-map table (``ratio`` per scenario, metric and map seed).
    points : pandas.DataFrame, optional
        ``sweep.csv`` or :func:`ite.study.sweep.points_frame`: which
        scenarios are readings of eq 7.
    """
    groups = _scenario_groups(claims, points)
    names = scenario_names(points)
    order, labels, separators = [], [], []
    for _, group in groups:
        if order:
            separators.append(len(order))
        order += group
        labels += [names.get(scenario, scenario) for scenario in group]
    n = len(order)
    fig = Figure(figsize=(13.5, 2.8 + 0.45 * n), layout="constrained")
    axes = fig.subplots(1, len(CLAIMS), sharey=True)
    rows = np.arange(n)[::-1].astype(float)
    for ax, claim in zip(axes, CLAIMS, strict=True):
        metric = claim["metric"]
        part = claims[claims["claim"] == claim["claim"]].set_index("scenario").reindex(order)
        ratio = part["ratio"].to_numpy(float)
        low, high = part["ci_low"].to_numpy(float), part["ci_high"].to_numpy(float)
        values = [ratio, low, high, [1.0]] + [
            part[c].to_numpy(float) for c in ("pooled_ratio", "ci_low_within", "ci_high_within")
        ]
        dots = None
        if replicates is not None:
            dots = replicates[replicates["metric"] == metric]
            values.append(dots["ratio"].to_numpy(float))
        span = np.concatenate(values)
        span = span[np.isfinite(span) & (span > 0)]
        left, right = 0.8 * span.min(), 1.25 * span.max()
        if metric == "lateral_variance":
            right = max(right, 1.25 * FOUR_TIMES_BAND[1])
            ax.axvspan(*FOUR_TIMES_BAND, **PAPER, gid=S4_BAND_GID, label="about four times (3-5)")
        elif metric == "iterations":
            left, right = min(left, 0.7), max(right, 1.4)
            ax.axvspan(*EQUIVALENCE_BAND, **PAPER, gid=S4_BAND_GID, label="equivalence margin (0.8-1.25)")
        else:
            left = min(left, 0.7)
            ax.axvspan(left, 1.0, **PAPER, gid=S4_BAND_GID, label="the modification walks farther")
        ax.axvline(1.0, color="k", lw=0.8)
        ax.hlines(rows, low, high, color="k", lw=1.5, label="map-level 95 % interval")
        if metric in S4_TOST_METRICS and "eq_low" in part.columns:
            # The interval the rule reads (two one-sided tests at 5 %): thick, inside the 95 % one.
            eq_low, eq_high = part["eq_low"].to_numpy(float), part["eq_high"].to_numpy(float)
            ax.hlines(rows, eq_low, eq_high, color="k", lw=4.5, gid=S4_TOST_GID,
                      label="map-level 90 % interval, which the rule reads")  # fmt: skip
        within_low, within_high = (
            part["ci_low_within"].to_numpy(float),
            part["ci_high_within"].to_numpy(float),
        )
        pooled = part["pooled_ratio"].to_numpy(float)
        # An error bar, so that the legend shows the glyph the panel draws: a square on its line.
        ax.errorbar(
            pooled, rows - 0.25, xerr=[pooled - within_low, within_high - pooled], fmt="s", color="0.6",
            ms=4, lw=1.0, capsize=0, label="ratio of pooled means, interval conditional on the maps",
        )  # fmt: skip
        if dots is not None:
            position = dict(zip(order, rows, strict=True))
            keep = dots["scenario"].isin(position)
            y = dots.loc[keep, "scenario"].map(position).to_numpy(float) + 0.22
            ax.plot(dots.loc[keep, "ratio"], y, ".", color="#607d8b", ms=4, gid=S4_DOTS_GID,
                    label="each map seed's ratio")  # fmt: skip
        verdicts = part["verdict"].fillna("inconclusive").to_numpy()
        for verdict, colour in VERDICT_COLOURS.items():
            chosen = verdicts == verdict
            ax.plot(ratio[chosen], rows[chosen], "o", color=colour, mec="k", ms=7,
                    label=f"{verdict} (the rule's verdict)")  # fmt: skip
        for separator in separators:
            ax.axhline(rows[separator] + 0.5, color="0.3", lw=0.8, ls="--", gid=S4_GROUP_GID)
        ax.set_xscale("log")
        ax.set_xlim(left, right)
        ax.xaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
        if (narrow := _narrow_ticks(left, right)) is not None:
            ax.xaxis.set_major_locator(FixedLocator(narrow))
            ax.xaxis.set_minor_locator(NullLocator())
        else:
            # Within a decade every minor tick gets its number; over several, only 2 and 5.
            dense = right / left < 12
            ax.xaxis.set_minor_formatter(
                FuncFormatter(lambda value, _, dense=dense: _minor_label(value, dense))
            )
            ax.tick_params(axis="x", which="minor", labelsize=7)
        ax.set_title(textwrap.fill(claim["title"], 34), fontsize=10, pad=24)
        label_sides(ax, metric)
        ax.set_xlabel("ratio original / modified (log scale)")
        ax.grid(axis="x", alpha=0.3, which="both")
    # Below the panels, where it hides no interval.
    figure_legend(fig, axes)
    axes[0].set_yticks(rows, labels)
    for (name, _), top in zip(groups, rows[[order.index(g[0]) for _, g in groups]], strict=True):
        axes[0].annotate(name, (0, top + 0.45), xycoords=("axes fraction", "data"), xytext=(-4, 0),
                         textcoords="offset points", ha="right", va="bottom", fontsize=8, fontweight="bold",
                         gid=S4_GROUP_GID)  # fmt: skip
    fig.suptitle(
        "Figure S4. The paper's claims per scenario: the map-level ratio original / modified, its 95 %\n"
        "interval (thin) and the 90 % one that claims 1 and 2's rules read (thick), coloured by verdict"
    )
    return fig
