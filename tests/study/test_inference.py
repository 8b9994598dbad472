"""Map-level intervals, Holm's adjustment and the interval conditional on the maps, by hand."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from ite.study import inference

T_975_1 = 12.706204736174707  # scipy.stats.t.ppf(0.975, 1)
T_975_2 = 4.302652729749464


def test_paired_t_interval_by_hand():
    # Per-map ratios 2 and 8: log ratios ln 2 and 3 ln 2, mean ln 4, standard
    # error sqrt(2) ln 2 / sqrt(2) = ln 2; 1 degree of freedom.
    level = inference.map_interval(np.array([2.0, 8.0]), np.array([1.0, 1.0]), "t-paired")
    assert level.ratio == pytest.approx(4.0)
    assert level.low == pytest.approx(4.0 / 2**T_975_1) and level.high == pytest.approx(4.0 * 2**T_975_1)
    # t = ln 4 / ln 2 = 2 on a Cauchy: p = 1 - 2 atan(2) / pi.
    assert level.p == pytest.approx(1 - 2 * math.atan(2) / math.pi)
    assert (level.n_maps, level.df) == (2, 1.0)


def test_unpaired_t_interval_by_hand():
    # log means of the original: ln 2, 3 ln 2 (variance 2 ln^2 2); of the
    # modified: 0, 0. Pooled variance ln^2 2, standard error ln 2 sqrt(2/2); 2 df.
    level = inference.map_interval(np.array([2.0, 8.0]), np.array([1.0, 1.0]), "t-unpaired")
    assert level.ratio == pytest.approx(4.0)
    assert level.low == pytest.approx(4.0 / 2**T_975_2) and level.high == pytest.approx(4.0 * 2**T_975_2)
    assert level.df == 2.0


def test_pairing_matters_when_the_variants_move_together():
    # Each map seed scales both variants alike: paired, the log ratios are all
    # ln 2 (no spread); unpaired, the spread of the log means is large.
    original = np.array([2.0, 20.0, 200.0])
    modified = original / 2
    paired = inference.map_interval(original, modified, "t-paired")
    unpaired = inference.map_interval(original, modified, "t-unpaired")
    assert paired.low == pytest.approx(2.0) and paired.high == pytest.approx(2.0)
    assert unpaired.low < 0.2 and unpaired.high > 20


def test_ninety_percent_interval_is_inside_the_ninety_five():
    original, modified = np.array([1.1, 0.9, 1.3, 1.0]), np.array([1.0, 1.0, 1.1, 0.95])
    wide = inference.map_interval(original, modified, level=0.95)
    narrow = inference.map_interval(original, modified, level=0.90)
    assert wide.low < narrow.low < narrow.ratio == wide.ratio < narrow.high < wide.high


T_95_1 = 6.313751514675043  # scipy.stats.t.ppf(0.95, 1)


@pytest.mark.parametrize("method", ["t-paired", "t-welch"])
def test_the_level_sets_the_quantile_of_the_interval(method):
    # Per-map ratios 2 and 8 (modified constant): the half-width in log is t(level) ln 2 for both
    # methods (1 degree of freedom), so 90 % uses t(0.95, 1) and 95 % t(0.975, 1).
    original, modified = np.array([2.0, 8.0]), np.array([1.0, 1.0])
    ninety = inference.map_interval(original, modified, method, level=0.90)
    ninety_five = inference.map_interval(original, modified, method, level=0.95)
    assert ninety.low == pytest.approx(4.0 / 2**T_95_1) and ninety.high == pytest.approx(4.0 * 2**T_95_1)
    assert ninety_five.low == pytest.approx(4.0 / 2**T_975_1)
    # The test does not depend on the level.
    assert ninety.p == pytest.approx(ninety_five.p)


def test_welch_interval_by_hand():
    # log means of the original ln 2, 3 ln 2 (sample variance a = 2 ln^2 2), of the modified
    # 0, ln 2 (b = ln^2 2 / 2): se = sqrt((a + b) / 2), df = (2 - 1)(a + b)^2 / (a^2 + b^2).
    original, modified = np.array([2.0, 8.0]), np.array([1.0, 2.0])
    level = inference.map_interval(original, modified, "t-welch")
    a, b = 2 * math.log(2) ** 2, math.log(2) ** 2 / 2
    df = (a + b) ** 2 / (a**2 + b**2)
    assert level.df == pytest.approx(df) and df == pytest.approx(25 / 17)
    estimate = (math.log(2) + 3 * math.log(2)) / 2 - math.log(2) / 2
    assert level.ratio == pytest.approx(math.exp(estimate))
    half = stats.t.ppf(0.975, df) * math.sqrt((a + b) / 2)
    assert (level.low, level.high) == (
        pytest.approx(math.exp(estimate - half)),
        pytest.approx(math.exp(estimate + half)),
    )


def test_a_negative_log_ratio_gets_its_two_sided_p_by_hand():
    # Per-map log ratios -0.1, -0.2, -0.3: mean -0.2, sd 0.1, t = -0.2 / (0.1 / sqrt 3) = -2 sqrt 3
    # on 2 degrees of freedom, whose two-sided p is 1 - |t| / sqrt(t^2 + 2) = 1 - sqrt(12 / 14).
    logs = np.array([-0.1, -0.2, -0.3])
    level = inference.map_interval(np.exp(logs), np.ones(3), "t-paired")
    assert 0.0 <= level.p <= 1.0
    assert level.p == pytest.approx(1 - math.sqrt(12 / 14)) and level.ratio < 1
    mirrored = inference.map_interval(np.exp(-logs), np.ones(3), "t-paired")
    assert mirrored.p == pytest.approx(level.p)


def test_the_sign_flip_p_by_hand():
    # Log ratios 1, 2, -0.5: of the 8 sign patterns, |sum| reaches the observed 2.5 in 4
    # (3.5, 2.5 and their mirror images): p = 0.5.
    assert inference.sign_flip_p(np.array([1.0, 2.0, -0.5])) == pytest.approx(0.5)
    # Five maps of one sign: only the pattern and its mirror reach it, the floor 2 / 32.
    assert inference.sign_flip_p(np.array([0.1, 0.2, 0.3, 0.4, 0.5])) == pytest.approx(0.0625)
    assert inference.sign_flip_floor(5) == pytest.approx(0.0625) and inference.sign_flip_floor(
        10
    ) == pytest.approx(2 / 1024)
    assert math.isnan(inference.sign_flip_p(np.array([0.1, np.nan])))


def test_one_map_gives_no_interval_and_bad_means_none_either():
    one = inference.map_interval(np.array([2.0]), np.array([1.0]))
    assert math.isnan(one.low) and math.isnan(one.high) and math.isnan(one.p) and one.n_maps == 1
    negative = inference.map_interval(np.array([2.0, -1.0]), np.array([1.0, 1.0]))
    assert math.isnan(negative.ratio) and math.isnan(negative.low)
    with pytest.raises(ValueError, match="unknown map interval 'bootstrap'"):
        inference.map_interval(np.array([1.0, 2.0]), np.array([1.0, 1.0]), "bootstrap")


def test_batched_studies_give_each_studys_interval():
    original = np.array([[2.0, 8.0], [1.0, 1.5]])
    modified = np.ones((2, 2))
    batch = inference.map_interval(original, modified)
    for row in range(2):
        single = inference.map_interval(original[row], modified[row])
        assert batch.low[row] == pytest.approx(single.low) and batch.p[row] == pytest.approx(single.p)


def test_geometric_ratio_by_hand():
    assert inference.geometric_ratio(np.array([2.0, 8.0]), np.array([1.0, 1.0])) == pytest.approx(4.0)
    assert inference.geometric_ratio(np.array([3.0]), np.array([2.0])) == pytest.approx(1.5)
    assert math.isnan(inference.geometric_ratio(np.array([0.0]), np.array([2.0])))


def test_per_map_means_by_hand():
    seeds, mean_original, mean_modified, counts = inference.per_map_means(
        np.array([1.0, 3.0, 10.0]), np.array([2.0, 2.0, 5.0]), np.array([4, 4, 1])
    )
    assert seeds.tolist() == [1, 4] and mean_original.tolist() == [10.0, 2.0]
    assert mean_modified.tolist() == [5.0, 2.0] and counts.tolist() == [1, 2]


def test_holm_by_hand():
    adjusted = inference.holm(np.array([0.01, 0.04, 0.03, np.nan]))
    # m = 3 finite: 3 x 0.01 = 0.03; 2 x 0.03 = 0.06; 1 x 0.04 = 0.04 -> kept monotone at 0.06.
    assert adjusted[:3] == pytest.approx([0.03, 0.06, 0.06]) and math.isnan(adjusted[3])
    assert inference.holm(np.array([0.5, 0.9])) == pytest.approx([1.0, 1.0])


def test_holm_with_a_nan_before_the_finite_p_values():
    # The NaN is not counted (m = 3) and stays where it is, whatever its place.
    adjusted = inference.holm(np.array([np.nan, 0.02, 0.01, 0.04]))
    assert math.isnan(adjusted[0])
    # 3 x 0.01 = 0.03; 2 x 0.02 = 0.04; 1 x 0.04 = 0.04.
    assert adjusted[1:] == pytest.approx([0.04, 0.03, 0.04])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.one_of(st.floats(0.0, 1.0), st.just(math.nan)), min_size=1, max_size=12))
def test_holm_never_lowers_a_p_value_keeps_its_order_and_skips_nans(p_values):
    p = np.array(p_values)
    adjusted = inference.holm(p)
    finite = np.isfinite(p)
    assert np.array_equal(np.isnan(adjusted), ~finite)
    # The NaNs change nothing: the finite p-values adjust as a family of their own.
    if finite.any():
        assert adjusted[finite] == pytest.approx(inference.holm(p[finite]))
    p, adjusted = p[finite], adjusted[finite]
    assert np.all(adjusted >= p - 1e-15) and np.all(adjusted <= 1.0)
    order = np.argsort(p, kind="stable")
    assert np.all(np.diff(adjusted[order]) >= -1e-15)


def test_the_conditional_interval_resamples_within_a_stratum():
    # One stratum of pairs (1, 1) and (3, 1): a resample of two pairs has
    # ratio 1, 2 or 3 with probabilities 1/4, 1/2, 1/4, so the 2.5 and 97.5
    # percentiles are 1 and 3; taking the rows as they are would give 2 and 2.
    low, high = inference.within_map_interval(
        np.array([1.0, 3.0]), np.ones(2), np.zeros(2), np.random.default_rng(0), 4000
    )
    assert (low, high) == (1.0, 3.0)


def test_the_conditional_interval_keeps_each_strata_count():
    # Damage A: five pairs (2, 1); damage B: five pairs (4, 1). Within each
    # damage every draw is the same, and each resample holds five of each: the
    # ratio is always 3. Resampling all ten pairs together would vary it.
    original = np.array([2.0] * 5 + [4.0] * 5)
    strata = np.array(["0/A"] * 5 + ["0/B"] * 5)
    low, high = inference.within_map_interval(original, np.ones(10), strata, np.random.default_rng(1), 2000)
    assert low == pytest.approx(3.0) and high == pytest.approx(3.0)


def test_the_conditional_interval_is_seeded():
    rng = np.random.default_rng(4)
    original, modified = rng.uniform(1, 2, 20), rng.uniform(1, 2, 20)
    strata = np.repeat(["a", "b"], 10)
    one = inference.within_map_interval(original, modified, strata, np.random.default_rng(7), 500)
    two = inference.within_map_interval(original, modified, strata, np.random.default_rng(7), 500)
    assert one == two and one[0] < one[1]


def _coverage_module():
    from conftest import ROOT
    from helpers import load_benchmark

    return load_benchmark("interval_coverage", "coverage_benchmark"), ROOT


@pytest.mark.parametrize("metric", ["lateral_variance", "iterations", "max_forward"])
def test_the_map_level_interval_covers_at_two_and_five_maps(metric):
    # benchmarks/interval_coverage.py, small: 1,500 simulated studies (Monte Carlo sd 0.006).
    import pandas as pd

    coverage, root = _coverage_module()
    statistics = pd.read_csv(root / "docs" / "results" / "statistics.csv")
    within = coverage.within_map_spreads(statistics, metric)
    between = coverage.between_map_spread(coverage.MEASURED_PER_MAP_RATIOS[metric])
    rng = np.random.default_rng(11)
    for maps in (2, 5):
        share = coverage.coverage(within, between, maps, 1500, rng)
        assert 0.93 <= share <= 0.97, (metric, maps, share)
