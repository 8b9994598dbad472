"""Batched evaluation of gaits with MuJoCo's C library: many 5 s walks stepped by ``mujoco.rollout``.

What an evaluation measures is in :mod:`ite.sim.evaluation`; this module steps
the physics in C on a persistent thread pool, and :func:`make_evaluator`
chooses the backend, the C library or MuJoCo Warp (:mod:`ite.sim.warp_backend`),
in one place.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import mujoco
import numpy as np
from mujoco import rollout

from ite.settings import RealityGap, SimulationSettings
from ite.sim.controller import check_params
from ite.sim.evaluation import (  # noqa: F401 - the names callers import from here
    BODY_CONTACT,
    DIVERGED,
    FLIPPED,
    STATUS_NAMES,
    VALID,
    BatchEvaluator,
    Evaluation,
)
from ite.sim.robot import build_model


@contextlib.contextmanager
def _counting_mujoco_warnings() -> Iterator[list[str]]:
    """Collect MuJoCo's warnings for the duration, then restore the previous handler."""
    previous = mujoco.get_mju_user_warning()
    messages: list[str] = []
    mujoco.set_mju_user_warning(messages.append)
    try:
        yield messages
    finally:
        mujoco.set_mju_user_warning(previous)


class Evaluator(BatchEvaluator):
    """Evaluates gaits with MuJoCo's C library, in batches, on a persistent ``mujoco.rollout`` pool.

    The trajectories of a batch are independent: each starts from the same
    initial state with a zero warm start, so the results are bitwise the same
    whatever the batch size and thread count.

    Parameters
    ----------
    model : mujoco.MjModel
        The robot (possibly damaged or perturbed); its timestep must be
        ``settings.timestep``.
    settings : SimulationSettings
    threads : int
        Worker threads of the rollout pool (1 runs on the calling thread).
    batch_size : int
        Gaits simulated per rollout call; bounds the memory of one call to
        about ``batch_size * n_steps * 36 * 8`` bytes (sensors and controls).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        settings: SimulationSettings | None = None,
        threads: int = 1,
        batch_size: int = 256,
    ) -> None:
        if threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        super().__init__(model, settings, batch_size)
        self.threads = threads
        self._datas = [mujoco.MjData(model) for _ in range(threads)]
        self._pool = rollout.Rollout(nthread=threads if threads > 1 else 0)

    def close(self) -> None:
        """Stop the worker threads."""
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def trajectory(self, params: np.ndarray) -> tuple[Evaluation, np.ndarray]:
        """One gait's evaluation and the robot's full physics state at every 10 ms sample.

        The states are recorded by the very rollout that makes the
        evaluation, so a picture drawn from them shows the robot the
        evaluation measured.

        Parameters
        ----------
        params : numpy.ndarray
            ``(P,)`` one gait.

        Returns
        -------
        Evaluation
            Of the one gait.
        numpy.ndarray
            ``(n_samples + 1, nstate)`` the ``mjSTATE_FULLPHYSICS`` state at
            t = 0, 0.01, ..., duration: row k is the state whose body position
            the path's sample k - 1 records (row 0, the start).
        """
        params = check_params(np.atleast_2d(params), self.settings.layout)
        if len(params) != 1:
            raise ValueError(f"trajectory() takes one gait, got {len(params)}")
        size = mujoco.mj_stateSize(self.model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        states = np.empty((1, self.settings.n_steps, size))
        result = self._evaluate_batch(params, states)
        # The rollout's state row t is the state after step t + 1; the sensors
        # of row t describe the state before that step, i.e. after step t.
        sampled = states[0, self._sample_steps - 1]
        return result, np.vstack([self._initial_state, sampled])

    def _evaluate_batch(self, params: np.ndarray, states: np.ndarray | None = None) -> Evaluation:
        if self._pool is None:
            raise RuntimeError("evaluator is closed")
        n = len(params)
        model = self.model
        control = self.controls(params)
        sensordata = np.empty((n, self.settings.n_steps, model.nsensordata))
        with _counting_mujoco_warnings() as warnings:
            self._pool.rollout(
                [model] * n,
                self._datas,
                np.tile(self._initial_state, (n, 1)),
                control,
                skip_checks=True,
                nstep=self.settings.n_steps,
                initial_warmstart=np.zeros((n, model.nv)),
                state=states,
                sensordata=sensordata,
            )
        result = self._measure(sensordata)
        result.mujoco_warnings = len(warnings)
        return result


def make_evaluator(
    damage: str = "none",
    settings: SimulationSettings | None = None,
    gap: RealityGap | None = None,
    seed: int | None = None,
    threads: int = 1,
    batch_size: int = 256,
) -> BatchEvaluator:
    """An evaluator for the damaged (and, with a gap and seed, perturbed) robot.

    The one place the physics backend is chosen (``settings.backend``):
    :class:`Evaluator` for ``mujoco``, :class:`ite.sim.warp_backend.WarpEvaluator`
    for ``warp``; both take the same gaits and return the same
    :class:`Evaluation`. ``threads`` concerns the C backend only.
    """
    settings = settings or SimulationSettings()
    check_backend(settings.backend)
    model = build_model(damage, settings.timestep, gap, seed)
    if settings.backend == "warp":
        from ite.sim.warp_backend import WarpEvaluator

        return WarpEvaluator(model, settings, batch_size=batch_size)
    return Evaluator(model, settings, threads=threads, batch_size=batch_size)


class BackendUnavailable(RuntimeError):
    """A physics backend whose packages are not installed; the message says how to install them."""


def check_backend(backend: str) -> None:
    """Raise :class:`BackendUnavailable` unless ``backend`` can run here."""
    if backend == "warp":
        try:
            import ite.sim.warp_backend  # noqa: F401 - importing it is the check
        except ImportError as error:
            raise BackendUnavailable(str(error)) from None
