"""The MuJoCo Warp backend against the C library, on the CPU (kernels compile once, then are cached).

Skipped, with the reason, where warp-lang or mujoco-warp is not installed;
`.ci/run` installs them (`pip install -e '.[warp]'`) and runs this file.
"""

from dataclasses import replace

import numpy as np
import pytest

from ite.cli import main
from ite.controller import random_gaits, tripod
from ite.maps import cell_index
from ite.settings import ConfigError, RealityGap, SimulationSettings
from ite.simulation import make_evaluator

SHORT = SimulationSettings(duration=1.0)


warp = pytest.importorskip("warp", reason="warp-lang is not installed (pip install -e '.[warp]')")
pytest.importorskip("mujoco_warp", reason="mujoco-warp is not installed (pip install -e '.[warp]')")


@pytest.mark.parametrize(("damage", "seed"), [("none", None), ("leg-1", 3)])
def test_warp_puts_gaits_in_the_cells_of_the_c_backend(damage, seed):
    gaits = np.vstack([tripod(), random_gaits(np.random.default_rng(5), 5)])
    gap = RealityGap() if seed is not None else None
    with make_evaluator(damage, SHORT, gap, seed) as evaluator:
        reference = evaluator.evaluate(gaits)
    with make_evaluator(
        damage, replace(SHORT, backend="warp"), gap, seed, batch_size=len(gaits)
    ) as evaluator:
        result = evaluator.evaluate(gaits)
    assert type(evaluator).__name__ == "WarpEvaluator"
    np.testing.assert_array_equal(result.valid, reference.valid)
    np.testing.assert_array_equal(cell_index(result.descriptor), cell_index(reference.descriptor))
    np.testing.assert_allclose(result.forward_distance, reference.forward_distance, atol=2e-3)
    np.testing.assert_allclose(result.lateral_variance, reference.lateral_variance, atol=1e-4)


def test_a_batch_too_large_for_the_device_names_the_largest_that_fits():
    from ite.robot import build_model
    from ite.warp_backend import WarpEvaluator

    with pytest.raises(ConfigError, match=r"the largest batch that fits is [\d,]+ \(map_elites.batch_size\)"):
        WarpEvaluator(build_model(), SHORT, batch_size=10**12)


def test_ite_evaluate_runs_on_warp(capsys):
    assert main(["evaluate", "--gait", "tripod", "--backend", "warp", "--json"]) == 0
    assert '"forward_distance": 0.48' in capsys.readouterr().out
