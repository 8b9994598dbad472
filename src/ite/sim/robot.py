"""The simulated hexapod: its MJCF, damage kinds and the seeded reality gap.

Legs are numbered 1-6 counter-clockwise seen from above, starting at the front
left: 1 front left, 2 middle left, 3 rear left, 4 rear right, 5 middle right,
6 front right. The robot faces +y at the start; +x is its right.

Damage names (usable on the CLI and in config; join several with commas):

``none``
    The intact robot.
``leg-K``
    Leg K removed entirely: its bodies, joints, actuators, sensors and
    contact pairs.
``short-K``
    Leg K's last segment (tibia and foot) at half length and half mass.
``blocked-K-JOINT`` or ``blocked-K-JOINT=DEG``
    Joint JOINT (``hip``, ``knee`` or ``ankle``) of leg K held at DEG degrees
    (default 0) by an equality constraint; its actuator is removed.
``unpowered-K-JOINT``
    Joint JOINT of leg K left passive: its actuator is removed, the joint
    keeps its damping.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from importlib import resources

import mujoco
import numpy as np

from ite.settings import RealityGap
from ite.sim.controller import JOINTS, N_LEGS

LEGS: tuple[int, ...] = tuple(range(1, N_LEGS + 1))
LEG_NAMES: dict[int, str] = {
    1: "front left",
    2: "middle left",
    3: "rear left",
    4: "rear right",
    5: "middle right",
    6: "front right",
}
DAMAGE_KINDS: tuple[str, ...] = ("none", "leg-K", "short-K", "blocked-K-JOINT[=DEG]", "unpowered-K-JOINT")

_DAMAGE_PATTERN = re.compile(
    r"^(?:(?P<none>none)"
    r"|(?P<kind>leg|short)-(?P<leg>[1-6])"
    r"|(?P<jkind>blocked|unpowered)-(?P<jleg>[1-6])-(?P<joint>hip|knee|ankle)"
    r"(?:=(?P<angle>[-+]?\d+(?:\.\d+)?))?)$"
)


#: Joint ranges of the MJCF (degrees), within which a blocked joint may be held.
JOINT_RANGE_DEG: dict[str, float] = {"hip": 90.0, "knee": 45.0, "ankle": 45.0}


class DamageError(ValueError):
    """A damage name that does not describe a known damage."""


@dataclass(frozen=True)
class Damage:
    """One damage: a kind, the leg it hits and, for joint damages, the joint."""

    kind: str
    leg: int = 0
    joint: str = ""
    angle_deg: float = 0.0


def parse_damage(name: str) -> tuple[Damage, ...]:
    """Parse a damage name (see the module docstring) into its parts.

    Raises
    ------
    DamageError
        For an unknown name, naming it and listing the known kinds.
    """
    if not isinstance(name, str) or not name.strip():
        raise DamageError(f"empty damage name; known kinds: {', '.join(DAMAGE_KINDS)}")
    parts: list[Damage] = []
    for token in (t.strip() for t in name.split(",")):
        match = _DAMAGE_PATTERN.match(token)
        if match is None:
            raise DamageError(
                f"unknown damage {token!r}; known kinds: {', '.join(DAMAGE_KINDS)} "
                "(K is a leg 1-6, JOINT one of hip, knee, ankle)"
            )
        if match["none"]:
            continue
        if match["kind"]:
            parts.append(Damage(kind=match["kind"], leg=int(match["leg"])))
        else:
            parts.append(
                Damage(
                    kind=match["jkind"],
                    leg=int(match["jleg"]),
                    joint=match["joint"],
                    angle_deg=float(match["angle"] or 0.0),
                )
            )
    removed = {d.leg for d in parts if d.kind == "leg"}
    for d in parts:
        if d.kind != "leg" and d.leg in removed:
            raise DamageError(f"damage {name!r} both removes leg {d.leg} and damages it")
    targets = [(d.leg, d.joint) for d in parts]
    for target in targets:
        if targets.count(target) > 1:
            what = f"joint {target[1]} of leg {target[0]}" if target[1] else f"leg {target[0]}"
            raise DamageError(f"damage {name!r} names {what} twice")
    for d in parts:
        limit = JOINT_RANGE_DEG.get(d.joint)
        if d.kind == "blocked" and abs(d.angle_deg) > limit:
            raise DamageError(
                f"damage {name!r}: a {d.joint} can be blocked within +-{limit:g} degrees, "
                f"not at {d.angle_deg:g}"
            )
    return tuple(parts)


def _apply_damage(spec: mujoco.MjSpec, damage: Damage) -> None:
    prefix = f"leg{damage.leg}"
    if damage.kind == "leg":
        spec.delete(spec.body(prefix))
    elif damage.kind == "short":
        tibia = spec.geom(f"{prefix}_tibia")
        foot = spec.geom(f"{prefix}_foot")
        tibia.fromto = np.asarray(tibia.fromto) * 0.5
        tibia.mass = tibia.mass * 0.5
        foot.pos = np.asarray(foot.pos) * 0.5
        foot.mass = foot.mass * 0.5
    else:
        joint = f"{prefix}_{damage.joint}"
        spec.delete(spec.actuator(joint))
        if damage.kind == "blocked":
            hold = spec.add_equality()
            hold.name = f"{joint}_blocked"
            hold.type = mujoco.mjtEq.mjEQ_JOINT
            hold.objtype = mujoco.mjtObj.mjOBJ_JOINT
            hold.name1 = joint
            data = np.zeros(12)
            data[0] = np.deg2rad(damage.angle_deg)
            hold.data = data


@dataclass(frozen=True)
class Perturbation:
    """One draw of the reality gap, over the intact robot's parts.

    Drawn over every part of the intact robot whatever the damage, so that a
    seed perturbs the surviving parts of a damaged robot exactly as it would
    perturb them on another damage.
    """

    friction: float
    mass: dict[str, float]
    gain: dict[str, float]
    heading_deg: float

    @classmethod
    def draw(cls, gap: RealityGap, seed: int) -> Perturbation:
        rng = np.random.default_rng([int(seed), _REALITY_GAP_STREAM])
        geoms = _INTACT_GEOMS
        actuators = _INTACT_ACTUATORS
        return cls(
            friction=float(1 + gap.friction * rng.uniform(-1, 1)),
            mass=dict(zip(geoms, 1 + gap.mass * rng.uniform(-1, 1, len(geoms)), strict=True)),
            gain=dict(zip(actuators, 1 + gap.gain * rng.uniform(-1, 1, len(actuators)), strict=True)),
            heading_deg=float(gap.heading_deg * rng.uniform(-1, 1)),
        )

    def apply(self, spec: mujoco.MjSpec) -> None:
        for pair in spec.pairs:
            friction = np.array(pair.friction)
            friction[:2] *= self.friction
            pair.friction = friction
        for geom in spec.geoms:
            if geom.name in self.mass and geom.mass > 0:
                geom.mass = geom.mass * self.mass[geom.name]
        for actuator in spec.actuators:
            factor = self.gain[actuator.name]
            gain = np.array(actuator.gainprm)
            bias = np.array(actuator.biasprm)
            gain[0] *= factor
            bias[1] *= factor
            actuator.gainprm = gain
            actuator.biasprm = bias
        half = np.deg2rad(self.heading_deg) / 2
        spec.body("torso").quat = np.array([np.cos(half), 0.0, 0.0, np.sin(half)])


# A fixed stream id keeps reality-gap draws apart from other uses of a seed.
_REALITY_GAP_STREAM = 0x4C17


def model_xml() -> str:
    """The intact robot's MJCF as shipped with the package."""
    return resources.files("ite.sim").joinpath("assets/hexapod.xml").read_text()


def _intact_spec() -> mujoco.MjSpec:
    return mujoco.MjSpec.from_string(model_xml())


_INTACT_GEOMS: tuple[str, ...] = tuple(
    ["torso"] + [f"leg{leg}_{part}" for leg in LEGS for part in ("coxa", "femur", "tibia", "foot")]
)
_INTACT_ACTUATORS: tuple[str, ...] = tuple(f"leg{leg}_{j}" for leg in LEGS for j in JOINTS)


def build_spec(
    damage: str = "none",
    timestep: float | None = None,
    gap: RealityGap | None = None,
    seed: int | None = None,
) -> mujoco.MjSpec:
    """The robot as an MjSpec: damaged, then perturbed when a gap and seed are given.

    Parameters
    ----------
    damage : str
        A damage name, see the module docstring.
    timestep : float, optional
        Physics step (s); the MJCF's own when None.
    gap, seed : optional
        With both given, the seed's draw of the reality gap is applied.
    """
    spec = _intact_spec()
    for part in parse_damage(damage):
        _apply_damage(spec, part)
    if timestep is not None:
        spec.option.timestep = float(timestep)
    if gap is not None and seed is not None:
        Perturbation.draw(gap, seed).apply(spec)
    return spec


def build_model(
    damage: str = "none",
    timestep: float | None = None,
    gap: RealityGap | None = None,
    seed: int | None = None,
) -> mujoco.MjModel:
    """Compile :func:`build_spec`'s robot, through the MJCF that :func:`export_xml` writes.

    MJCF output rounds some derived values (radian ranges, quaternions);
    compiling from that text makes the exported file and the simulated model
    the same model, bit for bit.
    """
    return mujoco.MjModel.from_xml_string(export_xml(damage, timestep, gap, seed))


def export_xml(
    damage: str = "none",
    timestep: float | None = None,
    gap: RealityGap | None = None,
    seed: int | None = None,
) -> str:
    """The MJCF of the robot the evaluator simulates, loadable on its own."""
    spec = build_spec(damage, timestep, gap, seed)
    spec.compile()
    return spec.to_xml()


def model_fingerprint() -> str:
    """SHA-256 of the intact model's MJCF: changes with any model or solver option."""
    return hashlib.sha256(model_xml().encode()).hexdigest()
