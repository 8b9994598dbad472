"""Choose the physics timestep: same-cell agreement of coarse steps with dt = 0.002.

For random gaits on the intact robot, each candidate timestep (dividing the
10 ms control interval) is compared with the fine reference step: the share
of gaits whose descriptor lands in the same 5-bin MAP-Elites cell, the share
with the same validity, and the mean end-point distance. The default
timestep is the largest candidate whose agreement, pooled over all gaits, is
at least 80 %.

    python benchmarks/timestep_fidelity.py --gaits 1024 --threads 2
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ite.qd.maps import cell_index
from ite.settings import SimulationSettings
from ite.sim.controller import random_gaits
from ite.sim.simulation import make_evaluator

REFERENCE_DT = 0.002
CANDIDATES = (0.01, 0.005, 0.0025)


def run(dt: float, gaits: np.ndarray, threads: int):
    start = time.perf_counter()
    with make_evaluator(settings=SimulationSettings(timestep=dt), threads=threads) as evaluator:
        result = evaluator.evaluate(gaits)
    return result, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gaits", type=int, default=1024)
    parser.add_argument("--sets", type=int, default=4, help="report agreement per set as well")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    gaits = random_gaits(np.random.default_rng(args.seed), args.gaits)
    reference, seconds = run(REFERENCE_DT, gaits, args.threads)
    print(f"reference dt {REFERENCE_DT}: {args.gaits / seconds:.1f} evals/s on {args.threads} threads")
    ref_cells = cell_index(reference.descriptor)
    chosen = None
    for dt in CANDIDATES:
        result, seconds = run(dt, gaits, args.threads)
        both_valid = result.valid & reference.valid
        same = (cell_index(result.descriptor) == ref_cells) & both_valid
        agreement = same.sum() / max(both_valid.sum(), 1)
        per_set = [
            same[s].sum() / max(both_valid[s].sum(), 1)
            for s in np.array_split(np.arange(args.gaits), args.sets)
        ]
        end_gap = np.linalg.norm(result.path[:, -1] - reference.path[:, -1], axis=1)[both_valid]
        print(
            f"dt {dt}: same cell {100 * agreement:.1f} % (per set "
            + ", ".join(f"{100 * a:.0f}" for a in per_set)
            + f"), same validity {100 * np.mean(result.valid == reference.valid):.1f} %, "
            f"mean end-point gap {1000 * end_gap.mean():.1f} mm, "
            f"invalid {100 * (1 - result.valid.mean()):.1f} %, "
            f"{args.gaits / seconds:.1f} evals/s on {args.threads} threads"
        )
        if chosen is None and agreement >= 0.8:
            chosen = dt
    print(f"largest timestep with >= 80 % same-cell agreement: {chosen}")


if __name__ == "__main__":
    main()
