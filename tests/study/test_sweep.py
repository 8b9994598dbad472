"""Eq 7's penalty weight as one knob: the setting, its points, lambda* by hand, and that it is one knob."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import per_map_rows
from scipy import stats

from ite.adapt.experiments import run_experiment
from ite.qd import shipped
from ite.qd.elites import load_elites
from ite.qd.map_build import build_map
from ite.settings import ConfigError, FitnessSettings, MapElitesSettings, Settings, length_unit
from ite.study import design, sweep

ROOT = Path(__file__).resolve().parents[2]


def config_of(*files):
    """The main config with ``files`` layered on it (top-level keys and sections merged one level deep)."""
    merged = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for name in files:
        for key, value in yaml.safe_load((ROOT / "config" / name).read_text()).items():
            merged[key] = (
                {**merged[key], **value} if isinstance(value, dict) and key != "scenarios" else value
            )
    return merged


# --- the setting ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("given", "kept", "scale"),
    [("m", "m", 1.0), ("dm", "dm", 10.0), (100, "cm", 100.0), (1000.0, "mm", 1000.0), (3.16, 3.16, 3.16)],
)
def test_a_unit_is_a_name_or_units_per_metre_and_a_named_scale_is_its_name(given, kept, scale):
    fitness = FitnessSettings(length_unit=given)
    assert fitness.length_unit == kept and fitness.unit_scale == scale
    assert FitnessSettings(length_unit=100) == FitnessSettings(length_unit="cm")


def test_the_penalty_weight_by_hand():
    # lambda = s w_v / w_d: metres 0.4 / 0.6, decimetres ten times that, weights 0.8 / 0.2 in metres 0.25.
    assert FitnessSettings().penalty_weight == pytest.approx(2 / 3)
    assert FitnessSettings(length_unit="dm").penalty_weight == pytest.approx(20 / 3)
    assert FitnessSettings(length_unit=31.6).penalty_weight == pytest.approx(31.6 * 2 / 3)
    assert FitnessSettings(0.8, 0.2, "m").penalty_weight == pytest.approx(0.25)
    assert FitnessSettings(0.6, 40.0, "m").penalty_weight == pytest.approx(
        FitnessSettings().penalty_weight * 100
    )
    assert FitnessSettings(0.0, 0.4).penalty_weight == math.inf


@pytest.mark.parametrize("bad", [0, -3.16, "ten", "furlong", True, math.inf, math.nan, None])
def test_a_bad_unit_is_refused_naming_the_key_and_what_it_accepts(bad):
    with pytest.raises(ConfigError, match=r"fitness\.length_unit must be one of m, dm, cm, mm or a number"):
        length_unit(bad)
    with pytest.raises(ConfigError, match="units per metre > 0"):
        Settings.from_mapping({"fitness": {"length_unit": bad}})


def test_every_shipped_map_is_found_by_the_identity_its_config_asks_for():
    # The whole robustness study plans every shipped map under the name the manifest records (its
    # Pareto maps: the Pareto check's config), and each map checks out when restored by that identity.
    entries = shipped.read_manifest(ROOT / "maps")
    assert len(entries) >= 21
    # The base's map-seed-0 maps are named plainly in a study ("original"), by their hash in maps/.
    planned = {
        spec.identity.name(): spec.identity
        for config in ("robustness.yaml", "robustness-pareto.yaml")
        for spec in design.plan(config_of(config)).maps.values()
    }
    for name, entry in entries.items():
        assert name in planned, name
        assert shipped.find(entries, planned[name]) is entry
        shipped.verify(ROOT / "maps", entry)
    # A unit given as its number of units per metre asks for the same maps.
    numeric = config_of("robustness.yaml")
    numeric["scenarios"] = {"cm-as-number": {"fitness": {"length_unit": 100}}}
    cm = design.plan(config_of("robustness.yaml"))
    assert set(design.plan(numeric).maps) <= set(cm.maps)


# --- the points of the sweep ---------------------------------------------------------------


def test_the_points_are_the_scenarios_that_change_only_the_fitness():
    points = sweep.points_frame(sweep.penalty_points(design.plan(config_of("robustness.yaml"))))
    # The placebo changes no fitness but is no point; paper and unit-24 have ten maps, the rest five.
    assert points["scenario"].tolist() == [
        "no-penalty",
        "weights-0.8-0.2",
        "paper",
        "unit-3.16",
        "unit-dm",
        "unit-24",
        "unit-31.6",
        "unit-cm",
        "unit-mm",
    ]
    assert points["penalty_weight"].tolist() == pytest.approx(
        [0.0, 0.25, 2 / 3, 2.1067, 20 / 3, 16.0, 21.067, 66.67, 666.7], rel=1e-3
    )
    # The zero dose keeps w_d but has no log lambda; the weights point has another w_d.
    assert points["on_curve"].tolist() == [False, False] + [True] * 7
    assert points["length_unit"].tolist()[3:6] == ["1/3.16 m", "dm", "1/24 m"]
    # No scenarios, no points: the base is no point of a sweep.
    assert sweep.penalty_points(design.plan(config_of())) == []


def test_the_points_of_extracted_maps_are_a_second_curve_of_their_own():
    config = config_of()
    pareto = {"maps": {"source": "pareto"}}
    config["scenarios"] = {
        "paper": {},
        "unit-cm": {"fitness": {"length_unit": "cm"}},
        "paper-pareto": pareto,
        "cm-pareto": {"fitness": {"length_unit": "cm"}, **pareto},
        "none-pareto": {"fitness": {"w_variance": 0}, **pareto},
        "rho-pareto": {"adaptation": {"length_scale": 0.4}, **pareto},  # more than its fitness
    }
    plan = design.plan(config)
    names = [p.scenario for p in sweep.penalty_points(plan)]
    assert names == ["paper", "unit-cm"]
    extracted = sweep.points_frame(sweep.penalty_points(plan, source="pareto"))
    assert extracted["scenario"].tolist() == ["none-pareto", "paper-pareto", "cm-pareto"]
    assert extracted["on_curve"].tolist() == [False, True, True]


def two_points(deviations=(-0.1, 0.0, 0.1)):
    # lambda 1 and 100; per-map log ratios log 2 + d and log 8 + d (the same d per map seed).
    d = np.array(deviations)
    replicates = pd.concat(
        [
            per_map_rows("a", np.exp(math.log(2) + d), np.ones(len(d))),
            per_map_rows("b", np.exp(math.log(8) + d), np.ones(len(d))),
        ]
    )
    points = pd.DataFrame({"scenario": ["a", "b"], "penalty_weight": [1.0, 100.0], "on_curve": [True, True]})
    return replicates, points


def test_lambda_star_and_its_paired_interval_by_hand():
    # log 4 lies halfway between log 2 and log 8: lambda* = 10. Along the segment the per-map
    # log ratio is (1 - w)(log 2 + d) + w (log 8 + d) = (1 + 2w) log 2 + d, so its standard error
    # is sd(d) / sqrt(3) at every w, and the accepted w satisfy |2w - 1| log 2 <= t se.
    replicates, points = two_points()
    star = sweep.lambda_star(replicates, points, method="t-paired", grid=20001)
    assert star["estimate"] == pytest.approx(10.0)
    se = np.std([-0.1, 0.0, 0.1], ddof=1) / math.sqrt(3)
    reach = stats.t.ppf(0.975, 2) * se / (2 * math.log(2))
    assert star["ci_low"] == pytest.approx(10 ** (2 * (0.5 - reach)), rel=1e-3)
    assert star["ci_high"] == pytest.approx(10 ** (2 * (0.5 + reach)), rel=1e-3)
    assert (star["bracket_low"], star["bracket_high"], star["crossings"]) == ("a", "b", 1)
    assert not star["below_range"] and not star["above_range"]


def test_lambda_star_by_welch_counts_the_shared_original_maps_once():
    # Welch: the original maps' log means vary by d (shared by both points), the modified ones
    # not at all, so the standard error is sd(d) / sqrt(3) with 2 degrees of freedom, as paired.
    replicates, points = two_points()
    paired = sweep.lambda_star(replicates, points, method="t-paired", grid=20001)
    welch = sweep.lambda_star(replicates, points, method="t-welch", grid=20001)
    assert welch["estimate"] == pytest.approx(10.0)
    assert (welch["ci_low"], welch["ci_high"]) == (
        pytest.approx(paired["ci_low"], rel=1e-3),
        pytest.approx(paired["ci_high"], rel=1e-3),
    )


def test_a_wide_interval_says_it_reaches_the_end_of_the_measured_range():
    replicates, points = two_points((-1.5, 0.0, 1.5))
    star = sweep.lambda_star(replicates, points, method="t-paired")
    assert star["estimate"] == pytest.approx(10.0)
    assert star["below_range"] and star["above_range"]
    assert star["ci_low"] == pytest.approx(1.0) and star["ci_high"] == pytest.approx(100.0)


def test_no_crossing_within_the_range_gives_no_estimate():
    replicates, points = two_points()
    star = sweep.lambda_star(replicates, points, target=20.0, method="t-paired")
    assert math.isnan(star["estimate"]) and star["crossings"] == 0
    assert math.isnan(star["ci_low"])  # 20 lies far above both points' intervals
    one = sweep.lambda_star(replicates[replicates.scenario == "a"], points, method="t-paired")
    assert math.isnan(one["estimate"]) and one["points"] == "a"


def curve_of(ratios, weights, on_curve=None, deviations=(-0.1, 0.0, 0.1)):
    # One point per ratio: its scenario "p{k}", per-map ratios ratio * exp(d), modified means 1.
    d = np.array(deviations)
    names = [f"p{k}" for k in range(len(ratios))]
    replicates = pd.concat(
        [
            per_map_rows(name, ratio * np.exp(d), np.ones(len(d)))
            for name, ratio in zip(names, ratios, strict=True)
        ]
    )
    on_curve = [True] * len(ratios) if on_curve is None else on_curve
    points = pd.DataFrame({"scenario": names, "penalty_weight": weights, "on_curve": on_curve})
    return replicates, points


def test_lambda_star_brackets_the_segment_it_crosses_and_leaves_off_curve_points_out():
    # Ratios 2, 3, 6 at lambda 1, 10, 100: four-fold lies between 3 and 6, at
    # log10 lambda* = 1 + log(4/3) / log 2. The off-curve point (ratio 8 at lambda 0.5) would
    # put a crossing below lambda 1 if it were joined to the curve.
    replicates, points = curve_of([8.0, 2.0, 3.0, 6.0], [0.5, 1.0, 10.0, 100.0], [False, True, True, True])
    star = sweep.lambda_star(replicates, points, method="t-paired")
    assert star["estimate"] == pytest.approx(10 ** (1 + math.log(4 / 3) / math.log(2)))
    assert (star["bracket_low"], star["bracket_high"], star["crossings"]) == ("p2", "p3", 1)
    assert star["points"] == "p1;p2;p3" and star["lambda_min"] == pytest.approx(1.0)
    assert star["ci_low"] < star["estimate"] < star["ci_high"]
    assert not star["below_range"] and not star["above_range"]


def test_a_curve_that_crosses_four_fold_more_than_once_gives_the_first_crossing_and_counts_them():
    # Ratios 2, 8, 2, 8 at lambda 1, 10, 100, 1000 cross log 4 halfway along each segment.
    replicates, points = curve_of([2.0, 8.0, 2.0, 8.0], [1.0, 10.0, 100.0, 1000.0])
    star = sweep.lambda_star(replicates, points, method="t-welch")
    assert star["estimate"] == pytest.approx(10**0.5)
    assert (star["bracket_low"], star["bracket_high"], star["crossings"]) == ("p0", "p1", 3)
    # The interval is the hull of every accepted lambda: it runs past the last crossing.
    assert star["ci_high"] > 10**2.5


def test_the_sweep_table_and_the_nearest_point():
    points = pd.DataFrame(
        {
            "scenario": ["paper", "unit-dm", "w"],
            "length_unit": ["m", "dm", "m"],
            "unit_scale": [1.0, 10.0, 1.0],
            "w_distance": [0.6, 0.6, 0.8],
            "w_variance": [0.4, 0.4, 0.2],
            "penalty_weight": [2 / 3, 20 / 3, 0.25],
            "on_curve": [True, True, False],
        }
    )
    claims = pd.DataFrame(
        {
            "scenario": ["paper", "unit-dm", "other"],
            "metric": "lateral_variance",
            "ratio": [1.5, 3.9, 1.0],
            "ci_low": [1.1, 3.0, 0.9],
            "ci_high": [2.1, 5.0, 1.1],
            "verdict": ["not reproduced", "reproduced", "inconclusive"],
            "n_maps": 5,
            "eq_low": [1.2, 3.1, 0.92],
            "eq_high": [1.9, 4.9, 1.08],
        }
    )
    table = sweep.sweep_table(claims, points)
    assert list(table.columns) == list(sweep.SWEEP_COLUMNS)
    # The 90 % interval the rules of claims 1 and 2 read travels with each point.
    assert table[["eq_low", "eq_high"]].values.tolist() == [[1.2, 1.9], [3.1, 4.9]]
    assert table["scenario"].tolist() == ["paper", "unit-dm"]  # "w" has no claims; "other" is no point
    assert sweep.nearest_point(points, 8.5) == "unit-dm"
    assert sweep.nearest_point(points, 3.0) == "unit-dm"  # nearer in log lambda, nearer "paper" in lambda
    assert sweep.nearest_point(points, 0.3) == "paper"  # the off-curve point is never the nearest
    assert sweep.nearest_point(points, math.nan) == ""


def zero_dose_study():
    # The zero dose "none" (3 maps) and the curve point "m" (5 maps) share original maps 0-2; the
    # original maps' log means are d_s (maps 3 and 4 far off, so using them would show), the zero
    # dose's modified ones -log 2 + a_s, the point's -log 8 + b_s, a and b of mean 0.
    a, b = np.array([-0.2, 0.0, 0.2]), np.array([-0.3, -0.1, 0.0, 0.1, 0.3])
    d = np.array([0.1, -0.1, 0.0, 3.0, 3.0])
    replicates = pd.concat(
        [
            per_map_rows("none", np.exp(d[:3]), np.exp(-math.log(2) + a)),
            per_map_rows("m", np.exp(d), np.exp(-math.log(8) + b)),
            per_map_rows("other-weights", np.exp(d[:3]), np.exp(a)),
        ]
    )
    points = pd.DataFrame(
        {
            "scenario": ["none", "other-weights", "m"],
            "w_distance": [0.6, 0.8, 0.6],
            "penalty_weight": [0.0, 0.0, 2 / 3],
            "on_curve": [False, False, True],
        }
    )
    return replicates, points, a, b


def test_the_zero_dose_share_and_the_penalty_s_own_effect_by_hand():
    replicates, points, a, b = zero_dose_study()
    table = sweep.zero_dose_table(replicates, points, level=0.95)
    assert list(table.columns) == list(sweep.ZERO_DOSE_COLUMNS)
    # Only the zero dose of the curve's w_d (0.6) is set against the curve: "other-weights" has w_d 0.8.
    (row,) = table.to_dict("records")
    assert (row["zero_dose"], row["point"], row["metric"]) == ("none", "m", "lateral_variance")
    assert (row["n_zero"], row["n_point"], row["n_original"]) == (3, 5, 3)
    # Over the shared original maps 0-2 (mean log 0): ratios 2 and 8, so log 2 / log 8 = 1/3 of the
    # point's log ratio comes without a penalty, and the penalty itself lowers the variance 4-fold.
    assert row["ratio_zero"] == pytest.approx(2.0)
    assert row["ratio_point"] == pytest.approx(8.0)
    assert row["share"] == pytest.approx(1 / 3)
    assert row["penalty_ratio"] == pytest.approx(4.0)
    va, vb = np.var(a, ddof=1) / 3, np.var(b, ddof=1) / 5
    df = (va + vb) ** 2 / (va**2 / 2 + vb**2 / 4)
    reach = stats.t.ppf(0.975, df) * math.sqrt(va + vb)
    assert row["penalty_low"] == pytest.approx(4.0 * math.exp(-reach))
    assert row["penalty_high"] == pytest.approx(4.0 * math.exp(reach))


def test_without_a_zero_dose_or_a_curve_the_zero_dose_table_is_empty_with_its_columns():
    replicates, points, _, _ = zero_dose_study()
    for kept in (["other-weights", "m"], ["none", "other-weights"]):
        table = sweep.zero_dose_table(replicates, points[points["scenario"].isin(kept)])
        assert table.empty and list(table.columns) == list(sweep.ZERO_DOSE_COLUMNS)


# --- one knob ------------------------------------------------------------------------------


def test_the_same_lambda_in_other_units_and_weights_gives_the_same_map_and_the_same_adaptation(tmp_path):
    # Centimetres with 0.6 / 0.4 and metres with 0.6 / 40: lambda = 66.7 in both. MAP-Elites ranks
    # one fitness within a cell, so the elites are the same; the fitness differs by the factor
    # s = 100 alone, and with gp_units: metres M-BOA sees the same numbers in both.
    budget = MapElitesSettings(evaluations=1280, random_init=256, batch_size=256, checkpoint_every=1280)
    centimetres = Settings(fitness=FitnessSettings(0.6, 0.4, "cm"), map_elites=budget)
    metres = Settings(fitness=FitnessSettings(0.6, 40.0, "m"), map_elites=budget)
    assert centimetres.fitness.penalty_weight == pytest.approx(metres.fitness.penalty_weight)
    frames = {}
    for name, settings in (("cm", centimetres), ("m", metres)):
        build_map("modified", None, 0, tmp_path / name, settings, progress=False)
        frames[name] = load_elites(tmp_path / name / "map.csv", settings)
    cm, m = frames["cm"], frames["m"]
    assert len(cm) == len(m) > 100
    assert np.array_equal(cm.cells, m.cells) and np.array_equal(cm.params, m.params)
    np.testing.assert_allclose(cm.performance, 100 * m.performance, rtol=1e-12)
    short = replace(centimetres.adaptation, max_trials=6)
    for damage, seed in (("leg-1", 0), ("leg-4", 1)):
        a = run_experiment(cm, damage, seed, replace(centimetres, adaptation=short))
        b = run_experiment(m, damage, seed, replace(metres, adaptation=short))
        assert [t.cell for t in a.trials] == [t.cell for t in b.trials] and a.stopped_by == b.stopped_by
        # The trials record the posterior and the measurement in the map's own fitness units.
        np.testing.assert_allclose([t.mu for t in a.trials], [100 * t.mu for t in b.trials], rtol=1e-9)
        np.testing.assert_allclose(
            [t.measurement.performance for t in a.trials],
            [100 * t.measurement.performance for t in b.trials],
            rtol=1e-9,
        )


def three_points(middle_ratio):
    # lambda 1, 10 and 100; per-map log ratios log 2 + d, log middle + d and log 8 + d.
    replicates, points = two_points()
    d = np.array([-0.1, 0.0, 0.1])
    middle = per_map_rows("c", np.exp(math.log(middle_ratio) + d), np.ones(len(d)))
    points = pd.DataFrame(
        {"scenario": ["a", "c", "b"], "penalty_weight": [1.0, 10.0, 100.0], "on_curve": [True, True, True]}
    )
    return pd.concat([replicates, middle]), points


@pytest.mark.parametrize(("middle_ratio", "inside"), [(3.5, True), (3.0, False)])
def test_a_held_out_point_against_its_neighbours_interpolation_by_hand(middle_ratio, inside):
    # Halfway in log lambda the neighbours interpolate log 4, standard error sd(d) / sqrt(3) = 0.0577
    # with 2 degrees of freedom: the interval reaches t * se = 0.248 either side. log(4 / 3.5) = 0.134
    # lies inside it, log(4 / 3) = 0.288 does not.
    replicates, points = three_points(middle_ratio)
    held = sweep.held_out_point(replicates, points, "c", method="t-paired")
    reach = stats.t.ppf(0.975, 2) * 0.1 / math.sqrt(3)
    assert held["between"] == "a;b" and held["penalty_weight"] == pytest.approx(10.0)
    assert held["interpolated"] == pytest.approx(4.0)
    assert (held["interpolated_low"], held["interpolated_high"]) == (
        pytest.approx(4 * math.exp(-reach)),
        pytest.approx(4 * math.exp(reach)),
    )
    assert held["measured"] == pytest.approx(middle_ratio)
    assert held["measured_low"] == pytest.approx(middle_ratio * math.exp(-reach))
    assert held["measured_inside"] is inside
    # Without c, lambda* is 10 (test_lambda_star_and_its_paired_interval_by_hand), c's own lambda.
    assert held["star_without"] == pytest.approx(10.0) and held["lambda_inside"]


def test_an_end_of_the_curve_or_a_point_off_it_cannot_be_held_out():
    replicates, points = three_points(4.0)
    assert sweep.held_out_point(replicates, points, "a") is None
    assert sweep.held_out_point(replicates, points, "b") is None
    assert sweep.held_out_point(replicates, points, "elsewhere") is None
