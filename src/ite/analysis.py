"""Tables and the verdict: from adaptation results to the paper's claims.

``summary``  one row per variant x map seed x damage x seed (from the
adaptation JSON files);
``statistics``  per damage (and ``all``) x metric, original against modified:
means, standard deviations, the ratio original / modified with a two-level
bootstrap 95 % interval (map seeds, then experiments within each), and two
tests (Mann-Whitney U, unpaired; Wilcoxon signed-rank, paired by map seed,
damage and seed, since a seed is the same perturbed robot for both variants
and a map seed the same MAP-Elites run);
``verdict``  each claim of the paper in its own words beside what was measured,
judged by :func:`agrees`, the one rule this study and the robustness study use.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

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


def read_result(path: str | Path) -> dict:
    """One adaptation result (the JSON written by ``ite adapt``)."""
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise ValueError(f"cannot read adaptation result {path}: {error}") from None


#: Summary column -> key of the adaptation result it comes from.
_RESULT_KEYS: dict[str, str] = {
    "iterations": "iterations",
    "stopped_by": "stopped_by",
    "best_performance": "best_performance",
    "forward_distance": "forward_distance",
    "max_forward": "max_forward",
    "lateral_variance": "lateral_variance",
    # Whether the answer's gait stayed on its feet (false only when every trial fell).
    "valid": "best_valid",
}


def summary_row(result: dict) -> dict:
    """The summary columns of one result; variant, map seed, damage and seed come from the result itself."""
    missing = [
        key for key in ("fitness", "map_seed", "damage", "seed", *_RESULT_KEYS.values()) if key not in result
    ]
    if missing:
        raise ValueError(f"adaptation result lacks {', '.join(missing)}")
    row = {
        "variant": result["fitness"]["name"],
        "map_seed": result["map_seed"],
        "damage": result["damage"],
        "seed": int(result["seed"]),
    }
    row.update({column: result[key] for column, key in _RESULT_KEYS.items()})
    return row


def summary_table(paths: Iterable[str | Path]) -> pd.DataFrame:
    """The summary table of the adaptation results in ``paths`` (:func:`summary_frame`)."""
    rows = []
    for path in paths:
        try:
            rows.append(summary_row(read_result(path)))
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None
    return summary_frame(rows)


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


def _percentile_interval(numerator: np.ndarray, denominator: np.ndarray) -> tuple[float, float]:
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = numerator / denominator
    ratios = ratios[np.isfinite(ratios)]
    if len(ratios) == 0:
        return math.nan, math.nan
    low, high = np.percentile(ratios, [2.5, 97.5])
    return float(low), float(high)


def paired_bootstrap_ratio(
    original: np.ndarray, modified: np.ndarray, rng: np.random.Generator, resamples: int = 10_000
) -> tuple[float, float]:
    """95 % percentile interval of mean(original) / mean(modified).

    Pairs (the same seed, hence the same perturbed robot) are resampled
    together, which keeps the pairing the experiment has.
    """
    n = len(original)
    if n == 0:
        return math.nan, math.nan
    index = rng.integers(0, n, size=(resamples, n))
    return _percentile_interval(original[index].mean(axis=1), modified[index].mean(axis=1))


def two_level_bootstrap_ratio(
    original: np.ndarray,
    modified: np.ndarray,
    replicate: np.ndarray,
    rng: np.random.Generator,
    resamples: int = 10_000,
) -> tuple[float, float]:
    """95 % percentile interval of mean(original) / mean(modified), resampling maps, then pairs.

    Each resample draws R replicates (map seeds) with replacement among the
    R present, then, within each drawn replicate, as many of its pairs as it
    holds, with replacement; the ratio is that of the pooled means of all
    drawn pairs. Experiments that share a map are not independent, and this
    interval carries the map-to-map variation the pair-level one ignores.
    With one replicate there is nothing to draw at the first level and the
    interval is :func:`paired_bootstrap_ratio`'s, draw for draw.

    Parameters
    ----------
    original, modified : numpy.ndarray
        ``(n,)`` paired measurements.
    replicate : numpy.ndarray
        ``(n,)`` the replicate (map seed) of each pair.
    rng : numpy.random.Generator
    resamples : int
    """
    original = np.asarray(original, float)
    modified = np.asarray(modified, float)
    if len(original) == 0:
        return math.nan, math.nan
    _, member = np.unique(np.asarray(replicate), return_inverse=True)
    groups = [np.flatnonzero(member == g) for g in range(member.max() + 1)]
    if len(groups) == 1:
        return paired_bootstrap_ratio(original, modified, rng, resamples)
    chosen = rng.integers(0, len(groups), size=(resamples, len(groups)))
    numerator = np.zeros(resamples)
    denominator = np.zeros(resamples)
    count = np.zeros(resamples)
    for position in range(len(groups)):
        for g, rows in enumerate(groups):
            drawn = np.flatnonzero(chosen[:, position] == g)
            index = rows[rng.integers(0, len(rows), size=(len(drawn), len(rows)))]
            numerator[drawn] += original[index].sum(axis=1)
            denominator[drawn] += modified[index].sum(axis=1)
            count[drawn] += len(rows)
    return _percentile_interval(numerator / count, denominator / count)


def replicate_ratios(
    original: np.ndarray, modified: np.ndarray, replicate: np.ndarray
) -> dict[int, tuple[float, float, float, int]]:
    """Per replicate: mean original, mean modified, their ratio and the number of pairs."""
    out = {}
    replicate = np.asarray(replicate)
    for label in np.unique(replicate):
        rows = replicate == label
        out[int(label)] = (
            float(np.mean(original[rows])),
            float(np.mean(modified[rows])),
            _ratio(original[rows], modified[rows]),
            int(rows.sum()),
        )
    return out


def replicate_test(ratios: np.ndarray) -> float:
    """Two-sided p of a one-sample t-test of log(ratio) = 0 over the replicates (maps).

    The unit is the map: each replicate contributes one ratio of means. An
    exact Wilcoxon signed-rank test over R replicates cannot give p below
    2 / 2^R (0.0625 with 5), so no effect could be significant with 5 maps;
    the t-test on log ratios can reach any p from R = 2 on, at the price of
    assuming the log ratios roughly normal. NaN with fewer than two
    replicates, a ratio that is not positive, or log ratios all equal.
    """
    ratios = np.asarray(ratios, float)
    if len(ratios) < 2 or not np.all(np.isfinite(ratios) & (ratios > 0)):
        return math.nan
    logs = np.log(ratios)
    if np.ptp(logs) == 0:
        return math.nan
    return float(scipy_stats.ttest_1samp(logs, 0.0).pvalue)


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
    on the same robots and the same MAP-Elites runs.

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
            low, high = two_level_bootstrap_ratio(
                original, modified, pair["map_seed"].to_numpy(), rng, resamples
            )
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


#: The paper's claims, quoted, with the metric each one is about and the rule of :func:`agrees`.
CLAIMS: tuple[dict[str, str], ...] = (
    {
        "claim": "lateral-variance",
        "metric": "lateral_variance",
        "quote": (
            "if we compare the mean variance (for all cases) before and after the modification, "
            "we will notice that the algorithm was improved by four times"
        ),
        "rule": (
            "agrees when the 95 % interval of the ratio original / modified lies above 1 (lower "
            "lateral variance with the modification) and reaches the band 3 to 5 (about four times)"
        ),
    },
    {
        "claim": "iterations",
        "metric": "iterations",
        "quote": (
            "the number of iterations was not significantly affected by the modification "
            "despite additional restrictions"
        ),
        "rule": (
            "agrees when the 95 % interval of the ratio original / modified contains 1; this is "
            "the absence of a detected effect, the paper's own criterion, not a test of "
            "equivalence (the equivalence line says whether the interval also lies within "
            "0.8 to 1.25)"
        ),
    },
    {
        "claim": "max-forward",
        "metric": "max_forward",
        "quote": (
            "we can say that the adaptation algorithm after adding the modification gave better "
            "results than the previous one"
        ),
        "rule": (
            "about the maximum distance travelled forward (the paper's Figure 6); agrees when the "
            "95 % interval of the ratio original / modified lies below 1 (farther with the "
            "modification)"
        ),
    },
)

#: Ratios within this band count as equivalent (a common +-20 % margin).
EQUIVALENCE_BAND = (0.8, 1.25)
#: "About four times": the band the lateral-variance ratio's interval must reach.
FOUR_TIMES_BAND = (3.0, 5.0)


def smallest_wilcoxon_p(n_pairs: int) -> float:
    """Smallest two-sided p-value the exact signed-rank test can give with ``n_pairs`` pairs.

    Reached when every pair differs in the same direction: 2 / 2^n.
    """
    return min(1.0, 2.0 / 2.0**n_pairs) if n_pairs > 0 else 1.0


def agrees(metric: str, ci_low: float, ci_high: float) -> bool:
    """Whether the 95 % interval of the ratio original / modified agrees with the paper's claim on ``metric``.

    - ``lateral_variance``: the interval lies above 1 and reaches the band 3-5;
    - ``iterations``: the interval contains 1;
    - ``max_forward``: the interval lies below 1 (higher with the modification).

    An interval with a NaN end agrees with nothing.
    """
    if not (np.isfinite(ci_low) and np.isfinite(ci_high)):
        return False
    if metric == "lateral_variance":
        low, high = FOUR_TIMES_BAND
        return bool(ci_low > 1.0 and ci_high >= low and ci_low <= high)
    if metric == "iterations":
        return bool(ci_low <= 1.0 <= ci_high)
    if metric == "max_forward":
        return bool(ci_high < 1.0)
    raise ValueError(f"no claim about {metric!r}")


def judge(metric: str, row: pd.Series) -> bool:
    """Whether a statistics row (damage ``all``) agrees with the claim on ``metric`` (:func:`agrees`)."""
    return agrees(metric, row["ratio_ci_low"], row["ratio_ci_high"])


def _format(value: float, digits: int = 3) -> str:
    if value is None or not np.isfinite(value):
        return "n/a"
    return f"{value:.{digits}g}"


def _direction(row: pd.Series, alpha: float) -> str:
    if not (np.isfinite(row["mean_original"]) and np.isfinite(row["mean_modified"])):
        return "n/a"
    if row["mean_modified"] == row["mean_original"]:
        side = "equal means"
    else:
        side = "higher" if row["mean_modified"] > row["mean_original"] else "lower"
        side = f"{side} with the modified fitness"
    p = row["p_wilcoxon"]
    return f"{side} ({'significant' if np.isfinite(p) and p < alpha else 'not significant'} at alpha)"


def verdict_markdown(
    statistics: pd.DataFrame,
    summary: pd.DataFrame,
    alpha: float = 0.05,
    map_evaluations: int | None = None,
) -> str:
    """The verdict page: each claim quoted, what this run measured, agrees or not.

    Parameters
    ----------
    statistics, summary : pandas.DataFrame
        :func:`statistics_table` and :func:`summary_table` outputs.
    alpha : float
        Significance level of the tests reported beside the rule.
    map_evaluations : int, optional
        The maps' budget, stated in the header so that a small run's verdict
        is not read as the paper-scale one.
    """
    overall = statistics[statistics["damage"] == ALL].set_index("metric")
    per_damage = statistics[statistics["damage"] != ALL]
    n_pairs = len(paired(summary, "iterations"))
    seeds = summary["seed"].nunique()
    n_maps = summary["map_seed"].nunique()
    floor = smallest_wilcoxon_p(n_pairs)
    scale = f"maps of {map_evaluations:,} evaluations, " if map_evaluations is not None else ""
    maps = "one map per variant" if n_maps == 1 else f"{n_maps} maps per variant (map seeds)"
    interval = (
        "a paired bootstrap 95 % interval (pairs resampled together)"
        if n_maps == 1
        else "a two-level bootstrap 95 % interval (map seeds resampled, then pairs within each)"
    )
    lines = [
        "# Verdict: the paper's claims against this run",
        "",
        f"Scale: {scale}{maps}, {seeds} seeds per damage, {n_pairs} paired experiments (map seed x "
        f"damage x seed, the same perturbed robot and MAP-Elites run for both variants); damages: "
        f"{', '.join(sorted(summary['damage'].unique()))}. "
        "The paper: maps of 300,000 evaluations, 10 experiments for each of 6 damages.",
        "",
        f"Ratios are original / modified with {interval}; each claim is judged by its interval. "
        "p-values are two-sided (Wilcoxon signed-rank, paired; Mann-Whitney U, unpaired), "
        f"reported beside it at alpha = {alpha}; experiments that share a map are not "
        "independent, so they overstate the evidence when there are few maps.",
        "",
    ]
    if floor >= alpha:
        lines += [
            f"**Too few pairs to decide:** with {n_pairs} pairs the paired test cannot give p below "
            f"{floor:.3g} >= alpha, and a bootstrap interval over so few pairs says little. Run more "
            "seeds or damages.",
            "",
        ]
    units = {"lateral_variance": "m^2", "max_forward": "m", "forward_distance": "m", "iterations": "trials"}
    for number, claim in enumerate(CLAIMS, start=1):
        metric = claim["metric"]
        row = overall.loc[metric]
        significant = per_damage[(per_damage["metric"] == metric) & (per_damage["p_wilcoxon"] < alpha)]
        significant_legs = [
            f"{leg.damage} ({'higher' if leg.mean_modified > leg.mean_original else 'lower'})"
            for leg in significant.itertuples()
        ]
        lines += [
            f"## Claim {number}: {metric.replace('_', ' ')}",
            "",
            f"> {claim['quote']}",
            "",
            f"- measured, all damages: original {_format(row['mean_original'])} "
            f"(sd {_format(row['std_original'])}) {units[metric]}, modified "
            f"{_format(row['mean_modified'])} (sd {_format(row['std_modified'])}) {units[metric]}",
            f"- direction: {_direction(row, alpha)}",
            f"- ratio original / modified: {_format(row['ratio'])} "
            f"[95 % CI {_format(row['ratio_ci_low'])}, {_format(row['ratio_ci_high'])}]",
            f"- p (Wilcoxon, paired): {_format(row['p_wilcoxon'])}; "
            f"p (Mann-Whitney): {_format(row['p_mannwhitney'])}",
            "- damages with a significant paired difference (modified against original): "
            f"{', '.join(significant_legs) or 'none'}",
        ]
        if metric == "iterations":
            low, high = EQUIVALENCE_BAND
            inside = bool(row["ratio_ci_low"] >= low and row["ratio_ci_high"] <= high)
            lines.append(
                f"- equivalence: the ratio's interval {'lies' if inside else 'does not lie'} within "
                f"{low} to {high}"
            )
        lines += [
            f"- rule: {claim['rule']}",
            "",
            f"**{'Agrees' if judge(metric, row) else 'Does not agree'}.**",
            "",
        ]
    return "\n".join(lines)
