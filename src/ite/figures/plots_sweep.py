"""Figure S5, the price of straightness: the three claims along eq 7's penalty weight.

Like :mod:`ite.figures.plots`, the function takes data and returns a matplotlib
Figure built without pyplot. The x axis is ``lambda = s w_v / w_d``
(:mod:`ite.study.sweep`) on a log scale; each panel is one claim's ratio
original / modified, with the five (or R) per-map ratios as dots, the
map-level 95 % interval as a bar coloured by the claim's verdict, and the
points of the curve (``w_d`` kept) joined by straight segments, no fitted
curve. A point with other weights is drawn apart, not joined. The zero dose
(``w_v = 0``: eq 7 without its penalty, ``lambda = 0``) has no place on a log
axis: it is drawn at the curve's left end, half a decade before its first
point, past a dotted break, and labelled "no penalty". Where the study also
ran the sweep from maps extracted from Pareto maps (``pareto_sweep.csv``),
that curve is drawn over it as a line with its map-level 95 % band, its own
zero dose as an open square, and its ``lambda*`` as a dotted line.
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedFormatter, FixedLocator, FuncFormatter, NullLocator

from ite.figures.panels import VERDICT_COLOURS, figure_legend, label_sides
from ite.study.analysis import CLAIMS, EQUIVALENCE_BAND, FOUR_TIMES_BAND, VERDICTS
from ite.study.sweep import point_label, study_star

#: The shading of a panel's region of the paper's claim.
CLAIM_REGION = {"color": "#9bbb59", "alpha": 0.25}
#: gid of the artists a test looks for.
BAND_GID, DOTS_GID, INTERVAL_GID, CURVE_GID, STAR_GID, BREAK_GID, TOST_GID = (
    "claim-band",
    "per-map",
    "interval",
    "curve",
    "lambda-star",
    "zero-dose-break",
    "tost-interval",
)
#: The curve from maps extracted from Pareto maps, and its gids.
PARETO_COLOUR = "#7b1fa2"
PARETO_GID, PARETO_STAR_GID = "pareto-curve", "pareto-lambda-star"
#: The claims whose rule reads the 90 % interval (two one-sided tests against a band).
TOST_METRICS: tuple[str, ...] = ("lateral_variance", "iterations")
#: The widest line of the title, in characters at its size, that the figure's 8.5 inches hold.
TITLE_WIDTH = 100
#: How far left of the first positive lambda the zero dose sits, in decades.
ZERO_DOSE_OFFSET = 0.5

#: Each panel's title: its claim in the paper's words.
TITLES: dict[str, str] = {claim["metric"]: claim["title"] for claim in CLAIMS}

PANELS: tuple[tuple[str, str], ...] = (
    ("lateral_variance", "lateral variance, original / modified"),
    ("iterations", "trials, original / modified"),
    ("max_forward", "max distance forward, original / modified"),
)


def x_positions(weights: pd.Series, also: pd.Series | None = None) -> pd.Series:
    """Where each point is drawn on the log axis: at its lambda, the zero dose left of the curve
    (of both curves, with ``also`` the other curve's weights)."""
    weights = weights.astype(float)
    every = weights if also is None else pd.concat([weights, also.astype(float)])
    positive = every[every > 0]
    zero = (positive.min() if len(positive) else 1.0) / 10**ZERO_DOSE_OFFSET
    return weights.where(weights > 0, zero)


def _shade(ax, metric: str) -> None:
    if metric == "lateral_variance":
        low, high = FOUR_TIMES_BAND
        ax.axhspan(low, high, gid=BAND_GID, **CLAIM_REGION, label=f"about four times ({low:g}-{high:g})")
    elif metric == "iterations":
        low, high = EQUIVALENCE_BAND
        ax.axhspan(low, high, gid=BAND_GID, **CLAIM_REGION, label=f"equivalence margin ({low:g}-{high:g})")
    else:
        ax.axhspan(1e-3, 1.0, gid=BAND_GID, **CLAIM_REGION, label="the modification walks farther (below 1)")


def plot_sweep(
    sweep: pd.DataFrame,
    replicates: pd.DataFrame,
    star: pd.DataFrame | None = None,
    pareto: pd.DataFrame | None = None,
) -> Figure:
    """Figure S5 from ``sweep.csv``, ``replicates.csv`` and ``lambda_star.csv`` (:mod:`ite.study.sweep`).

    Parameters
    ----------
    sweep : pandas.DataFrame
        One row per point and metric: ``penalty_weight``, ``on_curve``,
        ``ratio``, ``ci_low``, ``ci_high``, ``verdict``, and the point's unit
        and weights.
    replicates : pandas.DataFrame
        Per scenario, metric and map seed, ``ratio`` (the per-map ratios).
    star : pandas.DataFrame, optional
        ``lambda_star.csv``: the study's estimate and interval are drawn on
        the lateral-variance panel, and the Pareto curve's estimate (its
        ``maps`` ``pareto``) as a dotted line.
    pareto : pandas.DataFrame, optional
        ``pareto_sweep.csv``, as ``sweep``: drawn as a line and band.
    """
    pareto = sweep.iloc[0:0] if pareto is None else pareto
    sweep = sweep.assign(x=x_positions(sweep["penalty_weight"], pareto["penalty_weight"]))
    pareto = pareto.assign(x=x_positions(pareto["penalty_weight"], sweep["penalty_weight"]))
    points = sweep.drop_duplicates("scenario").sort_values("penalty_weight")
    zero_dose = bool((points["penalty_weight"] == 0).any())
    fig = Figure(figsize=(8.5, 10.5), layout="constrained")
    axes = fig.subplots(len(PANELS), 1, sharex=True)
    spread = 0.06  # in log10 lambda: how far apart a point's per-map dots are set
    for ax, (metric, label) in zip(axes, PANELS, strict=True):
        rows = sweep[sweep["metric"] == metric].sort_values("penalty_weight")
        _shade(ax, metric)
        ax.axhline(1.0, color="black", lw=0.8)
        curve = rows[rows["on_curve"].astype(bool)]
        ax.plot(curve["x"], curve["ratio"], color="#455a64", lw=1, zorder=2, gid=CURVE_GID)
        if zero_dose:
            gap = points.loc[points["penalty_weight"] == 0, "x"].iloc[0] * 10 ** (ZERO_DOSE_OFFSET / 2)
            ax.axvline(gap, color="#757575", ls=":", lw=1, gid=BREAK_GID)
        values = []
        for row in rows.itertuples():
            dots = replicates[(replicates["scenario"] == row.scenario) & (replicates["metric"] == metric)]
            offsets = np.linspace(-spread, spread, len(dots)) if len(dots) > 1 else np.zeros(len(dots))
            x_dots = row.x * 10**offsets
            ax.scatter(x_dots, dots["ratio"], s=12, color="#607d8b", alpha=0.8, zorder=3, gid=DOTS_GID)
            colour = VERDICT_COLOURS.get(row.verdict, "black")
            tost = metric in TOST_METRICS and "eq_low" in rows.columns
            ax.plot(
                [row.x] * 2,
                [row.ci_low, row.ci_high],
                color=colour,
                lw=1.2 if tost else 3,
                zorder=4,
                gid=INTERVAL_GID,
            )
            if tost:
                # The interval the rule reads: thick, inside the thin 95 % one.
                ax.plot([row.x] * 2, [row.eq_low, row.eq_high], color=colour, lw=4, zorder=4, gid=TOST_GID)
            marker = "o" if row.on_curve else ("s" if row.penalty_weight == 0 else "D")
            ax.scatter(
                [row.x],
                [row.ratio],
                marker=marker,
                s=40,
                color=colour,
                edgecolor="black",
                zorder=5,
            )
            values += [row.ci_low, row.ci_high, *dots["ratio"]]
        values += _draw_pareto(ax, pareto[pareto["metric"] == metric])
        finite = [v for v in values if np.isfinite(v) and v > 0]
        if finite:
            low, high = min([*finite, 0.8]), max([*finite, 1.25])
            ax.set_ylim(low / 1.25, high * 1.25)
        ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.set_title(TITLES[metric], fontsize=9, loc="left")
        label_sides(ax, metric, horizontal=False)
        if metric == "lateral_variance" and star is not None and len(star):
            _draw_star(ax, study_star(star))
            of_pareto = star[star["maps"] == "pareto"] if "maps" in star.columns else star.iloc[0:0]
            if len(of_pareto) and math.isfinite(float(of_pareto["estimate"].iloc[0])):
                estimate = float(of_pareto["estimate"].iloc[0])
                ax.axvline(estimate, color=PARETO_COLOUR, ls=":", lw=1.2, gid=PARETO_STAR_GID)
        ax.grid(True, which="major", axis="y", alpha=0.3)
    for ax in axes:
        ax.set_xscale("log")
        # Plain numbers on the log axes: 0.6, 1, 2, not 6 x 10^-1.
        ax.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
        ax.yaxis.set_minor_formatter(FuncFormatter(_minor_label))
        ax.tick_params(axis="y", which="minor", labelsize=7)
    bottom = axes[-1]
    bottom.xaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    bottom.set_xlabel("lambda = s w_v / w_d: eq 7's penalty on 1 m^2 of lateral variance against 1 m forward")
    # The named readings above the first panel, made after the log scale so that they sit right.
    top = axes[0].secondary_xaxis("top")
    top.xaxis.set_major_locator(FixedLocator(points["x"].to_numpy(float)))
    top.xaxis.set_major_formatter(FixedFormatter([point_label(row) for _, row in points.iterrows()]))
    top.xaxis.set_minor_locator(NullLocator())
    top.tick_params(axis="x", labelsize=7, labelrotation=30)
    _stagger(top.xaxis, np.log10(points["x"].to_numpy(float)))
    # The verdicts' colours, then every panel's region and interval, in one legend below the panels.
    proxies = [
        Line2D([], [], ls="", marker="s", ms=6, color=VERDICT_COLOURS[verdict], label=verdict)
        for verdict in VERDICTS
    ]
    proxies += [
        Line2D([], [], ls="", marker="o", ms=4, color="#607d8b", label="each map (map seed)"),
        Line2D([], [], color="k", lw=1.2, label="95 % interval, map level"),
        Line2D([], [], color="k", lw=4, label="90 % interval, which claims 1 and 2 read"),
    ]
    if len(pareto):
        proxies.append(
            Line2D([], [], color=PARETO_COLOUR, lw=1.2, label="maps extracted from Pareto maps, 95 % band")
        )
    figure_legend(fig, axes, ncol=3, first=proxies)
    shapes = "circles joined: w_d kept; diamond: other weights"
    if zero_dose:
        shapes += "; square: no penalty (lambda 0), left of the break"
    if len(pareto):
        shapes += "; purple: the same from maps extracted from Pareto maps; dotted: their lambda*"
    # Wrapped to the figure's width: each shape added to the key makes the line longer.
    key = textwrap.fill(f"(map-level intervals coloured by verdict; {shapes})", TITLE_WIDTH)
    fig.suptitle(
        f"Figure S5: the price of straightness. Ratio original / modified along eq 7's penalty weight\n{key}",
        fontsize=9,
    )
    return fig


#: Neighbouring named readings nearer than this (decades of lambda) would print over each other.
CROWDED_DECADES = 0.3
#: How far a crowded reading's name is raised above its neighbour's (points).
STAGGER_PAD = 24.0


def _stagger(axis, positions: np.ndarray) -> None:
    """Raise a crowded tick's name (1/31.6 m beside 1/24 m) to the lowest level that no name within
    :data:`CROWDED_DECADES` before it holds, so that none overlap however many crowd together."""
    ticks = axis.get_major_ticks(len(positions))
    levels: list[int] = []
    for k, tick in enumerate(ticks):
        taken = {levels[j] for j in range(k) if positions[k] - positions[j] < CROWDED_DECADES}
        level = min(set(range(len(taken) + 1)) - taken)
        levels.append(level)
        tick.set_pad(tick.get_pad() + level * STAGGER_PAD)


def _draw_pareto(ax, rows: pd.DataFrame) -> list[float]:
    """The curve from extracted maps: its points joined, their 95 % band, its points off the curve open;
    returns the values drawn, for the panel's limits."""
    if rows.empty:
        return []
    rows = rows.sort_values("penalty_weight")
    joined = rows[rows["on_curve"].astype(bool)]
    band = {"color": PARETO_COLOUR, "alpha": 0.12, "lw": 0}
    ax.fill_between(joined["x"], joined["ci_low"], joined["ci_high"], gid=PARETO_GID, **band)
    ax.plot(joined["x"], joined["ratio"], color=PARETO_COLOUR, lw=1.2, zorder=3, gid=PARETO_GID)
    # Off the curve, as the dedicated points are: the zero dose a square, other weights a diamond (open).
    apart = rows[~rows["on_curve"].astype(bool)]
    for shape, part in (
        ("s", apart[apart["penalty_weight"] == 0]),
        ("D", apart[apart["penalty_weight"] > 0]),
    ):
        if len(part):
            ax.plot(
                part["x"], part["ratio"], ls="", marker=shape, mfc="none", mec=PARETO_COLOUR, gid=PARETO_GID
            )
    return [*joined["ci_low"], *joined["ci_high"], *apart["ratio"]]


def _minor_label(value: float, _position: int) -> str:
    """2 and 5 of each decade get their number, the other minor ticks none."""
    if value <= 0:
        return ""
    leading = round(value / 10 ** np.floor(np.log10(value)))
    return f"{value:g}" if leading in (2, 5) else ""


def _draw_star(ax, star: pd.Series) -> None:
    """lambda* (where the ratio is 4) and its interval, on the lateral-variance panel."""
    estimate, low, high = (float(star[k]) for k in ("estimate", "ci_low", "ci_high"))
    if np.isfinite(low) and np.isfinite(high):
        ax.axvspan(low, high, color="#1565c0", alpha=0.1, gid=STAR_GID)
    if math.isfinite(estimate):
        ax.axvline(estimate, color="#1565c0", ls="--", lw=1, gid=STAR_GID)
        ax.annotate(
            f"ratio 4 at lambda {estimate:.3g} [{low:.3g}, {high:.3g}]",
            (estimate, 4.0),
            xytext=(6, -14),
            textcoords="offset points",
            fontsize=7,
            color="#1565c0",
        )
