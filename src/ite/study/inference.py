"""Inference whose unit is the map: intervals and tests from a few maps per variant.

Experiments that adapt with the same map are not independent: the map is the
unit of replication. With R maps per variant (map seeds), each map seed r
gives one log ratio

.. math::

    \\ell_r = \\log \\bar o_r - \\log \\bar m_r

of the mean of the original variant's experiments and the modified one's
(:func:`per_map_means`). The estimate is the geometric mean of the per-map
ratios, :math:`\\exp(\\bar\\ell)`, and its interval inverts a t-test on the
:math:`\\ell_r` (:func:`map_interval`):

- ``t-paired``: one-sample t on the :math:`\\ell_r`, R - 1 degrees of
  freedom. Valid whatever the dependence between the two variants of a map
  seed (they share a random stream and nothing else);
- ``t-unpaired``: two-sample t on :math:`\\log \\bar o_r` against
  :math:`\\log \\bar m_r`, pooled variance, 2R - 2 degrees of freedom. Valid
  when the two variants of a seed are independent; narrower at small R.
- ``t-welch``: the same two samples with their own variances (Welch), the
  Welch-Satterthwaite degrees of freedom (between R - 1 and 2R - 2). Valid
  when the two variants of a seed are independent, whatever their spreads.

All need R >= 2. :func:`sign_flip_p` is the exact sign-flip (permutation)
test of the per-map log ratios, which needs no normality but cannot go below
2 / 2^R (0.0625 at R = 5). A simulation with the spreads measured between and within
maps (``benchmarks/interval_coverage.py``) finds them at their nominal coverage from
R = 2 on, where a bootstrap that resamples maps then experiments does not.

:func:`holm` adjusts a family of p-values (Holm's step-down, family-wise
error); :func:`within_map_interval` is the interval conditional on the maps
at hand (pairs resampled within each map seed and damage), which says
nothing about another map seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats as scipy_stats

#: The map-level intervals (config key ``statistics.map_interval``).
MAP_INTERVALS: tuple[str, ...] = ("t-paired", "t-unpaired", "t-welch")


def per_map_means(
    original: np.ndarray, modified: np.ndarray, map_seed: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Map seeds (sorted), each one's mean original and mean modified value, and its number of pairs."""
    map_seed = np.asarray(map_seed)
    seeds, member = np.unique(map_seed, return_inverse=True)
    counts = np.bincount(member, minlength=len(seeds))
    mean_original = np.bincount(member, weights=np.asarray(original, float), minlength=len(seeds)) / counts
    mean_modified = np.bincount(member, weights=np.asarray(modified, float), minlength=len(seeds)) / counts
    return seeds, mean_original, mean_modified, counts


@dataclass(frozen=True)
class MapLevel:
    """The map-level estimate of a ratio original / modified.

    Attributes
    ----------
    ratio : float
        exp(mean log ratio): the geometric mean of the per-map ratios.
    low, high : float
        Its interval at the requested level.
    p : float
        Two-sided p of the t-test of log ratio = 0 that the interval inverts.
    n_maps : int
    df : float
        Degrees of freedom of the t quantile.
    """

    ratio: float
    low: float
    high: float
    p: float
    n_maps: int
    df: float


def map_interval(
    mean_original: np.ndarray, mean_modified: np.ndarray, method: str = "t-paired", level: float = 0.95
) -> MapLevel:
    """The ratio original / modified from per-map means, with its t interval and test.

    With :math:`\\ell_r = \\log \\bar o_r - \\log \\bar m_r` over R map seeds:

    - ``t-paired``: :math:`\\bar\\ell \\pm t_{R-1} \\, s_\\ell / \\sqrt{R}`;
    - ``t-unpaired``: :math:`\\bar\\ell \\pm t_{2R-2} \\, s_p \\sqrt{2/R}`,
      with :math:`s_p^2` the pooled variance of the log means;
    - ``t-welch``: :math:`\\bar\\ell \\pm t_{\\nu} \\sqrt{(s_o^2 + s_m^2)/R}`, with
      :math:`\\nu = (R - 1)(s_o^2 + s_m^2)^2 / (s_o^4 + s_m^4)` (Welch-Satterthwaite);

    then exponentiated. Arrays may carry leading axes (one study each, for
    simulations); the last axis is the map seeds.

    Returns
    -------
    MapLevel
        NaN throughout with fewer than 2 maps or a mean that is not
        positive (no log ratio); fields are arrays for batched input.
    """
    if method not in MAP_INTERVALS:
        raise ValueError(f"unknown map interval {method!r}; expected one of {', '.join(MAP_INTERVALS)}")
    mean_original = np.asarray(mean_original, float)
    mean_modified = np.asarray(mean_modified, float)
    n = mean_original.shape[-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        log_original, log_modified = np.log(mean_original), np.log(mean_modified)
    usable = np.all(np.isfinite(log_original) & np.isfinite(log_modified), axis=-1)
    if n < 2:
        nan = np.full(usable.shape, math.nan)
        return _level(nan, nan, nan, nan, n, math.nan)
    estimate = np.mean(log_original - log_modified, axis=-1)
    if method == "t-paired":
        df = n - 1
        spread = np.std(log_original - log_modified, axis=-1, ddof=1) / math.sqrt(n)
    elif method == "t-unpaired":
        df = 2 * n - 2
        pooled = (np.var(log_original, axis=-1, ddof=1) + np.var(log_modified, axis=-1, ddof=1)) / 2
        spread = np.sqrt(pooled * 2 / n)
    else:
        var_original = np.var(log_original, axis=-1, ddof=1)
        var_modified = np.var(log_modified, axis=-1, ddof=1)
        spread = np.sqrt((var_original + var_modified) / n)
        with np.errstate(divide="ignore", invalid="ignore"):
            df = (n - 1) * (var_original + var_modified) ** 2 / (var_original**2 + var_modified**2)
        # Both spreads 0 leave the degrees of freedom undefined; the p is NaN then anyway.
        df = np.where(np.isfinite(df), df, n - 1)
    quantile = scipy_stats.t.ppf(0.5 + level / 2, df)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = 2 * scipy_stats.t.sf(np.abs(estimate) / spread, df)
    p = np.where(spread > 0, p, math.nan)
    low, high = estimate - quantile * spread, estimate + quantile * spread
    estimate, low, high, p = (np.where(usable, v, math.nan) for v in (estimate, low, high, p))
    return _level(np.exp(estimate), np.exp(low), np.exp(high), p, n, df)


def _level(ratio, low, high, p, n: int, df) -> MapLevel:
    if np.ndim(ratio) == 0:
        return MapLevel(float(ratio), float(low), float(high), float(p), n, float(df))
    return MapLevel(ratio, low, high, p, n, df)


def welch_difference(a: np.ndarray, b: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    """The Welch interval at ``level`` of ``mean a - mean b`` for two independent samples (two sets of
    maps' log means), with the Welch-Satterthwaite degrees of freedom; NaNs unless both hold two finite
    values or more. No spread at all gives the difference itself as both ends."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if min(len(a), len(b)) < 2 or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return math.nan, math.nan
    parts = [(a.var(ddof=1) / len(a), len(a) - 1), (b.var(ddof=1) / len(b), len(b) - 1)]
    variance = sum(v for v, _ in parts)
    difference = float(a.mean() - b.mean())
    if variance == 0:
        return difference, difference
    df = variance**2 / sum(v**2 / d for v, d in parts)
    reach = float(scipy_stats.t.ppf(0.5 + level / 2, df)) * math.sqrt(variance)
    return difference - reach, difference + reach


def sign_flip_p(log_ratios: np.ndarray) -> float:
    """Exact two-sided sign-flip p of mean log ratio = 0, over the R per-map log ratios.

    Under the null each map's log ratio is as likely positive as negative, so
    the 2^R sign patterns are equally likely; p is the share of them whose
    absolute mean reaches the observed one. It needs no normality, and its
    smallest value is 2 / 2^R (:func:`sign_flip_floor`). NaN with a NaN, or
    with no map.
    """
    values = np.asarray(log_ratios, float)
    n = len(values)
    if n == 0 or not np.all(np.isfinite(values)):
        return math.nan
    signs = 1 - 2 * ((np.arange(2**n)[:, None] >> np.arange(n)) & 1)
    means = np.abs(signs @ values) / n
    observed = abs(values.mean())
    # Sign patterns whose mean equals the observed one up to rounding count as reaching it.
    return float(np.mean(means >= observed - 1e-12 * max(1.0, observed)))


def sign_flip_floor(n_maps: int) -> float:
    """The smallest two-sided p the sign-flip test can give with ``n_maps`` maps: 2 / 2^R."""
    return min(1.0, 2.0 / 2.0**n_maps) if n_maps > 0 else 1.0


def holm(p_values: np.ndarray) -> np.ndarray:
    """Holm's step-down adjusted p-values of a family; NaNs stay NaN and are not counted.

    With the m finite p-values sorted, :math:`p_{(1)} \\le \\dots \\le p_{(m)}`,
    the adjusted :math:`\\tilde p_{(i)} = \\max_{j \\le i} \\min(1, (m - j + 1) p_{(j)})`.
    Rejecting where :math:`\\tilde p < \\alpha` keeps the family-wise error
    at most :math:`\\alpha`.
    """
    p_values = np.asarray(p_values, float)
    adjusted = np.full(p_values.shape, math.nan)
    finite = np.flatnonzero(np.isfinite(p_values))
    m = len(finite)
    if m == 0:
        return adjusted
    order = finite[np.argsort(p_values[finite], kind="stable")]
    scaled = np.minimum(1.0, (m - np.arange(m)) * p_values[order])
    adjusted[order] = np.maximum.accumulate(scaled)
    return adjusted


def within_map_interval(
    original: np.ndarray,
    modified: np.ndarray,
    strata: np.ndarray,
    rng: np.random.Generator,
    resamples: int = 10_000,
    level: float = 0.95,
) -> tuple[float, float]:
    """Percentile interval of mean(original) / mean(modified), conditional on the maps at hand.

    Pairs are resampled with replacement within each stratum (a map seed
    and damage: the design fixes the number of experiments of each), so
    every resample keeps the design's counts; the maps themselves are not
    resampled. The interval reflects only the experiments' noise: it covers
    the ratio these maps would give with endless experiments, not the ratio
    of another map seed.

    Parameters
    ----------
    original, modified : numpy.ndarray
        ``(n,)`` paired measurements.
    strata : numpy.ndarray
        ``(n,)`` labels (any hashable values); pairs are drawn within each.
    rng : numpy.random.Generator
    resamples : int
    level : float
    """
    original = np.asarray(original, float)
    modified = np.asarray(modified, float)
    if len(original) == 0:
        return math.nan, math.nan
    _, member = np.unique(np.asarray(strata), return_inverse=True)
    numerator = np.zeros(resamples)
    denominator = np.zeros(resamples)
    for group in range(member.max() + 1):
        rows = np.flatnonzero(member == group)
        index = rows[rng.integers(0, len(rows), size=(resamples, len(rows)))]
        numerator += original[index].sum(axis=1)
        denominator += modified[index].sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = numerator / denominator
    ratios = ratios[np.isfinite(ratios)]
    if len(ratios) == 0:
        return math.nan, math.nan
    tail = 50 * (1 - level)
    low, high = np.percentile(ratios, [tail, 100 - tail])
    return float(low), float(high)


def geometric_ratio(mean_original: np.ndarray, mean_modified: np.ndarray) -> float:
    """exp(mean over maps of log(mean original / mean modified)): the point estimate, from one map on.

    NaN where a mean is not positive.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.log(np.asarray(mean_original, float)) - np.log(np.asarray(mean_modified, float))
    if len(logs) == 0 or not np.all(np.isfinite(logs)):
        return math.nan
    return float(np.exp(np.mean(logs)))
