"""One study's verdict page: each claim of the paper in its words beside what was measured.

With two maps per variant or more, each claim is judged by its map-level
interval (:mod:`ite.study.claims`); with one, no map-level interval exists, and
the page says so and judges by the interval conditional on that one map per
variant, labelled as such throughout.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ite.study.analysis import (
    ALL,
    CLAIMS,
    EQUIVALENCE_BAND,
    FOUR_TIMES_BAND,
    four_times_shown,
    paired,
    smallest_wilcoxon_p,
)
from ite.study.claims import Assessment, carried_note, verdict_note

UNITS = {"lateral_variance": "m^2", "max_forward": "m", "forward_distance": "m", "iterations": "trials"}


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
    word = "significant" if np.isfinite(p) and p < alpha else "not significant"
    # The signed-rank test and the ratio's interval answer different questions, and can disagree.
    return (
        f"{side} (the paired Wilcoxon test {word} at alpha: it tests the median of the paired "
        "differences, the interval the ratio of the means)"
    )


def _interval(low: float, high: float) -> str:
    return f"[{_format(low)}, {_format(high)}]"


def damage_lines(assessment: Assessment) -> list[str]:
    """Each damage's ratio, the leave-one-damage-out range, and the damages that carry the claim."""
    if not assessment.per_damage:
        return []
    each = ", ".join(f"{d} {_format(r)}" for d, r in assessment.per_damage.items())
    lines = [f"- ratio per damage: {each}"]
    if assessment.leave_one_out:
        low, high = assessment.loo_range
        lines.append(f"- leaving one damage out, the ratio ranges over {_interval(low, high)}")
    if assessment.carried_by:
        lines.append(f"- **{carried_note(assessment.metric, assessment.carried_by)}**")
    return lines


def verdict_markdown(
    statistics: pd.DataFrame,
    summary: pd.DataFrame,
    assessments: list[Assessment],
    alpha: float = 0.05,
    map_evaluations: int | None = None,
) -> str:
    """The verdict page of one study.

    Parameters
    ----------
    statistics, summary : pandas.DataFrame
        :func:`ite.study.analysis.statistics_table` and
        :func:`ite.study.analysis.summary_table` outputs.
    assessments : list of Assessment
        :func:`ite.study.claims.assess` on the same tables.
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
    lines = [
        "# Verdict: the paper's claims against this run",
        "",
        f"Scale: {scale}{maps}, {seeds} seeds per damage, {n_pairs} paired experiments (map seed x "
        f"damage x seed, the same perturbed robot and MAP-Elites run for both variants); damages: "
        f"{', '.join(sorted(summary['damage'].unique()))}. "
        "The paper: maps of 300,000 evaluations, 10 experiments for each of 6 damages.",
        "",
    ]
    if n_maps == 1:
        lines += [
            "**Conditional on one map per variant.** The map is the unit of replication, and with one "
            "map per variant no map-level interval exists: another map seed may give another answer. "
            "Each claim is judged here by a 95 % interval conditional on these two maps (experiments "
            "resampled within each damage), which measures only the experiments' noise. For the "
            "map-level answer, run several map seeds (`map_seeds`, or `config/robustness.yaml`).",
            "",
        ]
    else:
        method = assessments[0].method if assessments else "t-welch"
        lines += [
            f"Each claim is judged by its rule on the map-level 95 % interval of the ratio original / "
            f"modified: a {method} interval on the {n_maps} per-map log means (the map is the unit of "
            "replication); the point estimate is the geometric mean of the per-map ratios. An effect is "
            "shown when the primary p, that interval's t-test adjusted by Holm over the three claims, "
            f"is below {alpha:g}. The ratio of pooled means and an interval conditional on these maps "
            "(experiments resampled within each map seed and damage) are reported beside it.",
            "",
        ]
    lines += [
        f"p-values are two-sided (Wilcoxon signed-rank, paired; Mann-Whitney U, unpaired) at alpha = "
        f"{alpha}; they treat experiments that share a map as independent, so they overstate the "
        "evidence when there are few maps.",
        "",
    ]
    if floor >= alpha:
        lines += [
            f"**Too few pairs to decide:** with {n_pairs} pairs the paired test cannot give p below "
            f"{floor:.3g} >= alpha, and an interval over so few pairs says little. Run more seeds or "
            "damages.",
            "",
        ]
    for number, (claim, assessment) in enumerate(zip(CLAIMS, assessments, strict=True), start=1):
        metric = claim["metric"]
        row = overall.loc[metric]
        significant = per_damage[(per_damage["metric"] == metric) & (per_damage["p_wilcoxon"] < alpha)]
        significant_legs = [
            f"{leg.damage} ({'higher' if leg.mean_modified > leg.mean_original else 'lower'})"
            for leg in significant.itertuples()
        ]
        unit = UNITS[metric]
        lines += [
            f"## Claim {number}: {metric.replace('_', ' ')}",
            "",
            f"> {claim['quote']}",
            "",
            f"- measured, all damages: original {_format(row['mean_original'])} "
            f"(sd {_format(row['std_original'])}) {unit}, modified "
            f"{_format(row['mean_modified'])} (sd {_format(row['std_modified'])}) {unit}",
            f"- direction: {_direction(row, alpha)}",
        ]
        if assessment.conditional:
            lines.append(
                f"- ratio original / modified: {_format(row['ratio'])} [95 % CI conditional on one map "
                f"per variant {_interval(row['ratio_ci_low'], row['ratio_ci_high'])}]"
            )
        else:
            lines += [
                f"- ratio original / modified, map level: {_format(assessment.ratio)} "
                f"[95 % CI {_interval(assessment.ci_low, assessment.ci_high)}], primary p (Holm over the "
                f"3 claims) {_format(assessment.p_holm)}, raw p {_format(assessment.p_maps)}, sign-flip p "
                f"{_format(assessment.p_signflip)}",
                f"- ratio of pooled means: {_format(assessment.pooled_ratio)} [95 % CI conditional on "
                f"these maps {_interval(assessment.within_low, assessment.within_high)}]",
            ]
        lines += [
            f"- p (Wilcoxon, paired): {_format(row['p_wilcoxon'])}; "
            f"p (Mann-Whitney): {_format(row['p_mannwhitney'])}",
            "- damages with a significant paired difference (modified against original): "
            f"{', '.join(significant_legs) or 'none'}",
            *damage_lines(assessment),
        ]
        if metric == "iterations":
            low, high = EQUIVALENCE_BAND
            if assessment.conditional:
                lines.append(f"- equivalence within {low}-{high}: not testable with one map per variant")
            else:
                lines.append(
                    f"- equivalence within {low}-{high} (two one-sided tests at 5 %): the 90 % map-level "
                    f"interval {_interval(assessment.eq_low, assessment.eq_high)} "
                    f"{'lies' if assessment.equivalent else 'does not lie'} inside it"
                )
        if metric == "lateral_variance":
            low, high = FOUR_TIMES_BAND
            lines.append(f"- the band of 'about four times': {low:g} to {high:g}")
            if assessment.conditional:
                lines.append(
                    f"- about four times (90 % interval inside {low:g}-{high:g}): not testable with one map "
                    "per variant; it is ruled out when the 95 % interval lies wholly outside the band"
                )
            else:
                inside = "lies" if four_times_shown(assessment.eq_low, assessment.eq_high) else "does not lie"
                lines.append(
                    f"- about four times (two one-sided tests at 5 %): the 90 % map-level interval "
                    f"{_interval(assessment.eq_low, assessment.eq_high)} {inside} inside {low:g}-{high:g}"
                )
        lines += [f"- rule: {claim['rule']}", ""]
        word = assessment.verdict.capitalize()
        if assessment.conditional:
            word += ", conditional on one map per variant"
        note = verdict_note(assessment)
        lines += [f"**{word}.**" + (f" ({note}.)" if note else ""), ""]
    return "\n".join(lines)
