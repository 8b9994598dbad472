"""Power of the study's rules: how often a claim gets a decisive verdict with R maps per variant.

A verdict is *decisive* when :func:`ite.study.analysis.claim_verdict` gives
anything but ``inconclusive``. The script estimates, per scenario of the
snapshot's ``docs/results/replicates.csv`` and per claim, the probability of
each verdict when a study like that scenario's has R maps per variant, and
the smallest R at which a decisive verdict reaches 80 %.

The model. Per arm (original, modified), each map is one vector of the three
log per-map means (lateral variance, iterations, max forward), drawn from a
multivariate normal whose mean and covariance are the scenario's observed
ones across its map seeds: the original arm's from its maps, the modified
arm's from its own. The correlation between the claims' metrics within a map
is so kept, and Holm over a scenario's three claims acts as in the study. The
two arms are drawn independently (the variants of a map seed share nothing
but MAP-Elites' first random gaits; Welch, the study's primary interval,
assumes as much). The true ratio original / modified of a metric is then
exp(mean log original - mean log modified), the scenario's observed
geometric-mean ratio; ``--target-ratio`` moves the modified arm's mean log
lateral variance so that the true lateral-variance ratio is the value given,
its spread unchanged.

Each simulated study is judged as :func:`ite.study.claims.assess` judges a
scenario: per claim, :func:`ite.study.inference.map_interval` (``t-welch``)
gives the estimate, its 95 % interval and p, and its 90 % interval (the
equivalence test's); :func:`ite.study.inference.holm` adjusts the three p of
the study; an effect is shown where the adjusted p is below alpha; and
:func:`ite.study.analysis.claim_verdict` says the verdict. The rules are the
project's, read at run time, never restated here.

The spread is an assumption: the observed spread of a few maps (5 per arm
in the snapshot) is taken as the true one, though it is itself uncertain (with
4 degrees of freedom, the true standard deviation may be 0.6 to 2.9 times the
observed one, 95 %); so is the true ratio, taken as the observed estimate.
The figures say what the rules would do if the truth were what the snapshot
saw. A cell's Monte Carlo standard error is at most 0.5 / sqrt(studies)
(0.011 at the default 2000).

    python benchmarks/power.py                                   # the paper scenario
    python benchmarks/power.py --scenarios paper unit-31.6 --csv power.csv
    python benchmarks/power.py --scenarios paper --target-ratio 4  # at a true ratio of 4
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from ite.study import analysis
from ite.study.analysis import CLAIMS, INCONCLUSIVE, NOT_REPRODUCED, OPPOSITE, REPRODUCED
from ite.study.inference import MAP_INTERVALS, holm, map_interval

ROOT = Path(__file__).resolve().parents[1]
REPLICATES = ROOT / "docs" / "results" / "replicates.csv"
#: The claims' metrics, in the order of :data:`ite.study.analysis.CLAIMS` (the last axis of every draw).
METRICS: tuple[str, ...] = tuple(claim["metric"] for claim in CLAIMS)
ARMS: tuple[str, ...] = ("original", "modified")
#: The verdicts in the order of the tables: the three decisive ones, then inconclusive.
ORDER: tuple[str, ...] = (REPRODUCED, NOT_REPRODUCED, OPPOSITE, INCONCLUSIVE)
PRIMARY = "t-welch"
POWER = 0.8
CSV_COLUMNS: tuple[str, ...] = (
    "scenario",
    "claim",
    "metric",
    "maps",
    "verdict",
    "share",
    "decisive_share",
    "studies",
    "seed",
    "target_ratio",
    "maps_for_80",
)


class PowerError(ValueError):
    """Input the script cannot use: a missing file, an unknown scenario, too few maps."""


@dataclass(frozen=True)
class Model:
    """One scenario's simulation model: per arm, the mean and covariance of the three log per-map means.

    ``mean[arm]`` is (3,), ``cov[arm]`` (3, 3), in the order of :data:`METRICS`;
    ``observed_maps`` the number of map seeds they were measured on.
    """

    scenario: str
    mean: dict[str, np.ndarray]
    cov: dict[str, np.ndarray]
    observed_maps: int

    def true_ratio(self, metric: str) -> float:
        """The model's true ratio original / modified of ``metric``: exp of the difference of mean logs."""
        k = METRICS.index(metric)
        return float(math.exp(self.mean["original"][k] - self.mean["modified"][k]))


def read_replicates(path: str | Path) -> pd.DataFrame:
    """The per-map means table (``replicates.csv``); :class:`PowerError` if missing or short of columns."""
    path = Path(path)
    if not path.is_file():
        raise PowerError(f"no replicates table at {path}")
    table = pd.read_csv(path)
    needed = {"scenario", "metric", "map_seed", "mean_original", "mean_modified"}
    missing = needed - set(table.columns)
    if missing:
        raise PowerError(f"{path} lacks the column(s) {', '.join(sorted(missing))}")
    return table


def scenario_model(replicates: pd.DataFrame, scenario: str, target_ratio: float | None = None) -> Model:
    """The model of ``scenario`` (see the module's docstring) from its rows of ``replicates``.

    Only map seeds with all three metrics count. ``target_ratio`` sets the
    true lateral-variance ratio by moving the modified arm's mean log.
    """
    rows = replicates[replicates["scenario"] == scenario]
    if rows.empty:
        known = ", ".join(sorted(replicates["scenario"].unique()))
        raise PowerError(f"unknown scenario {scenario!r}; the replicates table has {known}")
    mean, cov = {}, {}
    for arm in ARMS:
        wide = rows.pivot_table(index="map_seed", columns="metric", values=f"mean_{arm}")
        missing = [m for m in METRICS if m not in wide.columns]
        if missing:
            raise PowerError(f"scenario {scenario!r} has no rows of {', '.join(missing)}")
        values = wide[list(METRICS)].dropna().to_numpy(float)
        if len(values) < 2:
            raise PowerError(f"scenario {scenario!r} has {len(values)} map seed(s) with every metric; need 2")
        if np.any(values <= 0):
            raise PowerError(f"scenario {scenario!r} has a per-map mean that is not positive (no log)")
        logs = np.log(values)
        mean[arm] = logs.mean(axis=0)
        cov[arm] = np.cov(logs, rowvar=False, ddof=1)
    if target_ratio is not None:
        if not target_ratio > 0:
            raise PowerError(f"--target-ratio must be positive, not {target_ratio}")
        k = METRICS.index("lateral_variance")
        mean["modified"] = mean["modified"].copy()
        mean["modified"][k] = mean["original"][k] - math.log(target_ratio)
    return Model(scenario, mean, cov, observed_maps=len(values))


def draw(model: Model, maps: int, studies: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Per-map means of ``studies`` simulated studies of ``maps`` maps per arm: (studies, maps, 3) each."""
    out = []
    for arm in ARMS:
        logs = rng.multivariate_normal(model.mean[arm], model.cov[arm], size=(studies, maps), method="eigh")
        out.append(np.exp(logs))
    return out[0], out[1]


def verdicts(
    original: np.ndarray, modified: np.ndarray, alpha: float = 0.05, method: str = PRIMARY
) -> np.ndarray:
    """Each simulated study's verdict of each claim, as :func:`ite.study.claims.assess` gives it.

    ``original`` and ``modified`` are per-map means (studies, maps, 3), the
    last axis in the order of :data:`METRICS`. Returns an array of verdicts
    (studies, 3).
    """
    return judge(original, modified, alpha, method)[0]


def judge(
    original: np.ndarray, modified: np.ndarray, alpha: float = 0.05, method: str = PRIMARY
) -> tuple[np.ndarray, np.ndarray]:
    """Each simulated study's verdicts (as :func:`verdicts`) and whether each claim's effect is shown.

    An effect against 1 is shown where the claim's Holm-adjusted p (over the
    study's three claims) is below ``alpha``: the ``shown`` that
    :func:`ite.study.analysis.claim_verdict` reads. Returns two arrays
    (studies, 3): the verdicts and the booleans.
    """
    main = [map_interval(original[..., k], modified[..., k], method, 0.95) for k in range(len(METRICS))]
    tost = [map_interval(original[..., k], modified[..., k], method, 0.90) for k in range(len(METRICS))]
    p = np.stack([np.atleast_1d(level.p) for level in main], axis=-1)
    columns = [
        [np.atleast_1d(getattr(level, name)) for level in main] for name in ("ratio", "low", "high")
    ] + [[np.atleast_1d(getattr(level, name)) for level in tost] for name in ("low", "high")]
    out = np.empty(p.shape, dtype=object)
    shown = np.zeros(p.shape, dtype=bool)
    for study in range(p.shape[0]):
        adjusted = holm(p[study])
        for k, metric in enumerate(METRICS):
            ratio, low, high, eq_low, eq_high = (float(column[k][study]) for column in columns)
            shown[study, k] = bool(np.isfinite(adjusted[k]) and adjusted[k] < alpha)
            # Looked up on the module at each call: the rule is the project's, whatever it is now.
            out[study, k] = analysis.claim_verdict(
                metric, ratio, low, high, eq_low, eq_high, bool(shown[study, k])
            )
    return out, shown


def cell_rng(seed: int, scenario: str, maps: int) -> np.random.Generator:
    """The Generator of one cell: fixed by the seed, the scenario and R, whatever else is run."""
    return np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(scenario.encode()), maps]))


def cell(
    model: Model, maps: int, studies: int, seed: int, alpha: float = 0.05, method: str = PRIMARY
) -> dict[str, dict[str, float]]:
    """Claim -> verdict -> share of ``studies`` simulated studies of ``maps`` maps per arm."""
    original, modified = draw(model, maps, studies, cell_rng(seed, model.scenario, maps))
    judged = verdicts(original, modified, alpha, method)
    return {
        claim["claim"]: {verdict: float(np.mean(judged[:, k] == verdict)) for verdict in ORDER}
        for k, claim in enumerate(CLAIMS)
    }


def decisive(shares: dict[str, float]) -> float:
    """The share of decisive verdicts: every verdict but inconclusive."""
    return 1.0 - shares[INCONCLUSIVE]


class Power:
    """The cells of one scenario, computed once each (the table's and the search's cells are the same)."""

    def __init__(self, model: Model, studies: int, seed: int, alpha: float = 0.05, method: str = PRIMARY):
        self.model, self.studies, self.seed, self.alpha, self.method = model, studies, seed, alpha, method
        self._cells: dict[int, dict[str, dict[str, float]]] = {}

    def __call__(self, maps: int) -> dict[str, dict[str, float]]:
        if maps < 2:
            raise PowerError(f"R must be at least 2 maps per variant, not {maps}")
        if maps not in self._cells:
            self._cells[maps] = cell(self.model, maps, self.studies, self.seed, self.alpha, self.method)
        return self._cells[maps]

    def maps_for(self, power: float = POWER, cap: int = 100) -> dict[str, int | None]:
        """Per claim, the smallest R in 2..cap whose decisive share reaches ``power``; None above the cap.

        R is scanned upwards, one at a time, until every claim has reached
        it or the cap: the first R whose estimate reaches it, noise and all.
        """
        found: dict[str, int | None] = {claim["claim"]: None for claim in CLAIMS}
        for maps in range(2, cap + 1):
            shares = self(maps)
            for claim, value in found.items():
                if value is None and decisive(shares[claim]) >= power:
                    found[claim] = maps
            if all(value is not None for value in found.values()):
                break
        return found


def spread_uncertainty(maps: int) -> tuple[float, float]:
    """The 95 % range of true sd / observed sd with ``maps`` maps (chi-square, maps - 1 df)."""
    df = maps - 1
    return (
        math.sqrt(df / scipy_stats.chi2.ppf(0.975, df)),
        math.sqrt(df / scipy_stats.chi2.ppf(0.025, df)),
    )


def table_lines(model: Model, power: Power, maps: Sequence[int], found: dict[str, int | None], cap: int):
    """The printed table of one scenario: per claim, the decisive share and each verdict's, per R."""
    ratios = ", ".join(f"{claim['claim']} {model.true_ratio(claim['metric']):.3g}" for claim in CLAIMS)
    low, high = spread_uncertainty(model.observed_maps)
    lines = [
        f"scenario {model.scenario}: true ratios original / modified {ratios}",
        f"  spreads of {model.observed_maps} maps per arm taken as true (the true sd may be "
        f"{low:.2f} to {high:.2f} times the observed one, 95 %)",
        f"  {'claim':<18}{'share':<16}" + "".join(f"{f'R={r}':>8}" for r in maps) + f"{'R for 80 %':>13}",
    ]
    for claim in CLAIMS:
        name = claim["claim"]
        reached = found[name]
        r80 = str(reached) if reached is not None else f"above {cap}"
        cells = [power(r)[name] for r in maps]
        lines.append(
            f"  {name:<18}{'decisive':<16}" + "".join(f"{decisive(c):>8.3f}" for c in cells) + f"{r80:>13}"
        )
        for verdict in ORDER:
            lines.append(f"  {'':<18}{verdict:<16}" + "".join(f"{c[verdict]:>8.3f}" for c in cells))
    return lines


def csv_rows(
    model: Model,
    power: Power,
    maps: Sequence[int],
    found: dict[str, int | None],
    target_ratio: float | None,
) -> list[dict]:
    """The tidy rows of one scenario: one per claim, R and verdict."""
    rows = []
    for claim in CLAIMS:
        for r in maps:
            shares = power(r)[claim["claim"]]
            for verdict in ORDER:
                rows.append(
                    {
                        "scenario": model.scenario,
                        "claim": claim["claim"],
                        "metric": claim["metric"],
                        "maps": r,
                        "verdict": verdict,
                        "share": shares[verdict],
                        "decisive_share": decisive(shares),
                        "studies": power.studies,
                        "seed": power.seed,
                        "target_ratio": target_ratio if target_ratio is not None else math.nan,
                        "maps_for_80": found[claim["claim"]],
                    }
                )
    return rows


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", nargs="+", default=["paper"], help="scenarios of the replicates table")
    parser.add_argument(
        "--maps", type=int, nargs="+", default=[5, 10, 20, 30], help="values of R per variant"
    )
    parser.add_argument("--studies", type=int, default=2000, help="simulated studies per scenario and R")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--alpha", type=float, default=0.05, help="Holm-adjusted p below it shows an effect")
    parser.add_argument("--method", choices=MAP_INTERVALS, default=PRIMARY, help="the map-level interval")
    parser.add_argument("--cap", type=int, default=100, help="largest R searched for 80 %% decisive")
    parser.add_argument("--replicates", type=Path, default=REPLICATES, help="the per-map means table")
    parser.add_argument(
        "--target-ratio", type=float, default=None, help="set the true lateral-variance ratio to this value"
    )
    parser.add_argument("--csv", type=Path, default=None, help="write the tidy table here")
    args = parser.parse_args(argv)
    if any(r < 2 for r in args.maps):
        parser.error(f"R must be at least 2 maps per variant: --maps {' '.join(map(str, args.maps))}")
    if args.cap < 2:
        parser.error(f"--cap must be at least 2, not {args.cap}")
    if args.studies < 1:
        parser.error(f"--studies must be at least 1, not {args.studies}")
    if not 0 < args.alpha < 1:
        parser.error(f"--alpha must lie in (0, 1), not {args.alpha}")
    if args.target_ratio is not None and not args.target_ratio > 0:
        parser.error(f"--target-ratio must be positive, not {args.target_ratio}")
    return args


def main(argv: Sequence[str] | None = None) -> list[dict]:
    """Run the script; returns the tidy rows it prints (and writes with ``--csv``)."""
    args = parse(argv)
    try:
        replicates = read_replicates(args.replicates)
        models = [scenario_model(replicates, name, args.target_ratio) for name in args.scenarios]
    except PowerError as error:
        sys.exit(f"power.py: {error}")
    start = time.perf_counter()
    target = f"; true lateral-variance ratio set to {args.target_ratio:g}" if args.target_ratio else ""
    print(
        f"power of the study's rules ({args.method}, Holm over the 3 claims, alpha {args.alpha:g}): "
        f"{args.studies} simulated studies per cell, seed {args.seed}{target}"
    )
    print(
        "model: per arm, per-map log means multivariate normal with the scenario's observed mean and "
        "covariance; arms independent"
    )
    rows = []
    for model in models:
        power = Power(model, args.studies, args.seed, args.alpha, args.method)
        found = power.maps_for(POWER, args.cap)
        print()
        print("\n".join(table_lines(model, power, args.maps, found, args.cap)))
        rows.extend(csv_rows(model, power, args.maps, found, args.target_ratio))
    elapsed = time.perf_counter() - start
    print(f"\nrun time {elapsed:.1f} s")
    if args.csv is not None:
        frame = pd.DataFrame(rows, columns=list(CSV_COLUMNS))
        frame["maps_for_80"] = frame["maps_for_80"].astype("Int64")
        frame.to_csv(args.csv, index=False)
        print(f"wrote {args.csv}")
    return rows


if __name__ == "__main__":
    main()
