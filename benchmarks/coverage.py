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

    python benchmarks/coverage.py                       # R = 2, 3, 5, 10; every t method
    python benchmarks/coverage.py --maps 2 5 --studies 1000 --correlation 0.5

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

    python benchmarks/coverage.py --design --maps 5 --studies 4000
    python benchmarks/coverage.py --lambda-star --studies 2000
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from ite.study.analysis import CLAIMS
from ite.study.inference import MAP_INTERVALS, map_interval
from ite.study.sweep import lambda_star

ROOT = Path(__file__).resolve().parents[1]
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

    Per-map log means of the lateral variance are drawn normal with each
    point's measured mean and spread, the original maps shared by every
    point (one draw per map seed); the truth is the measured curve's
    crossing of 4.
    """
    rows = replicates[replicates["metric"] == "lateral_variance"]
    truth = lambda_star(replicates, points, method=method)["estimate"]
    curve = points[points["on_curve"].astype(bool)]["scenario"]
    first = rows[rows["scenario"] == curve.iloc[0]]
    log_original = np.log(first["mean_original"].to_numpy(float))
    seeds = first["map_seed"].to_numpy(int)
    covered, crossed = 0, 0
    for _ in range(studies):
        drawn_original = rng.normal(log_original.mean(), log_original.std(ddof=1), len(seeds))
        parts = []
        for scenario in curve:
            log_modified = np.log(rows[rows["scenario"] == scenario]["mean_modified"].to_numpy(float))
            drawn = rng.normal(log_modified.mean(), log_modified.std(ddof=1), len(seeds))
            parts.append(
                pd.DataFrame(
                    {
                        "scenario": scenario,
                        "metric": "lateral_variance",
                        "map_seed": seeds,
                        "mean_original": np.exp(drawn_original),
                        "mean_modified": np.exp(drawn),
                    }
                )
            )
        result = lambda_star(pd.concat(parts), points, method=method)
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", type=int, nargs="+", default=[2, 3, 5, 10], help="values of R")
    parser.add_argument("--studies", type=int, default=4000, help="simulated studies per R and metric")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--correlation", type=float, default=0.0, help="of the two variants' map effects")
    parser.add_argument("--design", action="store_true", help="resample the real experiments (see above)")
    parser.add_argument("--pairs", action="store_true", help="with --design: one map seed for both variants")
    parser.add_argument("--lambda-star", action="store_true", help="coverage of the lambda* interval")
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
        help="with --lambda-star: the folder of replicates.csv and sweep.csv",
    )
    parser.add_argument(
        "--statistics",
        type=Path,
        default=ROOT / "docs" / "results" / "statistics.csv",
        help="statistics.csv giving each damage's within-map mean and sd",
    )
    args = parser.parse_args()
    if any(r < 2 for r in args.maps) or args.studies < 1 or not -1 < args.correlation < 1:
        parser.error("R must be >= 2, --studies >= 1 and --correlation in (-1, 1)")
    if args.design:
        main_design(args)
        return
    if args.lambda_star:
        main_lambda_star(args)
        return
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


if __name__ == "__main__":
    main()
