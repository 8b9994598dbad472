"""The robustness study: the paper's three claims in every scenario, over map replicates.

Per scenario (a complete study, see :mod:`ite.study.design`) and claim
(:data:`ite.study.analysis.CLAIMS`), :func:`claims_table` reports the map-level
ratio original / modified of the claim's metric over all damages, its 95 %
interval and test (:mod:`ite.study.claims`, the map as the unit), whether that
interval agrees with the claim (:func:`ite.study.analysis.agrees`), Holm-adjusted
p-values over the study's tests, equivalence for the iterations claim, the
ratio of pooled means with its interval conditional on the maps and the
experiment-level test (both read from the scenario's ``statistics.csv`` so
the two files agree), and what leaving one damage out does. It also gives
the ratio of each map replicate and of each damage; :func:`maps_table`
gives the quality of every distinct map, and :func:`verdict_markdown` says
per claim where it is reproduced and where not.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ite.study.analysis import (
    CLAIMS,
    EQUIVALENCE_BAND,
    FOUR_TIMES_BAND,
    agrees,
    four_times_reading,
    trials_effect_reading,
)
from ite.study.claims import assess, carried_note
from ite.study.inference import holm

CLAIM_COLUMNS: tuple[str, ...] = (
    "scenario",
    "claim",
    "metric",
    "mean_original",
    "mean_modified",
    "ratio",
    "ci_low",
    "ci_high",
    "p_experiments",
    "p_replicates",
    "n_maps",
    "n_experiments",
    "agrees",
    # Added with the map-level intervals; the columns above keep their names.
    "ci_method",
    "pooled_ratio",
    "ci_low_within",
    "ci_high_within",
    "agrees_within",
    "p_replicates_holm",
    "eq_low",
    "eq_high",
    "equivalent",
    "loo_low",
    "loo_high",
    "carried_by",
)
REPLICATE_COLUMNS: tuple[str, ...] = (
    "scenario",
    "claim",
    "metric",
    "map_seed",
    "mean_original",
    "mean_modified",
    "ratio",
    "n_experiments",
)
DAMAGE_COLUMNS: tuple[str, ...] = ("scenario", "claim", "metric", "damage", "ratio", "ratio_without")
MAP_COLUMNS: tuple[str, ...] = (
    "map",
    "variant",
    "map_seed",
    "length_unit",
    "w_distance",
    "w_variance",
    "evaluations",
    "elites",
    "coverage",
    "qd_score",
    "best_fitness",
    "best_max_forward",
    "scenarios",
)


def claims_table(
    summaries: Mapping[str, pd.DataFrame], statistics: Mapping[str, pd.DataFrame], method: str = "t-paired"
) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The claims (:data:`CLAIM_COLUMNS`), per-replicate (:data:`REPLICATE_COLUMNS`) and per-damage tables.

    ``ratio``, ``ci_low``, ``ci_high`` and ``p_replicates`` are map-level
    (:func:`ite.study.claims.assess` with ``method``), and ``agrees`` judges that
    interval; ``pooled_ratio`` and the ``_within`` interval, conditional on
    the maps, come from each scenario's ``statistics.csv``; ``eq_low`` and
    ``eq_high`` are the 90 % map-level interval, and ``equivalent`` (the
    iterations claim only) whether it lies inside the equivalence band;
    ``p_replicates_holm`` adjusts the ``p_replicates`` of the whole table,
    scenarios x claims, by Holm's method; ``loo_low``, ``loo_high`` and
    ``carried_by`` come from leaving one damage out.

    Parameters
    ----------
    summaries, statistics : mapping
        Scenario name -> its ``summary.csv`` and ``statistics.csv`` tables.
        Rows come in the order of ``summaries``, then of the claims.
    method : str
        The map-level interval (:data:`ite.study.inference.MAP_INTERVALS`).
    """
    rows, replicates, damages = [], [], []
    for scenario, summary in summaries.items():
        for assessment in assess(summary, statistics[scenario], method):
            for map_seed, (mean_original, mean_modified, n) in assessment.per_map.items():
                ratio = mean_original / mean_modified if mean_modified != 0 else math.nan
                replicates.append(
                    {
                        "scenario": scenario,
                        "claim": assessment.claim,
                        "metric": assessment.metric,
                        "map_seed": map_seed,
                        "mean_original": mean_original,
                        "mean_modified": mean_modified,
                        "ratio": ratio,
                        "n_experiments": n,
                    }
                )
            for damage, ratio in assessment.per_damage.items():
                damages.append(
                    {
                        "scenario": scenario,
                        "claim": assessment.claim,
                        "metric": assessment.metric,
                        "damage": damage,
                        "ratio": ratio,
                        "ratio_without": assessment.leave_one_out.get(damage, np.nan),
                    }
                )
            low, high = assessment.loo_range
            rows.append(
                {
                    "scenario": scenario,
                    "claim": assessment.claim,
                    "metric": assessment.metric,
                    "mean_original": assessment.mean_original,
                    "mean_modified": assessment.mean_modified,
                    "ratio": assessment.ratio,
                    "ci_low": assessment.ci_low,
                    "ci_high": assessment.ci_high,
                    "p_experiments": assessment.p_experiments,
                    "p_replicates": assessment.p_maps,
                    "n_maps": assessment.n_maps,
                    "n_experiments": assessment.n_experiments,
                    "agrees": agrees(assessment.metric, assessment.ci_low, assessment.ci_high),
                    "ci_method": method,
                    "pooled_ratio": assessment.pooled_ratio,
                    "ci_low_within": assessment.within_low,
                    "ci_high_within": assessment.within_high,
                    "agrees_within": assessment.agrees_within,
                    "p_replicates_holm": np.nan,
                    "eq_low": assessment.eq_low,
                    "eq_high": assessment.eq_high,
                    "equivalent": assessment.equivalent if assessment.metric == "iterations" else None,
                    "loo_low": low,
                    "loo_high": high,
                    "carried_by": ";".join(assessment.carried_by),
                }
            )
    table = pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))
    table["p_replicates_holm"] = holm(table["p_replicates"].to_numpy(float))
    return (
        table,
        pd.DataFrame(replicates, columns=list(REPLICATE_COLUMNS)),
        pd.DataFrame(damages, columns=list(DAMAGE_COLUMNS)),
    )


@dataclass(frozen=True)
class MapRecord:
    """A distinct map of the study: its name, the studies using it, and its table."""

    name: str
    scenarios: Sequence[str]
    frame: pd.DataFrame


def maps_table(records: Sequence[MapRecord]) -> pd.DataFrame:
    """One row per distinct map (:data:`MAP_COLUMNS`): what built it and how good it is.

    ``best_max_forward`` is the largest ``max_forward`` of its elites, in
    metres whatever the fitness's unit, so that maps of different units
    compare; ``best_fitness`` and ``qd_score`` are in the map's own fitness
    and unit.
    """
    rows = []
    for record in records:
        attrs = record.frame.attrs
        weights = attrs.get("fitness_weights", {})
        rows.append(
            {
                "map": record.name,
                "variant": attrs["fitness"],
                "map_seed": attrs["seed"],
                "length_unit": attrs["length_unit"],
                "w_distance": weights.get("w_distance"),
                "w_variance": weights.get("w_variance"),
                "evaluations": attrs["evaluations"],
                "elites": attrs["elites"],
                "coverage": attrs["coverage"],
                "qd_score": attrs["qd_score"],
                "best_fitness": attrs["best_fitness"],
                "best_max_forward": float(record.frame["max_forward"].max()) if len(record.frame) else np.nan,
                "scenarios": ";".join(record.scenarios),
            }
        )
    table = pd.DataFrame(rows, columns=list(MAP_COLUMNS))
    order = ["variant", "length_unit", "w_distance", "map_seed", "map"]
    return table.sort_values(order).reset_index(drop=True)


def _interval(row: pd.Series, low: str = "ci_low", high: str = "ci_high", ratio: str = "ratio") -> str:
    return f"{row[ratio]:.3g} [{row[low]:.3g}, {row[high]:.3g}]"


def _p(value: float) -> str:
    return f"{value:.2g}" if np.isfinite(value) else "n/a"


def row_note(row: pd.Series, alpha: float = 0.05) -> str:
    """What a scenario's "yes" or "no" needs beside it: where the interval lies, which tests survive Holm,
    why a "yes" stands beside a test that disagrees, and the damages that carry it."""
    notes = []
    band = f"{EQUIVALENCE_BAND[0]}-{EQUIVALENCE_BAND[1]}"
    if row["metric"] == "lateral_variance" and (reading := four_times_reading(row["ci_low"], row["ci_high"])):
        notes.append(reading)
    if row["metric"] == "iterations":
        if row["agrees"]:
            if bool(row["equivalent"]):
                notes.append(f"no effect detected, and equivalent: the 90 % interval lies inside {band}")
            else:
                notes.append(
                    "no effect detected, which a wide interval also gives; the 90 % interval is not inside "
                    f"{band}"
                )
            if np.isfinite(row["p_experiments"]) and row["p_experiments"] < alpha:
                notes.append(
                    f"the experiment-level Wilcoxon test is significant (p {_p(row['p_experiments'])}): it "
                    "treats the experiments that share a map as independent, the map-level interval does not"
                )
        elif reading := trials_effect_reading(row["ci_low"], row["ci_high"]):
            notes.append(reading)
    elif row["metric"] == "max_forward" and row["ci_low"] > 1.0:
        notes.append("the original fitness walks farther")
    # An interval that misses 1 is a test significant alone; say whether it survives the family.
    p_raw, p_holm = row["p_replicates"], row["p_replicates_holm"]
    if np.isfinite(p_raw) and np.isfinite(p_holm) and p_raw < alpha <= p_holm:
        notes.append(
            f"significant alone (p {_p(p_raw)}) but not after Holm's adjustment over "
            f"the study's tests (p {_p(p_holm)})"
        )
    elif np.isfinite(p_holm) and p_holm < alpha:
        notes.append(f"significant after Holm's adjustment over the study's tests (p {_p(p_holm)})")
    significant_experiments = np.isfinite(row["p_experiments"]) and row["p_experiments"] < alpha
    if row["metric"] != "iterations" and row["agrees"] and not significant_experiments:
        notes.append(
            f"the experiment-level Wilcoxon test is not significant (p {_p(row['p_experiments'])}): "
            "it tests paired differences' ranks, the interval a ratio of means"
        )
    if isinstance(row["carried_by"], str) and row["carried_by"]:
        notes.append(carried_note(row["metric"], row["carried_by"].split(";")))
    return "; ".join(notes)


def verdict_markdown(claims: pd.DataFrame, scale: str, alpha: float = 0.05) -> str:
    """Per claim: the paper's words, the scenarios in which it is reproduced, and those in which not.

    Parameters
    ----------
    claims : pandas.DataFrame
        :func:`claims_table`'s first table.
    scale : str
        One sentence on the scale of the maps and experiments.
    alpha : float
        Level of the tests, raw and Holm-adjusted.
    """
    low, high = FOUR_TIMES_BAND
    method = claims["ci_method"].iloc[0] if len(claims) else "t-paired"
    lines = [
        "# Robustness of the verdict: the paper's claims in every scenario",
        "",
        f"Scale: {scale}",
        "",
        "The map is the unit of replication. Ratios are original / modified over all damages: the "
        "geometric mean of the per-map ratios with its map-level 95 % interval, a "
        f"{method} interval on the per-map log ratios; a claim is reproduced in a scenario when "
        "that interval agrees with it. p (maps) is the t-test the interval inverts, and p (Holm) "
        f"the same adjusted over all {len(claims)} scenario x claim tests of this study. The ratio "
        'of pooled means (the paper\'s "mean for all cases") has an interval conditional on these '
        "maps (experiments resampled within each map seed and damage), which ignores the spread "
        "between maps. p (experiments) is the paired Wilcoxon test over all experiments, which "
        "treats experiments sharing a map as independent. 'Leave one out' is the range of the "
        "ratio with one damage left out.",
        "",
    ]
    for claim in CLAIMS:
        rows = claims[claims["claim"] == claim["claim"]]
        held = rows[rows["agrees"].astype(bool)]
        missed = rows[~rows["agrees"].astype(bool)]
        equivalence = claim["metric"] == "iterations"
        header = (
            "| scenario | ratio [95 % CI] | p (maps) | p (Holm) | pooled ratio [conditional CI] | "
            "p (experiments) | leave one out | maps | experiments | reproduced |"
        )
        rule = "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        if equivalence:
            header = header.replace("| reproduced |", "| 90 % CI | equivalent | reproduced |")
            rule += " --- | --- |"
        lines += [
            f"## {claim['metric'].replace('_', ' ')}",
            "",
            f"> {claim['quote']}",
            "",
            f"Rule: {claim['rule']}.",
            "",
            f"Reproduced in {len(held)} of {len(rows)} scenarios.",
            "",
            header,
            rule,
        ]
        for _, row in rows.iterrows():
            note = row_note(row, alpha)
            reproduced = ("yes" if row["agrees"] else "no") + (f" ({note})" if note else "")
            cells = [
                row["scenario"],
                _interval(row),
                _p(row["p_replicates"]),
                _p(row["p_replicates_holm"]),
                _interval(row, "ci_low_within", "ci_high_within", "pooled_ratio"),
                _p(row["p_experiments"]),
                f"{row['loo_low']:.3g}-{row['loo_high']:.3g}",
                str(row["n_maps"]),
                str(row["n_experiments"]),
            ]
            if equivalence:
                cells += [
                    f"[{row['eq_low']:.3g}, {row['eq_high']:.3g}]",
                    "yes" if row["equivalent"] else "no",
                ]
            lines.append("| " + " | ".join([*cells, reproduced]) + " |")
        lines.append("")
        lines.append(f"- reproduced: {', '.join(held['scenario']) or 'in no scenario'}")
        lines.append(f"- not reproduced: {', '.join(missed['scenario']) or 'none'}")
        if claim["metric"] == "lateral_variance":
            lines.append(f"- (the band of 'four times' is {low:g} to {high:g})")
        if equivalence:
            both = rows[rows["agrees"].astype(bool) & rows["equivalent"].astype(bool)]
            lines.append(
                f"- no effect detected and equivalent within {EQUIVALENCE_BAND[0]}-{EQUIVALENCE_BAND[1]}: "
                f"{', '.join(both['scenario']) or 'in no scenario'}"
            )
        lines.append("")
    return "\n".join(lines)
