"""benchmarks/power.py: the power of the study's rules, on synthetic replicates tables and the snapshot."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from helpers import load_benchmark

from ite.study import analysis, claims


@pytest.fixture(scope="module")
def power():
    return load_benchmark("power", "power_benchmark")


#: Centres of the log per-map means: lateral variance, iterations, max forward.
CENTRES = {"lateral_variance": math.log(0.006), "iterations": math.log(15.0), "max_forward": math.log(0.5)}


def replicates_of(scenario, lateral_ratio, spreads, maps=5, seed=0, iterations_ratio=1.0, forward_ratio=1.0):
    """A replicates table whose two arms are the same per-map log means up to one ratio per metric.

    Each metric's logs are its centre plus ``spreads[metric]`` times one fixed
    normal pattern (one per metric, so the metrics are not perfectly
    correlated); the modified arm's values are the original's over the
    metric's ratio (by default 1 for the iterations and max forward: both
    arms identical there).
    """
    ratios = {"lateral_variance": lateral_ratio, "iterations": iterations_ratio, "max_forward": forward_ratio}
    pattern = np.random.default_rng(seed).normal(size=(maps, 3))
    rows = []
    for k, (metric, centre) in enumerate(CENTRES.items()):
        claim = next(c["claim"] for c in analysis.CLAIMS if c["metric"] == metric)
        original = np.exp(centre + spreads[metric] * pattern[:, k])
        modified = original / ratios[metric]
        for map_seed in range(maps):
            rows.append(
                {
                    "scenario": scenario,
                    "claim": claim,
                    "metric": metric,
                    "map_seed": map_seed,
                    "mean_original": original[map_seed],
                    "mean_modified": modified[map_seed],
                    "ratio": original[map_seed] / modified[map_seed],
                    "n_experiments": 60,
                }
            )
    return pd.DataFrame(rows)


TINY = {"lateral_variance": 0.01, "iterations": 0.2, "max_forward": 0.05}
MODERATE = {"lateral_variance": 0.6, "iterations": 0.2, "max_forward": 0.1}


def test_the_model_is_the_tables_mean_and_covariance_and_the_target_moves_only_the_lateral_ratio(power):
    table = replicates_of("synthetic", 10.0, MODERATE)
    model = power.scenario_model(table, "synthetic")
    rows = table[table["metric"] == "iterations"]
    assert model.mean["modified"][1] == pytest.approx(np.log(rows["mean_modified"]).mean())
    assert model.cov["original"][1, 1] == pytest.approx(np.log(rows["mean_original"]).var(ddof=1))
    assert model.true_ratio("lateral_variance") == pytest.approx(10.0)
    assert model.true_ratio("iterations") == pytest.approx(1.0)
    moved = power.scenario_model(table, "synthetic", target_ratio=4.0)
    assert moved.true_ratio("lateral_variance") == pytest.approx(4.0)
    assert moved.true_ratio("max_forward") == pytest.approx(1.0)
    np.testing.assert_allclose(moved.cov["modified"], model.cov["modified"])


def test_a_lateral_ratio_of_ten_with_a_tiny_spread_is_decisively_not_reproduced(power):
    model = power.scenario_model(replicates_of("synthetic", 10.0, TINY), "synthetic")
    shares = power.cell(model, maps=5, studies=300, seed=1)["lateral-variance"]
    # Ten times, within a few per cent: the 95 % interval lies wholly above the band 3-5.
    assert power.decisive(shares) >= 0.99
    assert shares[analysis.NOT_REPRODUCED] >= 0.99
    assert shares[analysis.OPPOSITE] == 0.0
    assert sum(shares.values()) == pytest.approx(1.0)


def test_power_rises_with_the_number_of_maps_at_a_moderate_spread(power):
    model = power.scenario_model(replicates_of("synthetic", 1.5, MODERATE), "synthetic")
    cells = power.Power(model, studies=600, seed=2)
    for claim in ("lateral-variance", "iterations"):
        shares = [power.decisive(cells(r)[claim]) for r in (3, 6, 12, 24)]
        assert all(a < b for a, b in itertools.pairwise(shares)), (claim, shares)
        assert shares[-1] - shares[0] > 0.3, (claim, shares)
    found = cells.maps_for(0.8, cap=60)
    assert found["lateral-variance"] is not None and found["lateral-variance"] > 3
    # The search reads the same cells as the table: at the R found the share reaches 80 %, one below it not.
    r = found["iterations"]
    assert power.decisive(cells(r)["iterations"]) >= 0.8 > power.decisive(cells(r - 1)["iterations"])


def test_a_claim_that_never_reaches_the_power_is_above_the_cap(power):
    # A true lateral ratio of 3, the band's edge: the interval never lies wholly outside 3-5, and the
    # estimate falls below 3 (not reproduced ruled out, reproduced too) in about half the studies.
    model = power.scenario_model(replicates_of("synthetic", 3.0, MODERATE), "synthetic")
    found = power.Power(model, studies=200, seed=3).maps_for(0.8, cap=6)
    assert found["lateral-variance"] is None


def test_the_same_seed_gives_the_same_numbers_and_another_seed_others(power, tmp_path, capsys):
    table = replicates_of("synthetic", 1.5, MODERATE)
    path = tmp_path / "replicates.csv"
    table.to_csv(path, index=False)
    outputs = []
    for seed, name in ((5, "a.csv"), (5, "b.csv"), (6, "c.csv")):
        argv = ["--replicates", str(path), "--scenarios", "synthetic", "--maps", "3", "8"]
        power.main(
            [*argv, "--studies", "300", "--seed", str(seed), "--cap", "10", "--csv", str(tmp_path / name)]
        )
        outputs.append((tmp_path / name).read_text())
    assert outputs[0] == outputs[1]
    # Another seed, other shares (not only another seed column).
    shares = [pd.read_csv(tmp_path / name)["share"] for name in ("a.csv", "c.csv")]
    assert not shares[0].equals(shares[1])
    frame = pd.read_csv(tmp_path / "a.csv")
    assert list(frame.columns) == list(power.CSV_COLUMNS)
    assert len(frame) == 3 * 2 * 4
    sums = frame.groupby(["claim", "maps"])["share"].sum()
    np.testing.assert_allclose(sums, 1.0)
    printed = capsys.readouterr().out
    assert "R for 80 %" in printed and "run time" in printed and "taken as true" in printed


def test_each_simulated_study_gets_the_verdicts_assess_gives_it(power):
    # The script's verdicts are those of ite.study.claims.assess on a study of the same per-map means.
    # Three truths, so that the studies' verdicts differ: lateral ratios 4, 1.5 and 0.5; iterations
    # equal, fewer and more with the modification; max forward equal, farther and shorter. The
    # lateral spread is small enough for a 90 % interval inside 3-5 at five maps, large enough to miss.
    rng = np.random.default_rng(9)
    spreads = dict(MODERATE, lateral_variance=0.12)
    draws = []
    for lateral, iterations, forward in ((4.0, 1.0, 1.0), (1.5, 1.3, 0.9), (0.5, 0.7, 1.1)):
        table = replicates_of("s", lateral, spreads, iterations_ratio=iterations, forward_ratio=forward)
        draws.append(power.draw(power.scenario_model(table, "s"), 5, 12, rng))
    original = np.concatenate([d[0] for d in draws])
    modified = np.concatenate([d[1] for d in draws])
    judged = power.verdicts(original, modified)
    # With two maps or more the verdict reads only the map-level figures, not statistics.csv's.
    statistics = pd.DataFrame(
        [{"damage": analysis.ALL, "metric": m} for m in analysis.METRICS],
        columns=list(analysis.STATISTICS_COLUMNS),
    )
    for study in range(len(judged)):
        rows = []
        for variant, means in (("original", original[study]), ("modified", modified[study])):
            for map_seed, (lateral, iterations, forward) in enumerate(means):
                rows.append(
                    {
                        "variant": variant,
                        "map_seed": map_seed,
                        "damage": "leg-1",
                        "seed": 0,
                        "iterations": iterations,
                        "stopped_by": "ratio",
                        "best_performance": 0.1,
                        "forward_distance": forward,
                        "max_forward": forward,
                        "lateral_variance": lateral,
                        "valid": True,
                    }
                )
        summary = analysis.summary_frame(rows)
        assessed = claims.assess(summary, statistics, "t-welch")
        assert [a.verdict for a in assessed] == list(judged[study]), study
    # The check means something only if the studies disagree among themselves.
    kinds = [len(set(judged[:, k])) for k in range(3)]
    assert kinds[0] == 4 and min(kinds) >= 3, kinds


def test_the_verdicts_follow_the_projects_rule_whatever_it_says(power, monkeypatch):
    # A stand-in rule with the same signature: claim 1 reproduced when its 90 % interval lies inside
    # 3-5, inconclusive otherwise; the script's shares follow it, not a rule of its own.
    calls = []

    def rule(metric, ratio, ci_low, ci_high, eq_low, eq_high, shown):
        calls.append(metric)
        if metric == "lateral_variance" and 3.0 <= eq_low and eq_high <= 5.0:
            return analysis.REPRODUCED
        return analysis.INCONCLUSIVE

    monkeypatch.setattr(analysis, "claim_verdict", rule)
    ten = power.scenario_model(replicates_of("synthetic", 10.0, TINY), "synthetic")
    four = power.scenario_model(replicates_of("synthetic", 10.0, TINY), "synthetic", target_ratio=4.0)
    assert power.decisive(power.cell(ten, 5, 100, seed=1)["lateral-variance"]) == 0.0
    assert power.cell(four, 5, 100, seed=1)["lateral-variance"][analysis.REPRODUCED] >= 0.99
    assert set(calls) == set(power.METRICS) and len(calls) == 2 * 100 * 3


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--scenarios", "no-such-scenario"], "unknown scenario 'no-such-scenario'"),
        (["--replicates", "/no/such/replicates.csv"], "no replicates table at /no/such/replicates.csv"),
        (["--maps", "1", "5"], "R must be at least 2"),
        (["--studies", "0"], "--studies must be at least 1"),
    ],
)
def test_bad_input_is_one_clear_line_and_a_non_zero_exit(power, argv, message, capsys):
    with pytest.raises(SystemExit) as raised:
        power.main(argv)
    code = raised.value.code
    # argparse exits 2 and writes to stderr; a PowerError exits with its message.
    text = code if isinstance(code, str) else capsys.readouterr().err
    assert code != 0 and code is not None
    assert message in text
