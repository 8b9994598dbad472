"""The paper's claims judged on one study, with the map as the unit of replication.

For each claim (:data:`ite.study.analysis.CLAIMS`), :func:`assess` gathers what a
reviewer asks of it:

- the map-level estimate and 95 % interval of the ratio original / modified
  (:func:`ite.study.inference.map_interval`), which judges the claim where there
  are two maps per variant or more (:func:`ite.study.analysis.agrees`);
- the ratio of pooled means (the paper's "mean variance for all cases") and
  the interval conditional on these maps (the ``statistics.csv`` one),
  which judges it with one map per variant, labelled as such;
- for the iterations claim, equivalence within
  :data:`ite.study.analysis.EQUIVALENCE_BAND` by two one-sided tests (the 90 %
  map-level interval inside the band);
- each damage's ratio and the ratio without each damage (leave one damage
  out), and the damages that carry the claim: those without which the
  point estimate no longer points the claim's way (:func:`points_the_claims_way`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ite.study.analysis import (
    ALL,
    CLAIMS,
    EQUIVALENCE_BAND,
    agrees,
    four_times_reading,
    paired,
    trials_effect_reading,
)
from ite.study.inference import geometric_ratio, map_interval, per_map_means


def points_the_claims_way(metric: str, ratio: float) -> bool:
    """Whether a point estimate of the ratio original / modified points the way of the claim on ``metric``.

    Lateral variance: above 1 (lower with the modification); max forward:
    below 1 (farther with it); iterations: within the equivalence band.
    """
    if not np.isfinite(ratio):
        return False
    if metric == "lateral_variance":
        return bool(ratio > 1.0)
    if metric == "max_forward":
        return bool(ratio < 1.0)
    if metric == "iterations":
        low, high = EQUIVALENCE_BAND
        return bool(low <= ratio <= high)
    raise ValueError(f"no claim about {metric!r}")


def carried_note(metric: str, carriers: list[str]) -> str:
    """What a verdict says of the damages that carry a claim (empty when none do).

    A damage carries the claim when leaving it out moves the point estimate off
    the claim's way (:func:`points_the_claims_way`): across 1 for the lateral
    variance and the distance, out of the equivalence band for the iterations.
    """
    if not carriers:
        return ""
    if metric == "iterations":
        low, high = EQUIVALENCE_BAND
        turn = f"leaves {low}-{high}"
    else:
        turn = "points the other way"
    if len(carriers) == 1:
        return f"carried by {carriers[0]}: without it the estimate {turn}"
    return f"carried by each of {', '.join(carriers)}: without any one of them the estimate {turn}"


@dataclass(frozen=True)
class Assessment:
    """One claim on one study (see the module's docstring)."""

    claim: str
    metric: str
    method: str
    mean_original: float
    mean_modified: float
    pooled_ratio: float
    ratio: float
    ci_low: float
    ci_high: float
    p_maps: float
    eq_low: float
    eq_high: float
    within_low: float
    within_high: float
    p_experiments: float
    n_maps: int
    n_experiments: int
    per_damage: Mapping[str, float] = field(default_factory=dict)
    leave_one_out: Mapping[str, float] = field(default_factory=dict)
    #: Map seed -> (mean original, mean modified, paired experiments): what the map-level interval reads.
    per_map: Mapping[int, tuple[float, float, int]] = field(default_factory=dict)

    @property
    def conditional(self) -> bool:
        """True with one map per variant: no map-level interval exists, the verdict is conditional on it."""
        return self.n_maps < 2

    @property
    def agrees(self) -> bool:
        """The claim's rule on the map-level interval, or on the conditional one with one map."""
        if self.conditional:
            return agrees(self.metric, self.within_low, self.within_high)
        return agrees(self.metric, self.ci_low, self.ci_high)

    @property
    def agrees_within(self) -> bool:
        """The claim's rule on the interval conditional on these maps."""
        return agrees(self.metric, self.within_low, self.within_high)

    @property
    def equivalent(self) -> bool:
        """TOST at 5 %: the 90 % map-level interval lies inside the equivalence band (False without one)."""
        low, high = EQUIVALENCE_BAND
        return bool(np.isfinite(self.eq_low) and low <= self.eq_low and self.eq_high <= high)

    @property
    def carried_by(self) -> list[str]:
        """Damages without which the point estimate no longer points the claim's way."""
        if not points_the_claims_way(self.metric, self.ratio):
            return []
        return [d for d, r in self.leave_one_out.items() if not points_the_claims_way(self.metric, r)]

    @property
    def loo_range(self) -> tuple[float, float]:
        values = [v for v in self.leave_one_out.values() if np.isfinite(v)]
        return (min(values), max(values)) if values else (math.nan, math.nan)


def _point(pair: pd.DataFrame) -> float:
    _, mean_original, mean_modified, _ = per_map_means(
        pair["original"].to_numpy(float), pair["modified"].to_numpy(float), pair["map_seed"].to_numpy()
    )
    return geometric_ratio(mean_original, mean_modified)


def assess(summary: pd.DataFrame, statistics: pd.DataFrame, method: str = "t-paired") -> list[Assessment]:
    """Every claim of :data:`ite.study.analysis.CLAIMS` on one study, in that order.

    Parameters
    ----------
    summary : pandas.DataFrame
        The study's ``summary.csv``.
    statistics : pandas.DataFrame
        Its ``statistics.csv`` (:func:`ite.study.analysis.statistics_table`), which
        gives the pooled means, the conditional interval and the
        experiment-level test, so that the two files agree.
    method : str
        The map-level interval (:data:`ite.study.inference.MAP_INTERVALS`).
    """
    overall = statistics[statistics["damage"] == ALL].set_index("metric")
    out = []
    for claim in CLAIMS:
        metric = claim["metric"]
        row = overall.loc[metric]
        pair = paired(summary, metric)
        seeds, mean_original, mean_modified, counts = per_map_means(
            pair["original"].to_numpy(float), pair["modified"].to_numpy(float), pair["map_seed"].to_numpy()
        )
        main = map_interval(mean_original, mean_modified, method, 0.95)
        tost = map_interval(mean_original, mean_modified, method, 0.90)
        damages = sorted(pair["damage"].unique())
        out.append(
            Assessment(
                claim=claim["claim"],
                metric=metric,
                method=method,
                mean_original=float(row["mean_original"]),
                mean_modified=float(row["mean_modified"]),
                pooled_ratio=float(row["ratio"]),
                ratio=geometric_ratio(mean_original, mean_modified),
                ci_low=main.low,
                ci_high=main.high,
                p_maps=main.p,
                eq_low=tost.low,
                eq_high=tost.high,
                within_low=float(row["ratio_ci_low"]),
                within_high=float(row["ratio_ci_high"]),
                p_experiments=float(row["p_wilcoxon"]),
                n_maps=len(mean_original),
                n_experiments=len(pair),
                per_damage={d: _point(pair[pair["damage"] == d]) for d in damages},
                leave_one_out=(
                    {d: _point(pair[pair["damage"] != d]) for d in damages} if len(damages) > 1 else {}
                ),
                per_map={
                    int(seed): (float(o), float(m), int(n))
                    for seed, o, m, n in zip(seeds, mean_original, mean_modified, counts, strict=True)
                },
            )
        )
    return out


def conflict_note(assessment: Assessment, alpha: float) -> str:
    """Why a claim can agree while a test of it is not significant, or the reverse; empty when they match.

    The claims on lateral variance and distance need a difference; a
    non-significant test beside "agrees" needs its reason said. The
    iterations claim needs the absence of one, which a wide interval also
    gives: "agrees" there is not evidence of no effect; where its interval
    misses 1, the note says which way the trials moved.
    """
    p_maps, p_experiments = assessment.p_maps, assessment.p_experiments
    if assessment.metric == "iterations":
        if not assessment.agrees:
            if assessment.conditional:
                return trials_effect_reading(assessment.within_low, assessment.within_high)
            return trials_effect_reading(assessment.ci_low, assessment.ci_high)
        if assessment.conditional:
            return "no effect detected with one map per variant; this is not a test of equivalence"
        verdict = "is" if assessment.equivalent else "is not"
        return (
            "no effect detected is not evidence of no effect: the 90 % map-level interval "
            f"[{_g(assessment.eq_low)}, {_g(assessment.eq_high)}] {verdict} inside "
            f"{EQUIVALENCE_BAND[0]}-{EQUIVALENCE_BAND[1]}"
        )
    if not assessment.agrees:
        if assessment.metric != "lateral_variance":
            return ""
        if assessment.conditional:
            return four_times_reading(assessment.within_low, assessment.within_high)
        return four_times_reading(assessment.ci_low, assessment.ci_high)
    notes = []
    if not assessment.conditional and np.isfinite(p_maps) and p_maps >= alpha:
        notes.append(f"the map-level test gives p = {_g(p_maps)}")
    if np.isfinite(p_experiments) and p_experiments >= alpha:
        notes.append(
            f"the paired Wilcoxon test over experiments gives p = {_g(p_experiments)}, not significant: "
            "it tests the median of the paired differences, while the interval is of a ratio of means, "
            "which a few large values can carry"
        )
    if assessment.carried_by:
        notes.append(carried_note(assessment.metric, assessment.carried_by))
    return "; ".join(notes)


def _g(value: float) -> str:
    return f"{value:.3g}" if np.isfinite(value) else "n/a"
