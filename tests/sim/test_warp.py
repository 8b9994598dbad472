"""The MuJoCo Warp backend against the C library, on the CPU (kernels compile once, then are cached).

Skipped, with the reason, where warp-lang or mujoco-warp is not installed;
`.ci/run` installs them (`pip install -e '.[warp]'`) and runs this file with
ITE_REQUIRE_WARP=1, under which a missing package fails instead of skipping.

Tolerances are about twice the largest differences measured over 257 gaits
of 5 s (docs/architecture.md: 3.0e-4 m of forward distance, 5.8e-6 m^2
of lateral variance).
"""

import os
from dataclasses import replace

import numpy as np
import pytest

from ite.cli import main
from ite.qd.maps import cell_index
from ite.settings import ConfigError, RealityGap, SimulationSettings
from ite.sim.controller import random_gaits, tripod
from ite.sim.simulation import make_evaluator

SHORT = SimulationSettings(duration=1.0)


if os.environ.get("ITE_REQUIRE_WARP") == "1":
    import mujoco_warp  # noqa: F401 - required: fail, not skip, where it is missing
    import warp
else:
    warp = pytest.importorskip("warp", reason="warp-lang is not installed (pip install -e '.[warp]')")
    pytest.importorskip("mujoco_warp", reason="mujoco-warp is not installed (pip install -e '.[warp]')")

FORWARD_ATOL = 6e-4  # m
VARIANCE_ATOL = 1.2e-5  # m^2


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
    np.testing.assert_allclose(result.forward_distance, reference.forward_distance, atol=FORWARD_ATOL)
    np.testing.assert_allclose(result.max_forward, reference.max_forward, atol=FORWARD_ATOL)
    np.testing.assert_allclose(result.lateral_variance, reference.lateral_variance, atol=VARIANCE_ATOL)


def test_a_batch_too_large_for_the_device_names_the_largest_that_fits():
    from ite.sim.robot import build_model
    from ite.sim.warp_backend import WarpEvaluator

    with pytest.raises(ConfigError, match=r"the largest batch that fits is [\d,]+ \(map_elites.batch_size\)"):
        WarpEvaluator(build_model(), SHORT, batch_size=10**12)


def test_ite_evaluate_runs_on_warp_and_walks_the_c_librarys_tripod(capsys):
    import json

    assert main(["evaluate", "--gait", "tripod", "--json"]) == 0
    (c_library,) = json.loads(capsys.readouterr().out)
    assert main(["evaluate", "--gait", "tripod", "--backend", "warp", "--json"]) == 0
    (on_warp,) = json.loads(capsys.readouterr().out)
    assert cell_index(np.array(on_warp["descriptor"])) == cell_index(np.array(c_library["descriptor"]))
    assert on_warp["valid"] == c_library["valid"]
    assert abs(on_warp["forward_distance"] - c_library["forward_distance"]) < FORWARD_ATOL
