"""The hexapod model, each damage kind, and the seeded reality gap."""

import mujoco
import numpy as np
import pytest

from ite.settings import ConfigError, RealityGap, SimulationSettings
from ite.sim import robot
from ite.sim.controller import JOINT_NAMES, tripod
from ite.sim.robot import DamageError, Perturbation, build_model, parse_damage
from ite.sim.simulation import Evaluator


@pytest.fixture(scope="module")
def intact():
    return build_model()


def names(model, objtype, count):
    return {mujoco.mj_id2name(model, objtype, i) for i in range(count)}


def test_intact_robot_has_six_legs_of_three_joints(intact):
    assert intact.nu == 18 and intact.njnt == 19  # 18 leg joints + the free joint
    assert names(intact, mujoco.mjtObj.mjOBJ_ACTUATOR, intact.nu) == set(JOINT_NAMES)
    assert intact.body_mass.sum() == pytest.approx(3.358, abs=1e-9)
    for leg in robot.LEGS:
        assert intact.sensor(f"leg{leg}_contact").type == mujoco.mjtSensor.mjSENS_CONTACT


def test_robot_faces_plus_y_and_legs_are_numbered_counter_clockwise(intact):
    data = mujoco.MjData(intact)
    mujoco.mj_forward(intact, data)
    feet = np.array([data.geom(f"leg{leg}_foot").xpos[:2] for leg in robot.LEGS])
    assert np.all(feet[:3, 0] < 0) and np.all(feet[3:, 0] > 0)  # 1-3 left (x < 0), 4-6 right
    assert feet[0, 1] > feet[1, 1] > feet[2, 1]  # down the left side, front to rear
    assert feet[3, 1] < feet[4, 1] < feet[5, 1]  # up the right side
    angles = np.unwrap(np.arctan2(feet[:, 1], feet[:, 0]))
    assert np.all(np.diff(angles) > 0)  # counter-clockwise seen from above


def test_positive_hip_angle_swings_every_foot_forward(intact):
    data = mujoco.MjData(intact)
    mujoco.mj_forward(intact, data)
    before = np.array([data.geom(f"leg{leg}_foot").xpos[1] for leg in robot.LEGS])
    for leg in robot.LEGS:
        data.joint(f"leg{leg}_hip").qpos = 0.2
    mujoco.mj_forward(intact, data)
    after = np.array([data.geom(f"leg{leg}_foot").xpos[1] for leg in robot.LEGS])
    assert np.all(after > before)


@pytest.mark.parametrize("leg", robot.LEGS)
def test_leg_removal_deletes_bodies_joints_actuators_sensors_and_pairs(intact, leg):
    model = build_model(f"leg-{leg}")
    assert model.nbody == intact.nbody - 3
    assert model.njnt == intact.njnt - 3
    assert model.nu == intact.nu - 3
    assert model.npair == intact.npair - 1
    assert model.nsensor == intact.nsensor - 1
    gone = {f"leg{leg}_{j}" for j in ("hip", "knee", "ankle")}
    assert not gone & names(model, mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu)
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, f"leg{leg}_contact") == -1
    assert model.body_mass.sum() == pytest.approx(intact.body_mass.sum() - 0.388)


def test_short_leg_halves_the_last_segment_length_and_mass(intact):
    model = build_model("short-2")
    for part in ("tibia", "foot"):
        a, b = intact.geom(f"leg2_{part}"), model.geom(f"leg2_{part}")
        assert b.pos[2] == pytest.approx(a.pos[2] / 2)
    tibia = intact.body("leg2_tibia").id
    assert model.body_mass[tibia] == pytest.approx(intact.body_mass[tibia] / 2)
    assert intact.geom("leg2_tibia").size[1] == pytest.approx(2 * model.geom("leg2_tibia").size[1])
    assert model.nu == 18


def test_blocked_joint_is_held_at_its_angle_without_an_actuator():
    model = build_model("blocked-4-knee=20")
    assert model.nu == 17 and model.neq == 1
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "leg4_knee") == -1
    data = mujoco.MjData(model)
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert np.rad2deg(data.joint("leg4_knee").qpos[0]) == pytest.approx(20, abs=1.0)


def test_unpowered_joint_keeps_the_joint_and_loses_the_actuator():
    model = build_model("unpowered-3-hip")
    assert model.nu == 17 and model.neq == 0 and model.njnt == 19
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "leg3_hip") == -1


def test_damages_combine_with_commas():
    model = build_model("leg-1,short-3,unpowered-5-ankle")
    assert model.nu == 18 - 3 - 1


@pytest.mark.parametrize("name", ["leg-0", "leg-7", "legs-1", "blocked-1-elbow", "short", "", "leg-1,leg-1x"])
def test_unknown_damage_names_are_rejected_with_the_name(name):
    with pytest.raises(DamageError, match="damage"):
        parse_damage(name)


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("leg-1,leg-1", "names leg 1 twice"),
        ("short-2,short-2", "names leg 2 twice"),
        ("blocked-3-knee,unpowered-3-knee", "joint knee of leg 3 twice"),
        ("blocked-1-knee=60", r"within \+-45 degrees"),
        ("blocked-1-hip=-91", r"within \+-90 degrees"),
    ],
)
def test_conflicting_or_impossible_damages_are_rejected(name, message):
    with pytest.raises(DamageError, match=message):
        parse_damage(name)


def test_damaging_a_removed_leg_is_rejected():
    with pytest.raises(DamageError, match="removes leg 2"):
        parse_damage("leg-2,short-2")


def test_zero_reality_gap_reproduces_the_nominal_robot_exactly(intact):
    model = build_model(gap=RealityGap.nominal(), seed=123)
    compared = ("body_mass", "body_inertia", "pair_friction", "actuator_gainprm", "actuator_biasprm", "qpos0")
    for field in compared:
        np.testing.assert_array_equal(getattr(model, field), getattr(intact, field), err_msg=field)


def test_reality_gap_is_seeded_and_within_its_ranges(intact):
    gap = RealityGap(friction=0.2, mass=0.1, gain=0.1, heading_deg=5)
    a, b, c = (build_model(gap=gap, seed=s) for s in (7, 7, 8))
    np.testing.assert_array_equal(a.body_mass, b.body_mass)
    assert not np.array_equal(a.body_mass, c.body_mass)
    ratio = a.body_mass[1:] / intact.body_mass[1:]
    assert np.all((ratio >= 0.9 - 1e-12) & (ratio <= 1.1 + 1e-12))
    friction = a.pair_friction[:, 0] / intact.pair_friction[:, 0]
    assert np.all(np.abs(friction - friction[0]) < 1e-12) and 0.8 <= friction[0] <= 1.2
    gain = a.actuator_gainprm[:, 0] / intact.actuator_gainprm[:, 0]
    np.testing.assert_allclose(a.actuator_biasprm[:, 1], -a.actuator_gainprm[:, 0])
    assert np.all((gain >= 0.9) & (gain <= 1.1))
    yaw = 2 * np.arctan2(a.qpos0[6], a.qpos0[3])
    assert abs(np.rad2deg(yaw)) <= 5


def test_a_seed_perturbs_surviving_parts_the_same_on_every_damage():
    gap = RealityGap()
    intact, damaged = build_model(gap=gap, seed=3), build_model("leg-2", gap=gap, seed=3)
    for name in ("torso", "leg1_femur", "leg6_tibia"):
        assert damaged.body(name).mass[0] == intact.body(name).mass[0]
    assert damaged.actuator("leg5_knee").gainprm[0] == intact.actuator("leg5_knee").gainprm[0]


def test_heading_error_turns_the_robot_not_the_measuring_frame():
    settings = SimulationSettings()
    gait = tripod()[None]
    turned = robot.build_spec(timestep=settings.timestep)
    Perturbation(friction=1.0, mass={}, gain=dict.fromkeys(JOINT_NAMES, 1.0), heading_deg=15.0).apply(turned)
    with Evaluator(build_model(timestep=settings.timestep), settings) as ev:
        straight = ev.evaluate(gait)
    with Evaluator(turned.compile(), settings) as ev:
        left = ev.evaluate(gait)
    # Turned 15 degrees to the left (counter-clockwise), the robot walks off
    # towards -x in the nominal frame, and the same path length gets less y.
    assert left.path[0, 0] == pytest.approx([0, 0], abs=0.01)
    assert left.path[0, -1, 0] < straight.path[0, -1, 0] - 0.05
    assert left.lateral_variance[0] > 4 * straight.lateral_variance[0]


@pytest.mark.parametrize("bad", [{"mass": -0.1}, {"gain": 1.0}, {"heading_deg": float("nan")}])
def test_bad_reality_gap_ranges_are_rejected(bad):
    with pytest.raises(ConfigError, match="reality_gap"):
        RealityGap(**bad)


def test_exported_model_loads_on_its_own(tmp_path):
    path = tmp_path / "leg3.xml"
    path.write_text(robot.export_xml("leg-3", timestep=0.005))
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.nu == 15 and model.opt.timestep == 0.005
