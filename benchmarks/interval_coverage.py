"""Coverage of the verdict's map-level interval, on simulated studies with the measured spreads.

A simulated study has R map seeds per variant. Each map scales all its
experiments by a random factor exp(u), u normal with the spread measured
between maps (per-map log ratios of the paper-scale ``paper`` scenario:
lateral variance 2.40 and 1.56, iterations 0.83 and 1.32, max forward 1.13
and 0.95, map seeds 0 and 1), split evenly between the two variants and
drawn independently for them unless ``--correlation`` says otherwise.
Within a map, each damage's 10 experiments are lognormal with the mean and
standard deviation that damage had with map seed 0 (the committed
``docs/results/statistics.csv``, main config). The true ratio is that of
the expected per-map means, exp(E[log E(o | map) - log E(m | map)]).

For each R and metric the script prints the share of simulated studies
whose reported 95 % interval (:func:`ite.study.inference.map_interval`, the one
``claims.csv`` gives) contains the true ratio; nominal is 0.95, and with
``--studies 4000`` the Monte Carlo standard error is 0.003.

    python benchmarks/interval_coverage.py                       # R = 2, 3, 5, 10; every t method
    python benchmarks/interval_coverage.py --maps 2 5 --studies 1000 --correlation 0.5

``--design`` simulates this study's own design from its real experiments
instead (:func:`design_coverage`): per scenario of the committed snapshot
(``docs/results/scenarios/*/summary.csv``), a simulated study draws R maps
per variant from the scenario's maps, independently for the two variants
(the variants of a map seed share only MAP-Elites' first random gaits), and
one set of reality-gap robots (adaptation seeds) shared by every map of both
variants, as in the study; each experiment is the real one of that map,
damage and robot. The truth is the ratio of the scenario's own maps with
every robot. It prints, per scenario and claim, the coverage and the mean
width of the paired and the Welch interval: the simulation that chooses the
primary interval. ``--pairs`` draws the same map seed for both variants
instead.

``--lambda-star`` checks the interval of the penalty weight at which the
lateral-variance ratio is 4 (:func:`ite.study.sweep.lambda_star`): per-map
log means are drawn normal around the snapshot's measured ones, with their
measured spreads, the original maps shared by every point; the truth is
the crossing of the measured curve.

``--placebo`` simulates the placebo scenario (:func:`placebo_cell`): R more
original maps compared with R original maps, through the same statistics
and rules, as if the second set were the modified arm; there is no true
difference. Both arms are drawn from one distribution, that of
``benchmarks/power.py`` for the original arm (per map, the three log per-map
means multivariate normal with the mean and covariance of the original
arm's map seeds in ``--scenario``'s rows of ``replicates.csv``; the maps
are the same five in every scenario, their experiments not, so neither
are their means), the two arms drawn independently; each study is judged
by ``power.py``'s :func:`judge` (``t-welch`` at 95 % and 90 %, Holm over
the three claims, :func:`ite.study.analysis.claim_verdict`). Per claim it
prints how often the effect against 1 is shown (Holm-adjusted p below
alpha: at most about alpha, and the family-wise rate of at least one shown
effect at most alpha), the share of each verdict, and how the verdict
reads against "no effect" (:data:`PLACEBO_READINGS`), as the right reading
at a true ratio of 1, a false effect or a miss:

- claim 1 (about four times): *not reproduced* is right (four-fold ruled
  out: the 95 % interval wholly outside 3-5); *reproduced* or *opposite*
  is a false effect; *inconclusive* a miss;
- claim 2 (as many iterations, equivalence): *reproduced* is right (the
  90 % interval inside 0.8-1.25); *not reproduced* (an effect shown) or
  *opposite* is a false effect; *inconclusive* a miss;
- claim 3 (farther with the modification): *not reproduced* is right (the
  90 % interval's low end at least 0.8); *reproduced* or *opposite* (an
  effect shown, either way) is a false effect; *inconclusive* a miss.

Rates come with their Monte Carlo standard error sqrt(p (1 - p) / studies)
(0 where none of the studies had it: then below 3 / studies, 95 %).

    python benchmarks/interval_coverage.py --design --maps 5 --studies 4000
    python benchmarks/interval_coverage.py --lambda-star --studies 2000
    python benchmarks/interval_coverage.py --placebo --maps 5 10 --studies 4000 --csv placebo.csv
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import math
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import ModuleType

import numpy as np
import pandas as pd

from ite.study.analysis import CLAIMS, INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED
from ite.study.inference import MAP_INTERVALS, map_interval
from ite.study.sweep import lambda_star

ROOT = Path(__file__).resolve().parents[1]


def _sibling(name: str) -> ModuleType:
    """The module ``benchmarks/{name}.py`` (benchmarks/ is no package), loaded once by its file."""
    key = f"benchmarks_{name}"
    if key not in sys.modules:
        spec = importlib.util.spec_from_file_location(key, Path(__file__).with_name(f"{name}.py"))
        module = importlib.util.module_from_spec(spec)
        sys.modules[key] = module  # a dataclass looks its module up there
        spec.loader.exec_module(module)
    return sys.modules[key]


#: The power simulation, whose model and judging the placebo reuses.
power = _sibling("power")
#: Per-map ratios original / modified measured at the paper's scale (map seeds 0 and 1).
MEASURED_PER_MAP_RATIOS: dict[str, tuple[float, ...]] = {
    "lateral_variance": (2.40, 1.56),
    "iterations": (0.83, 1.32),
    "max_forward": (1.13, 0.95),
}
SEEDS_PER_DAMAGE = 10


def within_map_spreads(statistics: pd.DataFrame, metric: str) -> dict[str, np.ndarray]:
    """Per variant, each damage's (mean, sd) of ``metric``: arrays of shape (damages, 2)."""
    rows = statistics[(statistics["metric"] == metric) & (statistics["damage"] != "all")]
    return {
        variant: rows[[f"mean_{variant}", f"std_{variant}"]].to_numpy(float)
        for variant in ("original", "modified")
    }


def between_map_spread(ratios: tuple[float, ...]) -> float:
    """Standard deviation of the log per-map ratios: the spread of log(original / modified) between maps."""
    return float(np.std(np.log(ratios), ddof=1))


def simulate_means(
    rng: np.random.Generator,
    within: np.ndarray,
    map_effects: np.ndarray,
    seeds: int = SEEDS_PER_DAMAGE,
) -> np.ndarray:
    """Per-map means of one variant: ``map_effects`` (studies, R) scale lognormal experiments.

    ``within`` is (damages, 2): each damage's mean and sd; each map holds
    ``seeds`` experiments per damage.
    """
    mean, sd = within[:, 0], np.maximum(within[:, 1], 1e-12)
    sigma2 = np.log1p((sd / mean) ** 2)
    mu = np.log(mean) - sigma2 / 2
    studies, maps = map_effects.shape
    draws = rng.normal(size=(studies, maps, len(mean), seeds)) * np.sqrt(sigma2)[:, None] + mu[:, None]
    return np.exp(draws).mean(axis=(2, 3)) * np.exp(map_effects)


def coverage(
    within: dict[str, np.ndarray],
    between: float,
    maps: int,
    studies: int,
    rng: np.random.Generator,
    method: str = "t-paired",
    correlation: float = 0.0,
) -> float:
    """Share of ``studies`` simulated studies of ``maps`` maps whose 95 % interval covers the true ratio."""
    # Var(u_o - u_m) = 2 s^2 (1 - rho) is the measured between-map variance of the log ratio.
    s = between / np.sqrt(2 * (1 - correlation))
    first, second = rng.normal(size=(2, studies, maps))
    effect_original = s * first
    effect_modified = s * (correlation * first + np.sqrt(1 - correlation**2) * second)
    original = simulate_means(rng, within["original"], effect_original)
    modified = simulate_means(rng, within["modified"], effect_modified)
    truth = np.log(within["original"][:, 0].mean()) - np.log(within["modified"][:, 0].mean())
    level = map_interval(original, modified, method)
    covered = (np.log(level.low) <= truth) & (truth <= np.log(level.high))
    return float(np.mean(covered))


def experiment_arrays(summary: pd.DataFrame, metric: str) -> dict[str, np.ndarray]:
    """Per variant, ``metric`` averaged over the damages: an array (map seeds, robots).

    A robot is an adaptation seed: the same perturbed robot for every map of
    both variants. Averaging over the damages first is exact for the per-map
    mean, since every map meets every damage with every robot.
    """
    out = {}
    for variant in ("original", "modified"):
        rows = summary[summary["variant"] == variant]
        table = rows.pivot_table(index="map_seed", columns="seed", values=metric, aggfunc="mean")
        out[variant] = table.sort_index().sort_index(axis=1).to_numpy(float)
    return out


def design_coverage(
    arrays: dict[str, np.ndarray],
    maps: int,
    studies: int,
    rng: np.random.Generator,
    pairs: bool = False,
    level: float = 0.95,
) -> dict[str, tuple[float, float]]:
    """Coverage and mean log width of each t interval on studies resampled from the real experiments.

    Each simulated study draws ``maps`` maps per variant (with replacement;
    the same map seed for both variants when ``pairs``) and one set of
    robots (with replacement) that every map meets. The truth is
    ``mean_r log mean(original_r) - mean_r log mean(modified_r)`` over the
    scenario's maps with every robot.
    """
    original, modified = arrays["original"], arrays["modified"]
    n_maps, n_robots = original.shape
    truth = np.mean(np.log(original.mean(axis=1))) - np.mean(np.log(modified.mean(axis=1)))
    robots = rng.integers(0, n_robots, size=(studies, 1, n_robots))
    draw_original = rng.integers(0, n_maps, size=(studies, maps, 1))
    draw_modified = draw_original if pairs else rng.integers(0, n_maps, size=(studies, maps, 1))
    mean_original = original[draw_original, robots].mean(axis=-1)
    mean_modified = modified[draw_modified, robots].mean(axis=-1)
    out = {}
    for method in ("t-paired", "t-welch"):
        result = map_interval(mean_original, mean_modified, method, level)
        low, high = np.log(result.low), np.log(result.high)
        finite = np.isfinite(low) & np.isfinite(high)
        covered = (low <= truth) & (truth <= high)
        out[method] = (float(np.mean(covered[finite])), float(np.mean((high - low)[finite])))
    return out


def lambda_star_coverage(
    replicates: pd.DataFrame, points: pd.DataFrame, studies: int, rng: np.random.Generator, method: str
) -> tuple[float, float, int]:
    """Coverage of :func:`ite.study.sweep.lambda_star`'s interval, its truth, and the studies it crossed in.

    The study's design is kept: each point has its own map seeds (five at
    most points, ten at some). One original map is drawn per map seed,
    normal with the mean and spread of every measured original map's log
    mean, and shared by every point that has that seed; each point's
    modified maps are drawn normal with that point's measured mean and
    spread. The truth is the crossing of 4 by the model's own curve
    (the original mean less each point's modified mean), not the measured
    curve's: where points read different original seeds, the measured
    curve mixes their means.
    """
    rows = replicates[replicates["metric"] == "lateral_variance"]
    curve = list(points[points["on_curve"].astype(bool)]["scenario"])
    rows = rows[rows["scenario"].isin(curve)]
    by_seed = rows.drop_duplicates("map_seed").set_index("map_seed")
    log_original = np.log(by_seed["mean_original"].to_numpy(float))
    seeds = by_seed.index.to_numpy(int)
    modified = {}
    for scenario in curve:
        part = rows[rows["scenario"] == scenario]
        logs = np.log(part["mean_modified"].to_numpy(float))
        modified[scenario] = (part["map_seed"].to_numpy(int), logs.mean(), logs.std(ddof=1))

    def table(original: Mapping[int, float], draw: bool) -> pd.DataFrame:
        parts = []
        for scenario, (own_seeds, mean, sd) in modified.items():
            log_modified = rng.normal(mean, sd, len(own_seeds)) if draw else np.full(len(own_seeds), mean)
            parts.append(
                pd.DataFrame(
                    {
                        "scenario": scenario,
                        "metric": "lateral_variance",
                        "map_seed": own_seeds,
                        "mean_original": np.exp([original[s] for s in own_seeds]),
                        "mean_modified": np.exp(log_modified),
                    }
                )
            )
        return pd.concat(parts)

    exact = table(dict.fromkeys(seeds, log_original.mean()), draw=False)
    truth = lambda_star(exact, points, method=method)["estimate"]
    covered, crossed = 0, 0
    for _ in range(studies):
        drawn = dict(
            zip(seeds, rng.normal(log_original.mean(), log_original.std(ddof=1), len(seeds)), strict=True)
        )
        result = lambda_star(table(drawn, draw=True), points, method=method)
        if np.isfinite(result["ci_low"]):
            crossed += 1
            covered += int(result["ci_low"] <= truth <= result["ci_high"])
    return covered / max(crossed, 1), float(truth), crossed


def _snapshot_points(claims: pd.DataFrame) -> pd.DataFrame:
    """The snapshot's points of the sweep, from the scenario names (the workflow writes sweep.csv)."""
    scales = {"paper": 1.0, "unit-dm": 10.0, "unit-cm": 100.0, "unit-mm": 1000.0}
    for name in claims["scenario"].unique():
        if name.startswith("unit-") and name[5:6].isdigit():
            scales[name] = float(name[5:])
    rows = [
        {"scenario": name, "penalty_weight": scale * 0.4 / 0.6, "on_curve": True}
        for name, scale in scales.items()
        if name in set(claims["scenario"])
    ]
    return pd.DataFrame(rows).sort_values("penalty_weight").reset_index(drop=True)


def main_design(args: argparse.Namespace) -> None:
    rng = np.random.default_rng(args.seed)
    kind = "the same map seed for both variants" if args.pairs else "independent map draws per variant"
    print(f"design simulation: {args.studies} studies per cell, {kind}, robots shared by every map")
    print(f"{'scenario':<16}{'claim':<18}{'R':>3}{'paired':>9}{'width':>8}{'welch':>9}{'width':>8}")
    for path in sorted(args.scenarios.glob("*/summary.csv")):
        summary = pd.read_csv(path)
        for claim in CLAIMS:
            arrays = experiment_arrays(summary, claim["metric"])
            for r in args.maps:
                result = design_coverage(arrays, r, args.studies, rng, args.pairs)
                (cp, wp), (cw, ww) = result["t-paired"], result["t-welch"]
                cells = f"{cp:>9.3f}{wp:>8.3f}{cw:>9.3f}{ww:>8.3f}"
                print(f"{path.parent.name:<16}{claim['metric']:<18}{r:>3}{cells}")


def main_lambda_star(args: argparse.Namespace) -> None:
    rng = np.random.default_rng(args.seed)
    replicates = pd.read_csv(args.snapshot / "replicates.csv")
    sweep_path = args.snapshot / "sweep.csv"
    if sweep_path.exists():
        points = pd.read_csv(sweep_path).drop_duplicates("scenario")
    else:
        points = _snapshot_points(pd.read_csv(args.snapshot / "claims.csv"))
    print(f"lambda* coverage: {args.studies} simulated sweeps, points {', '.join(points['scenario'])}")
    for method in ("t-paired", "t-welch"):
        coverage_, truth, crossed = lambda_star_coverage(replicates, points, args.studies, rng, method)
        print(
            f"{method:<10} true lambda* {truth:.3g}: coverage {coverage_:.3f} "
            f"({crossed} studies with an interval)"
        )


#: Per claim's metric, the right reading of a placebo study (no true difference) under the claim's rule.
#: Every other decisive verdict is a false effect; ``inconclusive`` is a miss.
PLACEBO_READINGS: dict[str, str] = {
    "lateral_variance": NOT_REPRODUCED,
    "iterations": REPRODUCED,
    "max_forward": NOT_REPRODUCED,
}
PLACEBO_MAPS: tuple[int, ...] = (5, 10)
SHOWN, FALSE_EFFECT, MISS = "effect shown", "false effect", "miss"
ANY_SHOWN, ANY_FALSE = "any effect shown", "any false effect"
#: The family's rows of the placebo table: over the three claims of a study.
FAMILY = "all three"
PLACEBO_COLUMNS: tuple[str, ...] = (
    "scenario",
    "maps",
    "claim",
    "metric",
    "quantity",
    "value",
    "mc_se",
    "right_reading",
    "studies",
    "seed",
    "alpha",
)


def false_effects(metric: str) -> tuple[str, ...]:
    """The verdicts of the claim on ``metric`` that are false effects in a placebo study."""
    return tuple(v for v in power.ORDER if v not in (PLACEBO_READINGS[metric], INCONCLUSIVE))


def placebo_model(replicates: pd.DataFrame, scenario: str):
    """``power.py``'s model of ``scenario`` with the original arm's mean and covariance for both arms."""
    model = power.scenario_model(replicates, scenario)
    same = model.mean["original"]
    spread = model.cov["original"]
    return dataclasses.replace(
        model, mean={arm: same.copy() for arm in power.ARMS}, cov={arm: spread.copy() for arm in power.ARMS}
    )


def placebo_cell(
    model, maps: int, studies: int, seed: int, alpha: float = 0.05
) -> dict[str, dict[str, tuple[float, float]]]:
    """Claim (and :data:`FAMILY`) -> quantity -> (rate, Monte Carlo standard error) over ``studies``.

    ``model`` is a :func:`placebo_model` (any ``power.Model`` is drawn as it
    is). Per claim: the share whose effect is shown (:data:`SHOWN`), of each
    verdict, of false effects and of misses; for the family, the share of
    studies with at least one effect shown or one false effect.
    """
    rng = power.cell_rng(seed, f"placebo {model.scenario}", maps)
    original, modified = power.draw(model, maps, studies, rng)
    judged, shown = power.judge(original, modified, alpha, power.PRIMARY)
    false = np.stack([np.isin(judged[:, k], false_effects(m)) for k, m in enumerate(power.METRICS)], axis=1)

    def rate(hits: np.ndarray) -> tuple[float, float]:
        p = float(np.mean(hits))
        return p, math.sqrt(p * (1 - p) / len(hits))

    out: dict[str, dict[str, tuple[float, float]]] = {}
    for k, claim in enumerate(CLAIMS):
        quantities = {SHOWN: rate(shown[:, k])}
        quantities.update({verdict: rate(judged[:, k] == verdict) for verdict in power.ORDER})
        quantities[FALSE_EFFECT] = rate(false[:, k])
        quantities[MISS] = rate(judged[:, k] == INCONCLUSIVE)
        out[claim["claim"]] = quantities
    out[FAMILY] = {ANY_SHOWN: rate(shown.any(axis=1)), ANY_FALSE: rate(false.any(axis=1))}
    return out


def placebo_readings_lines() -> list[str]:
    """What "no effect" reads as under each claim's rule, one line per claim."""
    lines = []
    for claim in CLAIMS:
        metric = claim["metric"]
        lines.append(
            f"  {claim['claim']:<18}right: {PLACEBO_READINGS[metric]}; "
            f"false effect: {' or '.join(false_effects(metric))}; miss: {INCONCLUSIVE}"
        )
    return lines


def placebo_lines(scenario: str, cells: dict[int, dict]) -> list[str]:
    """The printed table of one scenario: rows of quantities per claim, a column per R."""
    maps = list(cells)
    lines = [
        f"{'claim':<18}{'quantity':<18}" + "".join(f"{f'R={r}':>16}" for r in maps),
    ]
    for name in [claim["claim"] for claim in CLAIMS] + [FAMILY]:
        for i, quantity in enumerate(cells[maps[0]][name]):
            values = "".join(
                f"{cells[r][name][quantity][0]:>9.4f} ±{cells[r][name][quantity][1]:.4f}" for r in maps
            )
            lines.append(f"{name if i == 0 else '':<18}{quantity:<18}{values}")
    return [f"scenario {scenario}", *lines]


def placebo_rows(scenario: str, cells: dict[int, dict], studies: int, seed: int, alpha: float) -> list[dict]:
    """The tidy rows of one scenario: one per R, claim (or the family) and quantity."""
    metrics = {claim["claim"]: claim["metric"] for claim in CLAIMS}
    rows = []
    for r, cell in cells.items():
        for name, quantities in cell.items():
            metric = metrics.get(name, "")
            for quantity, (value, se) in quantities.items():
                rows.append(
                    {
                        "scenario": scenario,
                        "maps": r,
                        "claim": name,
                        "metric": metric,
                        "quantity": quantity,
                        "value": value,
                        "mc_se": se,
                        "right_reading": PLACEBO_READINGS.get(metric, ""),
                        "studies": studies,
                        "seed": seed,
                        "alpha": alpha,
                    }
                )
    return rows


def main_placebo(args: argparse.Namespace) -> list[dict]:
    """Run ``--placebo``; returns the tidy rows (written with ``--csv``)."""
    try:
        replicates = power.read_replicates(args.snapshot / "replicates.csv")
        model = placebo_model(replicates, args.scenario)
    except power.PowerError as error:
        sys.exit(f"coverage.py: {error}")
    maps = args.maps or list(PLACEBO_MAPS)
    print(
        f"placebo: {args.studies} simulated studies per R, seed {args.seed}; both arms the original arm of "
        f"{args.scenario} ({model.observed_maps} map seeds: mean and covariance of the log per-map means), "
        "drawn independently"
    )
    print(f"judged as the study: {power.PRIMARY}, Holm over the 3 claims, alpha {args.alpha:g}")
    print("no effect reads, per claim:")
    print("\n".join(placebo_readings_lines()))
    print(
        f"{SHOWN}: Holm-adjusted p below alpha, either direction (on claim 1 an effect shown above 1 "
        f"still reads {NOT_REPRODUCED}); rate ± Monte Carlo standard error"
    )
    start = time.perf_counter()
    cells = {r: placebo_cell(model, r, args.studies, args.seed, args.alpha) for r in maps}
    elapsed = time.perf_counter() - start
    print("\n".join(placebo_lines(args.scenario, cells)))
    print(f"run time {elapsed:.1f} s")
    rows = placebo_rows(args.scenario, cells, args.studies, args.seed, args.alpha)
    if args.csv is not None:
        pd.DataFrame(rows, columns=list(PLACEBO_COLUMNS)).to_csv(args.csv, index=False)
        print(f"wrote {args.csv}")
    return rows


def main(argv: Sequence[str] | None = None) -> list[dict] | None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--maps", type=int, nargs="+", default=None, help="values of R (2 3 5 10; with --placebo 5 10)"
    )
    parser.add_argument("--studies", type=int, default=4000, help="simulated studies per R and metric")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--correlation", type=float, default=0.0, help="of the two variants' map effects")
    parser.add_argument("--design", action="store_true", help="resample the real experiments (see above)")
    parser.add_argument("--pairs", action="store_true", help="with --design: one map seed for both variants")
    parser.add_argument("--lambda-star", action="store_true", help="coverage of the lambda* interval")
    parser.add_argument("--placebo", action="store_true", help="original maps against original maps")
    parser.add_argument(
        "--scenario", default="paper", help="with --placebo: the scenario of the original arm"
    )
    parser.add_argument("--alpha", type=float, default=0.05, help="with --placebo: Holm-adjusted p below it")
    parser.add_argument("--csv", type=Path, default=None, help="with --placebo: write the tidy table here")
    parser.add_argument(
        "--scenarios",
        type=Path,
        default=ROOT / "docs" / "results" / "scenarios",
        help="with --design: a folder of {scenario}/summary.csv",
    )
    parser.add_argument(
        "--snapshot",
        type=Path,
        default=ROOT / "docs" / "results",
        help="with --lambda-star or --placebo: the folder of replicates.csv (and sweep.csv)",
    )
    parser.add_argument(
        "--statistics",
        type=Path,
        default=ROOT / "docs" / "results" / "statistics.csv",
        help="statistics.csv giving each damage's within-map mean and sd",
    )
    args = parser.parse_args(argv)
    if any(r < 2 for r in args.maps or ()) or args.studies < 1 or not -1 < args.correlation < 1:
        parser.error("R must be >= 2, --studies >= 1 and --correlation in (-1, 1)")
    if not 0 < args.alpha < 1:
        parser.error(f"--alpha must lie in (0, 1), not {args.alpha}")
    if args.placebo:
        return main_placebo(args)
    args.maps = args.maps or [2, 3, 5, 10]
    if args.design:
        main_design(args)
        return None
    if args.lambda_star:
        main_lambda_star(args)
        return None
    statistics = pd.read_csv(args.statistics)
    rng = np.random.default_rng(args.seed)
    print(f"within-map spreads from {args.statistics}; between-map spreads from the per-map ratios")
    print(f"{args.studies} simulated studies per cell; correlation of the map effects {args.correlation}")
    header = f"{'metric':<18}{'between sd':>11}{'method':>12}" + "".join(f"{f'R={r}':>8}" for r in args.maps)
    print(header)
    for metric, ratios in MEASURED_PER_MAP_RATIOS.items():
        within = within_map_spreads(statistics, metric)
        between = between_map_spread(ratios)
        for method in MAP_INTERVALS:
            cells = [
                coverage(within, between, r, args.studies, rng, method, args.correlation) for r in args.maps
            ]
            print(f"{metric:<18}{between:>11.3f}{method:>12}" + "".join(f"{c:>8.3f}" for c in cells))
    return None


if __name__ == "__main__":
    main()
