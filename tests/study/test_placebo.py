"""benchmarks/interval_coverage.py --placebo: original maps against original maps, synthetic replicates."""

import dataclasses

import numpy as np
import pandas as pd
import pytest
from helpers import load_benchmark
from test_power import MODERATE, replicates_of

from ite.study import analysis

ALPHA = 0.05
CLAIM_NAMES = [claim["claim"] for claim in analysis.CLAIMS]


@pytest.fixture(scope="module")
def coverage():
    return load_benchmark("interval_coverage", "coverage_benchmark")


@pytest.fixture(scope="module")
def table():
    # The modified arm far from the original on every metric: a placebo that read it would show effects.
    return replicates_of("synthetic", 10.0, MODERATE, iterations_ratio=1.6, forward_ratio=0.6)


def within_alpha(rates, studies, alpha=ALPHA):
    """Whether a rate (of a (rate, standard error) pair) is at most alpha plus three standard errors.

    The standard error is that of a rate alpha over ``studies``: the rate's if the truth were alpha.
    """
    return rates[0] <= alpha + 3 * np.sqrt(alpha * (1 - alpha) / studies)


def test_the_placebo_model_is_the_original_arm_for_both_arms(coverage, table):
    model = coverage.placebo_model(table, "synthetic")
    rows = table[table["metric"] == "lateral_variance"]
    for arm in coverage.power.ARMS:
        assert model.mean[arm][0] == pytest.approx(np.log(rows["mean_original"]).mean())
        assert model.cov[arm][0, 0] == pytest.approx(np.log(rows["mean_original"]).var(ddof=1))
    for metric in coverage.power.METRICS:
        assert model.true_ratio(metric) == pytest.approx(1.0)


@pytest.mark.parametrize("maps", [5, 10])
def test_with_identical_arms_effects_are_shown_at_most_at_alpha(coverage, table, maps):
    model = coverage.placebo_model(table, "synthetic")
    cell = coverage.placebo_cell(model, maps, studies=2000, seed=3, alpha=ALPHA)
    for name in CLAIM_NAMES:
        assert within_alpha(cell[name][coverage.SHOWN], 2000), (name, cell[name])
        # Not degenerate either (both arms one draw would show nothing): 40 or so of 2000 expected.
        assert cell[name][coverage.SHOWN][0] >= 0.005, (name, cell[name])
        # The right reading, the false effects and the misses part the studies among them.
        metric = next(c["metric"] for c in analysis.CLAIMS if c["claim"] == name)
        right = cell[name][coverage.PLACEBO_READINGS[metric]][0]
        parts = right + cell[name][coverage.FALSE_EFFECT][0] + cell[name][coverage.MISS][0]
        assert parts == pytest.approx(1.0)
        assert cell[name][coverage.FALSE_EFFECT][0] <= cell[name][coverage.SHOWN][0] + 1e-12
    family = cell[coverage.FAMILY]
    assert within_alpha(family[coverage.ANY_SHOWN], 2000), family
    assert within_alpha(family[coverage.ANY_FALSE], 2000), family
    # Holm keeps the family at most alpha, so above each claim's rate but not above their sum.
    shown = [cell[name][coverage.SHOWN][0] for name in CLAIM_NAMES]
    assert max(shown) <= family[coverage.ANY_SHOWN][0] <= sum(shown) + 1e-12


def test_a_second_arm_shifted_away_from_the_first_is_caught(coverage, table):
    # The check of the test above fails when the arms differ: the second arm's mean log lateral
    # variance and max forward one and a half of their spreads away from the first's.
    model = coverage.placebo_model(table, "synthetic")
    spread = np.sqrt(np.diag(model.cov["original"]))
    shifted = model.mean["original"] + 1.5 * spread * np.array([1.0, 0.0, -1.0])
    broken = dataclasses.replace(model, mean={"original": model.mean["original"], "modified": shifted})
    cell = coverage.placebo_cell(broken, 10, studies=500, seed=3, alpha=ALPHA)
    assert not within_alpha(cell["lateral-variance"][coverage.SHOWN], 500)
    assert not within_alpha(cell["max-forward"][coverage.FALSE_EFFECT], 500)
    assert not within_alpha(cell[coverage.FAMILY][coverage.ANY_SHOWN], 500)
    assert within_alpha(cell["iterations"][coverage.SHOWN], 500)


def test_the_same_seed_gives_the_same_numbers_and_another_seed_others(coverage, table, tmp_path, capsys):
    table.to_csv(tmp_path / "replicates.csv", index=False)
    outputs = []
    for seed, name in ((5, "a.csv"), (5, "b.csv"), (6, "c.csv")):
        argv = ["--placebo", "--snapshot", str(tmp_path), "--scenario", "synthetic", "--maps", "4", "7"]
        coverage.main([*argv, "--studies", "300", "--seed", str(seed), "--csv", str(tmp_path / name)])
        outputs.append((tmp_path / name).read_text())
    assert outputs[0] == outputs[1]
    values = [pd.read_csv(tmp_path / name)["value"] for name in ("a.csv", "c.csv")]
    assert not values[0].equals(values[1])
    frame = pd.read_csv(tmp_path / "a.csv")
    assert list(frame.columns) == list(coverage.PLACEBO_COLUMNS)
    assert set(frame["maps"]) == {4, 7}
    verdicts = frame[frame["quantity"].isin(analysis.VERDICTS)]
    np.testing.assert_allclose(verdicts.groupby(["claim", "maps"])["value"].sum(), 1.0)
    printed = capsys.readouterr().out
    assert "run time" in printed and "right: not reproduced" in printed and "any effect shown" in printed


def test_an_unknown_scenario_is_one_clear_line(coverage, table, tmp_path):
    table.to_csv(tmp_path / "replicates.csv", index=False)
    with pytest.raises(SystemExit) as raised:
        coverage.main(["--placebo", "--snapshot", str(tmp_path), "--scenario", "nope"])
    assert "unknown scenario 'nope'" in str(raised.value.code)
