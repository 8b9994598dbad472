"""Adaptation to damage with M-BOA, the map-based Bayesian optimisation (paper eq 6 and 11).

On the damaged robot, the Gaussian process of :mod:`ite.adapt.gp` (the map as
prior mean, eq 1-5) predicts how well each stored elite would walk now; an
upper confidence bound picks the elite to try next; each trial's measured
performance updates the process; the loop stops as soon as the best trial is
close enough to the best prediction (eq 11), or after a trial cap.

The parts are small and separate, in the manner of limbo, and the adaptation
loop :func:`adapt` composes them with the kernel, mean function and model of
:mod:`ite.adapt.gp`:

- acquisition: :class:`UCB` (eq 6), or :class:`RandomElites` for the
  ``random-map`` baseline;
- stopping criteria: :class:`RatioStop` (eq 11) and :class:`MaxTrials`;
- a trial: :class:`Measurement` (what the robot did), :class:`Trial` (which
  elite, what was predicted), :class:`Adaptation` (the run and its answer).

The damaged robot, the baselines and the experiment documents live in
:mod:`ite.adapt.experiments`.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] A. Cully, J. Clune, D. Tarapore and J.-B. Mouret, "Robots that can adapt like
   animals", Nature 521, 503-507, 2015, doi:10.1038/nature14422.
.. [3] N. Srinivas, A. Krause, S. Kakade and M. Seeger, "Gaussian process optimization in
   the bandit setting: no regret and experimental design", ICML 2010.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ite.adapt.gp import GaussianProcess, MapPrior, Matern52
from ite.qd.elites import ElitesMap
from ite.settings import AdaptationSettings

#: ``stopped_by`` values: the two criteria, and the single-trial baselines.
STOP_REASONS: tuple[str, ...] = ("ratio", "max_trials", "single")


# --- acquisition ------------------------------------------------------------------


class Acquisition(Protocol):
    """Chooses the elite to try next from the posterior."""

    def __call__(self, mu: np.ndarray, sigma: np.ndarray) -> int: ...


@dataclass(frozen=True)
class UCB:
    """Upper confidence bound (eq 6): ``argmax_x mu(x) + kappa sigma(x)``.

    Ties go to the first elite in the map's order.
    """

    kappa: float = 0.05

    def __call__(self, mu: np.ndarray, sigma: np.ndarray) -> int:
        return int(np.argmax(mu + self.kappa * sigma))


class RandomElites:
    """Elites drawn uniformly at random, ignoring the model (the ``random-map`` baseline).

    Draws without replacement (each elite once, in a random order) until
    every elite has been tried, then starts a fresh random order: a repeated
    trial would only measure the same gait again.
    """

    def __init__(self, rng: np.random.Generator, n_elites: int) -> None:
        if n_elites < 1:
            raise ValueError(f"cannot draw from an empty map ({n_elites} elites)")
        self._rng = rng
        self._n = int(n_elites)
        self._order = np.empty(0, dtype=np.intp)

    def __call__(self, mu: np.ndarray, sigma: np.ndarray) -> int:
        if len(self._order) == 0:
            self._order = self._rng.permutation(self._n)
        choice, self._order = int(self._order[0]), self._order[1:]
        return choice


# --- stopping criteria ------------------------------------------------------------


class StopCriterion(Protocol):
    """Says whether to stop after the trials so far; ``name`` goes into ``stopped_by``."""

    name: str

    def __call__(self, trials: Sequence[Trial], mu: np.ndarray) -> bool: ...


@dataclass(frozen=True)
class RatioStop:
    """Eq 11: stop once the best observed performance >= ratio x max_x mu(x).

    ``mu`` is the posterior after the latest trial's update. Only valid trials
    count as observed performance (a trial that falls cannot be the answer
    while a valid one exists), so with no valid trial this never stops.
    """

    ratio: float = 0.9
    name: str = "ratio"

    def __call__(self, trials: Sequence[Trial], mu: np.ndarray) -> bool:
        valid = [trial.performance for trial in trials if trial.valid]
        return bool(valid) and max(valid) >= self.ratio * float(np.max(mu))


@dataclass(frozen=True)
class MaxTrials:
    """Stop after ``max_trials`` trials (the paper's extra condition: 30)."""

    max_trials: int = 30
    name: str = "max_trials"

    def __call__(self, trials: Sequence[Trial], mu: np.ndarray) -> bool:
        return len(trials) >= self.max_trials


# --- trials -------------------------------------------------------------------------


@dataclass(frozen=True)
class Measurement:
    """What one trial measured on the damaged robot.

    Attributes
    ----------
    performance : float
        The map's fitness of the trial's path, in the map's length unit.
    valid : bool
        False when the gait fell (torso on the ground, flipped, diverged).
    descriptor : numpy.ndarray
        ``(6,)`` duty factors measured on the damaged robot.
    path : numpy.ndarray
        ``(T, 2)`` body (x, y) in metres every 10 ms.
    forward_distance, max_forward, lateral_variance : float
        ``y_T`` (m), ``max_t y_t`` (m), ``(1/T) sum_t x_t^2`` (m^2).
    """

    performance: float
    valid: bool
    descriptor: np.ndarray
    path: np.ndarray
    forward_distance: float
    max_forward: float
    lateral_variance: float


Measure = Callable[[np.ndarray], Measurement]


@dataclass(frozen=True)
class Trial:
    """One trial of an adaptation run.

    Attributes
    ----------
    index : int
        Trial number, 1 for the first.
    elite : int or None
        Row of the tried elite in the map (None for the tripod of ``none``).
    cell : int or None
        The elite's map cell.
    descriptor : numpy.ndarray or None
        The elite's descriptor as the map stores it.
    mu, sigma : float or None
        Posterior mean and standard deviation at the elite when it was
        chosen, before its own observation, in the map's fitness units.
    measurement : Measurement
    params : numpy.ndarray or None
        ``(P,)`` the gait parameters tried.
    """

    index: int
    elite: int | None
    cell: int | None
    descriptor: np.ndarray | None
    mu: float | None
    sigma: float | None
    measurement: Measurement
    params: np.ndarray | None = None

    @property
    def performance(self) -> float:
        return self.measurement.performance

    @property
    def valid(self) -> bool:
        return self.measurement.valid


def best_trial(trials: Sequence[Trial]) -> Trial:
    """The answer: the best valid trial, or the best of all when none is valid (ties: earliest)."""
    if not trials:
        raise ValueError("no trials to choose from")
    pool = [trial for trial in trials if trial.valid] or list(trials)
    return max(pool, key=lambda trial: (trial.performance, -trial.index))


@dataclass(frozen=True)
class Adaptation:
    """An adaptation run: its trials, why it stopped, and its answer.

    :meth:`ite.adapt.result.AdaptationResult.of` turns it, with the experiment's
    context, into the result document.
    """

    method: str
    trials: tuple[Trial, ...]
    stopped_by: str

    @property
    def best(self) -> Trial:
        return best_trial(self.trials)


# --- the adaptation loop --------------------------------------------------------------


def adapt(
    elites: ElitesMap,
    measure: Measure,
    settings: AdaptationSettings | None = None,
    acquisition: Acquisition | None = None,
    method: str = "mboa",
    performance_scale: float = 1.0,
) -> Adaptation:
    """M-BOA: try elites on the damaged robot until a stopping criterion holds.

    Each iteration: the acquisition (UCB, eq 6, by default) chooses an elite
    from the posterior (eq 2-3); the trial's measured performance updates the
    Gaussian process; then the stopping criteria are checked in order, eq 11
    (:class:`RatioStop`, on ``mu`` after the update) before the trial cap
    (:class:`MaxTrials`). The first trial is chosen by the acquisition over
    the prior (``mu = P``, ``sigma = 1``), which for UCB is the map's best
    elite.

    A trial whose gait falls enters the Gaussian process as
    ``min(measured, settings.fall_performance)``, so that the model does not
    keep recommending a gait that cannot be the answer; its measured
    performance is what the trial records.

    The Gaussian process sees performance divided by ``performance_scale``:
    its noise, signal variance and kappa are numbers on that scale (with
    ``adaptation.gp_units = "metres"``, the fitness unit's factor, so that
    they keep their meaning in metres whatever the unit). Trials record mu
    and sigma multiplied back, in the map's fitness units, and eq 11 compares
    like with like, so the scale changes which elites are tried only through
    the model. ``fall_performance`` is on the model's scale.

    Parameters
    ----------
    elites : ElitesMap
    measure : callable
        Runs one trial: gait parameters ``(P,)`` -> :class:`Measurement`.
    settings : AdaptationSettings
        Trial cap, stop ratio, length scale, kappa, noise.
    acquisition : callable, optional
        ``(mu, sigma) -> elite``; UCB with ``settings.kappa`` when None.
    method : str
        Name recorded in the result.
    performance_scale : float
        Fitness units per unit of the Gaussian process (> 0).

    Returns
    -------
    Adaptation
    """
    settings = settings or AdaptationSettings()
    scale = float(performance_scale)
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"performance_scale must be a finite number > 0, got {performance_scale!r}")
    prior = MapPrior(elites.descriptors, elites.performance / scale)
    gp = GaussianProcess(Matern52(settings.length_scale), prior, settings.noise, settings.max_trials)
    acquisition = acquisition or UCB(settings.kappa)
    stops: tuple[StopCriterion, ...] = (RatioStop(settings.stop_ratio), MaxTrials(settings.max_trials))
    trials: list[Trial] = []
    while True:
        sigma = gp.sigma
        elite = acquisition(gp.mean, sigma)
        measurement = measure(elites.params[elite])
        trials.append(
            Trial(
                index=len(trials) + 1,
                elite=elite,
                cell=int(elites.cells[elite]),
                descriptor=elites.descriptors[elite],
                mu=float(gp.mean[elite]) * scale,
                sigma=float(sigma[elite]) * scale,
                measurement=measurement,
                params=elites.params[elite],
            )
        )
        observed = measurement.performance / scale
        if not measurement.valid:
            observed = min(observed, settings.fall_performance)
        gp.add(elite, observed)
        for stop in stops:
            if stop(trials, gp.mean * scale):
                return Adaptation(method=method, trials=tuple(trials), stopped_by=stop.name)
