"""A placebo end to end: the original fitness against itself through the workflow's jobs and rules."""

import json

import pandas as pd
import pytest
from conftest import ROOT, SMOKE, run_to_the_end

from ite.study import analysis

PLACEBO = ROOT / "tests" / "data" / "robustness-placebo.yaml"


@pytest.fixture(scope="module")
def placebo(tmp_path_factory):
    """tests/data/robustness-placebo.yaml on the smoke config, run once; returns its results/ folder."""
    return run_to_the_end(tmp_path_factory.mktemp("placebo"), SMOKE, PLACEBO)


def test_the_second_arm_adapts_with_original_maps_of_the_other_seeds(placebo):
    root = placebo / "scenarios" / "placebo"
    second = json.loads((root / "adaptation" / "map-seed1" / "modified" / "leg-1" / "seed0.json").read_text())
    first = json.loads((root / "adaptation" / "map-seed1" / "original" / "leg-1" / "seed0.json").read_text())
    # The result files say what was adapted: an original map of seed 3 against one of seed 1.
    assert (second["fitness"]["name"], second["map_seed"]) == ("original", 3)
    assert (first["fitness"]["name"], first["map_seed"]) == ("original", 1)
    assert second["map_checksum"] != first["map_checksum"]


def test_the_summary_labels_the_second_arm_and_pairs_it_by_replicate(placebo):
    summary = pd.read_csv(placebo / "scenarios" / "placebo" / "summary.csv")
    assert sorted(set(summary.variant)) == ["modified", "original"]
    assert sorted(set(summary.map_seed)) == [0, 1]  # the replicate keys, not the seeds 2-3
    assert len(analysis.paired(summary, "iterations")) == 2 * 1 * 2  # replicates x damages x seeds
    baselines = pd.read_csv(placebo / "scenarios" / "placebo" / "baselines.csv")
    assert sorted(set(baselines.map_seed)) == [0, 1] and sorted(set(baselines.variant)) == [
        "modified",
        "original",
    ]


def test_the_placebo_is_judged_by_the_rules_and_is_no_point_of_the_sweep(placebo):
    claims = pd.read_csv(placebo / "robustness" / "claims.csv")
    assert set(claims.scenario) == {"placebo"} and len(claims) == 3
    assert set(claims[claims.scenario == "placebo"].verdict) <= set(analysis.VERDICTS)
    page = (placebo / "robustness" / "verdict.md").read_text()
    assert "**Placebo:** placebo compares the original fitness with itself" in page
    sweep = pd.read_csv(placebo / "robustness" / "sweep.csv")
    assert "placebo" not in set(sweep.scenario)
    maps = pd.read_csv(placebo / "robustness" / "maps.csv")
    original = maps[maps.variant == "original"].sort_values("map_seed")
    assert original.map_seed.tolist() == [0, 1, 2, 3]
    assert (original.scenarios == "placebo").all() and len(maps) == 4  # no modified map at all
