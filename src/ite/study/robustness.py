"""The robustness study: the paper's three claims in every scenario, over map replicates.

Per scenario (a complete study, see :mod:`ite.study.design`) and claim
(:data:`ite.study.analysis.CLAIMS`), :func:`claims_table` reports the map-level
ratio original / modified of the claim's metric over all damages, its 95 %
interval and test (:mod:`ite.study.claims`, the map as the unit) by the primary
method with the paired and the Welch intervals beside it, the exact sign-flip
p, the primary p (Holm over the scenario's three claims) and the study-wide
Holm p beside it, the claim's verdict by its rule
(:func:`ite.study.analysis.claim_verdict`), equivalence for the iterations claim, the
ratio of pooled means with its interval conditional on the maps and the
experiment-level test (both read from the scenario's ``statistics.csv`` so
the two files agree), and what leaving one damage out does. It also gives
the ratio of each map replicate and of each damage; :func:`maps_table`
gives the quality of every distinct map, and :func:`verdict_markdown` says
per claim where it is reproduced and where not.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ite.settings import FitnessSettings
from ite.study import sources, sweep
from ite.study.analysis import (
    CLAIMS,
    EQUIVALENCE_BAND,
    FOUR_TIMES_BAND,
    NOT_REPRODUCED,
    OPPOSITE,
    REPRODUCED,
    VERDICTS,
    claim_verdict,
    four_times_shown,
    interval_reading,
)
from ite.study.claims import assess, carried_note
from ite.study.inference import holm, sign_flip_floor
from ite.study.map_sharing import shared_maps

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
    # Added with one rule per claim: the verdict, the primary p and both t intervals.
    "verdict",
    "p_holm_scenario",
    "ci_low_paired",
    "ci_high_paired",
    "p_paired",
    "ci_low_welch",
    "ci_high_welch",
    "p_welch",
    "p_signflip",
    # Added with claim 1 tested as "about four times": whether an effect against 1 is shown (the
    # primary p below alpha), and the verdict with the study-wide Holm p deciding that instead.
    "effect_shown",
    "verdict_study_wide",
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
    # The Pareto map an extracted map comes from; empty for a map MAP-Elites built for its fitness.
    "source",
)


def claims_table(
    summaries: Mapping[str, pd.DataFrame],
    statistics: Mapping[str, pd.DataFrame],
    method: str = "t-welch",
    alpha: float = 0.05,
    checks: Collection[str] = (),
) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The claims (:data:`CLAIM_COLUMNS`), per-replicate (:data:`REPLICATE_COLUMNS`) and per-damage tables.

    ``ratio``, ``ci_low``, ``ci_high`` and ``p_replicates`` are map-level
    (:func:`ite.study.claims.assess` with ``method``), and ``agrees`` judges that
    interval; ``pooled_ratio`` and the ``_within`` interval, conditional on
    the maps, come from each scenario's ``statistics.csv``; ``eq_low`` and
    ``eq_high`` are the 90 % map-level interval, and ``equivalent`` (the
    iterations claim only) whether it lies inside the equivalence band;
    ``p_holm_scenario``, the primary p that decides significance, adjusts
    ``p_replicates`` by Holm's method over the scenario's three claims;
    ``p_replicates_holm`` adjusts them over the whole table, scenarios x
    claims (secondary: it moves whenever a scenario is added), the scenarios
    of ``checks`` apart, which are adjusted over their own family; ``verdict``
    is the claim's rule applied (one of
    :data:`ite.study.analysis.VERDICTS`), and ``agrees`` means
    ``reproduced``; the ``_paired`` and ``_welch`` columns are both 95 %
    t intervals and their p, whichever is primary; ``p_signflip`` is the
    exact sign-flip p over the maps; ``loo_low``, ``loo_high`` and
    ``carried_by`` come from leaving one damage out; ``effect_shown`` says
    whether the primary p is below ``alpha`` (an effect against 1, which
    claim 1's verdict does not need); ``verdict_study_wide`` applies the
    same rule with ``p_replicates_holm`` deciding whether an effect is
    shown (the primary verdict is ``verdict``).

    Parameters
    ----------
    summaries, statistics : mapping
        Scenario name -> its ``summary.csv`` and ``statistics.csv`` tables.
        Rows come in the order of ``summaries``, then of the claims.
    method : str
        The primary map-level interval (:data:`ite.study.inference.MAP_INTERVALS`).
    alpha : float
        The level the primary p is compared with.
    checks : collection of str
        Scenarios that check a method rather than the paper's claims (those whose maps are extracted
        from Pareto maps): a family of their own for ``p_replicates_holm``, so that running the check
        moves no study-wide p of the dedicated maps.
    """
    rows, replicates, damages = [], [], []
    for scenario, summary in summaries.items():
        for assessment in assess(summary, statistics[scenario], method, alpha):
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
                    "agrees": assessment.agrees,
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
                    "verdict": assessment.verdict,
                    "p_holm_scenario": assessment.p_holm,
                    "ci_low_paired": assessment.t_paired.low,
                    "ci_high_paired": assessment.t_paired.high,
                    "p_paired": assessment.t_paired.p,
                    "ci_low_welch": assessment.t_welch.low,
                    "ci_high_welch": assessment.t_welch.high,
                    "p_welch": assessment.t_welch.p,
                    "p_signflip": assessment.p_signflip,
                }
            )
    table = pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))
    in_checks = table["scenario"].isin(list(checks)).to_numpy()
    for family in (~in_checks, in_checks):
        table.loc[family, "p_replicates_holm"] = holm(table.loc[family, "p_replicates"].to_numpy(float))
    table["effect_shown"] = [_significant(p, alpha) for p in table["p_holm_scenario"]]
    table["verdict_study_wide"] = [
        _study_wide_verdict(row, alpha) if row["n_maps"] >= 2 else row["verdict"]
        for _, row in table.iterrows()
    ]
    return (
        table,
        pd.DataFrame(replicates, columns=list(REPLICATE_COLUMNS)),
        pd.DataFrame(damages, columns=list(DAMAGE_COLUMNS)),
    )


def _tally(verdicts: pd.Series) -> str:
    """How many of ``verdicts`` are each of :data:`ite.study.analysis.VERDICTS`, in words."""
    return ", ".join(f"{(verdicts == verdict).sum()} {verdict}" for verdict in VERDICTS)


def _study_wide_verdict(row: pd.Series, alpha: float) -> str:
    """A map-level row's verdict by its rule, the study-wide Holm p deciding whether an effect is shown."""
    shown = _significant(row["p_replicates_holm"], alpha)
    return claim_verdict(
        row["metric"], row["ratio"], row["ci_low"], row["ci_high"], row["eq_low"], row["eq_high"], shown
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
                "source": attrs.get("source") or "",
            }
        )
    table = pd.DataFrame(rows, columns=list(MAP_COLUMNS))
    # In the order of eq 7's penalty weight, as Figure S3 and the sweep are (text would put 3.16 before m).
    weight = [
        FitnessSettings(float(row.w_distance), float(row.w_variance), row.length_unit).penalty_weight
        if row.variant == "modified"
        else 0.0
        for row in table.itertuples()
    ]
    table["_weight"] = weight
    order = ["variant", "_weight", "w_distance", "map_seed", "map"]
    return table.sort_values(order).drop(columns="_weight").reset_index(drop=True)


def _interval(row: pd.Series, low: str = "ci_low", high: str = "ci_high", ratio: str = "ratio") -> str:
    return f"{row[ratio]:.3g} [{row[low]:.3g}, {row[high]:.3g}]"


def _p(value: float) -> str:
    return f"{value:.2g}" if np.isfinite(value) else "n/a"


def effect_shown(row: pd.Series, alpha: float = 0.05) -> bool:
    """Whether a claims row shows an effect against 1: its primary p (Holm in the scenario) below alpha."""
    return _significant(row["p_holm_scenario"], alpha)


def _significant(p: float, alpha: float) -> bool:
    """Whether a p-value shows an effect at level ``alpha`` (a NaN shows none)."""
    return bool(np.isfinite(p) and p < alpha)


def headline(row: pd.Series, alpha: float = 0.05) -> str:
    """At most about ten words on a claims row: what its verdict rests on (the README's headline).

    Whether an effect against 1 is shown is read from the row's primary p
    (:func:`effect_shown`), never from its unadjusted interval.
    """
    verdict, metric = row["verdict"], row["metric"]
    if metric == "lateral_variance":
        low, high = FOUR_TIMES_BAND
        band = f"{low:g}-{high:g}"
        effect = "effect shown" if effect_shown(row, alpha) else "no effect shown"
        if verdict == REPRODUCED:
            return f"four-fold: 90 % interval {row['eq_low']:.2f}-{row['eq_high']:.2f} inside {band}"
        if verdict == OPPOSITE:
            return "higher with the modification"
        if row["ci_low"] > high:
            return f"lower by more than {high:g}-fold"
        if row["ci_high"] < low:
            return f"below {low:g}-fold, {effect}"
        return f"90 % interval not inside {band}, {effect}"
    if metric == "iterations":
        if verdict == REPRODUCED:
            # The 95 % interval beside these words may reach past the band; the equivalence test's
            # 90 % interval is what lies inside it, so the words name that one.
            return (
                f"equivalent: 90 % interval {row['eq_low']:.2f}-{row['eq_high']:.2f} "
                f"inside {EQUIVALENCE_BAND[0]}-{EQUIVALENCE_BAND[1]}"
            )
        if verdict == NOT_REPRODUCED:
            return "more trials with the modification" if row["ratio"] < 1 else "fewer trials with it"
        return "neither equivalence nor an effect shown"
    if verdict == REPRODUCED:
        return "the modification walks farther"
    if verdict == OPPOSITE:
        return "the original walks farther"
    if verdict == NOT_REPRODUCED:
        return "a gain above 25 % ruled out"
    return "neither a gain nor its absence shown"


def row_note(row: pd.Series, alpha: float = 0.05) -> str:
    """What a claims row's verdict rests on, in words: where the interval lies, the primary p beside the
    others, equivalence, a significant experiment-level test the map-level one overrules, the carriers."""
    notes = []
    shown = effect_shown(row, alpha) if np.isfinite(row["p_holm_scenario"]) else None
    if reading := interval_reading(row["metric"], row["ci_low"], row["ci_high"], shown):
        notes.append(reading)
    if row["metric"] == "lateral_variance" and np.isfinite(row["eq_low"]):
        low, high = FOUR_TIMES_BAND
        # The rule reads the 90 % interval against the band (two one-sided tests): say where it lies.
        inside = "lies" if four_times_shown(row["eq_low"], row["eq_high"]) else "does not lie"
        notes.append(
            f"the 90 % interval [{row['eq_low']:.3g}, {row['eq_high']:.3g}] {inside} inside {low:g}-{high:g}"
        )
    p_primary = row["p_holm_scenario"]
    if np.isfinite(p_primary):
        words = "an effect shown" if p_primary < alpha else "no effect shown"
        notes.append(
            f"{words} against 1 (p {_p(p_primary)}, Holm over the scenario's 3 claims; raw "
            f"{_p(row['p_replicates'])}, study-wide Holm {_p(row['p_replicates_holm'])}, sign-flip "
            f"{_p(row['p_signflip'])})"
        )
    if row["metric"] == "iterations":
        inside = "lies" if bool(row["equivalent"]) else "does not lie"
        notes.append(
            f"the 90 % interval [{row['eq_low']:.3g}, {row['eq_high']:.3g}] {inside} inside "
            f"{EQUIVALENCE_BAND[0]}-{EQUIVALENCE_BAND[1]}"
        )
    if row["metric"] == "max_forward" and np.isfinite(row["eq_low"]):
        notes.append(f"the 90 % interval's lower end is {row['eq_low']:.3g}")
    if isinstance(row["carried_by"], str) and row["carried_by"]:
        notes.append(carried_note(row["metric"], row["carried_by"].split(";")))
    return "; ".join(notes)


def verdict_markdown(
    claims: pd.DataFrame,
    scale: str,
    alpha: float = 0.05,
    maps: pd.DataFrame | None = None,
    placebos: Sequence[str] = (),
    points: pd.DataFrame | None = None,
    checks: Collection[str] = (),
) -> str:
    """Per claim: the paper's words, its rule, and each scenario's verdict with what it rests on.

    With ``points`` (the sweep's, :func:`ite.study.sweep.points_frame`) each point of the sweep is
    named as every page names it (:func:`ite.study.sweep.point_name`); the other scenarios keep their
    config name, which claims.csv's ``scenario`` column holds for every row.

    Where the study-wide Holm p would give another verdict than the primary
    one (Holm within the scenario), a sentence says so; with ``maps``, a
    section says which scenarios share which maps.

    Parameters
    ----------
    claims : pandas.DataFrame
        :func:`claims_table`'s first table.
    scale : str
        One sentence on the scale of the maps and experiments.
    alpha : float
        Level of the tests.
    maps : pandas.DataFrame, optional
        :func:`maps_table`'s table.
    placebos : sequence of str
        The scenarios that compare the original fitness with itself
        (:func:`ite.study.design.placebo_seeds`): said so, with what their
        verdicts should read.
    points : pandas.DataFrame, optional
        The sweep's points, for their names.
    checks : collection of str
        The scenarios whose maps are extracted from Pareto maps (:func:`claims_table`): counted apart
        from the scenarios of dedicated maps, and their study-wide Holm p said to be their own family's.
    """
    names = sweep.scenario_names(points)
    in_checks = claims["scenario"].isin(list(checks))
    n_checks = int(in_checks.sum())
    family = f"over all {len(claims) - n_checks} scenario x claim tests"
    if n_checks:
        family += (
            " of dedicated maps; the "
            f"{n_checks} tests of the scenarios whose maps are extracted from Pareto maps, a check of that "
            "method, make a family of their own"
        )

    def name(scenario: str) -> str:
        return names.get(scenario, scenario)

    method = claims["ci_method"].iloc[0] if len(claims) else "t-welch"
    other = "paired t" if method != "t-paired" else "Welch t"
    history = (
        "; the primary interval was the paired t until a simulation of this design from its real "
        "experiments chose Welch, docs/statistics.md"
        if method == "t-welch"
        else ""
    )
    n_maps = int(claims["n_maps"].min()) if len(claims) else 0
    lines = [
        "# Robustness of the verdict: the paper's claims in every scenario",
        "",
        f"Scale: {scale}",
        "",
        "The map is the unit of replication. Ratios are original / modified over all damages: the "
        "geometric mean of the per-map ratios with its map-level 95 % interval, a "
        f"{method} interval on the per-map log means (the primary interval; the {other} interval "
        f"is in claims.csv beside it{history}). **Primary p**: the t-test that interval inverts, adjusted by "
        "Holm over the scenario's three claims, so that adding a scenario changes no other "
        f"scenario's p; an effect is shown when it is below {alpha:g}. The raw p, the study-wide "
        f"Holm p ({family}) and the exact sign-flip p are "
        "reported beside it, never instead of it. With "
        f"{n_maps} maps the sign-flip test cannot give p below {sign_flip_floor(n_maps):.3g}: a "
        "smaller p rests on the t-test's normality of the per-map log ratios. Every map of both "
        "variants meets the same reality-gap robots (one per adaptation seed), so every interval is "
        "conditional on those robots: noise common to all maps is not in it. The ratio of pooled "
        'means (the paper\'s "mean for all cases") has an interval conditional on these maps. '
        "p (experiments) is the paired Wilcoxon test over all experiments, which treats experiments "
        "sharing a map as independent. 'Leave one out' is the range of the ratio with one damage left "
        "out.",
        "",
        f"Verdicts: {', '.join(VERDICTS)}, each by its claim's rule, stated below.",
        "",
    ]
    if placebos:
        lines += [
            f"**Placebo:** {', '.join(placebos)} compare{'s' if len(placebos) == 1 else ''} the original "
            "fitness with itself (its second arm, named modified, adapts with original maps of other map "
            "seeds): no true difference exists. There the rules should read claim 1 not reproduced "
            "(four-fold ruled out), claim 2 reproduced (equivalence) or inconclusive, and claim 3 not "
            "reproduced; "
            "any other verdict, or an effect shown, is a false one.",
            "",
        ]
    for claim in CLAIMS:
        rows = claims[claims["claim"] == claim["claim"]]
        equivalence = claim["metric"] == "iterations"
        header = (
            "| scenario | ratio [95 % CI] | p (primary) | p (raw) | p (study-wide Holm) | p (sign-flip) | "
            "pooled ratio [conditional CI] | p (experiments) | leave one out | maps | verdict |"
        )
        rule = "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        if equivalence:
            header = header.replace("| verdict |", "| 90 % CI | equivalent | verdict |")
            rule += " --- | --- |"
        checked = rows["scenario"].isin(list(checks))
        counts = _tally(rows.loc[~checked, "verdict"])
        if checked.any():
            counts += (
                f"; of the {int(checked.sum())} scenarios of maps extracted from Pareto maps, "
                f"{_tally(rows.loc[checked, 'verdict'])}"
            )
        lines += [
            f"## {claim['metric'].replace('_', ' ')}",
            "",
            f"> {claim['quote']}",
            "",
            f"Rule: {claim['rule']}.",
            "",
            f"Of {int((~checked).sum())} scenarios{' of dedicated maps' if checked.any() else ''}: {counts}.",
            "",
            header,
            rule,
        ]
        for _, row in rows.iterrows():
            note = row_note(row, alpha)
            cells = [
                name(row["scenario"]),
                _interval(row),
                _p(row["p_holm_scenario"]),
                _p(row["p_replicates"]),
                _p(row["p_replicates_holm"]),
                _p(row["p_signflip"]),
                _interval(row, "ci_low_within", "ci_high_within", "pooled_ratio"),
                _p(row["p_experiments"]),
                f"{row['loo_low']:.3g}-{row['loo_high']:.3g}",
                str(row["n_maps"]),
            ]
            if equivalence:
                cells += [
                    f"[{row['eq_low']:.3g}, {row['eq_high']:.3g}]",
                    "yes" if row["equivalent"] else "no",
                ]
            lines.append("| " + " | ".join([*cells, f"**{row['verdict']}** ({note})"]) + " |")
        lines.append("")
        for verdict in VERDICTS:
            chosen = rows[rows["verdict"] == verdict]["scenario"]
            if len(chosen):
                lines.append(f"- {verdict}: {'; '.join(map(name, chosen))}")
        lines.append("")
        differ = rows[rows["verdict_study_wide"] != rows["verdict"]]
        for _, row in differ.iterrows():
            lines.append(
                f"With the study-wide Holm p ({_p(row['p_replicates_holm'])}) deciding instead of the "
                f"primary one ({_p(row['p_holm_scenario'])}), {name(row['scenario'])} would be "
                f"**{row['verdict_study_wide']}** instead of {row['verdict']}."
            )
        if len(differ):
            lines.append("")
    if maps is not None and (shared := shared_maps(maps, names)):
        lines += ["## Maps shared between scenarios", "", *shared, ""]
    return "\n".join(lines)


#: The tables :func:`study_tables` gives, by the robustness rule's output names.
STUDY_TABLES: tuple[str, ...] = (
    "claims",
    "replicates",
    "damages",
    "sweep",
    "lambda_star",
    "zero_dose",
    "sources",
    "pareto_sweep",
)


def study_tables(
    summaries: Mapping[str, pd.DataFrame],
    statistics: Mapping[str, pd.DataFrame],
    points: pd.DataFrame,
    options: Mapping[str, object],
    source_pairs: Mapping[str, str] | None = None,
    pareto_points: pd.DataFrame | None = None,
    curve_maps: str = "dedicated",
    checks: Collection[str] = (),
) -> dict[str, pd.DataFrame]:
    """The robustness job's tables from the scenarios' summaries and statistics (:data:`STUDY_TABLES`).

    :func:`claims_table` by the primary interval and level of ``options``;
    :func:`ite.study.sweep.sweep_table` on ``points``; and
    :func:`ite.study.sweep.lambda_star` (as a one-row table) by the primary
    interval's pairing: ``t-paired`` where the primary interval is paired,
    else the unpaired, Welch one (``t-unpaired``'s pooled variance has no
    counterpart across two points' modified maps and their shared
    original ones); :func:`ite.study.sweep.zero_dose_table` at the
    primary level; and :func:`ite.study.sources.source_table` for
    ``source_pairs`` (:func:`ite.study.sources.source_pairs`).

    Parameters
    ----------
    summaries, statistics : mapping
        Scenario name -> its ``summary.csv`` and ``statistics.csv`` tables, in the study's order.
    points : pandas.DataFrame
        The sweep's points (:func:`ite.study.sweep.points_frame`).
    options : mapping
        The config's ``statistics`` section: ``map_interval`` and ``alpha``.
    source_pairs : mapping, optional
        Scenario whose maps are extracted from Pareto maps -> its dedicated twin.
    pareto_points : pandas.DataFrame, optional
        The second curve's points, whose maps are extracted from Pareto maps
        (:func:`ite.study.sweep.penalty_points` with ``source="pareto"``):
        their claims (``pareto_sweep``) and, below the study's own, their
        ``lambda*`` (a second row of ``lambda_star``), paired by map seed.
    curve_maps : str
        The ``maps.source`` of the study's own curve, as its row of ``lambda_star`` names it.
    checks : collection of str
        The scenarios whose maps are extracted from Pareto maps where the study's own are dedicated: a
        study-wide Holm family of their own (:func:`claims_table`).
    """
    method, alpha = str(options["map_interval"]), float(options["alpha"])
    claims, replicates, damages = claims_table(summaries, statistics, method, alpha, checks)
    pairing = "t-paired" if method == "t-paired" else "t-welch"
    own = sweep.lambda_star(replicates, points, method=pairing)
    stars = [sweep.lambda_star_frame(own, maps=curve_maps)]
    pareto = points.iloc[0:0] if pareto_points is None else pareto_points
    if len(pareto):
        # Every lambda of a seed is extracted from that seed's one Pareto map, so two points' modified
        # maps of a seed are not independent: paired by map seed, whatever the primary interval.
        star = sweep.lambda_star(replicates, pareto, method="t-paired")
        stars.append(sweep.lambda_star_frame(star, maps="pareto"))
    return {
        "claims": claims,
        "replicates": replicates,
        "damages": damages,
        "sweep": sweep.sweep_table(claims, points),
        "lambda_star": pd.concat(stars, ignore_index=True),
        "zero_dose": sweep.zero_dose_table(replicates, points, level=1 - alpha),
        "sources": sources.source_table(replicates, source_pairs or {}, level=1 - alpha),
        "pareto_sweep": sweep.sweep_table(claims, pareto),
    }
