"""The robustness study: the paper's three claims in every scenario, over map replicates.

Per scenario (a complete study, see :mod:`ite.study`) and claim
(:data:`ite.analysis.CLAIMS`), :func:`claims_table` reports the ratio
original / modified of the claim's metric over all damages with its
two-level bootstrap interval and the experiment-level paired test, both read
from the scenario's ``statistics.csv`` so the two files agree; the
replicate-level test (:func:`ite.analysis.replicate_test`, the map as the
unit); and whether the interval agrees with the claim
(:func:`ite.analysis.agrees`). :func:`replicates_table` gives the ratio of
each map replicate, :func:`maps_table` the quality of every distinct map,
and :func:`verdict_markdown` says per claim where it is reproduced and
where not.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ite.analysis import ALL, CLAIMS, FOUR_TIMES_BAND, agrees, paired, replicate_ratios, replicate_test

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
    summaries: Mapping[str, pd.DataFrame], statistics: Mapping[str, pd.DataFrame]
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The claims table (:data:`CLAIM_COLUMNS`) and the per-replicate ratios (:data:`REPLICATE_COLUMNS`).

    Parameters
    ----------
    summaries, statistics : mapping
        Scenario name -> its ``summary.csv`` and ``statistics.csv`` tables.
        Rows come in the order of ``summaries``, then of the claims.
    """
    claims, replicates = [], []
    for scenario, summary in summaries.items():
        overall = statistics[scenario]
        overall = overall[overall["damage"] == ALL].set_index("metric")
        for claim in CLAIMS:
            metric = claim["metric"]
            row = overall.loc[metric]
            pair = paired(summary, metric)
            original, modified = pair["original"].to_numpy(float), pair["modified"].to_numpy(float)
            per_map = replicate_ratios(original, modified, pair["map_seed"].to_numpy())
            for map_seed, (mean_original, mean_modified, ratio, n) in per_map.items():
                replicates.append(
                    {
                        "scenario": scenario,
                        "claim": claim["claim"],
                        "metric": metric,
                        "map_seed": map_seed,
                        "mean_original": mean_original,
                        "mean_modified": mean_modified,
                        "ratio": ratio,
                        "n_experiments": n,
                    }
                )
            claims.append(
                {
                    "scenario": scenario,
                    "claim": claim["claim"],
                    "metric": metric,
                    "mean_original": float(row["mean_original"]),
                    "mean_modified": float(row["mean_modified"]),
                    "ratio": float(row["ratio"]),
                    "ci_low": float(row["ratio_ci_low"]),
                    "ci_high": float(row["ratio_ci_high"]),
                    "p_experiments": float(row["p_wilcoxon"]),
                    "p_replicates": replicate_test(np.array([r[2] for r in per_map.values()])),
                    "n_maps": len(per_map),
                    "n_experiments": len(pair),
                    "agrees": agrees(metric, row["ratio_ci_low"], row["ratio_ci_high"]),
                }
            )
    return (
        pd.DataFrame(claims, columns=list(CLAIM_COLUMNS)),
        pd.DataFrame(replicates, columns=list(REPLICATE_COLUMNS)),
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


def _interval(row: pd.Series) -> str:
    return f"{row['ratio']:.3g} [{row['ci_low']:.3g}, {row['ci_high']:.3g}]"


def _p(value: float) -> str:
    return f"{value:.2g}" if np.isfinite(value) else "n/a"


def verdict_markdown(claims: pd.DataFrame, scale: str) -> str:
    """Per claim: the paper's words, the scenarios in which it is reproduced, and those in which not.

    Parameters
    ----------
    claims : pandas.DataFrame
        :func:`claims_table`'s first table.
    scale : str
        One sentence on the scale of the maps and experiments.
    """
    low, high = FOUR_TIMES_BAND
    lines = [
        "# Robustness of the verdict: the paper's claims in every scenario",
        "",
        f"Scale: {scale}",
        "",
        "Ratios are original / modified over all damages, with a two-level bootstrap 95 % interval "
        "(map seeds resampled, then experiments within each); a claim is reproduced in a scenario "
        "when that interval agrees with it. p (experiments) is the paired Wilcoxon test over all "
        "experiments, which treats experiments sharing a map as independent; p (maps) is a t-test "
        "of the per-map log ratios, whose unit is the map.",
        "",
    ]
    for claim in CLAIMS:
        rows = claims[claims["claim"] == claim["claim"]]
        held = rows[rows["agrees"].astype(bool)]
        missed = rows[~rows["agrees"].astype(bool)]
        lines += [
            f"## {claim['metric'].replace('_', ' ')}",
            "",
            f"> {claim['quote']}",
            "",
            f"Rule: {claim['rule']}.",
            "",
            f"Reproduced in {len(held)} of {len(rows)} scenarios.",
            "",
            "| scenario | ratio [95 % CI] | p (experiments) | p (maps) | maps | experiments | reproduced |",
            "| --- | --- | --- | --- | --- | --- | --- |",
        ]
        for _, row in rows.iterrows():
            lines.append(
                f"| {row['scenario']} | {_interval(row)} | {_p(row['p_experiments'])} | "
                f"{_p(row['p_replicates'])} | {row['n_maps']} | {row['n_experiments']} | "
                f"{'yes' if row['agrees'] else 'no'} |"
            )
        lines.append("")
        lines.append(f"- reproduced: {', '.join(held['scenario']) or 'in no scenario'}")
        lines.append(f"- not reproduced: {', '.join(missed['scenario']) or 'none'}")
        if claim["metric"] == "lateral_variance":
            lines.append(f"- (the band of 'four times' is {low:g} to {high:g})")
        lines.append("")
    return "\n".join(lines)
