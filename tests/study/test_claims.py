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
    return summary, table, {a.metric: a for a in claims.assess(summary, table, "t-paired")}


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
    # Two maps of both signs: the sign-flip p is 2 / 2^2 = 0.5 whatever the spread.
    assert lateral.p_signflip == pytest.approx(0.5)


def test_the_welch_interval_by_hand_beside_the_paired_one(assessed):
    # Lateral variance: per-map log means of the original log(0.025), log(0.015), of the
    # modified log(0.01) twice (variance 0). Welch: se = sd_o / sqrt(2), df = (2-1)(s_o^2)^2/(s_o^4) = 1.
    _, _, by_metric = assessed
    lateral = by_metric["lateral_variance"]
    logs = np.log([0.025, 0.015])
    se = np.std(logs, ddof=1) / math.sqrt(2)
    half = stats.t.ppf(0.975, 1) * se
    centre = logs.mean() - math.log(0.01)
    assert lateral.t_welch.df == pytest.approx(1.0)
    assert (lateral.t_welch.low, lateral.t_welch.high) == (
        pytest.approx(math.exp(centre - half)),
        pytest.approx(math.exp(centre + half)),
    )
    # The paired differences have the same spread here (the modified side is constant).
    assert lateral.t_paired.low == pytest.approx(lateral.t_welch.low)


def test_holm_over_the_three_claims_is_the_primary_p(assessed):
    _, _, by_metric = assessed
    raw = [by_metric[m].p_maps for m in ("lateral_variance", "iterations", "max_forward")]
    # By hand: sort, scale by 3, 2, 1, accumulate the maximum, cap at 1.
    order = np.argsort(raw)
    scaled = np.minimum(1, np.array([3, 2, 1]) * np.sort(raw))
    expected = np.empty(3)
    expected[order] = np.maximum.accumulate(scaled)
    got = [by_metric[m].p_holm for m in ("lateral_variance", "iterations", "max_forward")]
    assert got == pytest.approx(expected)


def test_an_effect_is_shown_by_the_primary_p_not_the_raw_one(assessed):
    # The lateral variance's estimate 1.94 lies between 1 and 3 in both cases; only the p differs.
    _, _, by_metric = assessed
    lateral = dataclasses.replace(by_metric["lateral_variance"], ci_low=1.2, ci_high=2.9)
    raw_only = dataclasses.replace(lateral, p_maps=0.03, p_holm=0.09)  # significant alone, not after Holm
    assert not raw_only.shown
    assert dataclasses.replace(lateral, p_maps=0.03, p_holm=0.04).shown
    # A ratio of 4 [3.2, 5.1] with its 90 % interval inside 3-5: four-fold is shown by the two
    # one-sided tests, whatever the test against 1 says.
    four = dataclasses.replace(
        lateral, ratio=4.0, ci_low=3.2, ci_high=5.1, eq_low=3.4, eq_high=4.8, p_maps=0.01
    )
    assert dataclasses.replace(four, p_holm=0.06).verdict == "reproduced"
    assert dataclasses.replace(four, p_holm=0.03).verdict == "reproduced"
    # The opposite is an effect the other way, which the primary p decides: 0.5 [0.3, 0.8].
    higher = dataclasses.replace(lateral, ratio=0.5, ci_low=0.3, ci_high=0.8, eq_low=0.33, eq_high=0.75)
    assert dataclasses.replace(higher, p_maps=0.01, p_holm=0.06).verdict == "not reproduced"
    assert dataclasses.replace(higher, p_maps=0.01, p_holm=0.03).verdict == "opposite"


def test_equivalence_of_iterations_by_hand(assessed):
    _, _, by_metric = assessed
    iterations = by_metric["iterations"]
    logs = [math.log(1.25), math.log(0.8)]
    _, low, high = t_interval(logs, 0.90)
    assert iterations.ratio == pytest.approx(1.0)
    assert (iterations.eq_low, iterations.eq_high) == (pytest.approx(low), pytest.approx(high))
    # Contains 1 but far wider than 0.8-1.25: neither equivalent nor an effect: inconclusive.
    assert iterations.verdict == "inconclusive" and not iterations.agrees and not iterations.equivalent
    note = claims.verdict_note(iterations)
    assert "does not lie inside 0.8-1.25" in note and "no effect shown" in note


def equivalence_summary(spread):
    """Five maps: the original's iterations 10 in every map, the modified's 10 exp(spread k), k = -2..2."""
    rows = []
    for map_seed, k in enumerate(range(-2, 3)):
        for variant, value in (("original", 10.0), ("modified", 10.0 * math.exp(spread * k))):
            rows.append(
                {
                    "variant": variant, "map_seed": map_seed, "damage": "leg-1", "seed": 0,
                    "iterations": value, "stopped_by": "ratio", "best_performance": 0.1,
                    "forward_distance": 0.5, "max_forward": 0.5, "lateral_variance": 0.01, "valid": True,
                }
            )  # fmt: skip
    return analysis.summary_frame(rows)


def test_an_equivalence_shown_by_the_90_interval_but_not_by_the_95_comes_out_true():
    # sd of the modified log means a sqrt(10/4); se = sd / sqrt(5) = 0.09 with a = 0.1273;
    # t(0.95, 4) = 2.13185 and t(0.975, 4) = 2.77645: 90 % exp(+-0.1919) = [0.8254, 1.2115]
    # lies inside 0.8-1.25, 95 % exp(+-0.2499) = [0.7789, 1.2839] does not.
    a = 0.09 * math.sqrt(5) / math.sqrt(10 / 4)
    summary = equivalence_summary(a)
    table = analysis.statistics_table(summary, resamples=200)
    iterations = claims.assess(summary, table)[1]
    assert (iterations.eq_low, iterations.eq_high) == (
        pytest.approx(0.82541, abs=1e-4),
        pytest.approx(1.21153, abs=1e-4),
    )
    assert (iterations.ci_low, iterations.ci_high) == (
        pytest.approx(0.77887, abs=1e-4),
        pytest.approx(1.28392, abs=1e-4),
    )
    assert iterations.equivalent and iterations.verdict == "reproduced" and iterations.agrees
    claims_table, _, _ = robustness.claims_table({"s": summary}, {"s": table})
    row = claims_table[claims_table.metric == "iterations"].iloc[0]
    assert bool(row.equivalent) and row.verdict == "reproduced" and bool(row.agrees)
    # Twice the spread: the 90 % interval leaves the band.
    wider = equivalence_summary(2 * a)
    assert not claims.assess(wider, analysis.statistics_table(wider, resamples=200))[1].equivalent


def test_one_map_is_judged_conditionally(assessed):
    summary, _, _ = assessed
    one = summary[summary.map_seed == 0]
    table = analysis.statistics_table(one, resamples=300)
    lateral = claims.assess(one, table)[0]
    assert lateral.conditional and math.isnan(lateral.ci_low) and lateral.n_maps == 1
    row = table[(table.damage == "all") & (table.metric == "lateral_variance")].iloc[0]
    # The conditional interval is all there is: a whole interval between 1 and 3 (ratio 2.5).
    assert row.ratio_ci_low > 1 and row.ratio_ci_high < 3
    assert lateral.verdict == "not reproduced" and lateral.shown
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
    table, replicates, damages = robustness.claims_table(summaries, statistics, "t-paired")
    assert list(table.columns) == list(robustness.CLAIM_COLUMNS)
    assert list(damages.columns) == list(robustness.DAMAGE_COLUMNS) and len(damages) == 2 * 3 * 2
    a = table[(table.scenario == "a") & (table.metric == "lateral_variance")].iloc[0]
    ratio, low, high = t_interval([math.log(2.5), math.log(1.5)])
    assert (a.ratio, a.ci_low, a.ci_high) == (pytest.approx(ratio), pytest.approx(low), pytest.approx(high))
    assert (a.ci_low_paired, a.ci_high_paired) == (pytest.approx(low), pytest.approx(high))
    assert a.pooled_ratio == pytest.approx(2.0) and a.carried_by == "leg-1" and a.ci_method == "t-paired"
    # Scenario b: the modified variant's lateral variance is a quarter everywhere, in both maps.
    b = table[(table.scenario == "b") & (table.metric == "lateral_variance")].iloc[0]
    assert (
        b.ratio == pytest.approx(4.0) and b.ci_low == pytest.approx(4.0) and b.ci_high == pytest.approx(4.0)
    )
    # A zero spread gives no t p, so no effect against 1 is shown; but the 90 % interval is the
    # point 4, inside 3-5, so about four times is.
    assert math.isnan(b.p_replicates) and not bool(b.effect_shown)
    assert (b.eq_low, b.eq_high) == (pytest.approx(4.0), pytest.approx(4.0))
    assert b.verdict == "reproduced" and bool(b.agrees) and b.verdict_study_wide == "reproduced"
    # effect_shown is the primary p below alpha, row by row.
    assert table.effect_shown.tolist() == [bool(p < 0.05) for p in table.p_holm_scenario.fillna(1.0)]
    per_map = replicates[(replicates.scenario == "a") & (replicates.metric == "lateral_variance")]
    assert per_map.ratio.tolist() == pytest.approx([2.5, 1.5]) and per_map.n_experiments.tolist() == [6, 6]
    # The primary p: Holm over each scenario's own three claims, by hand (NaNs stay out of the family).
    for _, part in table.groupby("scenario"):
        raw = part.p_replicates.to_numpy(float)
        finite = np.flatnonzero(np.isfinite(raw))
        expected = np.full(3, np.nan)
        order = finite[np.argsort(raw[finite])]
        expected[order] = np.maximum.accumulate(
            np.minimum(1, (len(finite) - np.arange(len(finite))) * raw[order])
        )
        np.testing.assert_allclose(part.p_holm_scenario.to_numpy(float), expected)
        assert (part.p_holm_scenario.dropna() > part.p_replicates.dropna()).any()
    iterations = table[table.metric == "iterations"]
    assert iterations.equivalent.tolist() == [False, False]
    assert table[table.metric != "iterations"].equivalent.isna().all()
    assert set(table.verdict) <= set(analysis.VERDICTS)


def holm_by_hand(p_values):
    """Holm's step-down adjustment: the k-th smallest p (from 0) times m - k, kept increasing, at most 1."""
    p_values = np.asarray(p_values, float)
    adjusted, running = np.empty(len(p_values)), 0.0
    for rank, index in enumerate(np.argsort(p_values, kind="stable")):
        running = max(running, min(1.0, (len(p_values) - rank) * p_values[index]))
        adjusted[index] = running
    return adjusted


def test_adding_a_scenario_moves_only_the_study_wide_holm():
    # Scenario b walks farther with the modification on both maps (p about 0.02), so that the
    # study-wide Holm over six tests is not 1 throughout: there is something for it to move.
    names = {"a": summary_of(), "b": summary_of(forward={0: (0.5, 0.7), 1: (0.5, 0.71)})}
    statistics = {n: analysis.statistics_table(s, resamples=200) for n, s in names.items()}
    one, _, _ = robustness.claims_table({"a": names["a"]}, {"a": statistics["a"]})
    two, _, _ = robustness.claims_table(names, statistics)
    first = two[two.scenario == "a"].reset_index(drop=True)
    assert first.p_holm_scenario.tolist() == pytest.approx(one.p_holm_scenario.tolist())
    assert first.verdict.tolist() == one.verdict.tolist()
    # The study-wide Holm is Holm's adjustment over every scenario x claim test of the table.
    assert one.p_replicates_holm.tolist() == pytest.approx(holm_by_hand(one.p_replicates).tolist())
    assert two.p_replicates_holm.tolist() == pytest.approx(holm_by_hand(two.p_replicates).tolist())
    assert (two.p_replicates_holm < 1).sum() >= 2 and (one.p_replicates_holm < 1).sum() >= 2
    # Where scenario a's own adjustment is below 1, a second scenario's three tests raise it.
    moved = (one.p_replicates_holm < 1).to_numpy()
    assert moved.sum() >= 2, "the comparison below needs p values Holm leaves below 1"
    assert (first.p_replicates_holm[moved] > one.p_replicates_holm[moved]).all()


def test_a_check_of_extracted_maps_is_a_holm_family_of_its_own():
    # As above, b has p values Holm moves; as a check it must move none of a's, and be adjusted alone.
    names = {"a": summary_of(), "b": summary_of(forward={0: (0.5, 0.7), 1: (0.5, 0.71)})}
    statistics = {n: analysis.statistics_table(s, resamples=200) for n, s in names.items()}
    alone = {n: robustness.claims_table({n: names[n]}, {n: statistics[n]})[0] for n in names}
    both, _, _ = robustness.claims_table(names, statistics, checks=["b"])
    for name, table in alone.items():
        rows = both[both.scenario == name]
        assert rows.p_replicates_holm.tolist() == pytest.approx(table.p_replicates_holm.tolist())
    text = robustness.verdict_markdown(both, "a test scale.", checks=["b"])
    assert "over all 3 scenario x claim tests of dedicated maps; the 3 tests" in text
    assert "Of 1 scenarios of dedicated maps:" in text and "of the 1 scenarios of maps extracted" in text


def test_the_robustness_verdict_states_the_primary_p_and_every_verdict():
    summaries = {"a": summary_of()}
    statistics = {"a": analysis.statistics_table(summaries["a"], resamples=300)}
    table, _, _ = robustness.claims_table(summaries, statistics)
    text = robustness.verdict_markdown(table, "a test scale.")
    assert "**Primary p**" in text and "Holm over the scenario's three claims" in text
    assert "cannot give p below 0.5" in text  # two maps: the sign-flip floor 2 / 2^2
    assert "conditional on those robots" in text
    section = text[text.index("## iterations") :]
    iterations_row = next(line for line in section.splitlines() if line.startswith("| a |"))
    assert "**inconclusive**" in iterations_row and "does not lie inside 0.8-1.25" in iterations_row
    for claim in analysis.CLAIMS:
        assert f"Rule: {claim['rule']}." in text


def test_the_robustness_verdict_names_a_point_of_the_sweep_by_its_unit_and_lambda():
    summaries = {"unit-x": summary_of(), "rho-x": summary_of()}
    statistics = {name: analysis.statistics_table(frame, resamples=300) for name, frame in summaries.items()}
    table, _, _ = robustness.claims_table(summaries, statistics)
    points = pd.DataFrame(
        [{"scenario": "unit-x", "length_unit": "1/31.6 m", "unit_scale": 31.6, "w_distance": 0.6,
          "w_variance": 0.4, "penalty_weight": 21.07, "on_curve": True}]
    )  # fmt: skip
    text = robustness.verdict_markdown(table, "a test scale.", points=points)
    rows = [line for line in text.splitlines() if line.startswith("| ") and "**" in line]
    assert rows and all(row.startswith(("| 1/31.6 m (lambda 21.1) |", "| rho-x |")) for row in rows)
    assert "unit-x" not in text  # the config name stays in claims.csv, where a reader types it
    # Without the points, every scenario keeps its config name.
    assert "| unit-x |" in robustness.verdict_markdown(table, "a test scale.")


def test_the_study_verdict_is_map_level_with_several_maps(assessed):
    summary, table, _ = assessed
    text = verdict.verdict_markdown(table, summary, claims.assess(summary, table), map_evaluations=600)
    assert "map-level interval" in text and "Conditional on one map" not in text
    assert "**carried by leg-1: without it the estimate points the other way**" in text
    assert "ratio per damage: leg-1 2.83, leg-2 1" in text
    assert "equivalence within 0.8-1.25 (two one-sided tests at 5 %)" in text
    assert "primary p (Holm over the 3 claims)" in text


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
        robustness.MapRecord("modified-seed0-c", ["unit-3.16"], frame("modified", 0, 3.16)),
        robustness.MapRecord("modified", ["paper"], frame("modified", 0)),
    ]
    table = robustness.maps_table(records)
    assert list(table.columns) == list(robustness.MAP_COLUMNS)
    # Sorted by variant, then eq 7's penalty weight: m (0.667), 3.16 (2.11), cm (66.7); then the
    # original. As text the units would run 3.16, cm, m.
    assert table["map"].tolist() == ["modified", "modified-seed0-c", "modified-seed0-b", "original"]
    assert table["best_max_forward"].tolist() == [0.5, 0.5, 0.3, 0.5]
    assert table.set_index("map").loc["original", "scenarios"] == "paper;unit-cm"
    assert table["w_distance"].tolist() == [0.6] * 4 and (table.evaluations == 300).all()


def test_a_lateral_variance_far_beyond_four_times_says_so():
    # Both maps: the modified variant's lateral variance a tenth of the original's.
    summaries = {"a": summary_of(lateral={k: 0.1 for k in LATERAL})}
    statistics = {"a": analysis.statistics_table(summaries["a"], resamples=300)}
    table, _, _ = robustness.claims_table(summaries, statistics)
    row = table[table.metric == "lateral_variance"].iloc[0]
    assert row.ratio == pytest.approx(10.0) and not row.agrees and row.verdict == "not reproduced"
    assert "more than about four times" in robustness.row_note(row)
    assert robustness.headline(row) == "lower by more than 5-fold"


def claims_row(metric, low, high, verdict="inconclusive", **extra):
    row = {"metric": metric, "ratio": (low + high) / 2, "ci_low": low, "ci_high": high, "verdict": verdict}
    row |= {"p_replicates": 0.5, "p_replicates_holm": 1.0, "p_holm_scenario": 0.9, "p_signflip": 0.5}
    row |= {"p_experiments": 0.01, "carried_by": np.nan, "eq_low": low * 1.05, "eq_high": high / 1.05}
    row |= {"equivalent": False} | extra
    return pd.Series(row)


def test_a_scenario_row_says_what_its_interval_and_its_primary_p_show():
    # The paper scenario at R = 5 in metres: an effect smaller than claimed.
    lateral = claims_row("lateral_variance", 1.16, 2.07, p_replicates=0.011, p_holm_scenario=0.032)
    note = robustness.row_note(lateral)
    assert "between 1 and 3" in note
    assert "an effect shown against 1 (p 0.032, Holm over the scenario's 3 claims; raw 0.011" in note
    assert "lower with the modification" in note
    # An unadjusted interval above 1 whose adjusted p shows no effect: said to miss 1 before the
    # adjustment only, never as an effect.
    weak = robustness.row_note(claims_row("lateral_variance", 1.05, 2.30, p_holm_scenario=0.11))
    assert "no effect shown against 1 (p 0.11" in weak
    assert "above 1 before Holm's adjustment only" in weak and "lower with the modification" not in weak
    distance = robustness.row_note(claims_row("max_forward", 1.01, 1.13, p_holm_scenario=0.07))
    assert "lies above 1, but no effect is shown after Holm's adjustment" in distance
    assert "walks farther" not in distance
    equivalent = robustness.row_note(claims_row("iterations", 0.82, 1.32, equivalent=True))
    assert "lies inside 0.8-1.25" in equivalent
    wide = robustness.row_note(claims_row("iterations", 0.7, 1.23))
    assert "does not lie inside 0.8-1.25" in wide


def test_a_lateral_variance_row_says_where_its_90_interval_lies_against_the_band():
    # The rule reads the 90 % interval against 3-5 (two one-sided tests): 4.7 [3.38, 6.52] at five
    # maps has its 90 % interval [3.62, 6.08] reach past 5, so four-fold is not shown.
    past = claims_row("lateral_variance", 3.38, 6.52, ratio=4.7, eq_low=3.62, eq_high=6.08)
    inside = claims_row("lateral_variance", 3.2, 5.1, "reproduced", ratio=4.0, eq_low=3.4, eq_high=4.8)
    assert "the 90 % interval [3.62, 6.08] does not lie inside 3-5" in robustness.row_note(past)
    assert "the 90 % interval [3.4, 4.8] lies inside 3-5" in robustness.row_note(inside)
    assert "inside 3-5" not in robustness.row_note(claims_row("iterations", 0.64, 1.06, ratio=0.83))


def test_a_row_names_the_damages_that_carry_a_claim_and_how():
    several = claims_row("iterations", 0.625, 1.03, carried_by="leg-1;leg-2;leg-4")
    assert (
        "carried by each of leg-1, leg-2, leg-4: without any one of them the estimate leaves 0.8-1.25"
        in robustness.row_note(several)
    )
    one = claims_row("lateral_variance", 0.9, 2.0, carried_by="leg-6")
    assert "carried by leg-6: without it the estimate points the other way" in robustness.row_note(one)
    assert claims.carried_note("max_forward", []) == ""


@pytest.mark.parametrize(
    ("metric", "low", "high", "verdict", "words"),
    [
        ("lateral_variance", 3.2, 5.1, "reproduced", "four-fold: 90 % interval 3.36-4.86 inside 3-5"),
        ("lateral_variance", 8.1, 9.2, "not reproduced", "lower by more than 5-fold"),
        # The primary p (0.9 here) decides "no effect shown", not the unadjusted interval above 1.
        ("lateral_variance", 1.05, 2.3, "not reproduced", "below 3-fold, no effect shown"),
        ("lateral_variance", 0.86, 2.8, "not reproduced", "below 3-fold, no effect shown"),
        ("lateral_variance", 0.7, 3.97, "inconclusive", "90 % interval not inside 3-5, no effect shown"),
        ("lateral_variance", 0.2, 0.5, "opposite", "higher with the modification"),
        ("iterations", 0.85, 1.2, "reproduced", "equivalent: 90 % interval 0.89-1.14 inside 0.8-1.25"),
        ("iterations", 0.5, 0.94, "not reproduced", "more trials with the modification"),
        ("iterations", 0.63, 1.03, "inconclusive", "neither equivalence nor an effect shown"),
        ("max_forward", 1.14, 1.31, "opposite", "the original walks farther"),
        ("max_forward", 0.95, 1.13, "not reproduced", "a gain above 25 % ruled out"),
        ("max_forward", 0.8, 0.9, "reproduced", "the modification walks farther"),
    ],
)
def test_the_headline_says_in_a_few_words_what_the_verdict_rests_on(metric, low, high, verdict, words):
    text = robustness.headline(claims_row(metric, low, high, verdict))
    assert text == words and len(text.split()) <= 10


def test_the_headline_reads_the_effect_from_the_primary_p_at_the_level_given():
    row = claims_row("lateral_variance", 1.05, 2.3, "not reproduced", p_holm_scenario=0.03)
    assert robustness.headline(row) == "below 3-fold, effect shown"
    assert robustness.headline(row, alpha=0.01) == "below 3-fold, no effect shown"
    # An interval that contains 1 with a primary p below alpha (a paired test may disagree): shown.
    assert robustness.headline(claims_row("lateral_variance", 0.9, 2.3, p_holm_scenario=0.01)).endswith(
        ", effect shown"
    )


def test_the_study_wide_verdict_lets_the_study_wide_holm_p_decide_the_effect():
    # unit-mm's trials at five maps: an effect after Holm within the scenario, none study-wide.
    row = claims_row("iterations", 0.57, 0.81, "not reproduced", ratio=0.68, eq_low=0.59, eq_high=0.8)
    row = pd.concat([row, pd.Series({"p_holm_scenario": 0.01, "p_replicates_holm": 0.2, "n_maps": 5})])
    row = row[~row.index.duplicated(keep="last")]
    assert robustness._study_wide_verdict(row, 0.05) == "inconclusive"
    assert robustness._study_wide_verdict(row, 0.25) == "not reproduced"


def test_the_verdict_page_says_where_the_study_wide_verdict_differs_and_which_maps_are_shared():
    summaries = {"a": summary_of(), "b": summary_of()}
    statistics = {name: analysis.statistics_table(s, resamples=300) for name, s in summaries.items()}
    table, _, _ = robustness.claims_table(summaries, statistics)
    table["verdict_study_wide"] = table["verdict"]
    plain = robustness.verdict_markdown(table, "a test scale.")
    assert "deciding instead of the primary" not in plain and "## Maps shared" not in plain
    changed = table.copy()
    at = changed.index[(changed.scenario == "b") & (changed.metric == "iterations")][0]
    changed.loc[at, ["verdict", "verdict_study_wide", "p_replicates_holm"]] = [
        "not reproduced",
        "inconclusive",
        0.2,
    ]
    maps = pd.DataFrame(
        {
            "map": ["original", "original-seed1-x", "modified", "modified-seed1-y", "modified-seed0-z"],
            "variant": ["original", "original", "modified", "modified", "modified"],
            "map_seed": [0, 1, 0, 1, 0],
            "scenarios": ["a;b;c", "a;b;c", "a;b", "a;b", "c"],
        }
    )
    text = robustness.verdict_markdown(changed, "a test scale.", maps=maps)
    primary = robustness._p(changed.loc[at, "p_holm_scenario"])
    assert (
        f"With the study-wide Holm p (0.2) deciding instead of the primary one ({primary}), b would be "
        "**inconclusive** instead of not reproduced."
    ) in text
    assert "- The same 2 original maps (map seeds 0, 1) serve every scenario (3)" in text
    assert "- The same 2 modified maps (map seeds 0, 1) serve a; b:" in text
    assert "serve c" not in text  # a map of one scenario alone is shared with none
