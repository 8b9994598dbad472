"""Map-building throughput against the bare evaluator, bookkeeping share and peak memory.

At the same timestep, threads and batch size, ``--repeats`` rounds of:

1. :func:`ite.qd.map_build.build_map` with the budget, recording the batches
   of controllers it hands to the evaluator; its per-batch log separates the
   evaluator's time from everything else (selection, mutation, archive
   insertion, statistics, log and checkpoint writes);
2. the bare evaluator (``Evaluator.evaluate``) on exactly those batches, so
   that both sides simulate the same gaits (the cost of a step depends on the
   contacts, hence on the gait mix);
3. the bare evaluator on as many uniformly random gaits, the mix the
   evaluator's own benchmark uses.

Then the bookkeeping of one batch against an archive filled to ``--fill``
cells (what a 300,000-evaluation map reaches), split into ask (selection,
mutation), tell (fitness, GridArchive insertion) and statistics.

``--fitness pareto`` measures a Pareto map's build (src/ite/qd/pareto.py) the
same way: its archive (fronts per cell, pruning) is the bookkeeping.

Targets: map building at >= 0.95 of the evaluator's throughput,
bookkeeping <= 5 % of wall time, peak memory <= 1 GiB.

    python benchmarks/map_elites.py                                  # 2,048 evaluations, ~1 min
    python benchmarks/map_elites.py --evaluations 20000 --repeats 2  # longer
"""

from __future__ import annotations

import argparse
import resource
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from ite.qd import maps
from ite.qd.map_build import build_map
from ite.qd.map_elites import MapElites
from ite.qd.pareto import ParetoMapElites
from ite.settings import MapElitesSettings, Settings, SimulationSettings
from ite.sim.controller import random_gaits
from ite.sim.simulation import Evaluation, Evaluator, make_evaluator

PAPER_EVALUATIONS = 300_000


def bare_evaluator(settings: Settings, batches: list[np.ndarray], threads: int) -> float:
    """Evaluations per second of the evaluator alone on ``batches``, after one warm-up batch."""
    batch = settings.map_elites.batch_size
    with make_evaluator("none", settings.simulation, threads=threads, batch_size=batch) as evaluator:
        evaluator.evaluate(batches[0])
        start = time.perf_counter()
        for params in batches:
            evaluator.evaluate(params)
        return sum(len(b) for b in batches) / (time.perf_counter() - start)


def recorded_map(settings: Settings, fitness: str, evaluations: int, threads: int):
    """Build a map; returns its frame, log, wall time and the batches it evaluated."""
    batches: list[np.ndarray] = []
    evaluate = Evaluator.evaluate

    def recording(self: Evaluator, params: np.ndarray) -> Evaluation:
        batches.append(np.array(params))
        return evaluate(self, params)

    # Wrapping the method (a copy per batch, microseconds) is the one way to
    # see the controllers build_map evaluates without changing it.
    Evaluator.evaluate = recording
    try:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "map"
            start = time.perf_counter()
            frame = build_map(fitness, evaluations, 0, out, settings, threads=threads, progress=False)
            wall = time.perf_counter() - start
            log = pd.read_csv(out / maps.LOG_FILE)
    finally:
        Evaluator.evaluate = evaluate
    return frame, log, wall, batches


def filled_archive(probe: Settings, fitness: str, fill: int, members: int, rng: np.random.Generator):
    """An archive of ``fitness`` with ``fill`` occupied cells; a Pareto one offered ``members`` per cell."""
    # Distinct cells at their centres: exactly `fill` occupied cells before the probe.
    cells = rng.choice(maps.N_CELLS, size=fill, replace=False)
    centres = maps.cell_bins(cells) / (maps.N_BINS - 1)
    if fitness != "pareto":
        m = MapElites(fitness, seed=0, settings=probe)
        measures = np.zeros((fill, 3))
        m.insert(random_gaits(rng, fill), rng.normal(size=fill), centres, np.ones(fill, bool), measures)
        return m
    m = ParetoMapElites(seed=0, settings=probe)
    n = fill * members
    # Along a front: farther at some time costs lateral variance, so most offers stay.
    max_forward = rng.uniform(0, 2, n)
    measures = np.column_stack([max_forward - rng.uniform(0, 0.5, n), max_forward, max_forward**2 / 20])
    descriptor = np.repeat(centres, members, axis=0)
    born_before_the_probe = np.arange(-n, 0)
    m.insert(random_gaits(rng, n), descriptor, np.ones(n, bool), measures, born_before_the_probe)
    return m


def bookkeeping_per_batch(
    settings: Settings, fitness: str, fill: int, repeats: int, members: int = 1
) -> tuple[dict[str, float], int]:
    """Seconds per batch of ask, tell and summary with ``fill`` occupied cells, and the archive's size."""
    rng = np.random.default_rng(1)
    batch = settings.map_elites.batch_size
    probe = Settings(
        simulation=settings.simulation, map_elites=MapElitesSettings(batch_size=batch, random_init=0)
    )
    m = filled_archive(probe, fitness, fill, members, rng)
    size = m.summary()["elites"]
    samples = settings.simulation.n_samples
    results = []
    for _ in range(repeats + 1):
        contacts = rng.random((batch, samples, 6)) < rng.random((batch, 1, 6))
        path = np.zeros((batch, samples, 2))
        path[:, :, 1] = np.linspace(0, 1, samples) * rng.normal(size=(batch, 1))
        path[:, :, 0] = rng.normal(scale=0.05, size=(batch, samples))
        results.append(Evaluation(path=path, contacts=contacts, status=np.zeros(batch, np.int8)))
    m.ask(batch)  # the batch holding the tripod, untimed
    m.tell(results[0])
    times = {
        "ask (selection, mutation)": 0.0,
        "tell (fitness, insertion)": 0.0,
        "summary (statistics)": 0.0,
    }
    for result in results[1:]:
        start = time.perf_counter()
        m.ask(batch)
        asked = time.perf_counter()
        m.tell(result)
        told = time.perf_counter()
        m.summary()
        done = time.perf_counter()
        times["ask (selection, mutation)"] += asked - start
        times["tell (fitness, insertion)"] += told - asked
        times["summary (statistics)"] += done - told
    return {k: v / repeats for k, v in times.items()}, size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--evaluations", type=int, default=2048, help="budget of each run (default 2048)")
    parser.add_argument("--repeats", type=int, default=1, help="rounds of map / replay / random (default 1)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--timestep", type=float, default=SimulationSettings().timestep)
    parser.add_argument("--batch-size", type=int, default=MapElitesSettings().batch_size)
    parser.add_argument(
        "--fitness",
        default="original",
        choices=("original", "modified", "pareto"),
        help="pareto: a Pareto map (src/ite/qd/pareto.py), its archive's share measured the same way",
    )
    parser.add_argument("--fill", type=int, default=13_000, help="occupied cells for the bookkeeping probe")
    parser.add_argument(
        "--members", type=int, default=20, help="members offered per cell to the Pareto probe (default 20)"
    )
    args = parser.parse_args()
    if args.evaluations < 2 * args.batch_size or args.repeats < 1:
        parser.error(f"--evaluations must be at least two batches ({2 * args.batch_size}), --repeats >= 1")

    settings = Settings(
        simulation=SimulationSettings(timestep=args.timestep),
        map_elites=MapElitesSettings(batch_size=args.batch_size, evaluations=args.evaluations),
    )
    print(
        f"dt={args.timestep} threads={args.threads} batch={args.batch_size} "
        f"evaluations={args.evaluations} fitness={args.fitness} repeats={args.repeats}"
    )

    start = time.perf_counter()
    # The first archive imports ribs (scikit-learn, numba) and loads its compiled kernels.
    MapElites("original", 0, settings).insert(
        np.full((1, 36), 0.5), [0.0], np.zeros((1, 6)), [True], np.zeros((1, 3))
    )
    startup = time.perf_counter() - start

    rates: dict[str, list[float]] = {"map": [], "map steady": [], "replay": [], "random": []}
    shares = []
    for round_ in range(args.repeats):
        frame, log, wall, batches = recorded_map(settings, args.fitness, args.evaluations, args.threads)
        rates["map"].append(args.evaluations / wall)
        # The first batch pays the evaluator's thread-pool start, which the bare runs warm up.
        steady = (log["evaluations"].iloc[-1] - log["evaluations"].iloc[0]) / log["batch_s"].iloc[1:].sum()
        rates["map steady"].append(steady)
        shares.append(1 - log["evaluate_s"].sum() / log["batch_s"].sum())
        rates["replay"].append(bare_evaluator(settings, batches, args.threads))
        gaits = random_gaits(np.random.default_rng(round_ + 1), args.evaluations)
        rates["random"].append(bare_evaluator(settings, np.array_split(gaits, len(batches)), args.threads))
    mean = {k: float(np.mean(v)) for k, v in rates.items()}
    per_batch, size = bookkeeping_per_batch(
        settings, args.fitness, args.fill, repeats=20, members=args.members
    )
    batch_eval_s = args.batch_size / mean["replay"]
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    def spread(name: str) -> str:
        return ", ".join(f"{v:.1f}" for v in rates[name])

    print(f"archive start-up (ribs import, numba kernels): {startup:.2f} s, once per process")
    print(f"bare evaluator, the map's gaits:  {mean['replay']:7.1f} evals/s  ({spread('replay')})")
    print(f"bare evaluator, random gaits:     {mean['random']:7.1f} evals/s  ({spread('random')})")
    print(f"map building, whole build_map:    {mean['map']:7.1f} evals/s  ({spread('map')})")
    print(f"map building, after batch 1:      {mean['map steady']:7.1f} evals/s  ({spread('map steady')})")
    print(
        f"ratio map (after batch 1) / evaluator: {mean['map steady'] / mean['replay']:.3f} same gaits, "
        f"{mean['map steady'] / mean['random']:.3f} against random gaits"
    )
    print(f"bookkeeping share of the map's loop (its own log): {', '.join(f'{s:.2%}' for s in shares)}")
    held = f"{args.fill} cells, {size} members" if args.fitness == "pareto" else f"{args.fill} elites"
    print(f"bookkeeping of one batch with {held} (vs {batch_eval_s * 1e3:.0f} ms of simulation):")
    for name, seconds in per_batch.items():
        print(f"  {name:28s} {seconds * 1e3:7.2f} ms  = {seconds / batch_eval_s:.2%}")
    total = sum(per_batch.values())
    print(f"  {'total':28s} {total * 1e3:7.2f} ms  = {total / batch_eval_s:.2%}")
    print(
        f"map reached {frame.attrs['elites']} {'members' if args.fitness == 'pareto' else 'elites'} "
        f"({frame.attrs['coverage']:.1%} of cells), best {frame.attrs['best_fitness']:.4g}"
    )
    print(
        f"projected {PAPER_EVALUATIONS:,} evaluations: {PAPER_EVALUATIONS / mean['map steady'] / 60:.1f} min "
        f"on {args.threads} threads at this rate"
    )
    print(f"peak memory (max RSS of this process): {peak_mib:.0f} MiB")


if __name__ == "__main__":
    main()
