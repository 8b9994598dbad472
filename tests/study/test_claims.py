"""The claims judged with the map as the unit: assessments, the robustness tables and the verdict pages."""

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from ite.study import analysis, claims, robustness, verdict

# Map seed 0: the original variant's lateral variance is 0.04 on leg-1 and
# 0.01 on leg-2; map seed 1: 0.02 and 0.01; the modified variant's is 0.01
# everywhere. Per-map ratios 2.5 and 1.5; leg-1 carries the claim.
LATERAL = {(0, "leg-1"): 0.04, (0, "leg-2"): 0.01, (1, "leg-1"): 0.02, (1, "leg-2"): 0.01}
ITERATIONS = {0: (10, 8), 1: (8, 10)}  # original, modified per map seed: ratios 1.25 and 0.8
FORWARD = {0: (0.5, 0.6), 1: (0.5, 0.55)}


def summary_of(lateral=LATERAL, iterations=ITERATIONS, forward=FORWARD, seeds=3):
    rows = []
    for (map_seed, damage), original_lateral in lateral.items():
        for seed in range(seeds):
            for variant in ("original", "modified"):
                index = 0 if variant == "original" else 1
                rows.append(
                    {
                        "variant": variant,
                        "map_seed": map_seed,
                        "damage": damage,
                        "seed": seed,
                        "iterations": iterations[map_seed][index],
                        "stopped_by": "ratio",
                        "best_performance": 0.1,
                        "forward_distance": forward[map_seed][index],
                        "max_forward": forward[map_seed][index],
                        "lateral_variance": original_lateral if variant == "original" else 0.01,
                        "valid": True,
                    }
                )
    return analysis.summary_frame(rows)


def t_interval(logs, level=0.95):
    logs = np.asarray(logs)
    half = stats.t.ppf(0.5 + level / 2, len(logs) - 1) * np.std(logs, ddof=1) / math.sqrt(len(logs))
    return math.exp(logs.mean()), math.exp(logs.mean() - half), math.exp(logs.mean() + half)


@pytest.fixture
def assessed():
    summary = summary_of()
    table = analysis.statistics_table(summary, resamples=300)
    return summary, table, {a.metric: a for a in claims.assess(summary, table)}


def test_the_lateral_variance_claim_by_hand(assessed):
    _, _, by_metric = assessed
    lateral = by_metric["lateral_variance"]
    ratio, low, high = t_interval([math.log(2.5), math.log(1.5)])
    assert lateral.ratio == pytest.approx(ratio) and ratio == pytest.approx(math.sqrt(2.5 * 1.5))
    assert (lateral.ci_low, lateral.ci_high) == (pytest.approx(low), pytest.approx(high))
    assert lateral.pooled_ratio == pytest.approx(2.0)  # (0.025 + 0.015) / 2 / 0.01
    assert lateral.p_maps == pytest.approx(stats.ttest_1samp([math.log(2.5), math.log(1.5)], 0).pvalue)
    assert (lateral.n_maps, lateral.n_experiments) == (2, 12)
    assert lateral.per_damage == {"leg-1": pytest.approx(math.sqrt(8.0)), "leg-2": pytest.approx(1.0)}
    assert lateral.leave_one_out == {"leg-1": pytest.approx(1.0), "leg-2": pytest.approx(math.sqrt(8.0))}
    assert lateral.carried_by == ["leg-1"] and not lateral.conditional


def test_equivalence_of_iterations_by_hand(assessed):
    _, _, by_metric = assessed
    iterations = by_metric["iterations"]
    logs = [math.log(1.25), math.log(0.8)]
    _, low, high = t_interval(logs, 0.90)
    assert iterations.ratio == pytest.approx(1.0)
    assert (iterations.eq_low, iterations.eq_high) == (pytest.approx(low), pytest.approx(high))
    # Contains 1 (no effect detected) but far wider than 0.8-1.25: not equivalent.
    assert iterations.agrees and not iterations.equivalent
    note = claims.conflict_note(iterations, 0.05)
    assert "not evidence of no effect" in note and "is not inside 0.8-1.25" in note


def test_one_map_is_judged_conditionally(assessed):
    summary, _, _ = assessed
    one = summary[summary.map_seed == 0]
    table = analysis.statistics_table(one, resamples=300)
    lateral = claims.assess(one, table)[0]
    assert lateral.conditional and math.isnan(lateral.ci_low) and lateral.n_maps == 1
    row = table[(table.damage == "all") & (table.metric == "lateral_variance")].iloc[0]
    assert lateral.agrees == analysis.agrees("lateral_variance", row.ratio_ci_low, row.ratio_ci_high)
    assert lateral.ratio == pytest.approx(2.5) == lateral.pooled_ratio


def test_points_the_claims_way():
    assert claims.points_the_claims_way("lateral_variance", 1.2)
    assert not claims.points_the_claims_way("lateral_variance", 0.97)
    assert claims.points_the_claims_way("max_forward", 0.9) and not claims.points_the_claims_way(
        "max_forward", 1.0
    )
    assert claims.points_the_claims_way("iterations", 1.2) and not claims.points_the_claims_way(
        "iterations", 1.3
    )
    assert not claims.points_the_claims_way("iterations", math.nan)


def test_the_claims_table_by_hand():
    summaries = {"a": summary_of(), "b": summary_of(lateral={k: 0.04 for k in LATERAL})}
    statistics = {name: analysis.statistics_table(s, resamples=300) for name, s in summaries.items()}
    table, replicates, damages = robustness.claims_table(summaries, statistics)
    assert list(table.columns) == list(robustness.CLAIM_COLUMNS)
    assert list(damages.columns) == list(robustness.DAMAGE_COLUMNS) and len(damages) == 2 * 3 * 2
    a = table[(table.scenario == "a") & (table.metric == "lateral_variance")].iloc[0]
    ratio, low, high = t_interval([math.log(2.5), math.log(1.5)])
    assert (a.ratio, a.ci_low, a.ci_high) == (pytest.approx(ratio), pytest.approx(low), pytest.approx(high))
    assert a.pooled_ratio == pytest.approx(2.0) and a.carried_by == "leg-1" and a.ci_method == "t-paired"
    # Scenario b: the modified variant's lateral variance is a quarter everywhere, in both maps.
    b = table[(table.scenario == "b") & (table.metric == "lateral_variance")].iloc[0]
    assert (
        b.ratio == pytest.approx(4.0) and b.ci_low == pytest.approx(4.0) and b.ci_high == pytest.approx(4.0)
    )
    assert math.isnan(b.p_replicates) and bool(b.agrees) and b.carried_by == ""
    # Holm over the six tests: the finite p-values, sorted, times 4, 3, ... (max-accumulated).
    finite = table.p_replicates.dropna().sort_values()
    expected = np.maximum.accumulate(
        np.minimum(1, (len(finite) - np.arange(len(finite))) * finite.to_numpy())
    )
    assert table.loc[finite.index, "p_replicates_holm"].to_numpy() == pytest.approx(expected)
    per_map = replicates[(replicates.scenario == "a") & (replicates.metric == "lateral_variance")]
    assert per_map.ratio.tolist() == pytest.approx([2.5, 1.5]) and per_map.n_experiments.tolist() == [6, 6]
    iterations = table[table.metric == "iterations"]
    assert iterations.equivalent.tolist() == [False, False]
    assert table[table.metric != "iterations"].equivalent.isna().all()


def test_the_robustness_verdict_explains_a_yes_beside_a_weak_test():
    summaries = {"a": summary_of()}
    statistics = {"a": analysis.statistics_table(summaries["a"], resamples=300)}
    table, _, _ = robustness.claims_table(summaries, statistics)
    text = robustness.verdict_markdown(table, "a test scale.")
    iterations_row = next(
        line for line in text.splitlines() if line.startswith("| a |") and "not inside" in line
    )
    assert "yes (no effect detected" in iterations_row
    assert "no effect detected and equivalent within 0.8-1.25: in no scenario" in text
    assert "p (Holm)" in text and "leave one out" in text


def test_the_study_verdict_is_map_level_with_several_maps(assessed):
    summary, table, _ = assessed
    text = verdict.verdict_markdown(table, summary, claims.assess(summary, table), map_evaluations=600)
    assert "map-level interval" in text and "Conditional on one map" not in text
    assert "**carried by leg-1: without it the estimate points the other way**" in text
    assert "ratio per damage: leg-1 2.83, leg-2 1" in text
    assert "equivalence within 0.8-1.25 (two one-sided tests at 5 %)" in text


def test_a_single_map_verdict_explains_a_non_significant_test():
    # One map, one damage: the original's lateral variance is 5x in four seeds of
    # ten and equal in the rest. The ratio of means is 2.6, with an interval
    # reaching the band, while the signed-rank test sees four differences
    # (p = 2 / 2^4 = 0.125).
    rows = []
    for seed in range(10):
        for variant in ("original", "modified"):
            lateral = 0.05 if variant == "original" and seed < 4 else 0.01
            forward = 0.5 if variant == "original" else 0.6
            rows.append(
                {
                    "variant": variant, "map_seed": 0, "damage": "leg-1", "seed": seed,
                    "iterations": 5 + seed, "stopped_by": "ratio", "best_performance": 0.1,
                    "forward_distance": forward, "max_forward": forward,
                    "lateral_variance": lateral, "valid": True,
                }
            )  # fmt: skip
    summary = analysis.summary_frame(rows)
    table = analysis.statistics_table(summary, resamples=2000)
    lateral = claims.assess(summary, table)[0]
    assert lateral.pooled_ratio == pytest.approx(2.6) and lateral.p_experiments == pytest.approx(0.125)
    assert lateral.agrees and "Wilcoxon test over experiments gives p = 0.125" in claims.conflict_note(
        lateral, 0.05
    )
    page = verdict.verdict_markdown(table, summary, claims.assess(summary, table))
    verdict_line = next(line for line in page.splitlines() if line.startswith("**Agrees"))
    assert "conditional on one map per variant" in verdict_line and "Wilcoxon" in verdict_line


def test_the_maps_table_by_hand():
    def frame(variant, seed, unit="m", weights=(0.6, 0.4), forward=(0.2, 0.5)):
        table = pd.DataFrame({"max_forward": list(forward)})
        table.attrs.update(
            fitness=variant, seed=seed, length_unit=unit, evaluations=300,
            fitness_weights={"w_distance": weights[0], "w_variance": weights[1]},
            elites=2, coverage=2 / 15625, qd_score=3.5, best_fitness=0.5,
        )  # fmt: skip
        return table

    records = [
        robustness.MapRecord("modified-seed0-b", ["unit-cm"], frame("modified", 0, "cm", forward=(0.1, 0.3))),
        robustness.MapRecord("original", ["paper", "unit-cm"], frame("original", 0)),
        robustness.MapRecord("modified", ["paper"], frame("modified", 0)),
    ]
    table = robustness.maps_table(records)
    assert list(table.columns) == list(robustness.MAP_COLUMNS)
    # Sorted by variant, unit, weights, seed: modified (cm, then m), then original.
    assert table["map"].tolist() == ["modified-seed0-b", "modified", "original"]
    assert table["best_max_forward"].tolist() == [0.3, 0.5, 0.5]
    assert table.set_index("map").loc["original", "scenarios"] == "paper;unit-cm"
    assert table["w_distance"].tolist() == [0.6, 0.6, 0.6] and (table.evaluations == 300).all()


def test_a_lateral_variance_far_beyond_four_times_says_so():
    # Both maps: the modified variant's lateral variance a tenth of the original's.
    summaries = {"a": summary_of(lateral={k: 0.1 for k in LATERAL})}
    statistics = {"a": analysis.statistics_table(summaries["a"], resamples=300)}
    table, _, _ = robustness.claims_table(summaries, statistics)
    row = table[table.metric == "lateral_variance"].iloc[0]
    assert row.ratio == pytest.approx(10.0) and not row.agrees
    assert "more than about four times" in robustness.row_note(row)
    lateral = claims.assess(summaries["a"], statistics["a"])[0]
    assert "more than about four times" in claims.conflict_note(lateral, 0.05)


def claims_row(metric, low, high, agrees, **extra):
    row = {"metric": metric, "ratio": (low + high) / 2, "ci_low": low, "ci_high": high, "agrees": agrees}
    row |= {"p_replicates": 0.5, "p_replicates_holm": 1.0, "p_experiments": 0.01, "carried_by": np.nan}
    row |= {"equivalent": False} | extra
    return pd.Series(row)


def test_a_scenario_row_says_what_its_interval_shows():
    # The paper scenario at R = 5 in metres: an effect, smaller than claimed, not after Holm.
    lateral = claims_row("lateral_variance", 1.05, 2.30, False, p_replicates=0.036, p_replicates_holm=0.55)
    note = robustness.row_note(lateral)
    assert "between 1 and 3" in note
    assert "significant alone (p 0.036) but not after Holm's adjustment" in note
    assert "Holm" not in robustness.row_note(claims_row("lateral_variance", 1.05, 2.30, False))
    equivalent = robustness.row_note(claims_row("iterations", 0.82, 1.32, True, equivalent=True))
    assert "equivalent: the 90 % interval lies inside 0.8-1.25" in equivalent
    assert "wide interval" not in equivalent
    wide = robustness.row_note(claims_row("iterations", 0.7, 1.23, True, p_experiments=0.5))
    assert "which a wide interval also gives; the 90 % interval is not inside" in wide
    assert "Wilcoxon" not in wide
    # A significant test over experiments beside "no effect detected" is explained, not left standing.
    counted = robustness.row_note(
        claims_row("iterations", 0.82, 1.32, True, equivalent=True, p_experiments=0.04)
    )
    assert "Wilcoxon test is significant (p 0.04)" in counted and "share a map" in counted


def test_a_row_names_the_damages_that_carry_a_claim_and_how():
    # unit-cm at R = 5: the trials' estimate 0.801 sits at the band's edge, and
    # leaving out leg-1, leg-2 or leg-4 takes it below 0.8.
    several = claims_row("iterations", 0.625, 1.03, True, carried_by="leg-1;leg-2;leg-4")
    assert (
        "carried by each of leg-1, leg-2, leg-4: without any one of them the estimate leaves 0.8-1.25"
        in robustness.row_note(several)
    )
    one = claims_row("lateral_variance", 0.9, 2.0, False, carried_by="leg-6")
    assert "carried by leg-6: without it the estimate points the other way" in robustness.row_note(one)
    assert claims.carried_note("max_forward", []) == ""


def test_a_distance_interval_above_one_says_the_original_walks_farther_and_survives_holm():
    row = claims_row("max_forward", 1.14, 1.31, False, p_replicates=0.0013, p_replicates_holm=0.024)
    note = robustness.row_note(row)
    assert "the original fitness walks farther" in note
    assert "significant after Holm's adjustment over the study's tests (p 0.024)" in note
    assert "significant alone" not in note
    across = robustness.row_note(claims_row("max_forward", 0.95, 1.13, False, p_replicates=0.33))
    assert "walks farther" not in across and "Holm" not in across


def test_an_iterations_interval_off_one_says_which_way_the_trials_moved():
    # unit-mm at R = 5: 0.683 [0.496, 0.942], p 0.03 alone, 0.54 after Holm.
    more = robustness.row_note(
        claims_row("iterations", 0.496, 0.942, False, p_replicates=0.03, p_replicates_holm=0.54)
    )
    assert "the modified map needs more trials (the whole interval lies below 1)" in more
    assert "significant alone (p 0.03) but not after Holm's adjustment" in more
    assert "no effect detected" not in more
    fewer = robustness.row_note(claims_row("iterations", 1.12, 1.71, False, p_replicates_holm=0.01))
    assert "needs fewer trials" in fewer and "significant after Holm's adjustment" in fewer
    assert analysis.trials_effect_reading(0.8, 1.2) == ""
    assert analysis.trials_effect_reading(np.nan, 0.9) == ""
    summaries = summary_of(lateral={k: 0.1 for k in LATERAL})
    iterations = claims.assess(summaries, analysis.statistics_table(summaries, resamples=300))[1]
    assert iterations.metric == "iterations"
    moved = dataclasses.replace(iterations, n_maps=5, ci_low=0.5, ci_high=0.94)
    assert not moved.agrees and "needs more trials" in claims.conflict_note(moved, 0.05)
    # With one map per variant the note reads the interval conditional on it.
    within = dataclasses.replace(moved, n_maps=1, within_low=1.1, within_high=1.4)
    assert not within.agrees and "needs fewer trials" in claims.conflict_note(within, 0.05)
