"""Every ``statistics`` option followed: a non-default ``alpha`` and each ``map_interval``.

On a small constructed study (four map seeds, constant values within a
map, so that the per-map means are the values written here), the primary
interval of each method equals scipy's own t-test interval on the per-map
log means (``ttest_rel``, ``ttest_ind`` pooled and Welch), the primary p is
that test's p adjusted by Holm over the three claims, and the distance
claim's primary p lies between 0.05 and 0.2 for two of the methods: at
``alpha`` 0.2 its effect is shown and its verdict, and the headline on it,
change; at 0.05 not. lambda* takes the primary interval's pairing, and the
robustness job passes both options on.
"""

from __future__ import annotations

import math
import runpy
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from helpers import stand_in_map
from scipy import stats

from ite.qd import maps
from ite.study import analysis, claims, robustness, sweep, verdict

SCRIPTS = Path(__file__).resolve().parents[2] / "workflow" / "scripts"
METHODS = ("t-welch", "t-paired", "t-unpaired")
#: Per map seed: (original, modified) lateral variance, iterations and maximum forward distance.
PER_MAP = (
    ((0.010, 0.011), (10, 10), (0.50, 0.58)),
    ((0.012, 0.0115), (9, 10), (0.51, 0.55)),
    ((0.009, 0.0095), (11, 10), (0.49, 0.56)),
    ((0.011, 0.0105), (10, 11), (0.50, 0.52)),
)
METRIC_INDEX = {"lateral_variance": 0, "iterations": 1, "max_forward": 2}


def stand_in_map_1000(path):
    return stand_in_map(path, evaluations=1000)


def summary_of(per_map=PER_MAP, damages=("leg-1", "leg-2"), seeds=2) -> pd.DataFrame:
    """A summary table whose every experiment of a map seed has that seed's values."""
    rows = []
    for map_seed, values in enumerate(per_map):
        lateral, iterations, forward = values
        for damage in damages:
            for seed in range(seeds):
                for index, variant in enumerate(("original", "modified")):
                    rows.append(
                        {
                            "variant": variant,
                            "map_seed": map_seed,
                            "damage": damage,
                            "seed": seed,
                            "iterations": iterations[index],
                            "stopped_by": "ratio",
                            "best_performance": 0.1,
                            "forward_distance": forward[index],
                            "max_forward": forward[index],
                            "lateral_variance": lateral[index],
                            "valid": True,
                        }
                    )
    return analysis.summary_frame(rows)


def scipy_interval(metric: str, method: str, level: float = 0.95, per_map=PER_MAP):
    """(ratio, low, high, p) by scipy's t-tests on the per-map log means of ``metric``."""
    index = METRIC_INDEX[metric]
    log_original = np.log([values[index][0] for values in per_map])
    log_modified = np.log([values[index][1] for values in per_map])
    if method == "t-paired":
        test = stats.ttest_rel(log_original, log_modified)
    else:
        test = stats.ttest_ind(log_original, log_modified, equal_var=method == "t-unpaired")
    interval = test.confidence_interval(level)
    estimate = float(np.mean(log_original - log_modified))
    return math.exp(estimate), math.exp(interval.low), math.exp(interval.high), float(test.pvalue)


def holm_of_three(p_values):
    order = np.argsort(p_values)
    adjusted, running = np.empty(3), 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (3 - rank) * p_values[index]))
        adjusted[index] = running
    return adjusted


@pytest.fixture(scope="module")
def study():
    summary = summary_of()
    return summary, analysis.statistics_table(summary, resamples=200)


def table_of(study, method, alpha):
    summary, statistics = study
    table, _, _ = robustness.claims_table({"x": summary}, {"x": statistics}, method, alpha)
    return table.set_index("metric", drop=False).rename_axis(None)


@pytest.mark.parametrize("method", METHODS)
def test_each_map_interval_is_scipys_t_interval_on_the_per_map_log_means(study, method):
    table = table_of(study, method, 0.05)
    assert set(table["ci_method"]) == {method}
    raw = {}
    for metric in METRIC_INDEX:
        ratio, low, high, p = scipy_interval(metric, method)
        row = table.loc[metric]
        assert (row["ratio"], row["ci_low"], row["ci_high"]) == pytest.approx((ratio, low, high), rel=1e-9)
        assert row["p_replicates"] == pytest.approx(p, rel=1e-9)
        # The equivalence test's 90 % interval is the same method's.
        _, eq_low, eq_high, _ = scipy_interval(metric, method, level=0.90)
        assert (row["eq_low"], row["eq_high"]) == pytest.approx((eq_low, eq_high), rel=1e-9)
        # Both t intervals beside the primary one, whichever it is.
        for other, columns in (("t-paired", "paired"), ("t-welch", "welch")):
            _, other_low, other_high, other_p = scipy_interval(metric, other)
            assert (
                row[f"ci_low_{columns}"],
                row[f"ci_high_{columns}"],
                row[f"p_{columns}"],
            ) == pytest.approx((other_low, other_high, other_p), rel=1e-9)
        raw[metric] = p
    adjusted = holm_of_three(np.array([raw[m] for m in METRIC_INDEX]))
    assert table["p_holm_scenario"].tolist() == pytest.approx(adjusted.tolist(), rel=1e-9)


def test_the_three_methods_give_three_intervals(study):
    highs = {method: table_of(study, method, 0.05).loc["max_forward", "ci_high"] for method in METHODS}
    assert len({round(v, 9) for v in highs.values()}) == 3


@pytest.mark.parametrize("method", ["t-welch", "t-paired"])
def test_alpha_decides_whether_an_effect_is_shown_and_the_verdict_and_headline_follow(study, method):
    strict, loose = table_of(study, method, 0.05), table_of(study, method, 0.2)
    p = strict.loc["max_forward", "p_holm_scenario"]
    assert 0.05 < p < 0.2, "the data must put the distance claim's primary p between the two levels"
    assert loose.loc["max_forward", "p_holm_scenario"] == p  # alpha moves no p
    # At 0.05 no effect is shown and a gain above 25 % is ruled out (the 90 % lower end is above 0.8);
    # at 0.2 the effect is shown, the modification walking farther.
    assert strict.loc["max_forward", "eq_low"] >= analysis.EQUIVALENCE_BAND[0]
    assert strict.loc["max_forward", "verdict"] == analysis.NOT_REPRODUCED
    assert loose.loc["max_forward", "verdict"] == analysis.REPRODUCED
    assert not strict.loc["max_forward", "agrees"] and loose.loc["max_forward", "agrees"]
    assert robustness.headline(strict.loc["max_forward"]) != robustness.headline(loose.loc["max_forward"])
    assert robustness.headline(loose.loc["max_forward"]) == "the modification walks farther"
    # The claims whose p is far above both levels keep their verdicts.
    for metric in ("lateral_variance", "iterations"):
        assert strict.loc[metric, "verdict"] == loose.loc[metric, "verdict"]
    # The words of the verdict pages follow alpha too.
    page = robustness.verdict_markdown(loose.reset_index(drop=True), "a test scale.", 0.2)
    assert "an effect is shown when it is below 0.2" in page
    assert (
        f"an effect shown against 1 (p {p:.2g}" in page
        and f"no effect shown against 1 (p {p:.2g}" not in page
    )
    strict_page = robustness.verdict_markdown(strict.reset_index(drop=True), "a test scale.", 0.05)
    assert f"no effect shown against 1 (p {p:.2g}" in strict_page


def test_the_unpaired_pooled_t_shows_the_effect_at_either_level(study):
    # The pooled t has 2R - 2 degrees of freedom and a smaller p here: its own verdict.
    for alpha in (0.05, 0.2):
        row = table_of(study, "t-unpaired", alpha).loc["max_forward"]
        assert row["p_holm_scenario"] < 0.05 and row["verdict"] == analysis.REPRODUCED


def test_the_study_verdict_page_follows_alpha_and_the_method(study):
    summary, statistics = study
    for method, alpha in (("t-paired", 0.2), ("t-welch", 0.05)):
        assessments = claims.assess(summary, statistics, method, alpha)
        assert {a.method for a in assessments} == {method} and {a.alpha for a in assessments} == {alpha}
        page = verdict.verdict_markdown(statistics, summary, assessments, alpha=alpha)
        assert f"{alpha:g}" in page
        distance = next(a for a in assessments if a.metric == "max_forward")
        assert distance.shown == (alpha == 0.2)


def sweep_study():
    """Two scenarios on eq 7's curve whose lateral-variance ratios bracket 4, and their points."""
    rng = np.random.default_rng(3)
    summaries = {}
    for name, ratio in (("low", 2.0), ("high", 8.0)):
        per_map = []
        for values in PER_MAP:
            original = values[0][0]
            modified = original / ratio * math.exp(0.3 * rng.standard_normal())
            per_map.append(((original, modified), values[1], values[2]))
        summaries[name] = summary_of(tuple(per_map))
    statistics = {name: analysis.statistics_table(s, resamples=100) for name, s in summaries.items()}
    points = pd.DataFrame(
        {
            "scenario": ["low", "high"],
            "length_unit": ["m", "dm"],
            "unit_scale": [1.0, 10.0],
            "w_distance": [0.6, 0.6],
            "w_variance": [0.4, 0.4],
            "penalty_weight": [2 / 3, 20 / 3],
            "on_curve": [True, True],
        }
    )
    return summaries, statistics, points


@pytest.mark.parametrize(
    ("method", "pairing"), [("t-paired", "t-paired"), ("t-welch", "t-welch"), ("t-unpaired", "t-welch")]
)
def test_lambda_star_takes_the_primary_intervals_pairing(method, pairing):
    summaries, statistics, points = sweep_study()
    tables = robustness.study_tables(summaries, statistics, points, {"map_interval": method, "alpha": 0.2})
    star = tables["lambda_star"].iloc[0]
    assert star["method"] == pairing
    assert set(tables["claims"]["ci_method"]) == {method}
    direct = sweep.lambda_star(tables["replicates"], points, method=pairing)
    assert (star["estimate"], star["ci_low"], star["ci_high"]) == pytest.approx(
        (direct["estimate"], direct["ci_low"], direct["ci_high"]), rel=1e-12
    )
    other = sweep.lambda_star(
        tables["replicates"], points, method="t-welch" if pairing == "t-paired" else "t-paired"
    )
    assert star["ci_high"] != pytest.approx(other["ci_high"], rel=1e-6)


def test_the_robustness_job_passes_alpha_and_the_interval_on(tmp_path, monkeypatch):
    summaries, statistics, points = sweep_study()
    paths = {}
    for name in summaries:
        paths[name] = (tmp_path / f"{name}-summary.csv", tmp_path / f"{name}-statistics.csv")
        summaries[name].to_csv(paths[name][0], index=False)
        statistics[name].to_csv(paths[name][1], index=False)
    names = (*robustness.STUDY_TABLES, "maps")
    job = SimpleNamespace(
        input=SimpleNamespace(
            summaries=[str(p[0]) for p in paths.values()],
            statistics=[str(p[1]) for p in paths.values()],
            maps=["m/map.csv"],
        ),
        output=SimpleNamespace(
            **{name: str(tmp_path / f"{name}.csv") for name in names}, verdict=str(tmp_path / "verdict.md")
        ),
        log=[str(tmp_path / "robustness.log")],
        params=SimpleNamespace(
            scenarios=list(summaries),
            config_scenarios=list(summaries),
            placebos=[],
            map_names=["original"],
            map_studies=[list(summaries)],
            map_seeds=[0, 1, 2, 3],
            statistics={"alpha": 0.2, "bootstrap": 100, "seed": 0, "map_interval": "t-paired"},
            points=points.to_dict("records"),
            source_pairs={},
            pareto_points=[],
            curve_maps="dedicated",
            checks=[],
        ),
    )
    monkeypatch.setattr(maps, "load_map", stand_in_map_1000)
    monkeypatch.syspath_prepend(str(SCRIPTS))
    runpy.run_path(str(SCRIPTS / "robustness.py"), init_globals={"snakemake": job}, run_name="__main__")
    written = pd.read_csv(tmp_path / "claims.csv")
    assert set(written["ci_method"]) == {"t-paired"}
    assert pd.read_csv(tmp_path / "lambda_star.csv")["method"].tolist() == ["t-paired"]
    distance = written[written["metric"] == "max_forward"]
    assert (distance["p_holm_scenario"] < 0.2).all() and (distance["verdict"] == analysis.REPRODUCED).all()
    assert "an effect is shown when it is below 0.2" in (tmp_path / "verdict.md").read_text()


def test_the_statistics_job_passes_alpha_the_interval_and_the_bootstrap_on(tmp_path, monkeypatch):
    summary = summary_of()
    # Spread within each map, so that the bootstrap's seed matters.
    noise = np.random.default_rng(0).normal(0.0, 0.1, len(summary))
    summary["max_forward"] = summary["max_forward"] * np.exp(noise)
    summary.to_csv(tmp_path / "summary.csv", index=False)
    options = {"alpha": 0.2, "bootstrap": 150, "seed": 7, "map_interval": "t-paired"}
    job = SimpleNamespace(
        input=SimpleNamespace(summary=str(tmp_path / "summary.csv")),
        output=SimpleNamespace(
            statistics=str(tmp_path / "statistics.csv"), verdict=str(tmp_path / "verdict.md")
        ),
        log=[str(tmp_path / "statistics.log")],
        params=SimpleNamespace(statistics=options, map_evaluations=1000),
    )
    monkeypatch.syspath_prepend(str(SCRIPTS))
    runpy.run_path(str(SCRIPTS / "statistics.py"), init_globals={"snakemake": job}, run_name="__main__")
    written = pd.read_csv(tmp_path / "statistics.csv")
    expected = analysis.statistics_table(pd.read_csv(tmp_path / "summary.csv"), seed=7, resamples=150)
    np.testing.assert_allclose(written["ratio_ci_low"], expected["ratio_ci_low"], rtol=1e-12)
    other_seed = analysis.statistics_table(pd.read_csv(tmp_path / "summary.csv"), seed=8, resamples=150)
    assert not np.allclose(written["ratio_ci_low"], other_seed["ratio_ci_low"])
    page = (tmp_path / "verdict.md").read_text()
    assert "a t-paired interval" in page and "is below 0.2" in page and "alpha = 0.2" in page
