"""The batched evaluator: walking, determinism, validity, bounded output."""

import mujoco
import numpy as np
import pytest

from ite.settings import SimulationSettings
from ite.sim.controller import random_gaits, tripod
from ite.sim.robot import build_model, build_spec
from ite.sim.simulation import BODY_CONTACT, DIVERGED, FLIPPED, VALID, Evaluator, make_evaluator


@pytest.fixture(scope="module")
def gaits():
    return np.vstack([tripod(), random_gaits(np.random.default_rng(11), 23)])


@pytest.fixture(scope="module")
def reference(gaits):
    with make_evaluator(threads=1, batch_size=256) as evaluator:
        return evaluator.evaluate(gaits)


def test_tripod_walks_forward_at_least_20_cm_without_falling(reference):
    assert reference.status[0] == VALID
    assert reference.forward_distance[0] >= 0.2
    assert abs(reference.path[0, -1, 0]) < 0.1


def test_shapes_and_sampling(reference, gaits):
    n = len(gaits)
    assert reference.path.shape == (n, 500, 2)  # every 10 ms over 5 s
    assert reference.contacts.shape == (n, 500, 6)
    assert reference.descriptor.shape == (n, 6)
    assert np.all((reference.descriptor >= 0) & (reference.descriptor <= 1))
    assert np.all(np.isfinite(reference.path))


@pytest.mark.parametrize(("threads", "batch_size"), [(2, 256), (1, 1), (2, 5), (2, 7)])
def test_bitwise_identical_whatever_threads_and_batch_size(gaits, reference, threads, batch_size):
    with make_evaluator(threads=threads, batch_size=batch_size) as evaluator:
        again = evaluator.evaluate(gaits)
    assert again.path.tobytes() == reference.path.tobytes()
    assert again.contacts.tobytes() == reference.contacts.tobytes()
    assert again.status.tobytes() == reference.status.tobytes()


def test_order_in_the_batch_does_not_matter(gaits, reference):
    order = np.random.default_rng(0).permutation(len(gaits))
    with make_evaluator(threads=2) as evaluator:
        shuffled = evaluator.evaluate(gaits[order])
    assert shuffled.path.tobytes() == reference.path[order].tobytes()


def test_removed_leg_reads_zero_contact():
    with make_evaluator("leg-4") as evaluator:
        result = evaluator.evaluate(random_gaits(np.random.default_rng(2), 4))
    assert np.all(result.descriptor[:, 3] == 0)
    assert np.all(result.descriptor[:, [0, 1, 2, 4, 5]].sum(axis=1) > 0)


def test_body_on_the_ground_is_invalid():
    # Without leg 1 the tripod drops its front-left corner onto the floor.
    with make_evaluator("leg-1") as evaluator:
        result = evaluator.evaluate(tripod()[None])
    assert result.status[0] == BODY_CONTACT and not result.valid[0]


def test_upside_down_robot_is_flipped():
    spec = build_spec()
    torso = spec.body("torso")
    torso.quat = [0.0, 1.0, 0.0, 0.0]  # rolled 180 degrees
    torso.pos = [0, 0, 0.3]
    with Evaluator(spec.compile()) as evaluator:
        assert evaluator.evaluate(tripod()[None]).status[0] == FLIPPED


def test_silent_divergence_reset_is_detected_and_outputs_stay_finite(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    model = build_model()
    # Stiff enough that explicit Euler at dt 0.01 blows up within a step or two.
    model.actuator_gainprm[:, 0] *= 1e6
    model.actuator_biasprm[:, 1] *= 1e6
    model.actuator_forcerange[:] = [-1e12, 1e12]
    gaits = random_gaits(np.random.default_rng(5), 4)
    with Evaluator(model) as evaluator:
        result = evaluator.evaluate(gaits)
    assert np.all(result.status == DIVERGED)
    assert result.mujoco_warnings >= len(gaits)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    assert np.all(np.isfinite(result.path)) and np.all(np.isfinite(result.descriptor))


def test_controls_follow_the_period_every_10_ms():
    settings = SimulationSettings(timestep=0.005)
    with make_evaluator(settings=settings) as evaluator:
        control = evaluator.controls(tripod()[None])[0]
    assert control.shape == (settings.n_steps, 18)
    np.testing.assert_array_equal(control[0], control[1])  # two 5 ms steps per target
    np.testing.assert_array_equal(control[0], control[400])  # one period = 200 targets = 400 steps


def test_timestep_must_match_the_settings():
    with pytest.raises(ValueError, match="timestep"):
        Evaluator(build_model(timestep=0.005), SimulationSettings(timestep=0.01))


def test_empty_batch_gives_empty_results():
    with make_evaluator() as evaluator:
        result = evaluator.evaluate(np.zeros((0, 36)))
    assert len(result) == 0 and result.path.shape == (0, 500, 2)


def test_contact_sensor_agrees_with_mujoco_contacts():
    # Replay one gait with a Python loop and compare the foot sensors with
    # the contact list MuJoCo reports.
    model = build_model()
    data = mujoco.MjData(model)
    with Evaluator(model) as evaluator:
        control = evaluator.controls(tripod()[None])[0]
    floor = model.geom("floor").id
    feet = [model.geom(f"leg{leg}_foot").id for leg in range(1, 7)]
    columns = [model.sensor_adr[model.sensor(f"leg{leg}_contact").id] for leg in range(1, 7)]
    mismatches = 0
    for step in range(200):
        data.ctrl[:] = control[step]
        mujoco.mj_step(model, data)
        pairs = [(c.geom1, c.geom2) for c in data.contact[: data.ncon]]
        touching = {int(g) for pair in pairs if floor in pair for g in pair}
        for foot, column in zip(feet, columns, strict=True):
            mismatches += (foot in touching) != (data.sensordata[column] > 0)
    assert mismatches == 0
