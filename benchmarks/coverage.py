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

    python benchmarks/coverage.py                       # R = 2, 3, 5, 10; both t methods
    python benchmarks/coverage.py --maps 2 5 --studies 1000 --correlation 0.5
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from ite.study.inference import MAP_INTERVALS, map_interval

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", type=int, nargs="+", default=[2, 3, 5, 10], help="values of R")
    parser.add_argument("--studies", type=int, default=4000, help="simulated studies per R and metric")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--correlation", type=float, default=0.0, help="of the two variants' map effects")
    parser.add_argument(
        "--statistics",
        type=Path,
        default=ROOT / "docs" / "results" / "statistics.csv",
        help="statistics.csv giving each damage's within-map mean and sd",
    )
    args = parser.parse_args()
    if any(r < 2 for r in args.maps) or args.studies < 1 or not -1 < args.correlation < 1:
        parser.error("R must be >= 2, --studies >= 1 and --correlation in (-1, 1)")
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
