"""What an evaluation measures, and what every physics backend shares.

One evaluation starts the robot at rest in its initial pose, plays the gait's
joint targets (updated every 10 ms) for ``duration`` seconds and samples the
body's path and each foot's contact every 10 ms, at t = 0.01, 0.02, ...,
duration. Nothing else is recorded (no full physics state), so memory stays
at a few kilobytes per evaluation beside one batch of sensor readings.

A gait is invalid when, at any physics step, the torso touches the floor, the
torso turns upside down, or the simulation diverges. MuJoCo resets a
diverging simulation silently; the clock sensor betrays it, since after a
reset it no longer reads ``step * timestep``.

:class:`BatchEvaluator` turns gaits into controls and sensor readings into an
:class:`Evaluation`; the backends (:mod:`ite.sim.simulation` for MuJoCo's C
library, :mod:`ite.sim.warp_backend` for MuJoCo Warp) step the physics.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import mujoco
import numpy as np

from ite.settings import FitnessSettings, SimulationSettings
from ite.sim import behaviour, fitness
from ite.sim.controller import JOINT_NAMES, N_LEGS, SAMPLES_PER_PERIOD, check_params, joint_targets


class Status(IntEnum):
    """What became of a gait's evaluation; stored as ``int8`` in :attr:`Evaluation.status`."""

    VALID = 0
    BODY_CONTACT = 1
    FLIPPED = 2
    DIVERGED = 3


VALID, BODY_CONTACT, FLIPPED, DIVERGED = Status
#: Status -> how a person reads it (``ite evaluate`` prints it).
STATUS_NAMES: dict[int, str] = {
    Status.VALID: "valid",
    Status.BODY_CONTACT: "body touched the ground",
    Status.FLIPPED: "flipped over",
    Status.DIVERGED: "simulation diverged",
}


@dataclass
class Evaluation:
    """What a batch of evaluations measured.

    Attributes
    ----------
    path : numpy.ndarray
        ``(n, T, 2)`` body (x, y) in metres relative to the start, every 10 ms,
        in the nominal start frame (y forward, x lateral).
    contacts : numpy.ndarray
        ``(n, T, 6)`` bool, foot k touching the floor; all false for a removed
        leg.
    status : numpy.ndarray
        ``(n,)`` int8, :data:`VALID` or the reason the gait is invalid.
    mujoco_warnings : int
        Warnings MuJoCo raised while simulating (instabilities mostly); they
        are counted here instead of being appended to ``MUJOCO_LOG.TXT`` in
        the working directory.
    """

    path: np.ndarray
    contacts: np.ndarray
    status: np.ndarray
    mujoco_warnings: int = 0

    def __len__(self) -> int:
        return len(self.status)

    @property
    def valid(self) -> np.ndarray:
        return self.status == VALID

    @property
    def descriptor(self) -> np.ndarray:
        """``(n, 6)`` duty factor of each foot (eq 10)."""
        return behaviour.descriptor(self.contacts)

    @property
    def forward_distance(self) -> np.ndarray:
        return behaviour.forward_distance(self.path)

    @property
    def max_forward(self) -> np.ndarray:
        return behaviour.max_forward(self.path)

    @property
    def lateral_variance(self) -> np.ndarray:
        return behaviour.lateral_variance(self.path)

    def fitness(self, name: str, settings: FitnessSettings | None = None) -> np.ndarray:
        """Fitness ``name`` of every path, as :func:`ite.sim.fitness.score` computes it."""
        return fitness.score(name, self.path, settings)

    @classmethod
    def concatenate(cls, parts: list[Evaluation]) -> Evaluation:
        return cls(
            path=np.concatenate([p.path for p in parts]),
            contacts=np.concatenate([p.contacts for p in parts]),
            status=np.concatenate([p.status for p in parts]),
            mujoco_warnings=sum(p.mujoco_warnings for p in parts),
        )


class BatchEvaluator:
    """What every physics backend shares: gaits in, an :class:`Evaluation` out.

    It turns gaits into one row of actuator targets per physics step
    (:meth:`controls`), cuts a request into batches (:meth:`evaluate`) and
    reduces the sensor readings of a batch to paths, contacts and a status
    (:meth:`_measure`); a backend supplies :meth:`_evaluate_batch`, which
    steps a batch from :attr:`initial_state` and records every sensor at
    every step.

    Parameters
    ----------
    model : mujoco.MjModel
        The robot (possibly damaged or perturbed); its timestep must be
        ``settings.timestep``.
    settings : SimulationSettings
    batch_size : int
        Gaits simulated together.
    """

    def __init__(
        self, model: mujoco.MjModel, settings: SimulationSettings | None = None, batch_size: int = 256
    ) -> None:
        self.settings = settings or SimulationSettings()
        if abs(model.opt.timestep - self.settings.timestep) > 1e-12:
            raise ValueError(
                f"model timestep {model.opt.timestep} differs from settings {self.settings.timestep}"
            )
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, got {batch_size}")
        self.model = model
        self.batch_size = batch_size

        data = mujoco.MjData(model)
        mujoco.mj_resetData(model, data)
        mujoco.mj_forward(model, data)
        size = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._initial_state = np.empty(size)
        mujoco.mj_getState(model, data, self._initial_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._start_xy = data.site("torso").xpos[:2].copy()

        names = [model.actuator(i).name for i in range(model.nu)]
        self._actuator_joint = np.array([JOINT_NAMES.index(n) for n in names], dtype=np.intp)
        steps = np.arange(self.settings.n_steps)
        self._step_sample = (steps // self.settings.steps_per_sample) % SAMPLES_PER_PERIOD
        self._sample_steps = np.arange(1, self.settings.n_samples + 1) * self.settings.steps_per_sample

        adr = {model.sensor(i).name: int(model.sensor_adr[i]) for i in range(model.nsensor)}
        self._clock = adr["clock"]
        self._pos = adr["torso_pos"]
        self._quat = adr["torso_quat"]
        self._torso_contact = adr["torso_contact"]
        self._feet = [
            (leg, adr[f"leg{leg + 1}_contact"]) for leg in range(N_LEGS) if f"leg{leg + 1}_contact" in adr
        ]

    @property
    def start_xy(self) -> np.ndarray:
        """The body's (x, y) at t = 0, in the world frame: paths are measured from it (a copy)."""
        return self._start_xy.copy()

    @property
    def initial_state(self) -> np.ndarray:
        """The full physics state every evaluation starts from (a copy)."""
        return self._initial_state.copy()

    def close(self) -> None:
        """Release what the backend holds."""

    def __enter__(self) -> BatchEvaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def controls(self, params: np.ndarray) -> np.ndarray:
        """``(n, n_steps, nu)`` actuator targets of each gait, one row per physics step."""
        targets = joint_targets(params, self.settings.layout)[:, :, self._actuator_joint]
        # np.take along one axis copies rows far faster than a 2-D fancy index.
        return np.take(targets, self._step_sample, axis=1)

    def evaluate(self, params: np.ndarray) -> Evaluation:
        """Simulate every gait of ``params`` (shape ``(n, P)``, values in [0, 1])."""
        params = check_params(params, self.settings.layout)
        parts = [
            self._evaluate_batch(params[start : start + self.batch_size])
            for start in range(0, len(params), self.batch_size)
        ]
        if not parts:
            return Evaluation(
                path=np.zeros((0, self.settings.n_samples, 2)),
                contacts=np.zeros((0, self.settings.n_samples, N_LEGS), bool),
                status=np.zeros(0, np.int8),
            )
        return Evaluation.concatenate(parts)

    def _evaluate_batch(self, params: np.ndarray) -> Evaluation:
        raise NotImplementedError

    def _measure(self, sensordata: np.ndarray) -> Evaluation:
        n, n_steps, _ = sensordata.shape
        expected_time = np.arange(n_steps) * self.settings.timestep
        clock = sensordata[:, :, self._clock]
        diverged = np.any(np.abs(clock - expected_time) > 0.5 * self.settings.timestep, axis=1)
        diverged |= ~np.all(np.isfinite(sensordata), axis=(1, 2))
        quat = sensordata[:, :, self._quat : self._quat + 4]
        up_z = 1.0 - 2.0 * (quat[..., 1] ** 2 + quat[..., 2] ** 2)
        flipped = np.any(up_z < 0.0, axis=1)
        touched = np.any(sensordata[:, :, self._torso_contact] > 0, axis=1)

        status = np.full(n, VALID, np.int8)
        status[touched] = BODY_CONTACT
        status[flipped] = FLIPPED
        status[diverged] = DIVERGED

        sampled = sensordata[:, self._sample_steps, :]
        path = sampled[:, :, self._pos : self._pos + 2] - self._start_xy
        contacts = np.zeros((n, len(self._sample_steps), N_LEGS), bool)
        for leg, column in self._feet:
            contacts[:, :, leg] = sampled[:, :, column] > 0
        # A diverged run's readings are meaningless; keep them finite so that
        # no NaN reaches an archive, a table or a plot.
        path[diverged] = 0.0
        contacts[diverged] = False
        return Evaluation(path=path, contacts=contacts, status=status)
