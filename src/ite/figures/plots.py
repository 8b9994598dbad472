"""The paper's figures, one function per figure.

Each function takes data (a map table, results tables) and returns a
:class:`matplotlib.figure.Figure` built without pyplot, so that drawing needs
no display and leaves no global state; ``fig.savefig`` renders it with Agg.
"""

from __future__ import annotations

import copy

import matplotlib as mpl
import mujoco
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ite.figures.captions import map_scope
from ite.qd.maps import N_BINS, N_CELLS, cell_bins
from ite.settings import SAMPLE_INTERVAL
from ite.study.analysis import FOUR_TIMES_BAND

# --- Figure 2: the behaviour-performance map ----------------------------------------

#: Legs nested along the image's columns and rows, outermost first (left
#: side legs across, right side legs up).
MAP_COLUMN_LEGS: tuple[int, ...] = (1, 2, 3)
MAP_ROW_LEGS: tuple[int, ...] = (4, 5, 6)
MAP_SIDE = N_BINS**3


def _map_image(cells: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The 6-D map nested into a 125 x 125 image, NaN where a cell is empty.

    A cell with per-leg bins ``b_1 .. b_6`` (0..4) lands at column
    ``25 b_1 + 5 b_2 + b_3`` and row ``25 b_4 + 5 b_5 + b_6``: each of the
    5 x 5 blocks of 25 x 25 pixels holds one pair of leg 1 and leg 4 bins,
    and so on inwards.

    Parameters
    ----------
    cells : array_like
        Cell indices (see :func:`ite.qd.maps.cell_index`), shape ``(n,)``.
    values : array_like
        Value drawn for each cell, shape ``(n,)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(125, 125)``, indexed ``[row, column]``.
    """
    cells = np.asarray(cells, dtype=np.int64)
    values = np.asarray(values, dtype=float)
    if cells.shape != values.shape or cells.ndim != 1:
        raise ValueError(f"cells and values must be 1-D of one length, got {cells.shape} and {values.shape}")
    if np.any((cells < 0) | (cells >= N_CELLS)):
        raise ValueError(f"cell indices must lie in [0, {N_CELLS})")
    bins = cell_bins(cells)
    weights = N_BINS ** np.arange(2, -1, -1)
    column = bins[:, [leg - 1 for leg in MAP_COLUMN_LEGS]] @ weights
    row = bins[:, [leg - 1 for leg in MAP_ROW_LEGS]] @ weights
    image = np.full((MAP_SIDE, MAP_SIDE), np.nan)
    image[row, column] = values
    return image


def _nested_axis_label(legs: tuple[int, ...]) -> str:
    outer, middle, inner = legs
    return f"duty factor of leg {outer}  (inside each block: leg {middle}, then leg {inner})"


def _draw_map(
    fig: Figure, ax, frame: pd.DataFrame, title: str | None, cmap: str, vmin: float | None, vmax: float | None
) -> None:
    missing = [c for c in ("cell", "fitness") if c not in frame.columns]
    if missing:
        raise ValueError(f"a map table needs the columns cell and fitness; missing {', '.join(missing)}")
    image = _map_image(frame["cell"].to_numpy(), frame["fitness"].to_numpy())
    colours = mpl.colormaps[cmap].with_extremes(bad=(1.0, 1.0, 1.0, 0.0))
    artist = ax.imshow(
        np.ma.masked_invalid(image),
        origin="lower",
        cmap=colours,
        vmin=vmin,
        vmax=vmax,
        interpolation="nearest",
        extent=(0, MAP_SIDE, 0, MAP_SIDE),
    )
    block = N_BINS**2
    for position in range(0, MAP_SIDE + 1, N_BINS):
        thick = position % block == 0
        style = {"color": "0.25" if thick else "0.8", "linewidth": 1.0 if thick else 0.3, "zorder": 3}
        ax.axvline(position, **style)
        ax.axhline(position, **style)
    centres = np.arange(N_BINS) * block + block / 2
    labels = [f"{v:g}" for v in np.linspace(0, 1, N_BINS)]
    ax.set_xticks(centres, labels)
    ax.set_yticks(centres, labels)
    ax.tick_params(length=0)
    ax.set_xlim(0, MAP_SIDE)
    ax.set_ylim(0, MAP_SIDE)
    ax.set_aspect("equal")
    ax.set_xlabel(_nested_axis_label(MAP_COLUMN_LEGS))
    ax.set_ylabel(_nested_axis_label(MAP_ROW_LEGS))

    attrs = frame.attrs
    name = attrs.get("fitness", "")
    unit = attrs.get("length_unit")
    label = f"{name} fitness".strip() + (f" (lengths in {unit})" if unit else "")
    fig.colorbar(artist, ax=ax, label=label, shrink=0.85)
    if title is None:
        title = f"{name} map: {len(frame)} elites ({len(frame) / N_CELLS:.1%} of {N_CELLS} cells)".strip()
    ax.set_title(title)


def plot_map(
    frame: pd.DataFrame,
    title: str | None = None,
    cmap: str = "viridis",
    vmin: float | None = None,
    vmax: float | None = None,
) -> Figure:
    """Figure 2: a behaviour-performance map as the IT&E papers draw it.

    The 6-D grid of 5^6 cells is nested into a 125 x 125 image: the cell
    with per-leg bins ``b_1 .. b_6`` sits at column ``25 b_1 + 5 b_2 + b_3``
    and row ``25 b_4 + 5 b_5 + b_6``. Colour is the elite's fitness; empty
    cells stay blank. Thick lines bound the blocks of the outer legs (1
    across, 4 up), thin lines those of the middle legs (2 and 5).

    Parameters
    ----------
    frame : pandas.DataFrame
        A map as :func:`ite.qd.maps.load_map` returns it (columns ``cell``
        and ``fitness``; ``attrs`` used for labels when present).
    title : str, optional
        Default: the fitness name, elite count and coverage.
    cmap : str
        Matplotlib colour map of the fitness.
    vmin, vmax : float, optional
        Colour range; default the map's fitness range.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(7.4, 6.4), layout="constrained")
    _draw_map(fig, fig.add_subplot(), frame, title, cmap, vmin, vmax)
    return fig


def plot_maps(maps: dict[str, pd.DataFrame], cmap: str = "viridis") -> Figure:
    """Figure 2 for several maps side by side (one per fitness variant), as :func:`plot_map` draws each.

    Each panel has its own colour scale: the two fitnesses are not on one
    scale (eq 7 weighs the distance by 0.6 and subtracts a variance).

    Parameters
    ----------
    maps : dict of str to pandas.DataFrame
        Panel title (the variant) to map table, drawn left to right.
    cmap : str
        Matplotlib colour map of the fitness.
    """
    if not maps:
        raise ValueError("plot_maps needs at least one map")
    fig = Figure(figsize=(7.4 * len(maps), 6.4), layout="constrained")
    axes = fig.subplots(1, len(maps), squeeze=False)[0]
    for ax, (variant, frame) in zip(axes, maps.items(), strict=True):
        title = f"{variant}: {len(frame)} elites ({len(frame) / N_CELLS:.1%} of {N_CELLS} cells)"
        _draw_map(fig, ax, frame, title, cmap, None, None)
    evaluations = {frame.attrs.get("evaluations") for frame in maps.values()}
    budget = ""
    if len(evaluations) == 1 and None not in evaluations:
        budget = f" after {next(iter(evaluations)):,} evaluations each"
    fig.suptitle(
        f"Figure 2. Behaviour-performance maps{budget}: one cell per combination of the six "
        "feet's duty factors, coloured by its elite's fitness"
    )
    return fig


# --- Figure 1: the robot ------------------------------------------------------------


def plot_robot(model: mujoco.MjModel, image: np.ndarray | None = None) -> Figure:
    """Figure 1: the robot with its legs numbered.

    Top and side views drawn from the model's geoms in the initial pose (the
    torso box, the leg capsules, the spherical feet), each foot labelled
    with its leg number; with ``image`` (see :func:`ite.figures.rendering.render_robot`), the
    MuJoCo rendering is shown beside them.
    """
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    panels = 3 if image is not None else 2
    fig = Figure(figsize=(4.2 * panels, 4.2), layout="constrained")
    axes = fig.subplots(1, panels)
    if image is not None:
        axes[0].imshow(image)
        axes[0].set_axis_off()
        axes[0].set_title("MuJoCo rendering")
    top, side = axes[-2], axes[-1]
    for ax, (i, j) in ((top, (0, 1)), (side, (1, 2))):
        for g in range(model.ngeom):
            kind = model.geom_type[g]
            centre = data.geom_xpos[g]
            rotation = data.geom_xmat[g].reshape(3, 3)
            size = model.geom_size[g]
            if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
                ends = centre + np.outer([-1, 1], size[1] * rotation[:, 2])
                ax.plot(ends[:, i], ends[:, j], color="#555b63", lw=4, solid_capstyle="round")
            elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
                ax.add_patch(mpl.patches.Circle((centre[i], centre[j]), size[0], color="#d9733a"))
            elif kind == mujoco.mjtGeom.mjGEOM_BOX:
                # The outline of the box's face across this view's two axes.
                corners = np.zeros((5, 3))
                corners[:, i] = [-1, 1, 1, -1, -1]
                corners[:, j] = [-1, -1, 1, 1, -1]
                outline = centre + (corners * size) @ rotation.T
                ax.plot(outline[:, i], outline[:, j], color="#33508c", lw=2)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    feet = [g for g in range(model.ngeom) if model.geom(g).name.endswith("_foot")]
    for g in feet:
        leg = model.geom(g).name.removeprefix("leg").split("_")[0]
        position = data.geom_xpos[g][:2]
        # Each number sits just beyond its foot, away from the body.
        label = position + 0.05 * position / np.linalg.norm(position)
        top.annotate(leg, label, ha="center", va="center", fontsize=13, weight="bold")
    reach = max((np.abs(data.geom_xpos[g][:2]).max() for g in feet), default=0.2) + 0.09
    top.set_xlim(-reach, reach)
    top.set_ylim(-reach, reach)
    top.annotate("", xy=(0, 0.09), xytext=(0, -0.05), arrowprops={"arrowstyle": "->", "lw": 2})
    top.text(0.0, -0.08, "forward", ha="center", fontsize=9)
    side.axhline(0, color="k", lw=1)
    top.set(title="top view", xlabel="x, lateral (m)", ylabel="y, forward (m)")
    side.set(title="side view, from the right", xlabel="y, forward (m)", ylabel="z (m)")
    fig.suptitle("Figure 1. The simulated hexapod; legs numbered 1-6 counter-clockwise from the front left")
    return fig


# --- Figures 3 and 4: paths after damage ---------------------------------------------------


VARIANT_COLOURS: dict[str, str] = {"original": "#c0504d", "modified": "#4f81bd"}
VARIANT_LABELS: dict[str, str] = {"original": "original IT&E", "modified": "modified IT&E"}


#: The order of the two variants in Figures 3 and 4, as in the videos and the GIF: the original first.
PATH_PANELS: tuple[str, ...] = ("original", "modified")


def plot_paths(paths: dict[str, list[np.ndarray]], damage: str, number: int) -> Figure:
    """Figures 3 and 4: the adapted robots' paths after ``damage``, every seed drawn.

    Panel (a) shows the original variant, (b) the modified one, as the
    videos and the GIF put them (the paper puts the modification first), on
    shared axes, with the straight start-goal line x = 0 dashed. A dot marks
    where each walk ended: the robot's position at the end of the
    evaluation, whose y is the forward distance at the end (at most the
    maximum forward distance of Figure 6).

    Parameters
    ----------
    paths : dict
        ``{"original": [...], "modified": [...]}``, each a list of ``(T, 2)``
        arrays of (x, y) in metres, one per seed: the path of M-BOA's answer,
        sampled every 10 ms.
    damage : str
        Damage name, for the title.
    number : int
        Figure number (3 or 4).
    """
    fig = Figure(figsize=(9, 6), layout="constrained")
    axes = fig.subplots(1, 2, sharex=True, sharey=True)
    all_points = [p for v in paths.values() for p in v if len(p)]
    reach = max([float(np.max(p[:, 1])) for p in all_points] + [0.1])
    low = min([float(np.min(p[:, 1])) for p in all_points] + [0.0])
    # Equal scales on both axes, so that a sideways drift looks as large as it
    # is beside the distance walked; the lateral range covers every path.
    lateral = max([float(np.max(np.abs(p[:, 0]))) for p in all_points] + [0.0])
    half_width = max(1.1 * lateral, 0.3 * (reach - low))
    # Every path sampled as long: the dot's time is the evaluation's end.
    lengths = {len(p) for p in all_points}
    end = f" (t = {lengths.pop() * SAMPLE_INTERVAL:g} s)" if len(lengths) == 1 else ""
    for ax, letter, variant in zip(axes, "ab", PATH_PANELS, strict=True):
        ax.axvline(0.0, color="k", ls="--", lw=1, label="straight line x = 0")
        for index, path in enumerate(paths.get(variant, [])):
            ax.plot(
                path[:, 0],
                path[:, 1],
                color=VARIANT_COLOURS[variant],
                alpha=0.75,
                lw=1.4,
                label="one line per seed" if index == 0 else None,
            )
            ax.plot(
                path[-1, 0],
                path[-1, 1],
                "o",
                color=VARIANT_COLOURS[variant],
                ms=3,
                label=f"dot: where the walk ended{end}" if index == 0 else None,
            )
        ax.set_title(f"({letter}) {VARIANT_LABELS[variant]}")
        ax.set_xlabel("x, lateral (m)")
        ax.grid(alpha=0.3)
        ax.set_xlim(-half_width, half_width)
        ax.set_ylim(min(-0.05, low - 0.05 * reach), 1.1 * reach)
        ax.set_aspect("equal", adjustable="box")
    axes[0].set_ylabel("y, forward (m)")
    # Below the panels (inside, it would cover the paths' common start), in grey: it holds for both.
    handles, labels = axes[0].get_legend_handles_labels()
    grey = [copy.copy(handle) for handle in handles]
    for handle in grey[1:]:
        handle.set_color("0.35")
    fig.legend(grey, labels, loc="outside lower center", ncol=3, fontsize=9)
    seeds = max((len(v) for v in paths.values()), default=0)
    fig.suptitle(f"Figure {number}. Paths after adaptation, {damage} ({seeds} seeds)")
    return fig


# --- Figures 5-7: per-damage comparisons ---------------------------------------------------


#: Resamples of the bootstrap intervals drawn on the bars; seeded, so a figure is the same every time.
BAR_RESAMPLES = 2000


def _interval_of_mean(values: np.ndarray, rng: np.random.Generator) -> tuple[float, float]:
    """95 % percentile bootstrap interval of the mean: it stays within the values' own range."""
    if len(values) < 2:
        value = float(values[0]) if len(values) else np.nan
        return value, value
    means = values[rng.integers(0, len(values), size=(BAR_RESAMPLES, len(values)))].mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(low), float(high)


#: The group of Figures 5-7 that pools every damage: the paper's claims are about all damages.
ALL_DAMAGES = "all damages"


def _group_values(rows: pd.DataFrame, metric: str, groups: list[str]) -> list[np.ndarray]:
    """The values of ``metric`` in each group: a damage, or :data:`ALL_DAMAGES` for every row."""
    return [
        rows[metric].to_numpy(float)
        if group == ALL_DAMAGES
        else rows.loc[rows["damage"] == group, metric].to_numpy(float)
        for group in groups
    ]


def _grouped_bars(
    ax,
    groups: list[str],
    series: dict[str, list[np.ndarray]],
    colours: dict[str, str],
    labels: dict[str, str],
    hatched: dict[str, np.ndarray] | None = None,
    points: bool = True,
    means_as: str = "bars",
) -> tuple[dict[str, np.ndarray], float]:
    """Per group, side by side, one mark per series: the mean of its values, the 95 % bootstrap
    interval of the mean as an error bar, and each value as a dot.

    ``means_as`` is ``"bars"`` (a bar up to the mean) or ``"points"`` (a marker at the mean, for a log
    axis, where a bar's length would depend on where the axis happens to start). ``series[name]`` holds
    one array of values per group; ``hatched[name]`` marks, per group, bars to draw hatched. Returns
    each series' centres and the marks' width.
    """
    if means_as not in ("bars", "points"):
        raise ValueError(f"means_as must be 'bars' or 'points', not {means_as!r}")
    rng = np.random.default_rng(0)
    width = 0.8 / max(len(series), 1)
    x = np.arange(len(groups))
    centres = {}
    for k, (name, values) in enumerate(series.items()):
        centre = x + (k - (len(series) - 1) / 2) * width
        centres[name] = centre
        means = np.array([v.mean() if len(v) else np.nan for v in values])
        intervals = np.array([_interval_of_mean(v, rng) for v in values]).reshape(-1, 2)
        error = np.abs(np.vstack([means - intervals[:, 0], intervals[:, 1] - means]))
        if means_as == "points":
            ax.errorbar(centre, means, yerr=error, fmt="o", ms=7, mec="k", mew=0.6, capsize=3,
                        elinewidth=1.4, color=colours.get(name), ecolor="k", label=labels.get(name, name),
                        zorder=4)  # fmt: skip
        else:
            bars = ax.bar(
                centre,
                means,
                width,
                yerr=error,
                capsize=3,
                color=colours.get(name),
                label=labels.get(name, name),
                edgecolor="k",
                lw=0.5,
                alpha=0.85,
            )
        if points:
            for position, group_values in zip(centre, values, strict=True):
                jitter = rng.uniform(-0.3, 0.3, len(group_values)) * width
                ax.plot(position + jitter, group_values, ".", color="k", ms=3, alpha=0.55, zorder=3)
        if means_as == "bars" and hatched is not None and name in hatched:
            for bar, hatch in zip(bars, hatched[name], strict=True):
                if hatch:
                    bar.set_hatch(FELL_HATCH)
    ax.set_xticks(x, groups)
    ax.grid(axis="y", alpha=0.3)
    return centres, width


#: The hatching of Figure S2's bars whose answer fell in some seed; it means nothing else.
FELL_HATCH = "///"


#: How Figures 5-7 and S2 draw their bars, for titles and captions.
BARS = "bars: means; lines: 95 % bootstrap intervals of the means; dots: each experiment"
#: How Figure 7 (a log axis) draws its means instead.
POINTS = "large markers: means; lines: 95 % bootstrap intervals of the means; dots: each experiment"


#: How the paper's claims are marked in Figures 5-7 (Figure S4's colour for them).
PAPER_COLOUR = "#9bbb59"
#: The paper's "four times" lower lateral variance, as a ratio original / modified.
PAPER_VARIANCE_RATIO = 4.0
#: The artist id of a paper's mark, so that a reader of the figure (or a test) can find it.
PAPER_GID = "paper-claim"
#: The titles of Figures 5-7.
BY_DAMAGE_TITLES: dict[int, str] = {
    5: "Figure 5. Trials needed to adapt",
    6: "Figure 6. Maximum distance travelled forward (performance)",
    7: "Figure 7. Lateral variance, mean x^2 (eq 8)",
}


def _mark_paper_claim(ax, metric: str, centre: float, width: float, original: float) -> None:
    """Draw where the paper's claim puts the modified mean of all damages, given this original mean.

    The claims are ratios original / modified (:data:`ite.study.analysis.CLAIMS`):
    lateral variance "four times" lower (a line at the original mean / 4,
    over the band the project reads as "about four times", /5 to /3);
    iterations "not significantly affected" (a line at the original mean);
    the distance "better results" (a line at the original mean with an arrow
    up: above it). The mark spans the modified mark (bar or point) of the all-damages group.
    """
    if not np.isfinite(original):
        return
    left, right = centre - width / 2, centre + width / 2
    style = {"color": PAPER_COLOUR, "lw": 3, "zorder": 4, "gid": PAPER_GID}
    if metric == "lateral_variance":
        low, high = FOUR_TIMES_BAND
        ax.fill_between(
            [left, right],
            original / high,
            original / low,
            color=PAPER_COLOUR,
            alpha=0.35,
            lw=0,
            zorder=2,
            gid=PAPER_GID,
        )
        label = (
            f'the paper: "four times" lower than the original (its mean / {PAPER_VARIANCE_RATIO:g}; '
            f"band / {high:g} to / {low:g})"
        )
        level = original / PAPER_VARIANCE_RATIO
        ax.plot([left, right], [level, level], label=label, **style)
    elif metric == "iterations":
        label = 'the paper: "not significantly affected" (the original mean)'
        ax.plot([left, right], [original, original], label=label, **style)
    elif metric == "max_forward":
        label = 'the paper: "better results" (above the original mean)'
        ax.plot([left, right], [original, original], label=label, **style)
        ax.annotate(
            "",
            xy=(centre, original * 1.12),
            xytext=(centre, original),
            arrowprops={"arrowstyle": "-|>", "color": PAPER_COLOUR, "lw": 2},
            zorder=4,
        )


#: Metrics Figures 5-7 draw on a log axis: Figure 7's, where one damage's variance dwarfs the others'.
LOG_METRICS: tuple[str, ...] = ("lateral_variance",)


def plot_metric_by_damage(
    summary: pd.DataFrame, metric: str, number: int, ylabel: str, unit: str | float, log: bool | None = None
) -> Figure:
    """Figures 5, 6 and 7: a metric per damage and over all damages, original against modified.

    Grouped bars (points on a log axis, Figure 7) of the mean over the experiments (seeds, and map seeds
    where there are several), each experiment a dot, and the 95 % bootstrap
    interval of the mean as the error bar (where a standard deviation would
    run below zero for a quantity that cannot). A last group pools every
    damage (:data:`ALL_DAMAGES`), where the paper's claims lie; on its
    modified mark the paper's claim is marked (:func:`_mark_paper_claim`). The
    subtitle says what the experiments rest on (:func:`ite.figures.captions.map_scope`):
    the map seeds, from the summary's ``map_seed`` column, and eq 7's unit.

    Parameters
    ----------
    summary : pandas.DataFrame
        A study's summary table (:data:`ite.study.analysis.SUMMARY_COLUMNS`).
    metric : str
        The column drawn.
    number : int
        Figure number (5, 6 or 7), for the title.
    ylabel : str
        The y axis' label.
    unit : str or float
        ``fitness.length_unit`` of the study: the unit of eq 7's lengths.
    log : bool, optional
        A log y axis; default for the metrics of :data:`LOG_METRICS` (Figure 7:
        leg 6's lateral variance would dwarf the other damages' on a linear
        axis, and on a log one the gap between two bars is their ratio).
    """
    if log is None:
        log = metric in LOG_METRICS
    damages = sorted(summary["damage"].unique())
    groups = [*damages, ALL_DAMAGES]
    series = {
        variant: _group_values(summary[summary["variant"] == variant], metric, groups)
        for variant in ("original", "modified")
    }
    fig = Figure(figsize=(9, 5.2), layout="constrained")
    ax = fig.subplots()
    # On a log axis a bar's length depends on where the axis starts: the means are points there.
    means_as = "points" if log else "bars"
    centres, width = _grouped_bars(ax, groups, series, VARIANT_COLOURS, VARIANT_LABELS, means_as=means_as)
    # The pooled group apart from the damages.
    ax.axvline(len(damages) - 0.5, color="0.5", lw=0.8)
    original = series["original"][-1]
    _mark_paper_claim(
        ax, metric, centres["modified"][-1], width, float(original.mean()) if len(original) else np.nan
    )
    ax.set_xlabel("damage")
    ax.set_ylabel(ylabel + (" (log scale)" if log else ""))
    if log:
        ax.set_yscale("log")
        values = summary[metric].to_numpy(float)
        positive = values[values > 0]
        if len(positive):
            ax.set_ylim(bottom=positive.min() / 2)
    else:
        ax.set_ylim(bottom=0)
    # Above the axes, where it hides no bar or dot; the variants first, the paper's mark last.
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: labels[i].startswith("the paper"))
    ax.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        loc="lower left",
        bbox_to_anchor=(0.0, 1.0),
        ncol=3,
        frameon=False,
        fontsize=8,
    )
    scope = map_scope(summary["map_seed"], unit)
    title = BY_DAMAGE_TITLES.get(number, f"Figure {number}")
    fig.suptitle(f"{title}\n{scope}\n{POINTS if log else BARS}", fontsize=10)
    return fig
