"""Tables and the verdict: from adaptation results to the paper's claims.

``summary``  one row per variant x map seed x damage x seed (from the
adaptation JSON files);
``statistics``  per damage (and ``all``) x metric, original against modified:
means, standard deviations, the ratio of pooled means original / modified
with a 95 % interval conditional on the maps at hand (pairs resampled within
each map seed and damage, :func:`ite.study.inference.within_map_interval`), and two
experiment-level tests (Mann-Whitney U, unpaired; Wilcoxon signed-rank,
paired by map seed, damage and seed, since a seed is the same perturbed
robot for both variants and a map seed the same MAP-Elites run);
:data:`CLAIMS`  the paper's claims in its own words, each with one rule, and
:func:`claim_verdict`, which applies it: every verdict (:mod:`ite.study.verdict`,
:mod:`ite.study.robustness`, the README, the report and Figure S4) reads its
four words (:data:`VERDICTS`). Map-level inference lives in :mod:`ite.study.inference` and
:mod:`ite.study.claims`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from ite.adapt.result import AdaptationResult
from ite.study.inference import within_map_interval

SUMMARY_COLUMNS: tuple[str, ...] = (
    "variant",
    "map_seed",
    "damage",
    "seed",
    "iterations",
    "stopped_by",
    "best_performance",
    "forward_distance",
    "max_forward",
    "lateral_variance",
    "valid",
)
METRICS: tuple[str, ...] = ("iterations", "max_forward", "forward_distance", "lateral_variance")
STATISTICS_COLUMNS: tuple[str, ...] = (
    "damage",
    "metric",
    "mean_original",
    "std_original",
    "mean_modified",
    "std_modified",
    "ratio",
    "ratio_ci_low",
    "ratio_ci_high",
    "p_mannwhitney",
    "p_wilcoxon",
)
ALL = "all"
#: What pairs an original experiment with a modified one.
PAIRING: tuple[str, ...] = ("map_seed", "damage", "seed")


def read_result(path: str | Path) -> AdaptationResult:
    """One adaptation result (the JSON written by ``ite adapt``); :class:`ResultError` if it is none."""
    return AdaptationResult.read(path)


def summary_row(result: AdaptationResult, variant: str | None = None, map_seed: int | None = None) -> dict:
    """The summary columns of one result.

    Damage and seed come from the result itself, and so do the variant and
    map seed unless given: a placebo's second arm is labelled by its arm and
    replicate key (:func:`arm_of`), not by its map's fitness and seed.
    """
    return {
        "variant": result.variant if variant is None else variant,
        "map_seed": result.map_seed if map_seed is None else map_seed,
        "damage": result.damage,
        "seed": result.seed,
        "iterations": result.iterations,
        "stopped_by": result.stopped_by,
        "best_performance": result.best_performance,
        "forward_distance": result.forward_distance,
        "max_forward": result.max_forward,
        "lateral_variance": result.lateral_variance,
        # Whether the answer's gait stayed on its feet (false only when every trial fell).
        "valid": result.best_valid,
    }


class ArmError(ValueError):
    """A result that is not what the job directory holding it was for."""


def arm_of(result: AdaptationResult, arm: Mapping[str, Any], placebo: bool = False) -> dict[str, Any]:
    """The variant and map seed a result is summarised under: its job's arm and replicate key.

    In a placebo the second arm (``modified``) adapts with original maps of
    other seeds, so the arm and the key label its results. Anywhere else the
    result must say the same as its job, which this checks.

    Raises
    ------
    ArmError
        Outside a placebo, a result whose map's fitness or seed is not its job's.
    """
    variant, map_seed = str(arm["variant"]), int(arm["map_seed"])
    if placebo and variant == "modified":
        if result.variant != "original":
            raise ArmError(f"a placebo's second arm adapts with original maps, not {result.variant!r} ones")
        return {"variant": variant, "map_seed": map_seed}
    if result.variant != variant or result.map_seed not in (None, map_seed):
        raise ArmError(
            f"a result of the {result.variant} map of seed {result.map_seed} lies where the {variant} "
            f"map of seed {map_seed} was adapted"
        )
    return {"variant": variant, "map_seed": map_seed}


def summary_table(paths: Iterable[str | Path]) -> pd.DataFrame:
    """The summary table of the adaptation results in ``paths`` (:func:`summary_frame`)."""
    return summary_frame(summary_row(read_result(path)) for path in paths)


def summary_frame(rows: Iterable[dict]) -> pd.DataFrame:
    """Summary rows as a table, sorted by variant, map seed, damage and seed.

    The sort makes the table's bytes independent of the order the results
    were listed in.
    """
    table = pd.DataFrame(list(rows), columns=list(SUMMARY_COLUMNS))
    return table.sort_values(["variant", *PAIRING], kind="stable").reset_index(drop=True)


def _ratio(original: np.ndarray, modified: np.ndarray) -> float:
    denominator = float(np.mean(modified))
    if denominator == 0:
        return math.nan
    return float(np.mean(original)) / denominator


def _mannwhitney(original: np.ndarray, modified: np.ndarray) -> float:
    if len(original) == 0 or len(modified) == 0:
        return math.nan
    if np.all(original == original[0]) and np.all(modified == original[0]):
        return 1.0
    return float(scipy_stats.mannwhitneyu(original, modified, alternative="two-sided").pvalue)


def _wilcoxon(original: np.ndarray, modified: np.ndarray) -> float:
    difference = original - modified
    if len(difference) == 0:
        return math.nan
    if np.all(difference == 0):
        return 1.0  # no pair differs: no evidence of any effect
    return float(scipy_stats.wilcoxon(original, modified, alternative="two-sided").pvalue)


def paired(summary: pd.DataFrame, metric: str) -> pd.DataFrame:
    """Original and modified ``metric`` side by side, one row per (map seed, damage, seed) with both."""
    for variant in ("original", "modified"):
        if variant not in summary["variant"].unique():
            raise ValueError(f"the summary has no rows of the {variant!r} variant")
    wide = summary.pivot_table(index=list(PAIRING), columns="variant", values=metric)
    return wide[["original", "modified"]].dropna().reset_index()


def statistics_table(summary: pd.DataFrame, seed: int = 0, resamples: int = 10_000) -> pd.DataFrame:
    """Original against modified, per damage and over all damages, for each metric.

    Observations are paired on (map seed, damage, seed); a pair with either
    side missing is left out of every column, so both variants are compared
    on the same robots and the same MAP-Elites runs. The interval
    (``ratio_ci_low``, ``ratio_ci_high``) is conditional on the study's
    maps: it says how well the experiments pin down these maps' ratio, not
    what another map seed would give (:mod:`ite.study.claims` has the map-level
    one).

    Parameters
    ----------
    summary : pandas.DataFrame
        :func:`summary_table`'s output with both variants.
    seed : int
        Seed of the bootstrap's Generator.
    resamples : int
        Bootstrap resamples.
    """
    rng = np.random.default_rng(seed)
    pairs = {metric: paired(summary, metric) for metric in METRICS}
    damages = sorted(summary["damage"].unique())
    rows = []
    for damage in [*damages, ALL]:
        for metric in METRICS:
            pair = pairs[metric]
            if damage != ALL:
                pair = pair[pair["damage"] == damage]
            original = pair["original"].to_numpy(float)
            modified = pair["modified"].to_numpy(float)
            strata = pair["map_seed"].astype(str) + "/" + pair["damage"]
            low, high = within_map_interval(original, modified, strata.to_numpy(), rng, resamples)
            rows.append(
                {
                    "damage": damage,
                    "metric": metric,
                    "mean_original": float(np.mean(original)) if len(original) else math.nan,
                    "std_original": float(np.std(original, ddof=1)) if len(original) > 1 else math.nan,
                    "mean_modified": float(np.mean(modified)) if len(modified) else math.nan,
                    "std_modified": float(np.std(modified, ddof=1)) if len(modified) > 1 else math.nan,
                    "ratio": _ratio(original, modified),
                    "ratio_ci_low": low,
                    "ratio_ci_high": high,
                    "p_mannwhitney": _mannwhitney(original, modified),
                    "p_wilcoxon": _wilcoxon(original, modified),
                }
            )
    return pd.DataFrame(rows, columns=list(STATISTICS_COLUMNS))


#: Ratios within this band count as equivalent: the project's margin of +-20 % on the ratio scale
#: (0.8 = 1 / 1.25), a common choice in equivalence testing; the paper states none.
EQUIVALENCE_BAND = (0.8, 1.25)
#: "About four times": the project's reading of the paper's "four times", +-25 % around 4.
FOUR_TIMES_BAND = (3.0, 5.0)

#: The four verdicts a claim can get, in the order of the tables.
REPRODUCED = "reproduced"
INCONCLUSIVE = "inconclusive"
NOT_REPRODUCED = "not reproduced"
OPPOSITE = "opposite"
VERDICTS: tuple[str, ...] = (REPRODUCED, INCONCLUSIVE, NOT_REPRODUCED, OPPOSITE)

#: The paper's claims, quoted, with the metric each one is about, its rule (:func:`claim_verdict`) and
#: the title a figure's panel gives it, in the paper's words.
CLAIMS: tuple[dict[str, str], ...] = (
    {
        "claim": "lateral-variance",
        "metric": "lateral_variance",
        "title": 'Claim 1: the lateral variance "improved by four times"',
        "quote": (
            "if we compare the mean variance (for all cases) before and after the modification, "
            "we will notice that the algorithm was improved by four times"
        ),
        "rule": (
            "reproduced when about four times is shown (the 90 % interval of the ratio original / "
            "modified lies inside the band 3 to 5: two one-sided tests at 5 %); not reproduced when the "
            "95 % interval lies wholly outside the band (about four times ruled out); the opposite when an "
            "effect is shown (the primary test significant) with a higher lateral variance under the "
            "modification; inconclusive otherwise. Whether an effect against 1 is shown is reported "
            "beside the verdict, not in it"
        ),
    },
    {
        "claim": "iterations",
        "metric": "iterations",
        "title": 'Claim 2: the number of trials "not significantly affected"',
        "quote": (
            "the number of iterations was not significantly affected by the modification "
            "despite additional restrictions"
        ),
        "rule": (
            "reproduced when equivalence within 0.8 to 1.25 is shown (the 90 % interval of the ratio "
            "original / modified lies inside it: two one-sided tests at 5 %); not reproduced when an "
            "effect is shown (the primary test significant: more or fewer trials with the modification); "
            "inconclusive otherwise, since a wide interval that contains 1 is no evidence of no effect"
        ),
    },
    {
        "claim": "max-forward",
        "metric": "max_forward",
        "title": 'Claim 3: "better results" (the maximum distance forward)',
        "quote": (
            "we can say that the adaptation algorithm after adding the modification gave better "
            "results than the previous one"
        ),
        "rule": (
            "about the maximum distance travelled forward (the paper's Figure 6); reproduced when an "
            "effect is shown with the modification walking farther (ratio original / modified below 1); "
            "the opposite when an effect is shown with the original walking farther; not reproduced when "
            "the 90 % interval's lower end is at least 0.8 (a gain of more than 25 % for the "
            "modification ruled out by a one-sided test at 5 %); inconclusive otherwise"
        ),
    },
)


def smallest_wilcoxon_p(n_pairs: int) -> float:
    """Smallest two-sided p-value the exact signed-rank test can give with ``n_pairs`` pairs.

    Reached when every pair differs in the same direction: 2 / 2^n.
    """
    return min(1.0, 2.0 / 2.0**n_pairs) if n_pairs > 0 else 1.0


def _finite(*values: float) -> bool:
    return all(v is not None and np.isfinite(v) for v in values)


def claim_verdict(
    metric: str,
    ratio: float,
    ci_low: float,
    ci_high: float,
    eq_low: float,
    eq_high: float,
    shown: bool,
) -> str:
    """The verdict (one of :data:`VERDICTS`) of the claim on ``metric``, by its rule in :data:`CLAIMS`.

    Parameters
    ----------
    metric : str
        ``lateral_variance``, ``iterations`` or ``max_forward``.
    ratio, ci_low, ci_high : float
        The estimate of the ratio original / modified and its 95 % interval.
    eq_low, eq_high : float
        Its 90 % interval (the two one-sided tests' of claims 1 and 2); NaN
        where none exists (one map per variant), which shows neither
        equivalence nor about four times.
    shown : bool
        Whether an effect is shown: the primary test is significant (its
        adjusted p below alpha). The direction is the estimate's.

    Returns
    -------
    str
        ``reproduced``, ``inconclusive``, ``not reproduced`` or
        ``opposite``; ``inconclusive`` where the estimate or its interval
        has a NaN.
    """
    if not _finite(ratio, ci_low, ci_high):
        return INCONCLUSIVE
    if metric == "lateral_variance":
        if shown and ratio < 1.0:
            return OPPOSITE
        if four_times_shown(eq_low, eq_high):
            return REPRODUCED
        if not meets_four_times(ci_low, ci_high):
            return NOT_REPRODUCED
        return INCONCLUSIVE
    if metric == "iterations":
        if equivalent(eq_low, eq_high):
            return REPRODUCED
        if shown:
            return NOT_REPRODUCED
        return INCONCLUSIVE
    if metric == "max_forward":
        if shown and ratio < 1.0:
            return REPRODUCED
        if shown and ratio > 1.0:
            return OPPOSITE
        if _finite(eq_low) and eq_low >= EQUIVALENCE_BAND[0]:
            return NOT_REPRODUCED
        return INCONCLUSIVE
    raise ValueError(f"no claim about {metric!r}")


def meets_four_times(ci_low: float, ci_high: float) -> bool:
    """Whether a lateral-variance 95 % interval meets the band 3-5 (if not, four-fold is ruled out)."""
    low, high = FOUR_TIMES_BAND
    return ci_high >= low and ci_low <= high


def _inside(band: tuple[float, float], eq_low: float, eq_high: float) -> bool:
    """Two one-sided tests at 5 %: the 90 % interval ``[eq_low, eq_high]`` inside ``band``, ends included."""
    low, high = band
    return bool(_finite(eq_low, eq_high) and low <= eq_low and eq_high <= high)


def equivalent(eq_low: float, eq_high: float) -> bool:
    """TOST at 5 %: the 90 % interval ``[eq_low, eq_high]`` lies inside :data:`EQUIVALENCE_BAND`."""
    return _inside(EQUIVALENCE_BAND, eq_low, eq_high)


def four_times_shown(eq_low: float, eq_high: float) -> bool:
    """TOST at 5 %: the 90 % interval ``[eq_low, eq_high]`` lies inside :data:`FOUR_TIMES_BAND`.

    The paper's "about four times" tested as "about the same" is: both one-sided
    tests (ratio above 3, ratio below 5) reject at 5 %. False without a 90 %
    interval (one map per variant).
    """
    return _inside(FOUR_TIMES_BAND, eq_low, eq_high)


def interval_reading(metric: str, ci_low: float, ci_high: float, shown: bool | None = None) -> str:
    """Where an unadjusted 95 % interval of the ratio original / modified lies, in words.

    Empty with a NaN end. Lateral variance: against 1 and the band 3-5;
    iterations and distance: against 1, in the direction of the trials or
    the distance. The words name the interval as unadjusted: the test that
    decides whether an effect is shown is adjusted for multiplicity, so with
    ``shown`` False an interval that misses 1 is said to do so before the
    adjustment only, never as an effect (``shown`` None: not said).
    """
    if not _finite(ci_low, ci_high):
        return ""
    misses_one = ci_low > 1.0 or ci_high < 1.0
    only_unadjusted = shown is False and misses_one
    unadjusted = "the unadjusted 95 % interval"
    if metric == "lateral_variance":
        low, high = FOUR_TIMES_BAND
        band = f"{low:g}-{high:g}"
        if ci_low > high:
            direction = "lower with the modification by more than about four times"
            if only_unadjusted:
                direction = "about four times ruled out (no effect shown after Holm's adjustment)"
            return f"{direction}: {unadjusted} lies above {band}"
        if ci_high < 1.0:
            if only_unadjusted:
                return f"{unadjusted} lies below 1, but no effect is shown after Holm's adjustment"
            return f"higher with the modification: {unadjusted} lies below 1"
        if ci_low > 1.0 and ci_high < low:
            if only_unadjusted:
                return (
                    f"{unadjusted} lies between 1 and {low:g} (about four times ruled out; above 1 "
                    "before Holm's adjustment only)"
                )
            return (
                "lower with the modification, by less than about four times: "
                f"{unadjusted} lies between 1 and {low:g}"
            )
        if ci_high < low:
            return f"{unadjusted} contains 1 and lies below {low:g}: about four times ruled out"
        if ci_low > 1.0:
            if only_unadjusted:
                return f"{unadjusted} lies above 1 before Holm's adjustment only, and meets {band}"
            return f"lower with the modification: {unadjusted} lies above 1 and meets {band}"
        return f"{unadjusted} contains 1 and reaches {band}: neither an effect nor about four times ruled out"
    if metric in ("iterations", "max_forward"):
        if not misses_one:
            return f"{unadjusted} contains 1"
        if only_unadjusted:
            side = "above" if ci_low > 1.0 else "below"
            return f"{unadjusted} lies {side} 1, but no effect is shown after Holm's adjustment"
        if metric == "iterations":
            if ci_high < 1.0:
                return f"the modified map needs more trials: {unadjusted} lies below 1"
            return f"the modified map needs fewer trials: {unadjusted} lies above 1"
        if ci_low > 1.0:
            return f"the original fitness walks farther: {unadjusted} lies above 1"
        return f"the modification walks farther: {unadjusted} lies below 1"
    raise ValueError(f"no claim about {metric!r}")
