"""What Figures S4 and S5 share: a colour per verdict, each side of 1 in words, one legend per figure.

Both figures draw the ratio original / modified of each claim, S4 along x
and S5 along y; the words for each side of 1 and the verdicts' colours are
kept here so that the two say the same.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence

from matplotlib.artist import Artist
from matplotlib.figure import Figure

#: One colour per verdict, shared by Figures S4 and S5.
VERDICT_COLOURS: dict[str, str] = {
    "reproduced": "#2e7d32",
    "inconclusive": "#9e9e9e",
    "not reproduced": "#ef6c00",
    "opposite": "#c62828",
}
#: What a ratio original / modified below 1 and above 1 means, per claim's metric, in words: each side's
#: label sits on its own side of 1 in Figures S4 and S5.
SIDES: dict[str, tuple[str, str]] = {
    "lateral_variance": ("higher lateral variance with the modification", "lower with the modification"),
    "iterations": ("more trials with the modification", "fewer trials with the modification"),
    "max_forward": ("the modification walks farther", "the original walks farther"),
}
#: gid of the two side labels of a panel.
SIDE_GID = "side"


def label_sides(ax, metric: str, horizontal: bool = True) -> None:
    """Say what each side of 1 means, each label on its own side (Figure S4's x axis, S5's y axis)."""
    below, above = SIDES[metric]
    common = {"fontsize": 7, "color": "#37474f", "gid": SIDE_GID}
    if horizontal:
        # Wrapped: a panel may have little room on one side of 1.
        below, above = textwrap.fill(f"< {below}", 22), textwrap.fill(f"{above} >", 22)
        where = ax.get_xaxis_transform()  # x in data, y in axes fraction: just above the panel
        ax.annotate(below, (1.0, 1.0), xycoords=where, xytext=(-3, 2), textcoords="offset points",
                    ha="right", va="bottom", multialignment="right", **common)  # fmt: skip
        ax.annotate(above, (1.0, 1.0), xycoords=where, xytext=(3, 2), textcoords="offset points",
                    ha="left", va="bottom", **common)  # fmt: skip
    else:
        where = ax.get_yaxis_transform()  # x in axes fraction, y in data: at the right edge
        ax.annotate(f"{above} (above 1)", (0.99, 1.0), xycoords=where, xytext=(0, 3),
                    textcoords="offset points", ha="right", va="bottom", **common)  # fmt: skip
        ax.annotate(f"{below} (below 1)", (0.99, 1.0), xycoords=where, xytext=(0, -3),
                    textcoords="offset points", ha="right", va="top", **common)  # fmt: skip


def figure_legend(
    fig: Figure, axes, ncol: int = 3, first: Sequence[Artist] = (), last: Sequence[Artist] = ()
) -> None:
    """One legend for the whole figure, below it: ``first`` (proxy artists), then each label the panels
    draw, once, in the order they first draw it, then ``last``."""
    handles: dict[str, object] = {artist.get_label(): artist for artist in first}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, handle)
    handles.update({artist.get_label(): artist for artist in last})
    fig.legend(list(handles.values()), list(handles), loc="outside lower center", ncol=ncol, fontsize=7,
               frameon=False)  # fmt: skip
