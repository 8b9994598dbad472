"""An extracted map against the dedicated map of the same fitness and seed, at the map level.

The Pareto map (:mod:`ite.qd.pareto`) is worth its build only if the maps
extracted from it (:mod:`ite.qd.extraction`) are as good as those MAP-Elites
builds for one fitness. :func:`compare_maps` measures one pair, both read in
the same fitness and unit:

* ``coverage`` of each: occupied cells / 15,625;
* ``qd_score`` of each: ``sum_i (f_i - qd_offset)`` over its elites;
* ``shared_cells``: the share of the dedicated map's cells that the
  extracted map fills too;
* in the shared cells, the fitness difference extracted - dedicated: its
  median and quartiles (``difference_q1``, ``difference_median``,
  ``difference_q3``), in the fitness's unit;
* the median over each map's elites of ``y_T``, ``max_t y_t`` and the
  lateral variance (``{measure}_median_extracted`` and ``_dedicated``; NaN
  for a map without those columns): whether the two searches keep elites
  that walk as far and as straight; and their quartiles
  (``{measure}_q1_{side}``, ``{measure}_q3_{side}``), the spread of each
  distribution that Figure S6 draws.

:func:`comparison_table` does it for every pair it is given, one row each.
The adaptation-level comparison (ratios of the three claims' measures) is
the study's own: a scenario with ``maps: {source: pareto}`` beside its
dedicated twin.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
import pandas as pd

from ite.qd.maps import MEASURE_COLUMNS, N_CELLS

SIDES: tuple[str, ...] = ("extracted", "dedicated")
#: Columns of :func:`comparison_table`, after the labels it is given.
COMPARISON_COLUMNS: tuple[str, ...] = (
    "coverage_extracted",
    "coverage_dedicated",
    "qd_score_extracted",
    "qd_score_dedicated",
    "shared_cells",
    "difference_q1",
    "difference_median",
    "difference_q3",
    # The elites' medians of the three measures (metres, m^2), each map's own: what each search kept.
    *(f"{measure}_median_{side}" for measure in MEASURE_COLUMNS for side in SIDES),
    # And their quartiles: the distributions, not only their middles.
    *(f"{measure}_{q}_{side}" for measure in MEASURE_COLUMNS for q in ("q1", "q3") for side in SIDES),
)


def compare_maps(extracted: pd.DataFrame, dedicated: pd.DataFrame, qd_offset: float) -> dict[str, float]:
    """The map-level measures of one extracted map against its dedicated twin (module notes).

    Parameters
    ----------
    extracted, dedicated : pandas.DataFrame
        Maps with ``cell`` and ``fitness`` columns, in the same fitness and unit.
    qd_offset : float
        The QD-score's offset (``map_elites.qd_offset``).
    """
    ext = extracted.set_index("cell")["fitness"]
    ded = dedicated.set_index("cell")["fitness"]
    shared = ded.index.intersection(ext.index)
    difference = (ext.loc[shared] - ded.loc[shared]).to_numpy(float)
    quartiles = np.quantile(difference, [0.25, 0.5, 0.75]) if len(difference) else [np.nan] * 3
    return {
        "coverage_extracted": len(ext) / N_CELLS,
        "coverage_dedicated": len(ded) / N_CELLS,
        "qd_score_extracted": float(np.sum(ext.to_numpy(float) - qd_offset)),
        "qd_score_dedicated": float(np.sum(ded.to_numpy(float) - qd_offset)),
        "shared_cells": len(shared) / len(ded) if len(ded) else np.nan,
        "difference_q1": float(quartiles[0]),
        "difference_median": float(quartiles[1]),
        "difference_q3": float(quartiles[2]),
        **{
            f"{measure}_median_{side}": float(frame[measure].median()) if measure in frame else np.nan
            for measure in MEASURE_COLUMNS
            for side, frame in zip(SIDES, (extracted, dedicated), strict=True)
        },
        **{
            f"{measure}_{name}_{side}": float(frame[measure].quantile(q)) if measure in frame else np.nan
            for measure in MEASURE_COLUMNS
            for name, q in (("q1", 0.25), ("q3", 0.75))
            for side, frame in zip(SIDES, (extracted, dedicated), strict=True)
        },
    }


def comparison_table(
    pairs: Iterable[tuple[dict[str, Any], pd.DataFrame, pd.DataFrame]], qd_offset: float
) -> pd.DataFrame:
    """One row per ``(labels, extracted, dedicated)``: the labels, then :data:`COMPARISON_COLUMNS`."""
    rows = [
        {**labels, **compare_maps(extracted, dedicated, qd_offset)} for labels, extracted, dedicated in pairs
    ]
    return pd.DataFrame(rows)
