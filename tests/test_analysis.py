"""Summary, statistics and verdict on constructed adaptation results."""

import json

import numpy as np
import pandas as pd
import pytest

from ite import analysis


def write_results(tmp_path, values):
    """values[(variant, damage, seed)] = (iterations, max_forward, lateral_variance)."""
    entries = []
    for (variant, damage, seed), (iterations, max_forward, lateral) in values.items():
        path = tmp_path / f"{variant}-{damage}-{seed}.json"
        path.write_text(
            json.dumps(
                {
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
        entries.append((variant, damage, seed, path))
    return entries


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
    assert four_times.iloc[0][["variant", "damage", "seed"]].tolist() == ["modified", "leg-1", 0]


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
    with pytest.raises(ValueError, match="lacks"):
        analysis.summary_table([("original", "leg-1", 0, path)])
    path.write_text("{not json")
    with pytest.raises(ValueError, match="cannot read"):
        analysis.summary_table([("original", "leg-1", 0, path)])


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
