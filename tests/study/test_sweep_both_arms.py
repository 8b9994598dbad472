"""lambda* where both variants' maps vary: every expected value by an independent computation.

The tests of tests/study/test_sweep.py give the modified maps means of
exactly 1, so the modified maps' share of the standard error and of the
Welch-Satterthwaite degrees of freedom is zero there. Here both arms vary,
with unequal spreads. Each expected value is computed in this file, never
by :func:`ite.study.sweep.lambda_star`:

- the curve's node values (the log ratio at each measured point) and the
  first crossing of ``log target``, by linear interpolation in ``log lambda``;
- the interval by a scan 50 times finer than the function's grid, with the
  t quantile of :mod:`scipy.stats` at each point: Welch's standard error is
  the variance of the per-seed combination of the original maps (the same
  maps at both points) plus each point's modified maps' variance, with
  Welch-Satterthwaite degrees of freedom; the paired one the standard
  deviation of the per-seed combined log ratios, R - 1 degrees of freedom.

Tolerance of an interval end: the function searches a grid of ``GRID``
points over ``log lambda`` from the first point to the last, so each end it
finds is the grid point inside the accepted set nearest the true end,
within one grid step of it, and never outside (the grid's points are
tested exactly). The ends are compared on ``log lambda`` to one step of the
function's grid plus one of the scan's.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from ite.study import sweep

GRID = 4001
SCAN = 50 * GRID
LEVEL = 0.95


def curve(ratios, weights, spreads, original_spread=0.2, seeds=5, shift=0.3, rng_seed=1):
    """Replicates and points: one point per ratio, its modified maps' log means spread by ``spreads[k]``.

    The original maps are the same at every point (one per map seed, as in
    the study, where the original maps are shared); each point's modified
    maps are its own. Returns ``(replicates, points, original, modified)``,
    the last two the log means (``modified[k]`` is point k's).
    """
    rng = np.random.default_rng(rng_seed)
    original = shift + original_spread * rng.standard_normal(seeds)
    modified = [
        shift - math.log(ratio) + spread * rng.standard_normal(seeds)
        for ratio, spread in zip(ratios, spreads, strict=True)
    ]
    names = [f"p{k}" for k in range(len(ratios))]
    rows = [
        pd.DataFrame(
            {
                "scenario": name,
                "metric": "lateral_variance",
                "map_seed": range(seeds),
                "mean_original": np.exp(original),
                "mean_modified": np.exp(m),
            }
        )
        for name, m in zip(names, modified, strict=True)
    ]
    points = pd.DataFrame({"scenario": names, "penalty_weight": weights, "on_curve": True})
    # The function reads the means back through a log; so do the expectations.
    replicates = pd.concat(rows, ignore_index=True)
    original = np.log(replicates["mean_original"].to_numpy()[:seeds])
    modified = [np.log(r["mean_modified"].to_numpy()) for r in rows]
    return replicates, points, original, modified


def welch_at(o, m_low, m_high, w):
    """Estimate, standard error and Welch-Satterthwaite df of the interpolated log ratio at weights ``w``."""
    w = np.asarray(w, float)[:, None]
    combined = (1 - w) * o[None, :] + w * o[None, :]  # the same original maps at both ends
    parts = [
        (combined.var(axis=1, ddof=1) / o.size, o.size - 1),
        ((1 - w[:, 0]) ** 2 * m_low.var(ddof=1) / m_low.size, m_low.size - 1),
        (w[:, 0] ** 2 * m_high.var(ddof=1) / m_high.size, m_high.size - 1),
    ]
    estimate = combined.mean(axis=1) - (1 - w[:, 0]) * m_low.mean() - w[:, 0] * m_high.mean()
    variance = sum(v for v, _ in parts)
    df = variance**2 / sum(v**2 / d for v, d in parts)
    return estimate, np.sqrt(variance), df


def paired_at(o, m_low, m_high, w):
    """Estimate, standard error and df (R - 1) of the interpolated per-seed log ratio at weights ``w``."""
    w = np.asarray(w, float)[:, None]
    ratios = (1 - w) * (o - m_low)[None, :] + w * (o - m_high)[None, :]
    return ratios.mean(axis=1), ratios.std(axis=1, ddof=1) / math.sqrt(o.size), np.full(len(w), o.size - 1.0)


def expected(points, original, modified, method, target=4.0, level=LEVEL):
    """lambda*, its interval and the crossings, by this file's formulas (see the module's docstring)."""
    goal = math.log(target)
    logs = np.log(points["penalty_weight"].to_numpy(float))
    nodes = [original.mean() - m.mean() if method == "t-welch" else np.mean(original - m) for m in modified]
    crossings = [k for k in range(len(nodes) - 1) if (nodes[k] - goal) * (nodes[k + 1] - goal) < 0]
    crossings += [k for k in range(len(nodes) - 1) if nodes[k] == goal and k not in crossings]
    crossings += [len(nodes) - 1] if nodes[-1] == goal else []
    crossings = sorted(crossings)
    if crossings and crossings[0] < len(nodes) - 1:
        k = crossings[0]
        star = logs[k] + (goal - nodes[k]) / (nodes[k + 1] - nodes[k]) * (logs[k + 1] - logs[k])
        estimate, brackets = math.exp(star), (f"p{k}", f"p{k + 1}")
    elif crossings:
        estimate, brackets = math.exp(logs[-1]), (f"p{len(nodes) - 2}", f"p{len(nodes) - 1}")
    else:
        estimate, brackets = math.nan, ("", "")
    accepted = []
    at = welch_at if method == "t-welch" else paired_at
    for k in range(len(nodes) - 1):
        x = np.linspace(logs[k], logs[k + 1], SCAN)
        value, error, df = at(original, modified[k], modified[k + 1], (x - logs[k]) / (logs[k + 1] - logs[k]))
        accepted.append(x[np.abs(value - goal) <= stats.t.ppf(0.5 + level / 2, df) * error])
    accepted = np.concatenate(accepted)
    step = (logs[-1] - logs[0]) / (GRID - 1) + (logs[-1] - logs[0]) / (SCAN - 1)
    return {
        "estimate": estimate,
        "brackets": brackets,
        "crossings": len(crossings),
        "log_low": accepted.min() if len(accepted) else math.nan,
        "log_high": accepted.max() if len(accepted) else math.nan,
        "logs": logs,
        "step": step,
    }


def assert_matches(star, want):
    """The function's result against this file's: estimate to 1e-9, the ends to a grid step, the flags."""
    if math.isnan(want["estimate"]):
        assert math.isnan(star["estimate"])
    else:
        assert star["estimate"] == pytest.approx(want["estimate"], rel=1e-9)
    assert (star["bracket_low"], star["bracket_high"]) == want["brackets"]
    assert star["crossings"] == want["crossings"]
    logs = want["logs"]
    if math.isnan(want["log_low"]):
        assert math.isnan(star["ci_low"]) and math.isnan(star["ci_high"])
        assert not star["below_range"] and not star["above_range"]
        return
    assert math.log(star["ci_low"]) == pytest.approx(want["log_low"], abs=want["step"])
    assert math.log(star["ci_high"]) == pytest.approx(want["log_high"], abs=want["step"])
    # The grid's accepted points lie inside the true set: never beyond its ends.
    assert math.log(star["ci_low"]) >= want["log_low"] - 1e-12
    assert math.log(star["ci_high"]) <= want["log_high"] + 1e-12
    assert star["below_range"] == (want["log_low"] <= logs[0])
    assert star["above_range"] == (want["log_high"] >= logs[-1])


# --- two points, unequal variances ----------------------------------------------------------


@pytest.mark.parametrize("method", ["t-welch", "t-paired"])
def test_lambda_star_with_unequal_spreads_in_both_arms_matches_welch_satterthwaite_by_hand(method):
    # Modified maps spread 0.05 at lambda 1 and 0.4 at lambda 100, the original ones 0.2: the
    # standard error grows along the segment and the Welch df changes with it.
    replicates, points, original, modified = curve([2.0, 8.0], [1.0, 100.0], [0.05, 0.4])
    star = sweep.lambda_star(replicates, points, method=method, grid=GRID)
    want = expected(points, original, modified, method)
    assert want["crossings"] == 1 and not math.isnan(want["log_low"])
    assert_matches(star, want)
    assert star["ci_low"] < star["estimate"] < star["ci_high"]


def test_the_welch_df_is_the_satterthwaite_one_not_the_original_maps_alone():
    # The modified maps' share is what makes Welch differ from the paired interval here: with
    # their spread zero (test_sweep.py's data) the two coincide; with it large they do not.
    replicates, points, original, modified = curve([2.0, 8.0], [1.0, 100.0], [0.3, 0.6], original_spread=0.02)
    welch = sweep.lambda_star(replicates, points, method="t-welch", grid=GRID)
    paired = sweep.lambda_star(replicates, points, method="t-paired", grid=GRID)
    _, _, df = welch_at(original, modified[0], modified[1], np.linspace(0, 1, 11))
    # Mid-segment both points' modified maps weigh alike: Satterthwaite's df exceeds any part's R - 1 = 4.
    assert df.max() > 7 and df.min() > 4
    for star, method in ((welch, "t-welch"), (paired, "t-paired")):
        assert_matches(star, expected(points, original, modified, method))
    assert (
        abs(math.log(welch["ci_high"]) - math.log(paired["ci_high"]))
        > 10 * expected(points, original, modified, "t-welch")["step"]
    )


# --- a crossing past the first pair ---------------------------------------------------------


@pytest.mark.parametrize("method", ["t-welch", "t-paired"])
def test_a_crossing_between_the_third_and_fourth_points(method):
    replicates, points, original, modified = curve(
        [1.5, 2.2, 3.0, 6.5], [0.5, 2.0, 8.0, 60.0], [0.1, 0.25, 0.05, 0.3]
    )
    want = expected(points, original, modified, method)
    assert want["brackets"] == ("p2", "p3") and want["crossings"] == 1
    assert_matches(sweep.lambda_star(replicates, points, method=method, grid=GRID), want)


# --- no crossing ----------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["t-welch", "t-paired"])
def test_a_curve_wholly_below_the_target_gives_no_estimate_and_an_interval_at_its_top(method):
    # Ratios 2, 2.8, 3.4: no crossing; the last point's spread lets its interval reach 4.
    replicates, points, original, modified = curve([2.0, 2.8, 3.4], [1.0, 10.0, 100.0], [0.05, 0.1, 0.35])
    want = expected(points, original, modified, method)
    assert want["crossings"] == 0 and want["log_high"] == want["logs"][-1]
    star = sweep.lambda_star(replicates, points, method=method, grid=GRID)
    assert_matches(star, want)
    assert math.isnan(star["estimate"]) and star["above_range"] and not star["below_range"]


@pytest.mark.parametrize("method", ["t-welch", "t-paired"])
def test_a_curve_wholly_above_the_target_gives_no_estimate_and_an_interval_at_its_foot(method):
    replicates, points, original, modified = curve([4.6, 6.0, 9.0], [1.0, 10.0, 100.0], [0.35, 0.1, 0.05])
    want = expected(points, original, modified, method)
    assert want["crossings"] == 0 and want["log_low"] == want["logs"][0]
    star = sweep.lambda_star(replicates, points, method=method, grid=GRID)
    assert_matches(star, want)
    assert math.isnan(star["estimate"]) and star["below_range"] and not star["above_range"]


def test_a_curve_far_from_the_target_gives_no_interval():
    replicates, points, original, modified = curve([1.2, 1.5, 1.8], [1.0, 10.0, 100.0], [0.05, 0.1, 0.05])
    want = expected(points, original, modified, "t-welch")
    assert want["crossings"] == 0 and math.isnan(want["log_low"])
    assert_matches(sweep.lambda_star(replicates, points, method="t-welch", grid=GRID), want)


def exact_target(value: float) -> float:
    """A target whose ``math.log`` is ``value`` exactly (the curve then touches it, no rounding between)."""
    target = math.exp(value)
    for _ in range(8):
        if math.log(target) == value:
            return target
        target = np.nextafter(target, math.inf if math.log(target) < value else 0.0)
    raise AssertionError(f"no float target has log {value!r}")


@pytest.mark.parametrize("middle", [7.0, 2.0])
def test_a_curve_touching_the_target_at_both_ends_counts_two_crossings_and_gives_the_first(middle):
    # The first and last points have the same maps, the middle one lies above (or below) them; the
    # target is their log ratio exactly. The first segment starts on the target (a crossing), the
    # second ends on it (no sign change: counted once, as the last point's): two, the first at lambda 1.
    replicates, points, original, modified = curve([4.0, middle, 4.0], [1.0, 10.0, 100.0], [0.2, 0.1, 0.2])
    modified[2] = modified[0]
    last = replicates["scenario"] == "p2"
    replicates.loc[last, "mean_modified"] = replicates.loc[
        replicates["scenario"] == "p0", "mean_modified"
    ].to_numpy()
    target = exact_target(float(original.mean() - modified[0].mean()))
    star = sweep.lambda_star(replicates, points, target=target, method="t-welch", grid=GRID)
    want = expected(points, original, modified, "t-welch", target=target)
    assert want["crossings"] == 2 and want["estimate"] == pytest.approx(1.0)
    assert_matches(star, want)
    assert (star["bracket_low"], star["bracket_high"]) == ("p0", "p1")
    # Both ends of the range are accepted (the estimate is the target there).
    assert star["below_range"] and star["above_range"]


# --- not monotone ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["t-welch", "t-paired"])
def test_a_curve_that_is_not_monotone_gives_the_first_of_its_crossings_and_the_hull(method):
    # Up through 4, up again, down through 4, down: two crossings, the first in the first segment;
    # the interval is the hull of every accepted lambda, which reaches the second crossing.
    replicates, points, original, modified = curve(
        [3.0, 6.0, 5.0, 2.0], [1.0, 10.0, 100.0, 1000.0], [0.1, 0.2, 0.15, 0.05]
    )
    want = expected(points, original, modified, method)
    assert want["crossings"] == 2 and want["brackets"] == ("p0", "p1")
    star = sweep.lambda_star(replicates, points, method=method, grid=GRID)
    assert_matches(star, want)
    assert star["ci_high"] > 100.0 > star["estimate"]
