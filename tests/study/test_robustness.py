"""Numerical robustness: random and extreme gaits on the intact robot and after each leg loss.

Every gait must come back finite, with a status; a silent divergence reset
must be caught. The normal run simulates 1,000 gaits per robot; the slow run
10,000.
"""

import numpy as np
import pytest

from ite.sim.controller import GRID, n_params, random_gaits
from ite.sim.simulation import DIVERGED, STATUS_NAMES, make_evaluator

ROBOTS = ["none", *(f"leg-{leg}" for leg in range(1, 7))]


def extreme_gaits(rng: np.random.Generator, n: int) -> np.ndarray:
    """Half random grid gaits, half with every amplitude 1 and duties at 0 or 1."""
    gaits = random_gaits(rng, n)
    extreme = gaits[n // 2 :].reshape(-1, 12, 3)
    extreme[:, :, 0] = 1.0
    extreme[:, :, 2] = rng.choice([0.0, 1.0], size=extreme.shape[:2])
    gaits[n // 2 :] = extreme.reshape(-1, n_params())
    return gaits


def check_robot(damage: str, n: int, seed: int) -> dict[str, int]:
    gaits = extreme_gaits(np.random.default_rng([seed, len(damage)]), n)
    with make_evaluator(damage, threads=2, batch_size=250) as evaluator:
        result = evaluator.evaluate(gaits)
    assert len(result) == n
    for name in ("path", "descriptor", "forward_distance", "max_forward", "lateral_variance"):
        assert np.all(np.isfinite(getattr(result, name))), (damage, name)
    assert np.all(np.isfinite(result.fitness("modified"))) and np.all(np.isfinite(result.fitness("original")))
    assert np.all((result.descriptor >= 0) & (result.descriptor <= 1))
    # Every MuJoCo instability warning belongs to a gait flagged as diverged.
    diverged = int(np.sum(result.status == DIVERGED))
    assert (result.mujoco_warnings == 0) == (diverged == 0), (damage, result.mujoco_warnings, diverged)
    counts = np.bincount(result.status, minlength=len(STATUS_NAMES))
    return {STATUS_NAMES[code]: int(count) for code, count in enumerate(counts)}


@pytest.mark.parametrize("damage", ROBOTS)
def test_a_thousand_random_and_extreme_gaits_per_robot(damage, record_property):
    counts = check_robot(damage, 1000, seed=0)
    record_property("status_counts", counts)
    print(f"{damage}: {counts}")
    assert sum(counts.values()) == 1000


@pytest.mark.slow
@pytest.mark.parametrize("damage", ROBOTS)
def test_ten_thousand_gaits_per_robot(damage):
    counts = check_robot(damage, 10_000, seed=1)
    print(f"{damage}: {counts}")


def test_the_extreme_gaits_are_extreme():
    gaits = extreme_gaits(np.random.default_rng(0), 10).reshape(10, 12, 3)
    assert np.all(gaits[5:, :, 0] == 1.0) and np.all(np.isin(gaits[5:, :, 2], [0.0, 1.0]))
    assert np.all(np.isin(gaits, GRID))
