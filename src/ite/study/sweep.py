"""Eq 7's penalty weight as one knob: the claims along it, and where "four times" lies.

With lengths in a unit of ``s`` per metre, the modified fitness (eq 7) is
``w_d s y - w_v s^2 v = w_d s (y - lambda v)``, ``lambda = s w_v / w_d``
(:attr:`ite.settings.FitnessSettings.penalty_weight`): the penalty on 1 m^2
of lateral variance against 1 m walked forward. MAP-Elites ranks one
fitness's values within a cell, so a modified map's elites depend on
``lambda`` alone; with ``adaptation.gp_units: metres`` M-BOA sees
``w_d (y - lambda v)``, the same scale at every point where ``w_d`` is kept.

A scenario is a *point* of the sweep when it differs from the base study in
its ``fitness`` section alone (:func:`penalty_points`). The points that keep
the base's ``w_d`` and a penalty lie on one curve (``on_curve``); a point with
other weights (``weights-0.8-0.2``) differs from the curve's point of the same
``lambda`` through ``w_d``, so it is shown but not joined to the curve, and so
is the zero dose (``w_v = 0``, ``lambda = 0``: eq 7's ``max y`` without the
penalty, which is not the original fitness's ``y_T``).

:func:`sweep_table` gathers each point's three claims;
:func:`zero_dose_table` sets the zero dose against the curve's points;
:func:`held_out_point` checks the interpolation against a point it did not see;
:func:`lambda_star` estimates the ``lambda`` at which the lateral-variance
ratio original / modified equals 4, with a confidence interval from the
map-level data, by inverting a t-test along the curve interpolated linearly
in log ratio against log ``lambda`` between measured points.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from ite.settings import unit_label
from ite.study.design import Plan, map_source
from ite.study.inference import welch_difference

POINT_COLUMNS: tuple[str, ...] = (
    "scenario",
    "length_unit",
    "unit_scale",
    "w_distance",
    "w_variance",
    "penalty_weight",
    "on_curve",
)
SWEEP_COLUMNS: tuple[str, ...] = (
    *POINT_COLUMNS,
    "metric",
    "ratio",
    "ci_low",
    "ci_high",
    "verdict",
    "n_maps",
    # The 90 % interval the rules of claims 1 and 2 read (two one-sided tests).
    "eq_low",
    "eq_high",
)
LAMBDA_STAR_COLUMNS: tuple[str, ...] = (
    "target",
    "estimate",
    "ci_low",
    "ci_high",
    "below_range",
    "above_range",
    "lambda_min",
    "lambda_max",
    "bracket_low",
    "bracket_high",
    "crossings",
    "method",
    "level",
    "points",
    # Which curve: the points' maps ``dedicated`` (the study's curve) or extracted from ``pareto`` maps.
    "maps",
)
ZERO_DOSE_COLUMNS: tuple[str, ...] = (
    "zero_dose",
    "point",
    "penalty_weight",
    "metric",
    "n_zero",
    "n_point",
    "n_original",
    "ratio_zero",
    "ratio_point",
    "share",
    "penalty_ratio",
    "penalty_low",
    "penalty_high",
    "level",
)


@dataclass(frozen=True)
class PenaltyPoint:
    """One point of the sweep: a scenario and its eq 7 settings."""

    scenario: str
    length_unit: str
    unit_scale: float
    w_distance: float
    w_variance: float
    penalty_weight: float
    on_curve: bool


def penalty_points(plan: Plan, source: str | None = None) -> list[PenaltyPoint]:
    """The scenarios of ``plan`` that differ from its base in their ``fitness`` settings alone, as points.

    A point also keeps the base's damages and seeds; its number of maps may
    differ. The base itself is no point, nor a placebo: a study without
    scenarios has none.

    ``source`` (``maps.source``) picks the curve: by default the base's own,
    so that every point's maps are made as the base's are; ``pareto`` on a
    base of dedicated maps gives the second curve, the scenarios that differ
    from the base in their fitness and in taking their maps from Pareto maps
    (:func:`ite.study.sources.source_pairs` sets each beside its twin).
    """
    if not plan.scenarios:
        return []
    base, base_config = plan.base, plan.base_config
    wanted = map_source(base_config) if source is None else source
    points = []
    for study in plan.studies:
        name, settings, config = study.name, study.settings, study.config
        same_rest = replace(settings, fitness=base.fitness) == base
        # A point may have more maps than another (where the claims are decided); a placebo is none,
        # and the maps of one curve are all made one way (dedicated, or extracted from Pareto maps).
        same_design = all(config.get(k) == base_config.get(k) for k in ("damages", "seeds")) and (
            map_source(config) == wanted
        )
        # A user's fitness function has no penalty weight: neither it nor a change beside it is a point.
        own_function = settings.fitness.function is not None or base.fitness.function is not None
        if not (same_rest and same_design) or study.placebo or own_function:
            continue
        fitness = settings.fitness
        points.append(
            PenaltyPoint(
                scenario=name,
                length_unit=unit_label(fitness.length_unit),
                unit_scale=fitness.unit_scale,
                w_distance=fitness.w_distance,
                w_variance=fitness.w_variance,
                penalty_weight=fitness.penalty_weight,
                # The zero dose (no penalty) keeps w_d but has no log lambda: drawn apart, not joined.
                on_curve=fitness.w_distance == base.fitness.w_distance and fitness.penalty_weight > 0,
            )
        )
    return points


def lambda_text(value: float) -> str:
    """``lambda`` as every page writes it: three significant digits (0.667, 21.1, 667, 1500)."""
    rounded = float(f"{value:.3g}")
    if abs(rounded) >= 1000:
        # The g format would write 1.50e+03 (and 1.00e+03 for 999.6); past three digits, zeros.
        return f"{rounded:.0f}"
    return f"{value:#.3g}".rstrip(".")


def point_label(point: Mapping) -> str:
    """A point's short name, for an axis: its unit (``m``, ``dm``, ``1/31.6 m``), its weights off the
    curve (``weights 0.8 / 0.2``), or ``no penalty`` at ``lambda = 0``.

    ``point`` is a row of :func:`points_frame` or of ``sweep.csv``.
    """
    if float(point["penalty_weight"]) == 0:
        return "no penalty"
    if not bool(point["on_curve"]):
        return f"weights {float(point['w_distance']):g} / {float(point['w_variance']):g}"
    return str(point["length_unit"])


#: What the metre reading is called beside its name: this study's default reading, not the paper's unit.
DEFAULT_READING = "the default reading"


def point_name(point: Mapping) -> str:
    """A point named one way on every page, table and figure: ``1/31.6 m (lambda 21.1)``.

    The metre reading of the base weights is marked as this study's default reading of eq 7 (the paper
    states no unit, so metres are this study's choice); eq 7 without its penalty is
    ``no penalty (lambda 0)``. The config's scenario name is left to where a reader types it.
    """
    weight = float(point["penalty_weight"])
    if weight == 0:
        return "no penalty (lambda 0)"
    name = f"{point_label(point)} (lambda {lambda_text(weight)})"
    if bool(point["on_curve"]) and float(point["unit_scale"]) == 1.0:
        name += f", {DEFAULT_READING}"
    return name


def scenario_names(points: pd.DataFrame | None) -> dict[str, str]:
    """Scenario -> :func:`point_name` for the points of ``points``; other scenarios keep their config name."""
    if points is None or points.empty or "length_unit" not in points.columns:
        return {}
    return {row["scenario"]: point_name(row) for _, row in points.drop_duplicates("scenario").iterrows()}


def points_frame(points: Sequence[PenaltyPoint]) -> pd.DataFrame:
    """The points as a table (:data:`POINT_COLUMNS`), sorted by ``lambda``."""
    frame = pd.DataFrame([asdict(p) for p in points], columns=list(POINT_COLUMNS))
    return frame.sort_values(["penalty_weight", "scenario"], kind="stable").reset_index(drop=True)


def sweep_table(claims: pd.DataFrame, points: pd.DataFrame) -> pd.DataFrame:
    """Each point's claims (:data:`SWEEP_COLUMNS`): ratio, 95 % and 90 % intervals, verdict; by lambda."""
    columns = ["scenario", "metric", "ratio", "ci_low", "ci_high", "verdict", "n_maps", "eq_low", "eq_high"]
    table = points.merge(claims[columns], on="scenario", how="inner")
    return table[list(SWEEP_COLUMNS)].reset_index(drop=True)


@dataclass(frozen=True)
class _Point:
    log_lambda: float
    scenario: str
    #: map seed -> log per-map mean of the original and of the modified variant.
    log_original: Mapping[int, float]
    log_modified: Mapping[int, float]


def _curve_points(replicates: pd.DataFrame, points: pd.DataFrame, metric: str) -> list[_Point]:
    curve = points[points["on_curve"].astype(bool)].sort_values("penalty_weight")
    rows = replicates[replicates["metric"] == metric]
    out = []
    for point in curve.itertuples():
        part = rows[rows["scenario"] == point.scenario]
        if part.empty:
            continue
        with np.errstate(divide="ignore"):
            original = dict(zip(part["map_seed"].astype(int), np.log(part["mean_original"]), strict=True))
            modified = dict(zip(part["map_seed"].astype(int), np.log(part["mean_modified"]), strict=True))
        out.append(_Point(math.log(point.penalty_weight), point.scenario, original, modified))
    return out


def _combined(low: np.ndarray, high: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean and sample variance of ``(1 - w) low + w high`` over paired samples, for every ``w``."""
    covariance = np.cov(low, high, ddof=1)
    mean = (1 - w) * low.mean() + w * high.mean()
    variance = (1 - w) ** 2 * covariance[0, 0] + w**2 * covariance[1, 1] + 2 * w * (1 - w) * covariance[0, 1]
    return mean, np.maximum(variance, 0.0)


def _segment(a: _Point, b: _Point, w: np.ndarray, method: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Estimate, standard error and degrees of freedom of the interpolated log ratio at weights ``w``."""
    w = np.asarray(w, float)
    nan = np.full(w.shape, math.nan)
    if method == "t-paired":
        seeds = sorted(set(a.log_original) & set(a.log_modified) & set(b.log_original) & set(b.log_modified))
        if len(seeds) < 2:
            return nan, nan, nan
        low = np.array([a.log_original[s] - a.log_modified[s] for s in seeds])
        high = np.array([b.log_original[s] - b.log_modified[s] for s in seeds])
        mean, variance = _combined(low, high, w)
        return mean, np.sqrt(variance / len(seeds)), np.full(w.shape, len(seeds) - 1.0)
    # Unpaired: the original maps (shared by the points, or not) combined per map seed, the two
    # points' modified maps as independent samples; Welch-Satterthwaite degrees of freedom.
    shared = sorted(set(a.log_original) & set(b.log_original))
    low = np.array(list(a.log_modified.values()))
    high = np.array(list(b.log_modified.values()))
    if min(len(shared), len(low), len(high)) < 2:
        return nan, nan, nan
    original = [np.array([p.log_original[s] for s in shared]) for p in (a, b)]
    mean_original, var_original = _combined(original[0], original[1], w)
    estimate = mean_original - (1 - w) * low.mean() - w * high.mean()
    parts = [
        (var_original / len(shared), len(shared) - 1),
        ((1 - w) ** 2 * low.var(ddof=1) / len(low), len(low) - 1),
        (w**2 * high.var(ddof=1) / len(high), len(high) - 1),
    ]
    variance = sum(v for v, _ in parts)
    with np.errstate(divide="ignore", invalid="ignore"):
        df = variance**2 / sum(v**2 / d for v, d in parts)
    return estimate, np.sqrt(variance), np.where(np.isfinite(df), df, math.inf)


def lambda_star(
    replicates: pd.DataFrame,
    points: pd.DataFrame,
    target: float = 4.0,
    level: float = 0.95,
    method: str = "t-welch",
    metric: str = "lateral_variance",
    grid: int = 4001,
) -> dict:
    """Where the ratio original / modified of ``metric`` equals ``target`` along the curve, with its interval.

    Between two measured points of the curve (``on_curve``) the log ratio is
    taken as linear in ``log lambda``. The estimate is the first ``lambda``
    at which the interpolated estimate crosses ``log target``; the interval
    is the set of ``lambda`` at which a t-test of "interpolated log ratio =
    log target" is not rejected at ``1 - level``, which accounts for both
    bracketing points' map-level spread and for the original maps they
    share. The interpolation itself is assumed, not tested: its error is not
    in the interval.

    Parameters
    ----------
    replicates : pandas.DataFrame
        ``replicates.csv``: per scenario, claim and map seed, the mean
        original and mean modified value.
    points : pandas.DataFrame
        :func:`points_frame`.
    target : float
        The ratio sought (the paper's "four times").
    level : float
    method : str
        ``t-welch`` (the variants' maps as independent samples; the original
        maps shared by the points) or ``t-paired`` (by map seed).
    metric : str
    grid : int
        Points of the search grid over ``log lambda``.

    Returns
    -------
    dict
        :data:`LAMBDA_STAR_COLUMNS`. ``below_range`` / ``above_range`` say
        the interval reaches the smallest / largest measured ``lambda`` (it
        may extend beyond); ``estimate`` is NaN where the curve does not
        cross the target within the measured range; ``crossings`` counts
        the crossings (more than one: the measured curve is not monotone).
    """
    curve = _curve_points(replicates, points, metric)
    goal = math.log(target)
    empty = {
        "target": target,
        "estimate": math.nan,
        "ci_low": math.nan,
        "ci_high": math.nan,
        "below_range": False,
        "above_range": False,
        "lambda_min": math.nan,
        "lambda_max": math.nan,
        "bracket_low": "",
        "bracket_high": "",
        "crossings": 0,
        "method": method,
        "level": level,
        "points": ";".join(p.scenario for p in curve),
    }
    if len(curve) < 2:
        return empty
    logs = np.array([p.log_lambda for p in curve])
    nodes = [float(_segment(point, point, np.zeros(1), method)[0][0]) for point in curve]
    crossings = []
    for k in range(len(curve) - 1):
        low, high = nodes[k] - goal, nodes[k + 1] - goal
        if low == 0 or low * high < 0:
            crossings.append(k)
    if nodes[-1] == goal:
        crossings.append(len(curve) - 1)
    search = np.unique(np.concatenate([np.linspace(logs[0], logs[-1], grid), logs]))
    segment = np.minimum(np.searchsorted(logs, search, side="right") - 1, len(curve) - 2)
    accepted = np.zeros(search.shape, bool)
    for k in range(len(curve) - 1):
        here = segment == k
        w = (search[here] - logs[k]) / (logs[k + 1] - logs[k])
        estimate, error, df = _segment(curve[k], curve[k + 1], w, method)
        quantile = scipy_stats.t.ppf(0.5 + level / 2, df)
        with np.errstate(invalid="ignore"):
            accepted[here] = np.where(
                error > 0, np.abs(estimate - goal) <= quantile * error, estimate == goal
            ) & np.isfinite(estimate)
    accepted = search[accepted]
    result = dict(empty, lambda_min=float(np.exp(logs[0])), lambda_max=float(np.exp(logs[-1])))
    result["crossings"] = len(crossings)
    if crossings:
        k = crossings[0]
        if k == len(curve) - 1:
            star = logs[k]
        else:
            span = nodes[k + 1] - nodes[k]
            star = logs[k] + (goal - nodes[k]) / span * (logs[k + 1] - logs[k]) if span else logs[k]
        k = min(k, len(curve) - 2)
        result.update(
            estimate=float(np.exp(star)), bracket_low=curve[k].scenario, bracket_high=curve[k + 1].scenario
        )
    if len(accepted):
        result.update(
            ci_low=float(np.exp(min(accepted))),
            ci_high=float(np.exp(max(accepted))),
            below_range=bool(min(accepted) <= logs[0]),
            above_range=bool(max(accepted) >= logs[-1]),
        )
    return result


def held_out_point(
    replicates: pd.DataFrame,
    points: pd.DataFrame,
    scenario: str,
    target: float = 4.0,
    level: float = 0.95,
    method: str = "t-welch",
    metric: str = "lateral_variance",
) -> dict | None:
    """A curve point against the curve drawn without it: did the interpolation foresee what it measured?

    With the point left out, its two neighbours on the curve give, at its
    ``lambda``, the interpolated log ratio ``(1 - w) r_a + w r_b``,
    ``w = (log lambda - log lambda_a) / (log lambda_b - log lambda_a)``, with
    the interval of :func:`lambda_star`'s test (same ``method`` and
    ``level``). The point's own ratio and interval come from the same test at
    ``w = 0``. :func:`lambda_star` of the curve without the point says where
    four-fold was expected before the point was measured.

    Returns
    -------
    dict or None
        ``scenario``, ``penalty_weight``, ``between`` (the neighbours,
        ``;``-separated), ``interpolated`` with ``interpolated_low`` /
        ``interpolated_high``, ``measured`` with ``measured_low`` /
        ``measured_high``, ``measured_inside`` (the measured ratio inside the
        interpolation's interval), ``star_without`` with ``star_without_low``
        / ``star_without_high`` and ``lambda_inside`` (the point's ``lambda``
        inside that interval), ``method`` and ``level``. None where the point
        is not on the curve or has no neighbour on one side.
    """
    curve = _curve_points(replicates, points, metric)
    index = next((k for k, point in enumerate(curve) if point.scenario == scenario), None)
    if index is None or index == 0 or index == len(curve) - 1:
        return None
    before, point, after = curve[index - 1], curve[index], curve[index + 1]
    w = np.array([(point.log_lambda - before.log_lambda) / (after.log_lambda - before.log_lambda)])

    def interval(a: _Point, b: _Point, at: np.ndarray) -> tuple[float, float, float]:
        estimate, error, df = (float(v[0]) for v in _segment(a, b, at, method))
        reach = float(scipy_stats.t.ppf(0.5 + level / 2, df)) * error
        return math.exp(estimate), math.exp(estimate - reach), math.exp(estimate + reach)

    interpolated, low, high = interval(before, after, w)
    measured, measured_low, measured_high = interval(point, point, np.zeros(1))
    without = lambda_star(
        replicates,
        points[points["scenario"] != scenario],
        target=target,
        level=level,
        method=method,
        metric=metric,
    )
    weight = math.exp(point.log_lambda)
    return {
        "scenario": scenario,
        "penalty_weight": weight,
        "between": f"{before.scenario};{after.scenario}",
        "interpolated": interpolated,
        "interpolated_low": low,
        "interpolated_high": high,
        "measured": measured,
        "measured_low": measured_low,
        "measured_high": measured_high,
        "measured_inside": bool(low <= measured <= high),
        "star_without": without["estimate"],
        "star_without_low": without["ci_low"],
        "star_without_high": without["ci_high"],
        "lambda_inside": bool(without["ci_low"] <= weight <= without["ci_high"]),
        "method": method,
        "level": level,
    }


def zero_dose_table(replicates: pd.DataFrame, points: pd.DataFrame, level: float = 0.95) -> pd.DataFrame:
    """How much of each curve point's effect the zero dose already has, and what the penalty adds.

    The zero dose (``penalty_weight`` 0, the curve's ``w_d``) is eq 7's
    ``max_t y_t`` without its penalty. Against a curve point ``p``, over the
    original maps that both adapt (the same maps, shared), with ``o`` the
    mean over those maps of the log per-map mean, and ``z`` and ``m_p`` the
    same over the zero dose's and over the point's modified maps:

    - ``ratio_zero = exp(o - z)`` and ``ratio_point = exp(o - m_p)``, the
      ratios original / modified over the same original maps (each side's
      modified maps all taken, so where the two have other map seeds
      ``ratio_point`` may differ from the point's ratio in ``sweep.csv``);
    - ``share = (o - z) / (o - m_p)``: the part of the point's log ratio that
      the switch from ``y_T`` to ``max y`` gives without any penalty (1: all
      of it, 0: none);
    - ``penalty_ratio = exp(z - m_p)`` with its Welch interval at ``level``:
      what the penalty itself changes, no penalty / with it. The two sets of
      modified maps are different maps (another fitness), so they are taken
      as independent samples; the shared original maps cancel.

    Parameters
    ----------
    replicates : pandas.DataFrame
        ``replicates.csv``.
    points : pandas.DataFrame
        :func:`points_frame`.
    level : float

    Returns
    -------
    pandas.DataFrame
        :data:`ZERO_DOSE_COLUMNS`, one row per zero dose, curve point (by ``lambda``) and metric;
        empty where the study has no zero dose or no curve point.
    """
    rows = []
    curve_points = points[points["on_curve"].astype(bool)].sort_values("penalty_weight")
    curve_weights = set(curve_points["w_distance"])
    zeros = points[(points["penalty_weight"] == 0) & points["w_distance"].isin(curve_weights)]
    for zero in zeros["scenario"]:
        for point in curve_points.itertuples():
            for metric in replicates["metric"].drop_duplicates():
                of_metric = replicates[replicates["metric"] == metric]
                a = of_metric[of_metric["scenario"] == zero].set_index("map_seed")
                b = of_metric[of_metric["scenario"] == point.scenario].set_index("map_seed")
                shared = sorted(set(a.index) & set(b.index))
                if len(a) < 2 or len(b) < 2 or not shared:
                    continue
                with np.errstate(divide="ignore"):
                    original = float(np.mean(np.log(a.loc[shared, "mean_original"].to_numpy(float))))
                    z = np.log(a["mean_modified"].to_numpy(float))
                    m = np.log(b["mean_modified"].to_numpy(float))
                low, high = (math.exp(v) for v in welch_difference(z, m, level))
                effect_zero, effect_point = original - z.mean(), original - m.mean()
                rows.append(
                    {
                        "zero_dose": zero,
                        "point": point.scenario,
                        "penalty_weight": point.penalty_weight,
                        "metric": metric,
                        "n_zero": len(z),
                        "n_point": len(m),
                        "n_original": len(shared),
                        "ratio_zero": math.exp(effect_zero),
                        "ratio_point": math.exp(effect_point),
                        "share": effect_zero / effect_point if effect_point else math.nan,
                        "penalty_ratio": math.exp(z.mean() - m.mean()),
                        "penalty_low": low,
                        "penalty_high": high,
                        "level": level,
                    }
                )
    return pd.DataFrame(rows, columns=list(ZERO_DOSE_COLUMNS))


def lambda_star_frame(result: Mapping, maps: str = "dedicated") -> pd.DataFrame:
    """:func:`lambda_star`'s result as a one-row table (:data:`LAMBDA_STAR_COLUMNS`), its curve's
    maps (``dedicated`` or ``pareto``) named."""
    return pd.DataFrame([{**result, "maps": maps}], columns=list(LAMBDA_STAR_COLUMNS))


def study_star(star: pd.DataFrame) -> pd.Series:
    """The row of ``lambda_star.csv`` of the study's own curve, its dedicated maps (a table written
    before the ``maps`` column has that row alone)."""
    if "maps" in star.columns and (star["maps"] == "dedicated").any():
        return star[star["maps"] == "dedicated"].iloc[0]
    return star.iloc[0]


def nearest_point(points: pd.DataFrame, penalty_weight: float) -> str:
    """The scenario of the measured curve point nearest ``penalty_weight`` in ``log lambda`` ("" if none)."""
    curve = points[points["on_curve"].astype(bool)]
    if curve.empty or not np.isfinite(penalty_weight):
        return ""
    distance = np.abs(np.log(curve["penalty_weight"].to_numpy(float)) - math.log(penalty_weight))
    return str(curve["scenario"].iloc[int(np.argmin(distance))])
