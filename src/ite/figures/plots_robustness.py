"""Figures of the robustness study: S3, what each fitness does to the map; S4, the claims per scenario.

Like :mod:`ite.figures.plots`, each function takes data and returns a matplotlib
Figure built without pyplot.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

from ite.figures.plots import VARIANT_COLOURS, VARIANT_LABELS
from ite.study.analysis import CLAIMS, FOUR_TIMES_BAND

#: Colour of a modified map built with other eq 7 weights than the default.
OTHER_WEIGHTS_COLOUR = "#8064a2"
#: How the paper's claim is drawn in Figure S4.
PAPER = {"color": "#9bbb59", "alpha": 0.25}
_UNIT_ORDER = ("m", "cm", "mm")


def _map_group(frame: pd.DataFrame) -> tuple[str, str, str]:
    """(unit, series label, colour) of a map, from its metadata."""
    attrs = frame.attrs
    variant, unit = attrs["fitness"], attrs["length_unit"]
    weights = attrs.get("fitness_weights", {})
    label, colour = VARIANT_LABELS.get(variant, variant), VARIANT_COLOURS.get(variant)
    if variant == "modified" and (weights.get("w_distance"), weights.get("w_variance")) != (0.6, 0.4):
        label += f", weights {weights['w_distance']:g} / {weights['w_variance']:g}"
        colour = OTHER_WEIGHTS_COLOUR
    return unit, label, colour


def plot_map_measures(frames: Sequence[pd.DataFrame]) -> Figure:
    """Figure S3: the elites' lateral variance and maximum forward distance, original against modified.

    One column per length unit of the modified fitness, pooled over the map
    seeds of each kind of map; the original maps, stored in metres and the
    same in every unit, are in every column; the measures themselves are in metres (the map files'
    ``lateral_variance`` and ``max_forward`` columns), so columns compare.
    Histograms are densities over each kind's elites; lateral variance on a
    log scale, since it spans orders of magnitude.

    Parameters
    ----------
    frames : sequence of pandas.DataFrame
        Maps as :func:`ite.qd.maps.load_map` returns them.
    """
    if not frames:
        raise ValueError("plot_map_measures needs at least one map")
    groups: dict[str, dict[tuple[str, str], list[pd.DataFrame]]] = {}
    shared = []
    for frame in frames:
        unit, label, colour = _map_group(frame)
        if frame.attrs["fitness"] == "original":
            # Stored in metres, an original map serves every unit: it goes in every column.
            shared.append(((label, colour), frame))
            continue
        groups.setdefault(unit, {}).setdefault((label, colour), []).append(frame)
    if not groups:
        groups["m"] = {}
    for unit in groups:
        originals: dict[tuple[str, str], list[pd.DataFrame]] = {}
        for key, frame in shared:
            originals.setdefault(key, []).append(frame)
        groups[unit] = {**originals, **groups[unit]}
    units = sorted(groups, key=lambda u: _UNIT_ORDER.index(u) if u in _UNIT_ORDER else len(_UNIT_ORDER))
    fig = Figure(figsize=(4.6 * len(units), 7.2), layout="constrained")
    axes = fig.subplots(2, len(units), squeeze=False)
    lateral = np.concatenate([f["lateral_variance"].to_numpy(float) for f in frames])
    positive = lateral[lateral > 0]
    low = max(float(positive.min()) if len(positive) else 1e-6, 1e-8)
    high = max(float(lateral.max()), low * 10)
    lateral_bins = np.geomspace(low, high, 40)
    forward = np.concatenate([f["max_forward"].to_numpy(float) for f in frames])
    forward_bins = np.linspace(min(0.0, float(forward.min())), float(forward.max()) + 1e-9, 40)
    for column, unit in enumerate(units):
        top, bottom = axes[0, column], axes[1, column]
        for (label, colour), members in groups[unit].items():
            elites = pd.concat(members, ignore_index=True)
            text = f"{label} ({len(members)} maps, {len(elites):,} elites)"
            values = np.clip(elites["lateral_variance"].to_numpy(float), low, None)
            style = {"density": True, "histtype": "step", "lw": 1.6, "color": colour}
            top.hist(values, bins=lateral_bins, **style)
            top.axvline(np.median(values), color=colour, ls=":", lw=1)
            bottom.hist(elites["max_forward"], bins=forward_bins, label=text, **style)
            bottom.axvline(elites["max_forward"].median(), color=colour, ls=":", lw=1)
        top.set_xscale("log")
        top.set(title=f"fitness lengths in {unit}", xlabel="lateral variance of an elite, mean x^2 (m^2)")
        bottom.set(xlabel="maximum forward distance of an elite (m)")
        # The long right tail of the distances leaves room for the legend.
        bottom.legend(fontsize=7, loc="upper right")
        for ax in (top, bottom):
            ax.set_ylabel("density")
            ax.grid(alpha=0.3)
    # One column is too narrow for the title on one line.
    separator = " " if len(units) > 1 else "\n"
    fig.suptitle(f"Figure S3. What each fitness does to the map{separator}(dotted: medians)")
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


def plot_robustness(claims: pd.DataFrame) -> Figure:
    """Figure S4: a forest plot, one panel per claim, one row per scenario.

    Each row is the map-level ratio original / modified with its 95 %
    interval (the map as the unit), filled when the interval agrees with the
    paper's claim, hollow when not; below it, in grey, the ratio of pooled
    means with its interval conditional on the maps, which leaves out the
    spread between maps. The claim is drawn in each panel: the band 3-5 of "four times"
    lower lateral variance; no effect on iterations (ratio 1); a farther
    walk with the modification (ratio below 1).

    Parameters
    ----------
    claims : pandas.DataFrame
        :func:`ite.study.robustness.claims_table`'s first table.
    """
    scenarios = list(dict.fromkeys(claims["scenario"]))
    fig = Figure(figsize=(13, 2.4 + 0.42 * len(scenarios)), layout="constrained")
    axes = fig.subplots(1, len(CLAIMS), sharey=True)
    rows = np.arange(len(scenarios))[::-1]
    for ax, claim in zip(axes, CLAIMS, strict=True):
        part = claims[claims["claim"] == claim["claim"]].set_index("scenario").reindex(scenarios)
        ratio = part["ratio"].to_numpy(float)
        low, high = part["ci_low"].to_numpy(float), part["ci_high"].to_numpy(float)
        agrees = part["agrees"].fillna(False).to_numpy(bool)
        finite = np.isfinite(ratio)
        span = np.concatenate(
            [ratio[finite], low[np.isfinite(low)], high[np.isfinite(high)], [1.0]]
            + [part[c].to_numpy(float) for c in ("pooled_ratio", "ci_low_within", "ci_high_within")]
        )
        span = span[np.isfinite(span) & (span > 0)]
        left, right = 0.8 * span.min(), 1.25 * span.max()
        if claim["metric"] == "lateral_variance":
            band = FOUR_TIMES_BAND
            right = max(right, 1.25 * band[1])
            ax.axvspan(*band, **PAPER, label="paper: about 4x lower with the modification")
        elif claim["metric"] == "max_forward":
            ax.axvspan(min(left, 0.5), 1.0, **PAPER, label="paper: farther with the modification")
        else:
            ax.axvline(1.0, color=PAPER["color"], lw=6, alpha=0.5, label="paper: not affected (ratio 1)")
        ax.axvline(1.0, color="k", lw=0.8)
        ax.hlines(rows, low, high, color="k", lw=1.5)
        pooled = part["pooled_ratio"].to_numpy(float)
        within_low, within_high = (
            part["ci_low_within"].to_numpy(float),
            part["ci_high_within"].to_numpy(float),
        )
        ax.hlines(rows - 0.22, within_low, within_high, color="0.55", lw=1.0)
        ax.plot(pooled, rows - 0.22, "|", color="0.55", ms=7, label="pooled means, conditional on the maps")
        ax.plot(ratio[agrees], rows[agrees], "o", color="k", ms=6, label="interval agrees")
        ax.plot(ratio[~agrees], rows[~agrees], "o", mfc="white", mec="k", ms=6, label="does not agree")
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
        ax.set_title(claim["metric"].replace("_", " "))
        ax.set_xlabel("ratio original / modified (log scale)")
        ax.grid(axis="x", alpha=0.3, which="both")
        # Below the panel, where it hides no interval.
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=1, frameon=False)
    axes[0].set_yticks(rows, scenarios)
    fig.suptitle(
        "Figure S4. The paper's claims per scenario (map-level 95 % intervals; grey: conditional on the maps)"
    )
    return fig
