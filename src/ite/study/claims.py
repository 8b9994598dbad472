"""The paper's claims judged on one study, with the map as the unit of replication.

For each claim (:data:`ite.study.analysis.CLAIMS`), :func:`assess` gathers what a
reviewer asks of it:

- the map-level estimate and 95 % interval of the ratio original / modified
  (:func:`ite.study.inference.map_interval`) by the primary method, with the
  paired and the Welch intervals both reported, and the exact sign-flip p;
- the primary p: the primary method's t-test, adjusted by Holm over the
  study's three claims (a family that does not grow with the study), which
  decides whether an effect is shown; the claim's verdict follows its rule
  (:func:`ite.study.analysis.claim_verdict`) where there are two maps per
  variant or more;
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
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from ite.study.analysis import (
    ALL,
    CLAIMS,
    EQUIVALENCE_BAND,
    FOUR_TIMES_BAND,
    NOT_REPRODUCED,
    REPRODUCED,
    claim_verdict,
    equivalent,
    four_times_shown,
    interval_reading,
    paired,
)
from ite.study.inference import MapLevel, geometric_ratio, holm, map_interval, per_map_means, sign_flip_p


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
    """One claim on one study (see the module's docstring).

    ``ratio``, ``ci_low``, ``ci_high``, ``p_maps``, ``eq_low`` and
    ``eq_high`` are the primary method's (``method``); ``t_paired`` and
    ``t_welch`` hold both t intervals whatever the primary; ``p_holm`` is
    ``p_maps`` adjusted by Holm over the study's three claims, the one p
    that decides significance (:attr:`shown`).
    """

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
    p_holm: float = math.nan
    p_signflip: float = math.nan
    t_paired: MapLevel | None = None
    t_welch: MapLevel | None = None
    alpha: float = 0.05

    @property
    def conditional(self) -> bool:
        """True with one map per variant: no map-level interval exists, the verdict is conditional on it."""
        return self.n_maps < 2

    @property
    def shown(self) -> bool:
        """Whether an effect is shown: the Holm-adjusted primary p below alpha.

        With one map per variant there is no map-level test: the interval
        conditional on the maps decides (an effect when it misses 1).
        """
        if self.conditional:
            low, high = self.within_low, self.within_high
            return bool(np.isfinite(low) and np.isfinite(high) and (low > 1.0 or high < 1.0))
        return bool(np.isfinite(self.p_holm) and self.p_holm < self.alpha)

    @property
    def verdict(self) -> str:
        """The claim's verdict by its rule (:func:`ite.study.analysis.claim_verdict`)."""
        if self.conditional:
            nan = math.nan
            return claim_verdict(
                self.metric, self.pooled_ratio, self.within_low, self.within_high, nan, nan, self.shown
            )
        return claim_verdict(
            self.metric, self.ratio, self.ci_low, self.ci_high, self.eq_low, self.eq_high, self.shown
        )

    @property
    def agrees(self) -> bool:
        """The verdict is ``reproduced``."""
        return self.verdict == REPRODUCED

    @property
    def agrees_within(self) -> bool:
        """The claim's rule on the interval conditional on these maps (no equivalence test there)."""
        within_shown = bool(
            np.isfinite(self.within_low)
            and np.isfinite(self.within_high)
            and (self.within_low > 1.0 or self.within_high < 1.0)
        )
        nan = math.nan
        verdict = claim_verdict(
            self.metric, self.pooled_ratio, self.within_low, self.within_high, nan, nan, within_shown
        )
        return verdict == REPRODUCED

    @property
    def equivalent(self) -> bool:
        """TOST at 5 %: the 90 % map-level interval lies inside the equivalence band (False without one)."""
        return equivalent(self.eq_low, self.eq_high)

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


def assess(
    summary: pd.DataFrame, statistics: pd.DataFrame, method: str = "t-welch", alpha: float = 0.05
) -> list[Assessment]:
    """Every claim of :data:`ite.study.analysis.CLAIMS` on one study, in that order.

    The primary p of each claim is its map-level test adjusted by Holm over
    the study's three claims (``Assessment.p_holm``).

    Parameters
    ----------
    summary : pandas.DataFrame
        The study's ``summary.csv``.
    statistics : pandas.DataFrame
        Its ``statistics.csv`` (:func:`ite.study.analysis.statistics_table`), which
        gives the pooled means, the conditional interval and the
        experiment-level test, so that the two files agree.
    method : str
        The primary map-level interval (:data:`ite.study.inference.MAP_INTERVALS`).
    alpha : float
        The level against which the Holm-adjusted p decides an effect.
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
        with np.errstate(divide="ignore", invalid="ignore"):
            log_ratios = np.log(mean_original) - np.log(mean_modified)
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
                p_signflip=sign_flip_p(log_ratios) if len(log_ratios) > 1 else math.nan,
                t_paired=map_interval(mean_original, mean_modified, "t-paired", 0.95),
                t_welch=map_interval(mean_original, mean_modified, "t-welch", 0.95),
                alpha=alpha,
            )
        )
    adjusted = holm(np.array([a.p_maps for a in out]))
    return [replace(a, p_holm=float(p)) for a, p in zip(out, adjusted, strict=True)]


def verdict_note(assessment: Assessment) -> str:
    """What a claim's verdict rests on, in words: where its interval lies, the primary p, and more.

    The primary p (Holm over the study's three claims) decides significance;
    the raw p and the sign-flip p are given beside it, never instead of it.
    For the iterations claim the note says whether equivalence is shown;
    the damages that carry a claim are named.
    """
    notes = []
    if assessment.conditional:
        reading = interval_reading(
            assessment.metric, assessment.within_low, assessment.within_high, assessment.shown
        )
        if reading:
            notes.append(reading)
        if assessment.metric == "iterations":
            notes.append("equivalence is not testable with one map per variant")
        if assessment.metric == "lateral_variance" and assessment.verdict != NOT_REPRODUCED:
            notes.append("about four times is not testable with one map per variant")
        return "; ".join(notes)
    reading = interval_reading(assessment.metric, assessment.ci_low, assessment.ci_high, assessment.shown)
    if reading:
        notes.append(reading)
    if np.isfinite(assessment.p_holm):
        word = "an effect shown" if assessment.shown else "no effect shown"
        notes.append(
            f"{word} (p {_g(assessment.p_holm)}, Holm over the scenario's 3 claims; raw p "
            f"{_g(assessment.p_maps)}, sign-flip p {_g(assessment.p_signflip)})"
        )
    if assessment.metric == "lateral_variance":
        low, high = FOUR_TIMES_BAND
        verdict = "lies" if four_times_shown(assessment.eq_low, assessment.eq_high) else "does not lie"
        notes.append(
            f"the 90 % interval [{_g(assessment.eq_low)}, {_g(assessment.eq_high)}] {verdict} inside "
            f"{low:g}-{high:g}"
        )
    if assessment.metric == "iterations":
        band = f"{EQUIVALENCE_BAND[0]}-{EQUIVALENCE_BAND[1]}"
        verdict = "lies" if assessment.equivalent else "does not lie"
        notes.append(
            f"the 90 % interval [{_g(assessment.eq_low)}, {_g(assessment.eq_high)}] {verdict} inside {band}"
        )
    if assessment.carried_by:
        notes.append(carried_note(assessment.metric, assessment.carried_by))
    return "; ".join(notes)


def _g(value: float) -> str:
    return f"{value:.3g}" if np.isfinite(value) else "n/a"
