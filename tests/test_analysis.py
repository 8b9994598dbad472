"""Summary, statistics and verdict on constructed adaptation results."""

import json

import numpy as np
import pandas as pd
import pytest

from ite import analysis


def write_results(tmp_path, values, map_seed=0):
    """values[(variant, damage, seed)] = (iterations, max_forward, lateral_variance); returns the paths."""
    paths = []
    for (variant, damage, seed), (iterations, max_forward, lateral) in values.items():
        path = tmp_path / f"{variant}-{map_seed}-{damage}-{seed}.json"
        path.write_text(
            json.dumps(
                {
                    "fitness": {"name": variant},
                    "map_seed": map_seed,
                    "damage": damage,
                    "seed": seed,
                    "iterations": iterations,
                    "stopped_by": "ratio",
                    "best_performance": max_forward,
                    "forward_distance": max_forward * 0.9,
                    "max_forward": max_forward,
                    "lateral_variance": lateral,
                    "best_valid": True,
                }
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


def test_verdict_agrees_when_the_data_say_so(four_times):
    table = analysis.statistics_table(four_times, resamples=2000)
    text = analysis.verdict_markdown(table, four_times)
    assert text.count("**Agrees.**") == 3
    assert "improved by four times" in text and "not significantly affected" in text


def test_verdict_disagrees_when_the_data_say_so(tmp_path):
    values = {}
    for seed in range(10):
        values[("original", "leg-3", seed)] = (5, 0.5 + 0.01 * seed, 0.010 + 0.001 * seed)
        values[("modified", "leg-3", seed)] = (20 + seed, 0.3, 0.011 + 0.001 * seed)
    summary = analysis.summary_table(write_results(tmp_path, values))
    text = analysis.verdict_markdown(analysis.statistics_table(summary, resamples=500), summary)
    assert text.count("**Does not agree.**") == 3


def test_a_result_missing_keys_is_named(tmp_path):
    path = tmp_path / "r.json"
    path.write_text(json.dumps({"iterations": 3}))
    with pytest.raises(ValueError, match=r"r\.json: adaptation result lacks fitness, map_seed"):
        analysis.summary_table([path])
    path.write_text("{not json")
    with pytest.raises(ValueError, match="cannot read"):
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
    text = analysis.verdict_markdown(
        analysis.statistics_table(summary, resamples=200), summary, map_evaluations=2500
    )
    assert "Too few pairs to decide" in text and "2,500 evaluations" in text


def test_verdict_has_no_warning_with_enough_pairs(four_times):
    text = analysis.verdict_markdown(analysis.statistics_table(four_times, resamples=200), four_times)
    assert "Too few pairs" not in text
    assert text.count("- direction: ") == 3 and "equivalence: the ratio's interval lies" in text


# --- replicates: the two-level bootstrap, pairing, the replicate test, the rule -----------------


def test_two_level_bootstrap_by_hand():
    # Map A: every pair (2, 1); map B: every pair (4, 1). A resample draws two
    # maps: AA gives a ratio of 2, AB or BA 3, BB 4, with probabilities 1/4,
    # 1/2, 1/4; within a map every draw is the same. So the 2.5 and 97.5
    # percentiles are 2 and 4 exactly, where resampling pairs alone would
    # stay near 3.
    original = np.array([2.0] * 5 + [4.0] * 5)
    modified = np.ones(10)
    replicate = np.array([0] * 5 + [7] * 5)
    low, high = analysis.two_level_bootstrap_ratio(
        original, modified, replicate, np.random.default_rng(1), 4000
    )
    assert (low, high) == (2.0, 4.0)
    pair_low, pair_high = analysis.paired_bootstrap_ratio(original, modified, np.random.default_rng(1), 4000)
    assert 2.0 < pair_low < 3.0 < pair_high < 4.0 and pair_high - pair_low < 1.5


def test_two_level_bootstrap_pools_unequal_replicates():
    # Map A holds 1 pair (2, 1), map B 3 pairs (4, 1): drawing B twice pools 6
    # pairs, A and B 4 pairs with a pooled ratio (2 + 12) / 4 = 3.5.
    original, modified = np.array([2.0, 4.0, 4.0, 4.0]), np.ones(4)
    low, high = analysis.two_level_bootstrap_ratio(
        original, modified, np.array([0, 1, 1, 1]), np.random.default_rng(0), 4000
    )
    assert (low, high) == (2.0, 4.0)
    rng = np.random.default_rng(3)
    draws = [analysis.two_level_bootstrap_ratio(original, modified, [0, 1, 1, 1], rng, 200) for _ in range(3)]
    assert all(d[0] in (2.0, 3.5, 4.0) and d[1] in (2.0, 3.5, 4.0) for d in draws)


def test_one_replicate_is_the_paired_bootstrap_draw_for_draw():
    rng_values = np.random.default_rng(5)
    original, modified = rng_values.uniform(1, 2, 30), rng_values.uniform(1, 2, 30)
    one = analysis.two_level_bootstrap_ratio(original, modified, np.zeros(30), np.random.default_rng(9), 3000)
    two = analysis.paired_bootstrap_ratio(original, modified, np.random.default_rng(9), 3000)
    assert one == two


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


@pytest.mark.parametrize(
    ("metric", "low", "high", "expected"),
    [
        ("lateral_variance", 1.5, 3.6, True),  # above 1, reaches 3
        ("lateral_variance", 1.5, 2.9, False),  # stops short of the band
        ("lateral_variance", 0.9, 4.0, False),  # not above 1
        ("lateral_variance", 5.5, 8.0, False),  # beyond the band
        ("lateral_variance", 4.9, 8.0, True),
        ("iterations", 0.8, 1.1, True),
        ("iterations", 0.75, 0.92, False),
        ("max_forward", 0.8, 0.99, True),
        ("max_forward", 0.9, 1.0, False),
        ("max_forward", 1.11, 1.15, False),
        ("max_forward", np.nan, 0.9, False),
    ],
)
def test_one_rule_for_both_verdicts(metric, low, high, expected):
    assert analysis.agrees(metric, low, high) is expected
    row = pd.Series({"ratio_ci_low": low, "ratio_ci_high": high, "ratio": 1.0})
    assert analysis.judge(metric, row) is expected


def test_the_replicate_test_has_the_map_as_its_unit():
    ratios = np.array([1.8, 2.2, 2.0, 2.5, 1.9])
    expected = __import__("scipy").stats.ttest_1samp(np.log(ratios), 0.0).pvalue
    assert analysis.replicate_test(ratios) == pytest.approx(expected)
    # Five replicates all in one direction: the exact Wilcoxon floor is 2 / 2^5 = 0.0625,
    # the t-test goes below it.
    assert analysis.smallest_wilcoxon_p(5) == 0.0625 and analysis.replicate_test(ratios) < 0.001
    assert np.isnan(analysis.replicate_test(np.array([2.0])))
    assert np.isnan(analysis.replicate_test(np.array([2.0, -1.0])))
