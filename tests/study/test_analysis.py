"""Summary, statistics and verdict on constructed adaptation results."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from helpers import result_document

from ite.study import analysis, claims, verdict


def write_results(tmp_path, values, map_seed=0):
    """values[(variant, damage, seed)] = (iterations, max_forward, lateral_variance); returns the paths."""
    paths = []
    for (variant, damage, seed), (iterations, max_forward, lateral) in values.items():
        path = tmp_path / f"{variant}-{map_seed}-{damage}-{seed}.json"
        path.write_text(
            json.dumps(
                result_document(
                    fitness={"name": variant},
                    map_seed=map_seed,
                    damage=damage,
                    seed=seed,
                    iterations=iterations,
                    stopped_by="ratio",
                    best_performance=max_forward,
                    forward_distance=max_forward * 0.9,
                    max_forward=max_forward,
                    lateral_variance=lateral,
                    best_valid=True,
                )
            )
        )
        paths.append(path)
    return paths


@pytest.fixture
def four_times(tmp_path):
    rng = np.random.default_rng(0)
    values = {}
    for damage in ("leg-1", "leg-2"):
        for seed in range(10):
            lateral = rng.uniform(0.01, 0.02)
            iterations = int(rng.integers(3, 10))
            values[("original", damage, seed)] = (iterations, 0.4 + 0.01 * seed, 4 * lateral)
            values[("modified", damage, seed)] = (iterations, 0.5 + 0.01 * seed, lateral)
    return analysis.summary_table(write_results(tmp_path, values))


def test_summary_has_one_sorted_row_per_result(four_times):
    assert list(four_times.columns) == list(analysis.SUMMARY_COLUMNS)
    assert len(four_times) == 40
    assert four_times.iloc[0][["variant", "map_seed", "damage", "seed"]].tolist() == [
        "modified",
        0,
        "leg-1",
        0,
    ]


def page(summary, resamples=500, **options):
    """The verdict page of a summary, as the workflow's statistics job writes it."""
    table = analysis.statistics_table(summary, resamples=resamples)
    return verdict.verdict_markdown(table, summary, claims.assess(summary, table), **options)


def test_statistics_by_hand(four_times):
    table = analysis.statistics_table(four_times, resamples=2000)
    assert list(table.columns) == list(analysis.STATISTICS_COLUMNS)
    assert len(table) == 3 * 4  # (2 damages + all) x 4 metrics
    lateral = table[(table.damage == "all") & (table.metric == "lateral_variance")].iloc[0]
    assert lateral.ratio == pytest.approx(4.0)
    assert lateral.ratio_ci_low == pytest.approx(4.0) and lateral.ratio_ci_high == pytest.approx(4.0)
    assert lateral.p_wilcoxon < 1e-4
    iterations = table[(table.damage == "leg-1") & (table.metric == "iterations")].iloc[0]
    assert iterations.p_wilcoxon == 1.0 and iterations.ratio == 1.0
    forward = table[(table.damage == "leg-2") & (table.metric == "max_forward")].iloc[0]
    assert forward.mean_original == pytest.approx(0.445)
    assert forward.std_modified == pytest.approx(np.std(0.5 + 0.01 * np.arange(10), ddof=1))


def test_statistics_are_seeded(four_times):
    a = analysis.statistics_table(four_times, seed=1, resamples=500)
    b = analysis.statistics_table(four_times, seed=1, resamples=500)
    pd.testing.assert_frame_equal(a, b)


def test_verdict_reproduces_when_the_data_say_so(four_times):
    text = page(four_times, 2000)
    # One map per variant: judged on the interval conditional on it, and said so. The modification
    # walks farther: reproduced. The lateral variance is exactly 4x lower and the trials are the
    # same in every pair, but "about four times" and equivalence both need a map-level interval.
    assert text.count("**Reproduced, conditional on one map per variant.**") == 1
    assert text.count("**Inconclusive, conditional on one map per variant.**") == 2
    assert "about four times (90 % interval inside 3-5): not testable with one map per variant" in text
    assert "no map-level interval exists" in text
    assert "improved by four times" in text and "not significantly affected" in text


def test_verdict_does_not_reproduce_when_the_data_say_so(tmp_path):
    values = {}
    for seed in range(10):
        values[("original", "leg-3", seed)] = (5, 0.5 + 0.01 * seed, 0.010 + 0.001 * seed)
        values[("modified", "leg-3", seed)] = (20 + seed, 0.3, 0.011 + 0.001 * seed)
    summary = analysis.summary_table(write_results(tmp_path, values))
    text = page(summary)
    # A slightly higher lateral variance and a shorter walk with the modification (both the
    # opposite of the paper's claims), and far more trials (not reproduced).
    assert text.count("**Not reproduced, conditional on one map per variant.**") == 1
    assert text.count("**Opposite, conditional on one map per variant.**") == 2


def test_a_result_missing_keys_is_named(tmp_path):
    path = tmp_path / "r.json"
    path.write_text(json.dumps(result_document(drop=("fitness", "map_seed"))))
    with pytest.raises(ValueError, match=r"r\.json is not an adaptation result: it lacks fitness, map_seed$"):
        analysis.summary_table([path])
    path.write_text("{not json")
    with pytest.raises(ValueError, match=r"r\.json is not an adaptation result: it is not JSON"):
        analysis.summary_table([path])


def test_smallest_wilcoxon_p_by_hand():
    assert analysis.smallest_wilcoxon_p(4) == 0.125
    assert analysis.smallest_wilcoxon_p(6) == pytest.approx(0.03125)


def test_verdict_warns_when_too_few_pairs_to_decide(tmp_path):
    values = {}
    for seed in range(2):
        for damage in ("leg-1", "leg-3"):
            values[("original", damage, seed)] = (5, 0.5, 0.04)
            values[("modified", damage, seed)] = (5, 0.6, 0.01)
    summary = analysis.summary_table(write_results(tmp_path, values))
    text = page(summary, 200, map_evaluations=2500)
    assert "Too few pairs to decide" in text and "2,500 evaluations" in text


def test_verdict_has_no_warning_with_enough_pairs(four_times):
    text = page(four_times, 200)
    assert "Too few pairs" not in text
    assert text.count("- direction: ") == 3 and "not testable with one map per variant" in text


# --- replicates: pairing and the rule ------------------------------------------------------------


def test_pairs_are_matched_by_map_seed_damage_and_seed(tmp_path):
    # The same (damage, seed) under two map seeds are two experiments; a pair
    # missing in one map seed drops that pair only.
    values0 = {("original", "leg-1", 0): (5, 0.5, 0.02), ("modified", "leg-1", 0): (5, 0.5, 0.01)}
    values1 = {("original", "leg-1", 0): (9, 0.7, 0.08), ("modified", "leg-1", 0): (9, 0.6, 0.02)}
    values1[("original", "leg-1", 1)] = (4, 0.4, 0.05)  # its modified twin is missing
    paths = write_results(tmp_path, values0, map_seed=0) + write_results(tmp_path, values1, map_seed=1)
    summary = analysis.summary_table(paths)
    assert summary["map_seed"].tolist() == [0, 1, 0, 1, 1]
    pairs = analysis.paired(summary, "lateral_variance")
    assert pairs[["map_seed", "damage", "seed"]].values.tolist() == [[0, "leg-1", 0], [1, "leg-1", 0]]
    assert pairs["original"].tolist() == [0.02, 0.08] and pairs["modified"].tolist() == [0.01, 0.02]
    table = analysis.statistics_table(summary, resamples=500)
    lateral = table[(table.damage == "all") & (table.metric == "lateral_variance")].iloc[0]
    assert lateral.ratio == pytest.approx((0.02 + 0.08) / (0.01 + 0.02))


NAN = math.nan


@pytest.mark.parametrize(
    ("metric", "ratio", "low", "high", "eq", "shown", "expected"),
    [
        # Claim 1: about four times shown, the 90 % interval inside 3-5 (two one-sided tests).
        ("lateral_variance", 4.0, 3.2, 5.1, (3.4, 4.8), True, "reproduced"),
        # The TOST on its edges: inside 3-5 closed, a hair outside is not.
        ("lateral_variance", 3.9, 2.8, 5.3, (3.0, 5.0), True, "reproduced"),
        ("lateral_variance", 3.9, 2.8, 5.3, (2.999, 4.9), True, "inconclusive"),
        # The effect against 1 is reported beside the verdict, not needed by it.
        ("lateral_variance", 4.0, 2.9, 5.4, (3.05, 4.95), False, "reproduced"),
        # The 1/31.6 m point at five maps: an effect, the estimate in 3-5, the 95 % interval meeting
        # the band, but the 90 % interval reaching past 5: four-fold not shown.
        ("lateral_variance", 4.70, 3.38, 6.52, (3.62, 6.08), True, "inconclusive"),
        ("lateral_variance", 4.0, 1.1, 14.0, (1.3, 12.0), False, "inconclusive"),  # no effect shown
        # The audit's lenient case: an effect, an interval that just reaches 3, an estimate of 1.8.
        ("lateral_variance", 1.8, 1.05, 3.0, (1.1, 2.8), True, "inconclusive"),
        # An estimate above the band whose interval still meets it.
        ("lateral_variance", 5.5, 3.5, 8.0, (3.8, 7.5), True, "inconclusive"),
        ("lateral_variance", 1.55, 1.05, 2.30, (1.15, 2.1), False, "not reproduced"),  # below 3
        ("lateral_variance", 8.6, 8.08, 9.15, (8.2, 9.0), True, "not reproduced"),  # above 5
        ("lateral_variance", 0.5, 0.3, 0.8, (0.33, 0.75), True, "opposite"),
        ("lateral_variance", NAN, NAN, NAN, (NAN, NAN), False, "inconclusive"),
        # Claim 2: equivalence decides; an effect otherwise; else inconclusive.
        ("iterations", 1.0, 0.78, 1.28, (0.83, 1.21), False, "reproduced"),
        ("iterations", 0.8, 0.63, 1.03, (0.66, 0.97), False, "inconclusive"),
        # A trials interval wholly below 1 that is not significant after the adjustment.
        ("iterations", 0.75, 0.6, 0.95, (0.63, 0.9), False, "inconclusive"),
        ("iterations", 0.75, 0.6, 0.95, (0.63, 0.9), True, "not reproduced"),
        # Equivalence that hangs on its third decimal.
        ("iterations", 1.04, 0.82, 1.32, (0.870, 1.2474), False, "reproduced"),
        ("iterations", 1.04, 0.82, 1.32, (0.870, 1.2501), False, "inconclusive"),
        # Equivalence wins over a small effect inside the margin.
        ("iterations", 0.9, 0.85, 0.96, (0.86, 0.95), True, "reproduced"),
        # Claim 3: an effect each way; a gain of more than 25 % ruled out; else inconclusive.
        ("max_forward", 0.9, 0.85, 0.95, (0.86, 0.94), True, "reproduced"),
        ("max_forward", 1.22, 1.14, 1.31, (1.16, 1.29), True, "opposite"),
        ("max_forward", 1.04, 0.95, 1.13, (0.97, 1.11), False, "not reproduced"),
        ("max_forward", 0.95, 0.7, 1.2, (0.75, 1.15), False, "inconclusive"),
        ("max_forward", 0.9, 0.8, 0.99, (0.8, 0.98), False, "not reproduced"),  # lower end at 0.8
    ],
)
def test_one_rule_per_claim(metric, ratio, low, high, eq, shown, expected):
    assert analysis.claim_verdict(metric, ratio, low, high, *eq, shown) == expected


def test_every_verdict_is_one_of_four_words():
    assert analysis.VERDICTS == ("reproduced", "inconclusive", "not reproduced", "opposite")
    with pytest.raises(ValueError, match="no claim about 'speed'"):
        analysis.claim_verdict("speed", 1.0, 0.9, 1.1, 0.9, 1.1, False)


@pytest.mark.parametrize(
    ("low", "high", "words"),
    [
        (5.5, 8.0, "more than about four times: the unadjusted 95 % interval lies above 3-5"),
        (1.05, 2.30, "by less than about four times: the unadjusted 95 % interval lies between 1 and 3"),
        (0.86, 2.82, "the unadjusted 95 % interval contains 1 and lies below 3: about four times ruled out"),
        (0.51, 4.70, "neither an effect nor about four times ruled out"),
        (0.2, 0.9, "higher with the modification"),
        (1.5, 3.6, "the unadjusted 95 % interval lies above 1 and meets 3-5"),
        (np.nan, 3.6, ""),
    ],
)
def test_a_lateral_variance_interval_says_where_it_lies(low, high, words):
    reading = analysis.interval_reading("lateral_variance", low, high)
    assert (words in reading) if words else reading == ""


def test_a_trials_or_distance_interval_says_which_way_it_lies():
    assert "needs more trials" in analysis.interval_reading("iterations", 0.5, 0.94)
    assert "needs fewer trials" in analysis.interval_reading("iterations", 1.1, 1.5)
    assert analysis.interval_reading("iterations", 0.8, 1.2) == "the unadjusted 95 % interval contains 1"
    assert "original fitness walks farther" in analysis.interval_reading("max_forward", 1.1, 1.3)
    assert "modification walks farther" in analysis.interval_reading("max_forward", 0.7, 0.9)


@pytest.mark.parametrize("metric", ["lateral_variance", "iterations", "max_forward"])
@pytest.mark.parametrize(("low", "high"), [(1.05, 2.3), (5.5, 8.0), (0.2, 0.9), (1.5, 3.6), (0.6, 0.95)])
def test_an_interval_that_misses_1_is_no_effect_where_the_adjusted_test_shows_none(metric, low, high):
    # Unadjusted, an interval that misses 1 reads as an effect; with no effect shown after Holm's
    # adjustment, the words say it misses 1 before the adjustment only.
    shown = analysis.interval_reading(metric, low, high, shown=True)
    hidden = analysis.interval_reading(metric, low, high, shown=False)
    assert "Holm" not in shown and "Holm's adjustment" in hidden
    for effect in ("lower with the modification", "higher with the modification", "walks farther", "needs"):
        assert effect not in hidden


def test_a_result_is_summarised_under_its_arm_and_a_placebo_second_arm_is_relabelled(tmp_path):
    (path,) = write_results(tmp_path, {("original", "leg-1", 0): (10, 0.5, 0.01)}, map_seed=7)
    result = analysis.read_result(path)
    # A placebo's second arm: an original map of seed 7, summarised as the 'modified' arm of replicate 2.
    arm = analysis.arm_of(result, {"variant": "modified", "map_seed": 2}, placebo=True)
    assert arm == {"variant": "modified", "map_seed": 2}
    row = analysis.summary_row(result, **arm)
    assert (row["variant"], row["map_seed"], row["damage"]) == ("modified", 2, "leg-1")
    assert analysis.arm_of(result, {"variant": "original", "map_seed": 7}) == {
        "variant": "original",
        "map_seed": 7,
    }
    # Outside a placebo a result must be what its job was for.
    with pytest.raises(
        analysis.ArmError, match="original map of seed 7 lies where the modified map of seed 2"
    ):
        analysis.arm_of(result, {"variant": "modified", "map_seed": 2})
    with pytest.raises(analysis.ArmError, match="lies where the original map of seed 3"):
        analysis.arm_of(result, {"variant": "original", "map_seed": 3})
