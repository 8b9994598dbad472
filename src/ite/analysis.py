"""Tables and the verdict: from adaptation results to the paper's claims.

``summary``  one row per variant x damage x seed (from the adaptation JSON files);
``statistics``  per damage (and ``all``) x metric, original against modified:
means, standard deviations, the ratio original / modified with a paired
bootstrap 95 % interval, and two tests (Mann-Whitney U, unpaired; Wilcoxon
signed-rank, paired by seed, since a seed is the same perturbed robot for
both variants);
``verdict``  each claim of the paper in its own words beside what was measured.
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


def summary_row(result: dict, variant: str, damage: str, seed: int) -> dict:
    """The summary columns of one result."""
    missing = [key for key in _RESULT_KEYS.values() if key not in result]
    if missing:
        raise ValueError(f"adaptation result for {variant}/{damage}/seed {seed} lacks {', '.join(missing)}")
    row = {"variant": variant, "damage": damage, "seed": int(seed)}
    row.update({column: result[key] for column, key in _RESULT_KEYS.items()})
    return row


def summary_table(entries: Iterable[tuple[str, str, int, str | Path]]) -> pd.DataFrame:
    """The summary table from ``(variant, damage, seed, json_path)`` entries.

    Rows are sorted by variant, damage and seed so that the table's bytes do
    not depend on the order the files were listed in.
    """
    rows = [summary_row(read_result(path), v, d, s) for v, d, s, path in entries]
    table = pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))
    return table.sort_values(["variant", "damage", "seed"], kind="stable").reset_index(drop=True)


def _ratio(original: np.ndarray, modified: np.ndarray) -> float:
    denominator = float(np.mean(modified))
    if denominator == 0:
        return math.nan
    return float(np.mean(original)) / denominator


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
    numerator = original[index].mean(axis=1)
    denominator = modified[index].mean(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = numerator / denominator
    ratios = ratios[np.isfinite(ratios)]
    if len(ratios) == 0:
        return math.nan, math.nan
    low, high = np.percentile(ratios, [2.5, 97.5])
    return float(low), float(high)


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


def statistics_table(summary: pd.DataFrame, seed: int = 0, resamples: int = 10_000) -> pd.DataFrame:
    """Original against modified, per damage and over all damages, for each metric.

    Observations are paired on (damage, seed); a pair with either side
    missing is left out of every column, so both variants are compared on
    the same robots.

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
    wide = summary.pivot_table(index=["damage", "seed"], columns="variant", values=list(METRICS))
    for variant in ("original", "modified"):
        if variant not in summary["variant"].unique():
            raise ValueError(f"the summary has no rows of the {variant!r} variant")
    damages = sorted(summary["damage"].unique())
    rows = []
    for damage in [*damages, ALL]:
        part = wide if damage == ALL else wide.loc[[damage]]
        for metric in METRICS:
            pair = part[metric][["original", "modified"]].dropna()
            original = pair["original"].to_numpy(float)
            modified = pair["modified"].to_numpy(float)
            low, high = paired_bootstrap_ratio(original, modified, rng, resamples)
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


#: The paper's claims, quoted, with the metric each one is about.
CLAIMS: tuple[dict[str, str], ...] = (
    {
        "metric": "lateral_variance",
        "quote": (
            "if we compare the mean variance (for all cases) before and after the modification, "
            "we will notice that the algorithm was improved by four times"
        ),
        "rule": (
            "agrees when the lateral variance is significantly lower with the modified fitness "
            "(paired Wilcoxon p < alpha) and the ratio original / modified lies between 3 and 5 "
            "(about four times)"
        ),
    },
    {
        "metric": "iterations",
        "quote": (
            "the number of iterations was not significantly affected by the modification "
            "despite additional restrictions"
        ),
        "rule": (
            "agrees when the paired Wilcoxon test finds no difference at level alpha; this is the "
            "paper's own criterion, not a test of equivalence (the equivalence line says whether "
            "the ratio's interval also lies within 0.8 to 1.25)"
        ),
    },
    {
        "metric": "max_forward",
        "quote": (
            "we can say that the adaptation algorithm after adding the modification gave better "
            "results than the previous one"
        ),
        "rule": (
            "about the maximum distance travelled forward (the paper's Figure 6); agrees when it "
            "is significantly larger with the modified fitness (paired Wilcoxon p < alpha)"
        ),
    },
)

#: Ratios within this band count as equivalent (a common +-20 % margin).
EQUIVALENCE_BAND = (0.8, 1.25)


def smallest_wilcoxon_p(n_pairs: int) -> float:
    """Smallest two-sided p-value the exact signed-rank test can give with ``n_pairs`` pairs.

    Reached when every pair differs in the same direction: 2 / 2^n.
    """
    return min(1.0, 2.0 / 2.0**n_pairs) if n_pairs > 0 else 1.0


def judge(metric: str, row: pd.Series, alpha: float = 0.05) -> bool:
    """Whether the measured statistics ``row`` (damage ``all``) agree with the claim on ``metric``."""
    p = row["p_wilcoxon"]
    significant = bool(np.isfinite(p) and p < alpha)
    if metric == "lateral_variance":
        about_four = bool(np.isfinite(row["ratio"]) and 3.0 <= row["ratio"] <= 5.0)
        return significant and row["mean_modified"] < row["mean_original"] and about_four
    if metric == "iterations":
        return not significant
    if metric == "max_forward":
        return significant and row["mean_modified"] > row["mean_original"]
    raise ValueError(f"no claim about {metric!r}")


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
        Significance level.
    map_evaluations : int, optional
        The maps' budget, stated in the header so that a small run's verdict
        is not read as the paper-scale one.
    """
    overall = statistics[statistics["damage"] == ALL].set_index("metric")
    per_damage = statistics[statistics["damage"] != ALL]
    pairs = summary.pivot_table(index=["damage", "seed"], columns="variant", values="iterations").dropna()
    n_pairs = len(pairs)
    seeds = summary["seed"].nunique()
    floor = smallest_wilcoxon_p(n_pairs)
    scale = f"maps of {map_evaluations:,} evaluations, " if map_evaluations is not None else ""
    lines = [
        "# Verdict: the paper's claims against this run",
        "",
        f"Scale: {scale}{seeds} seeds per damage, {n_pairs} paired experiments (damage x seed, the "
        f"same perturbed robot for both variants); damages: {', '.join(sorted(summary['damage'].unique()))}. "
        "The paper: maps of 300,000 evaluations, 10 experiments for each of 6 damages.",
        "",
        "Ratios are original / modified with a paired bootstrap 95 % interval; p-values are "
        "two-sided (Wilcoxon signed-rank, paired by seed; Mann-Whitney U, unpaired); "
        f"alpha = {alpha}.",
        "",
    ]
    if floor >= alpha:
        lines += [
            f"**Too few pairs to decide:** with {n_pairs} pairs the paired test cannot give p below "
            f"{floor:.3g} >= alpha, so no difference can be significant: claims 1 and 3 cannot "
            "agree and claim 2 agrees by default. Run more seeds or damages.",
            "",
        ]
    units = {"lateral_variance": "m^2", "max_forward": "m", "forward_distance": "m", "iterations": "trials"}
    for number, claim in enumerate(CLAIMS, start=1):
        metric = claim["metric"]
        row = overall.loc[metric]
        agrees = judge(metric, row, alpha)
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
            f"**{'Agrees' if agrees else 'Does not agree'}.**",
            "",
        ]
    return "\n".join(lines)
