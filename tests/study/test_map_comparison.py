"""Extracted against dedicated maps, map level (ite.study.map_comparison, benchmarks/pareto_check.py)."""

import pandas as pd
import pytest
from helpers import load_benchmark, quick

from ite.qd import shipped
from ite.qd.map_build import build_map
from ite.qd.maps import N_CELLS
from ite.study.map_comparison import compare_maps


def test_the_measures_of_one_pair_by_hand():
    extracted = pd.DataFrame({"cell": [1, 2, 3], "fitness": [1.0, 2.0, 0.5]})
    dedicated = pd.DataFrame({"cell": [2, 3, 4, 5], "fitness": [1.5, 1.0, 3.0, 1.0]})
    got = compare_maps(extracted, dedicated, qd_offset=-1.0)
    assert got["coverage_extracted"] == 3 / N_CELLS and got["coverage_dedicated"] == 4 / N_CELLS
    # sum (f + 1): 2 + 3 + 1.5, and 2.5 + 2 + 4 + 2.
    assert got["qd_score_extracted"] == 6.5 and got["qd_score_dedicated"] == 10.5
    # Cells 2 and 3 of the dedicated map's four; differences +0.5 and -0.5.
    assert got["shared_cells"] == 0.5
    assert (got["difference_q1"], got["difference_median"], got["difference_q3"]) == (-0.25, 0.0, 0.25)
    # Without the three measures, their medians are unknown; with them, each map's own median.
    assert pd.isna(got["lateral_variance_median_extracted"])
    measured = compare_maps(
        extracted.assign(
            forward_distance=[0.1, 0.2, 0.6], max_forward=[0.2, 0.3, 0.7], lateral_variance=[1e-3, 4e-3, 2e-3]
        ),
        dedicated.assign(forward_distance=0.4, max_forward=0.5, lateral_variance=[1e-3, 2e-3, 3e-3, 5e-3]),
        -1.0,
    )
    assert measured["forward_distance_median_extracted"] == pytest.approx(0.2)
    assert measured["max_forward_median_dedicated"] == pytest.approx(0.5)
    assert measured["lateral_variance_median_extracted"] == pytest.approx(2e-3)
    assert measured["lateral_variance_median_dedicated"] == pytest.approx(2.5e-3)
    # Quartiles by linear interpolation: of 0.1, 0.2, 0.6 at positions 0.5 and 1.5.
    assert measured["forward_distance_q1_extracted"] == pytest.approx(0.15)
    assert measured["forward_distance_q3_extracted"] == pytest.approx(0.4)
    # Of 1, 2, 3, 5 (x 1e-3) at positions 0.75 and 2.25.
    assert measured["lateral_variance_q1_dedicated"] == pytest.approx(1.75e-3)
    assert measured["lateral_variance_q3_dedicated"] == pytest.approx(3.5e-3)
    assert pd.isna(got["max_forward_q1_extracted"])


def test_the_check_pairs_each_shipped_dedicated_map_with_its_seeds_pareto_map(tmp_path):
    check = load_benchmark("pareto_check", "pareto_check")
    folder = tmp_path / "maps"
    for fitness in ("pareto", "original", "modified"):
        build_map(fitness, 300, 2, tmp_path / fitness, quick(), progress=False)
        shipped.ship(tmp_path / fitness, folder)
    pairs = list(check.shipped_pairs(folder))
    assert sorted(labels["variant"] for labels, _, _ in pairs) == ["modified", "original"]
    for labels, extracted, dedicated in pairs:
        assert labels["pareto"].startswith("pareto-seed2-") and extracted.attrs["source"] == labels["pareto"]
        # The first 41 controllers (the tripod and the random start) are the same in both searches.
        assert compare_maps(extracted, dedicated, -1.0)["shared_cells"] > 0
    with pytest.raises(SystemExit, match="ships no Pareto map"):
        check_main(check, tmp_path / "empty")


def check_main(check, folder):
    import sys

    argv, sys.argv = sys.argv, ["pareto_check.py", "--folder", str(folder)]
    try:
        check.main()
    finally:
        sys.argv = argv
