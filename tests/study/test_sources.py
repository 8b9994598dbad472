"""Extracted maps against dedicated ones at the adaptation level: the pairs, the ratios and the verdicts."""

import math

import numpy as np
import pandas as pd
import pytest
from helpers import per_map_rows
from scipy import stats

from ite.study import sources
from ite.study.design import plan


def study(**scenarios):
    base = {
        "variants": ["original", "modified"],
        "damages": ["leg-1"],
        "seeds": 1,
        "map_seed": 0,
        "map_seeds": 2,
    }
    return plan({**base, "scenarios": scenarios})


def test_a_pareto_scenario_is_paired_with_the_dedicated_scenario_that_differs_in_its_maps_alone():
    pareto = {"maps": {"source": "pareto"}}
    pairs = sources.source_pairs(
        study(
            paper={},
            cm={"fitness": {"length_unit": "cm"}},
            **{
                "paper-pareto": pareto,
                "cm-pareto": {"fitness": {"length_unit": "cm"}, **pareto},
                # No dedicated twin: millimetres are not run from dedicated maps, nor the length scale.
                "mm-pareto": {"fitness": {"length_unit": "mm"}, **pareto},
                "rho-pareto": {"adaptation": {"length_scale": 0.4}, **pareto},
                # Another number of map seeds still has a twin: the seeds both have are compared.
                "paper-pareto-3": {"map_seeds": 3, **pareto},
                # A placebo's second arm is original maps of other seeds: never a twin, nor paired.
                "placebo": {"placebo": {"map_seed": 2}},
                "placebo-pareto": {"placebo": {"map_seed": 4}, **pareto},
            },
        )
    )
    assert pairs == {"paper-pareto": "paper", "cm-pareto": "cm", "paper-pareto-3": "paper"}
    # A placebo has the base's settings, yet is no twin even when it is the only dedicated scenario.
    alone = study(placebo={"placebo": {"map_seed": 2}}, **{"paper-pareto": pareto})
    assert sources.source_pairs(alone) == {}


def test_scenarios_of_extracted_maps_are_checks_only_beside_a_study_of_dedicated_maps():
    pareto = {"maps": {"source": "pareto"}}
    mixed = study(
        paper={}, **{"paper-pareto": pareto, "cm-pareto": {"fitness": {"length_unit": "cm"}, **pareto}}
    )
    assert sources.check_scenarios(mixed) == ["paper-pareto", "cm-pareto"]
    # A study that takes every map from Pareto maps is no check of itself.
    whole = plan({**study().base_config, "maps": {"source": "pareto"}, "scenarios": {"a": {}, "b": {}}})
    assert sources.check_scenarios(whole) == []


def test_the_ratio_extracted_over_dedicated_and_its_two_welch_intervals_by_hand():
    # The dedicated twin has a fifth map seed, far off, which the extracted side lacks: left out.
    a, b = np.array([-0.03, 0.0, 0.03, 0.0]), np.array([-0.05, 0.05, 0.0, 0.0, 5.0])
    replicates = pd.concat(
        [
            per_map_rows("x-pareto", np.exp(0.05 + a), np.exp(math.log(1.5) + a)),
            per_map_rows("x", np.exp(b), np.exp(b)),
        ]
    )
    table = sources.source_table(replicates, {"x-pareto": "x"})
    assert list(table.columns) == list(sources.SOURCE_COLUMNS)
    modified = table[table["arm"] == "modified"].iloc[0]
    assert (modified["n_extracted"], modified["n_dedicated"]) == (4, 4)
    assert modified["ratio"] == pytest.approx(1.5)
    b = b[:4]
    va, vb = np.var(a, ddof=1) / 4, np.var(b, ddof=1) / 4
    df = (va + vb) ** 2 / (va**2 / 3 + vb**2 / 3)
    for level, low, high in ((0.95, "ci_low", "ci_high"), (0.90, "eq_low", "eq_high")):
        reach = stats.t.ppf(0.5 + level / 2, df) * math.sqrt(va + vb)
        assert modified[low] == pytest.approx(1.5 * math.exp(-reach))
        assert modified[high] == pytest.approx(1.5 * math.exp(reach))
    # 50 % more lateral variance, the 95 % interval wholly above 1.25: the extracted maps do worse.
    assert modified["verdict"] == "worse"
    original = table[table["arm"] == "original"].iloc[0]
    assert original["ratio"] == pytest.approx(math.exp(0.05)) and original["verdict"] == "as good"


@pytest.mark.parametrize(
    ("metric", "ci", "eq", "verdict"),
    [
        ("iterations", (0.85, 1.2), (0.87, 1.18), "as good"),
        ("iterations", (0.7, 1.2), (0.75, 1.1), "undecided"),  # the 90 % interval passes 0.8
        ("iterations", (1.3, 1.6), (1.32, 1.55), "worse"),  # more trials
        ("iterations", (0.5, 0.7), (0.52, 0.68), "better"),
        ("max_forward", (0.6, 0.75), (0.62, 0.73), "worse"),  # a shorter walk
        ("max_forward", (1.3, 1.5), (1.32, 1.45), "better"),
        ("lateral_variance", (1.1, 1.6), (1.15, 1.5), "undecided"),  # above 1, not beyond the margin
        ("lateral_variance", (math.nan, math.nan), (math.nan, math.nan), "undecided"),
    ],
)
def test_each_verdict_by_the_margin_and_the_side_that_is_worse(metric, ci, eq, verdict):
    assert sources.source_verdict(metric, ci, eq) == verdict


def test_without_pairs_or_with_one_map_a_side_there_is_no_row():
    one_map = per_map_rows("x-pareto", [1.0], [1.0])
    replicates = pd.concat([one_map, per_map_rows("x", [1.0, 2.0], [1.0, 2.0])])
    assert sources.source_table(replicates, {"x-pareto": "x"}).empty
    empty = sources.source_table(replicates, {})
    assert empty.empty and list(empty.columns) == list(sources.SOURCE_COLUMNS)


def test_a_readings_map_rows_are_its_scenarios_but_the_original_arms_which_serve_every_pair():
    table = pd.DataFrame(
        {
            "scenario": ["a", "a", "b", "b"],
            "arm": ["original", "modified", "original", "modified"],
            "k": range(4),
        }
    )
    assert sources.reading_rows(table, "b", "modified")["k"].tolist() == [3]
    assert sources.reading_rows(table, "b", "original")["k"].tolist() == [0, 2]
