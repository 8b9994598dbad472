"""A tiny robustness study end to end: scenarios, map replicates, shared maps, the claims and S3/S4."""

import json

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, SMOKE, snakemake

from ite import analysis, robustness

TINY = ROOT / "tests" / "data" / "robustness-tiny.yaml"
SCENARIOS = ["base", "unit-cm", "rho-0.4"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """tests/data/robustness-tiny.yaml on the smoke config, run once; returns its results/ folder."""
    work = tmp_path_factory.mktemp("robustness")
    result = snakemake(work, "--configfile", str(SMOKE), str(TINY), "--cores", "2", check=False)
    assert result.returncode == 0, result.stderr[-4000:]
    return work / "results"


def test_each_scenario_is_a_complete_study(tiny):
    for name in SCENARIOS:
        root = tiny / "scenarios" / name
        for table in ("summary.csv", "baselines.csv", "statistics.csv", "verdict.md"):
            assert (root / table).stat().st_size > 0, (name, table)
        for figure in ("fig5_iterations", "fig6_distance", "fig7_variance"):
            assert (root / "figures" / f"{figure}.png").exists()
    assert not (tiny / "summary.csv").exists()  # with scenarios, the base is not a study of its own


def test_replicates_are_paired_and_kept_apart(tiny):
    summary = pd.read_csv(tiny / "scenarios" / "rho-0.4" / "summary.csv")
    assert list(summary.columns) == list(analysis.SUMMARY_COLUMNS)
    assert len(summary) == 2 * 2 * 1 * 3  # variants x map seeds x damages x seeds
    assert sorted(set(summary.map_seed)) == [0, 1]
    assert len(analysis.paired(summary, "iterations")) == 2 * 3
    baselines = pd.read_csv(tiny / "scenarios" / "rho-0.4" / "baselines.csv")
    assert set(baselines.method) == {"map-best"} and sorted(set(baselines.map_seed)) == [0, 1]


def test_scenarios_layer_on_the_base_without_defaults(tiny):
    # The base (smoke + tiny) sets max_trials 5 and kappa 0.07; rho-0.4 sets only the length scale.
    path = tiny / "scenarios" / "rho-0.4" / "adaptation" / "map-seed1" / "modified" / "leg-1" / "seed2.json"
    document = json.loads(path.read_text())
    assert document["adaptation"]["length_scale"] == 0.4
    assert (document["adaptation"]["kappa"], document["adaptation"]["max_trials"]) == (0.07, 5)
    assert document["map_seed"] == 1 and len(document["map_checksum"]) == 64
    base = json.loads(
        (tiny / "scenarios" / "base" / "adaptation" / "modified" / "leg-1" / "seed0.json").read_text()
    )
    assert base["adaptation"]["length_scale"] == 0.1 and base["map_seed"] == 0


def test_maps_are_built_once_and_shared(tiny):
    maps = pd.read_csv(tiny / "robustness" / "maps.csv")
    assert list(maps.columns) == list(robustness.MAP_COLUMNS)
    assert len(maps) == 8 and len(list((tiny / "maps").iterdir())) == 8
    shared = maps[maps.length_unit == "m"]
    assert set(shared.scenarios) == {"base;rho-0.4"} and set(maps[maps.length_unit == "cm"].scenarios) == {
        "unit-cm"
    }
    assert (maps.best_max_forward > 0).all() and (maps.coverage > 0).all()
    # A map of the base's settings and first map seed keeps its plain name.
    assert {"original", "modified"} <= set(maps["map"])


def test_the_claims_table_agrees_with_each_scenarios_statistics(tiny):
    claims = pd.read_csv(tiny / "robustness" / "claims.csv")
    assert list(claims.columns) == list(robustness.CLAIM_COLUMNS)
    assert claims[["scenario", "claim"]].values.tolist() == [
        [s, c["claim"]] for s in SCENARIOS for c in analysis.CLAIMS
    ]
    assert (claims.n_maps == 2).all()
    assert claims.set_index("scenario").loc["rho-0.4", "n_experiments"].tolist() == [6, 6, 6]
    for scenario, part in claims.groupby("scenario"):
        stats = pd.read_csv(tiny / "scenarios" / scenario / "statistics.csv")
        overall = stats[stats.damage == "all"].set_index("metric")
        for row in part.itertuples():
            assert row.ci_low == overall.loc[row.metric, "ratio_ci_low"]
            assert row.agrees == analysis.agrees(row.metric, row.ci_low, row.ci_high)
    replicates = pd.read_csv(tiny / "robustness" / "replicates.csv")
    assert list(replicates.columns) == list(robustness.REPLICATE_COLUMNS) and len(replicates) == 3 * 3 * 2
    verdict = (tiny / "robustness" / "verdict.md").read_text()
    assert verdict.count("## ") == 3 and "improved by four times" in verdict and "Reproduced in" in verdict


def test_figures_s3_and_s4(tiny):
    for name in ("figS3_map_measures", "figS4_robustness"):
        png = tiny / "figures" / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
        assert (tiny / "figures" / f"{name}.pdf").read_bytes()[:5] == b"%PDF-"


def test_the_new_map_columns_are_in_every_map(tiny):
    from ite.maps import MEASURE_COLUMNS, load_map

    for directory in (tiny / "maps").iterdir():
        frame = load_map(directory)
        assert all(np.isfinite(frame[c]).all() for c in MEASURE_COLUMNS)
