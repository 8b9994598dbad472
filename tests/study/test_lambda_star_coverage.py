"""benchmarks/interval_coverage.py --lambda-star: the design kept, the model's own lambda* the truth."""

import math

import numpy as np
import pandas as pd
import pytest
from helpers import load_benchmark, per_map_rows


@pytest.fixture(scope="module")
def coverage():
    return load_benchmark("interval_coverage", "coverage_benchmark")


def two_points_over_different_original_maps():
    # a (lambda 1) adapts original seeds 0-9, b (lambda 100) seeds 0-4, which sit high (log 0.5 above
    # the others' -0.5: a pooled log mean of 0). Modified log means -log 2 at a and -log 8 at b.
    spread = np.array([-0.1, 0.05, 0.0, -0.05, 0.1])
    original = np.exp(np.concatenate([0.5 + spread, -0.5 + spread]))
    a = per_map_rows("a", original, np.exp(-math.log(2) + np.concatenate([spread, -spread])))
    b = per_map_rows("b", original[:5], np.exp(-math.log(8) + spread))
    points = pd.DataFrame({"scenario": ["a", "b"], "penalty_weight": [1.0, 100.0], "on_curve": [True, True]})
    return pd.concat([a, b]), points


def test_the_truth_is_the_models_crossing_where_points_read_different_original_maps(coverage):
    from ite.study.sweep import lambda_star

    replicates, points = two_points_over_different_original_maps()
    rate, truth, crossed = coverage.lambda_star_coverage(
        replicates, points, 300, np.random.default_rng(0), "t-welch"
    )
    # The model: ratios exp(0 + log 2) = 2 at a and 8 at b, so 4 halfway in log lambda, at 10.
    assert truth == pytest.approx(10.0, rel=1e-3)
    # The measured curve reads b over the high seeds alone: 8 e^0.5, crossing 4 before 10.
    assert lambda_star(replicates, points)["estimate"] < 9.0
    assert crossed == 300 and rate >= 0.85
