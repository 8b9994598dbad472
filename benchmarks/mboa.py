"""Time one M-BOA step (GP update plus UCB) over a full 15,625-cell map, beside one trial's simulation.

A step is what the adaptation loop does between two trials: add the trial's
observation to the Gaussian process (incremental Cholesky update of eq 2-3
at every elite) and take the UCB argmax (eq 6). The map is synthetic: one
elite per cell of the 5^6 grid, its descriptor jittered around the cell
centre, its performance random; neither changes the cost. The from-scratch
posterior (:func:`ite.adapt.gp.gp_posterior`) after 30 trials is timed too, and
so is one trial's 5 s simulation on the damaged robot, for scale.

    python benchmarks/mboa.py --runs 20
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ite.adapt import mboa
from ite.adapt.gp import GaussianProcess, MapPrior, Matern52, gp_posterior
from ite.settings import Settings
from ite.sim.controller import tripod
from ite.sim.simulation import make_evaluator

N_CELLS = 5**6


def full_map(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    bins = np.stack(np.unravel_index(np.arange(N_CELLS), (5,) * 6), axis=1)
    descriptors = np.clip(bins / 4 + rng.uniform(-0.1, 0.1, bins.shape), 0.0, 1.0)
    return descriptors, rng.uniform(0.0, 2.0, N_CELLS)


def time_steps(descriptors: np.ndarray, performance: np.ndarray, trials: int, rng: np.random.Generator):
    settings = Settings().adaptation
    gp = GaussianProcess(
        Matern52(settings.length_scale), MapPrior(descriptors, performance), settings.noise, trials
    )
    ucb = mboa.UCB(settings.kappa)
    seconds = np.empty(trials)
    observed = rng.uniform(0.0, 1.0, trials)
    for t in range(trials):
        start = time.perf_counter()
        elite = ucb(gp.mean, gp.sigma)
        gp.add(elite, float(observed[t]))
        seconds[t] = time.perf_counter() - start
    return seconds, gp


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=20, help="adaptation runs of 30 steps to time")
    parser.add_argument("--trials", type=int, default=30, help="steps per run (paper's cap: 30)")
    parser.add_argument("--simulations", type=int, default=20, help="single trials to simulate")
    parser.add_argument("--damage", default="leg-1")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if min(args.runs, args.trials, args.simulations) < 1:
        parser.error("--runs, --trials and --simulations must be >= 1")

    rng = np.random.default_rng(args.seed)
    descriptors, performance = full_map(rng)
    time_steps(descriptors, performance, args.trials, rng)  # warm caches and allocators
    steps = np.concatenate(
        [time_steps(descriptors, performance, args.trials, rng)[0] for _ in range(args.runs)]
    )
    _, gp = time_steps(descriptors, performance, args.trials, rng)
    start = time.perf_counter()
    tried = gp.observed
    gp_posterior(
        descriptors,
        performance,
        descriptors[tried],
        gp.observations,
        performance[tried],
        Settings().adaptation.length_scale,
        Settings().adaptation.noise,
    )
    scratch = time.perf_counter() - start

    settings = Settings()
    with make_evaluator(args.damage, settings.simulation, settings.reality_gap, args.seed) as evaluator:
        gait = tripod(settings.simulation.layout)[None, :]
        evaluator.evaluate(gait)
        sim = np.empty(args.simulations)
        for i in range(args.simulations):
            start = time.perf_counter()
            evaluator.evaluate(gait)
            sim[i] = time.perf_counter() - start

    ms = 1e3
    print(f"map: {N_CELLS} elites; {args.runs} runs x {args.trials} steps")
    print(
        f"GP update + UCB per step: median {np.median(steps) * ms:.2f} ms, "
        f"95th percentile {np.percentile(steps, 95) * ms:.2f} ms, max {steps.max() * ms:.2f} ms "
        f"(target <= 5 ms)"
    )
    print(f"from-scratch gp_posterior after {args.trials} trials: {scratch * ms:.2f} ms")
    print(
        f"one trial's simulation ({settings.simulation.duration:g} s at dt {settings.simulation.timestep:g}, "
        f"{args.damage}): median {np.median(sim) * ms:.2f} ms"
    )


if __name__ == "__main__":
    main()
