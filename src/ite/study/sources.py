"""Maps extracted from Pareto maps against dedicated maps, at the adaptation level.

A scenario with ``maps: {source: pareto}`` whose every other setting is a
dedicated scenario's (:func:`source_pairs`) adapts extracted maps where its
twin adapts maps MAP-Elites built for the fitness. For each arm and claim's
measure, :func:`source_table` gives the map-level ratio extracted /
dedicated, ``exp(mean log e - mean log d)`` over the two sets of per-map
means, of the map seeds both have. The two sets are different maps of
different searches, taken as independent samples: the interval is Welch,
at ``level`` (``ci_low``, ``ci_high``; 95 % by default) and at 90 %
(``eq_low``, ``eq_high``, the two one-sided tests of equivalence). That is
an assumption: a seed's Pareto map and dedicated map share their first
1,001 controllers (the tripod and the random ones) and nothing after, so
some correlation between them is possible; a paired interval would use it.

The verdict, with the margin :data:`MARGIN` (the study's margin for "about
the same"):

- ``as good``: the 90 % interval lies inside the margin;
- ``worse`` / ``better``: the interval at ``level`` (the study's 1 - alpha,
  written in the column ``level``) lies wholly beyond the margin on
  the side where the extracted maps do worse / better (:data:`WORSE_ABOVE`);
- ``undecided`` otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ite.study.design import Plan, map_source
from ite.study.inference import welch_difference

SOURCE_COLUMNS: tuple[str, ...] = (
    "scenario",
    "dedicated",
    "arm",
    "metric",
    "n_extracted",
    "n_dedicated",
    "ratio",
    "ci_low",
    "ci_high",
    "eq_low",
    "eq_high",
    "verdict",
    "level",
)
#: Columns of :func:`map_pairs`' labels, before :data:`ite.study.map_comparison.COMPARISON_COLUMNS`.
MAP_PAIR_COLUMNS: tuple[str, ...] = (
    "scenario",
    "dedicated",
    "arm",
    "map_seed",
    "penalty_weight",
    "extracted_map",
    "dedicated_map",
    "qd_offset",
)
#: The margin inside which an extracted map adapts as well as a dedicated one (ratio extracted / dedicated).
MARGIN: tuple[float, float] = (0.8, 1.25)
#: Per measure, whether a ratio above 1 means the extracted maps do worse (more lateral variance, more
#: trials) or better (a farther walk).
WORSE_ABOVE: Mapping[str, bool] = {"lateral_variance": True, "iterations": True, "max_forward": False}
ARMS: tuple[str, ...] = ("original", "modified")


def source_pairs(plan: Plan) -> dict[str, str]:
    """Each scenario whose maps come from Pareto maps -> its dedicated twin (the first, in plan order).

    A twin has the same settings, damages and seeds and is no placebo, so the two differ in where their
    maps come from alone (and maybe in how many map seeds they run: :func:`source_table` compares the
    seeds both have). A scenario without a twin is left out.
    """
    pairs = {}
    # A placebo's second arm is original maps of other seeds: no map of its own to stand in for.
    dedicated = [s for s in plan.studies if map_source(s.config) == "dedicated" and not s.placebo]
    for study in plan.studies:
        if map_source(study.config) != "pareto" or study.placebo:
            continue
        for twin in dedicated:
            same = (
                twin.settings == study.settings
                and set(twin.map_seeds) & set(study.map_seeds)
                and all(twin.config.get(k) == study.config.get(k) for k in ("damages", "seeds"))
            )
            if same:
                pairs[study.name] = twin.name
                break
    return pairs


def check_scenarios(plan: Plan) -> list[str]:
    """The scenarios whose maps are extracted from Pareto maps in a study whose own maps are dedicated.

    They check a method (can one archive stand in for a map per fitness?) rather than the paper's
    claims, so the study-wide tests count them apart (:func:`ite.study.robustness.claims_table`).
    Where the base config itself takes its maps from Pareto maps, they are the study: none is a check.
    """
    if map_source(plan.base_config) != "dedicated":
        return []
    return [study.name for study in plan.studies if map_source(study.config) == "pareto"]


def map_pairs(plan: Plan, pairs: Mapping[str, str]) -> list[dict]:
    """Each extracted map beside the dedicated map it stands in for, once (:data:`MAP_PAIR_COLUMNS`).

    For every pair of :func:`source_pairs`, arm and map seed both scenarios have: the extracted map and
    the twin's. The original arm's maps are the same for every pair of a seed, so they appear once, under
    the first pair. ``penalty_weight`` is the modified arm's ``lambda`` (NaN for the original arm);
    ``qd_offset`` the scenario's ``map_elites.qd_offset``, which both maps' QD-scores take.
    """
    studies = {study.name: study for study in plan.studies}
    out, seen = [], set()
    for scenario, twin in pairs.items():
        extracted, dedicated = studies[scenario], studies[twin]
        for arm in ARMS:
            for seed in (s for s in extracted.map_seeds if s in dedicated.map_seeds):
                names = (extracted.maps[(arm, seed)], dedicated.maps[(arm, seed)])
                if names in seen:
                    continue
                seen.add(names)
                weight = extracted.settings.fitness.penalty_weight if arm == "modified" else math.nan
                offset = extracted.settings.map_elites.qd_offset
                values = (scenario, twin, arm, seed, weight, *names, offset)
                out.append(dict(zip(MAP_PAIR_COLUMNS, values, strict=True)))
    return out


def reading_rows(map_sources: pd.DataFrame, scenario: str, arm: str) -> pd.DataFrame:
    """The rows of ``map_sources.csv`` (:func:`map_pairs`) behind one reading: the original arm's
    extracted maps are the same for every pair and appear once, so they are its rows whatever the
    scenario; a modified arm's are its scenario's."""
    rows = map_sources[map_sources["arm"] == arm]
    return rows if arm == "original" else rows[rows["scenario"] == scenario]


def source_verdict(metric: str, ci: tuple[float, float], eq: tuple[float, float]) -> str:
    """``as good``, ``worse``, ``better`` or ``undecided`` (module docstring), from the two intervals."""
    low, high = MARGIN
    if not all(np.isfinite([*ci, *eq])):
        return "undecided"
    if low <= eq[0] and eq[1] <= high:
        return "as good"
    above, below = ci[0] > high, ci[1] < low
    if above or below:
        return "worse" if above == WORSE_ABOVE.get(metric, True) else "better"
    return "undecided"


def source_table(
    replicates: pd.DataFrame, pairs: Mapping[str, str], level: float = 0.95, eq_level: float = 0.90
) -> pd.DataFrame:
    """Extracted / dedicated per pair, arm and measure (:data:`SOURCE_COLUMNS`), with the verdict.

    Parameters
    ----------
    replicates : pandas.DataFrame
        ``replicates.csv``: per scenario, metric and map seed, the mean of each arm.
    pairs : mapping
        :func:`source_pairs`.
    level, eq_level : float
        The interval's level and that of the equivalence test's interval.
    """
    rows = []
    for scenario, twin in pairs.items():
        for arm in ARMS:
            for metric in replicates["metric"].drop_duplicates():
                of_metric = replicates[replicates["metric"] == metric]
                sides = [of_metric[of_metric["scenario"] == name] for name in (scenario, twin)]
                common = set(sides[0]["map_seed"]) & set(sides[1]["map_seed"])
                means = [side.loc[side["map_seed"].isin(common), f"mean_{arm}"] for side in sides]
                with np.errstate(divide="ignore"):
                    e, d = (np.log(m.to_numpy(float)) for m in means)
                if min(len(e), len(d)) < 2 or not (np.all(np.isfinite(e)) and np.all(np.isfinite(d))):
                    continue
                ci = tuple(math.exp(v) for v in welch_difference(e, d, level))
                eq = tuple(math.exp(v) for v in welch_difference(e, d, eq_level))
                rows.append(
                    {
                        "scenario": scenario,
                        "dedicated": twin,
                        "arm": arm,
                        "metric": metric,
                        "n_extracted": len(e),
                        "n_dedicated": len(d),
                        "ratio": math.exp(e.mean() - d.mean()),
                        "ci_low": ci[0],
                        "ci_high": ci[1],
                        "eq_low": eq[0],
                        "eq_high": eq[1],
                        "verdict": source_verdict(str(metric), ci, eq),
                        "level": level,
                    }
                )
    return pd.DataFrame(rows, columns=list(SOURCE_COLUMNS))
