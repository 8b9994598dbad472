"""How closely MuJoCo Warp agrees with MuJoCo's C library on the project's evaluations.

For the tripod and ``--gaits`` random gaits, on the intact robot and on two
damaged robots perturbed by a seed's reality gap, both backends evaluate the
same gaits; the script prints the share put in the same map cell, the share
of equal validity, and the largest differences of forward distance, maximum
forward distance and lateral variance (over the gaits valid on both).

    python benchmarks/warp_agreement.py --gaits 256
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ite.qd.maps import cell_index
from ite.settings import RealityGap, SimulationSettings
from ite.sim.controller import random_gaits, tripod
from ite.sim.simulation import make_evaluator

ROBOTS = (("none", None), ("leg-1", 3), ("short-4,blocked-2-knee", 7))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gaits", type=int, default=256)
    parser.add_argument("--seed", type=int, default=0, help="seed of the random gaits")
    args = parser.parse_args()
    gaits = np.vstack([tripod(), random_gaits(np.random.default_rng(args.seed), args.gaits)])
    c_settings = SimulationSettings()
    warp_settings = SimulationSettings(backend="warp")
    for damage, seed in ROBOTS:
        gap = RealityGap() if seed is not None else None
        with make_evaluator(damage, c_settings, gap, seed) as evaluator:
            reference = evaluator.evaluate(gaits)
        started = time.perf_counter()
        with make_evaluator(damage, warp_settings, gap, seed, batch_size=len(gaits)) as evaluator:
            result = evaluator.evaluate(gaits)
        seconds = time.perf_counter() - started
        same_cell = cell_index(result.descriptor) == cell_index(reference.descriptor)
        same_valid = result.valid == reference.valid
        both = result.valid & reference.valid
        robot = f"{damage}" + (f", seed {seed}'s reality gap" if seed is not None else ", nominal")
        print(f"{robot}: {len(gaits)} gaits ({reference.valid.sum()} valid in C), {seconds:.0f} s on warp")
        print(f"  same cell {same_cell.mean():.1%}, same validity {same_valid.mean():.1%}")
        for name in ("forward_distance", "max_forward", "lateral_variance"):
            gap_ = np.abs(getattr(result, name) - getattr(reference, name))[both]
            print(f"  {name}: largest difference {gap_.max():.3g}, median {np.median(gap_):.3g}")
        print(
            f"  tripod forward distance: C {reference.forward_distance[0]:.6f} m, "
            f"warp {result.forward_distance[0]:.6f} m"
        )


if __name__ == "__main__":
    main()
