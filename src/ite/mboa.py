"""Adaptation to damage with M-BOA, the map-based Bayesian optimisation (paper eq 1-6 and 11).

On the damaged robot, a Gaussian process whose prior mean is the map's
performance predicts how well each stored elite would walk now; an upper
confidence bound picks the elite to try next; each trial's measured
performance updates the process; the loop stops as soon as the best trial is
close enough to the best prediction (eq 11), or after a trial cap.

The parts are small and separate, in the manner of limbo, and the adaptation
loop :func:`adapt` composes them:

- kernel: :class:`Matern52` (length scale rho, signal variance 1);
- mean function: :class:`MapPrior`, the map's performance ``P(x)``;
- model: :class:`GaussianProcess` (eq 1-5), updated one trial at a time
  through an incremental Cholesky factor; :func:`gp_posterior` is the same
  posterior computed from scratch;
- acquisition: :class:`UCB` (eq 6), or :class:`RandomElites` for the
  ``random-map`` baseline;
- stopping criteria: :class:`RatioStop` (eq 11) and :class:`MaxTrials`.

Methods (:data:`METHODS`): ``mboa``; ``none`` (the tripod gait, no
adaptation); ``map-best`` (the map's best elite, no learning);
``random-map`` (uniformly random elites, stopped by the same criteria on a
Gaussian process that only serves the stop rule).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from scipy.linalg import cho_factor, solve_triangular
from scipy.spatial.distance import cdist

from ite.settings import AdaptationSettings, FitnessSettings

if TYPE_CHECKING:
    import pandas as pd

    from ite.settings import Settings
    from ite.simulation import Evaluator

METHODS: tuple[str, ...] = ("mboa", "none", "map-best", "random-map")
#: ``stopped_by`` values: the two criteria, and the single-trial baselines.
STOP_REASONS: tuple[str, ...] = ("ratio", "max_trials", "single")
#: Number of behaviour descriptor dimensions (one duty factor per leg).
N_DESCRIPTOR = 6

# The random-map baseline draws from its own stream of the seed, so that its
# choice of elites never coincides with the reality-gap draw of that seed.
RANDOM_MAP_STREAM = 0x4D42

_SQRT5 = math.sqrt(5.0)


# --- kernel -------------------------------------------------------------------


@dataclass(frozen=True)
class Matern52:
    """Matern 5/2 covariance with signal variance 1.

    ``k(x, x') = (1 + sqrt(5) r / rho + 5 r^2 / (3 rho^2)) exp(-sqrt(5) r / rho)``
    with ``r = ||x - x'||`` the Euclidean distance between descriptors and
    ``rho`` the length scale (paper: 0.1). ``k(x, x) = 1``.

    Parameters
    ----------
    length_scale : float
        rho, > 0.
    """

    length_scale: float = 0.1

    def __post_init__(self) -> None:
        if not (math.isfinite(self.length_scale) and self.length_scale > 0):
            raise ValueError(f"kernel length scale must be a finite number > 0, got {self.length_scale!r}")

    def of_distance(self, distance: np.ndarray) -> np.ndarray:
        """``k`` as a function of the distance ``r`` (any shape)."""
        scaled = _SQRT5 * np.asarray(distance, dtype=float) / self.length_scale
        return (1.0 + scaled + scaled * scaled / 3.0) * np.exp(-scaled)

    def __call__(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Covariance matrix ``k(a_i, b_j)``, shape ``(len(a), len(b))``."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        if a.shape[0] == 0 or b.shape[0] == 0:
            return np.zeros((a.shape[0], b.shape[0]))
        # cdist takes the differences before squaring, which keeps small
        # distances exact where the |a|^2 + |b|^2 - 2ab expansion would not.
        return self.of_distance(cdist(a, b))


# --- mean function --------------------------------------------------------------


class MapPrior:
    """The map as the Gaussian process's prior mean: ``P(x)`` at each elite.

    Parameters
    ----------
    descriptors : numpy.ndarray
        ``(n, d)`` the elites' behaviour descriptors (the points ``x``).
    performance : numpy.ndarray
        ``(n,)`` the performance the map stores for each elite.
    """

    def __init__(self, descriptors: np.ndarray, performance: np.ndarray) -> None:
        descriptors = np.asarray(descriptors, dtype=float)
        performance = np.asarray(performance, dtype=float)
        if descriptors.ndim != 2 or descriptors.shape[0] == 0:
            raise ValueError(f"the map needs at least one elite as an (n, d) array, got {descriptors.shape}")
        if performance.shape != (descriptors.shape[0],):
            raise ValueError(
                f"the map has {descriptors.shape[0]} descriptors but performance of shape {performance.shape}"
            )
        if not (np.all(np.isfinite(descriptors)) and np.all(np.isfinite(performance))):
            raise ValueError("the map holds NaN or infinite descriptors or performance")
        self.descriptors = descriptors
        self.performance = performance

    def __len__(self) -> int:
        return len(self.performance)

    def __call__(self, index: int | np.ndarray) -> np.ndarray:
        """Prior mean ``P(x)`` at the elites ``index``."""
        return self.performance[index]


# --- the Gaussian process -----------------------------------------------------


def _as_matrix(name: str, array: np.ndarray, columns: int | None = None) -> np.ndarray:
    array = np.asarray(array, dtype=float)
    if array.ndim != 2 or (columns is not None and array.shape[1] != columns):
        wanted = f"(n, {columns})" if columns is not None else "(n, d)"
        raise ValueError(f"{name} must have shape {wanted}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} holds NaN or infinite values")
    return array


def _as_vector(name: str, array: np.ndarray, length: int) -> np.ndarray:
    array = np.asarray(array, dtype=float)
    if array.shape != (length,):
        raise ValueError(f"{name} must have shape ({length},), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} holds NaN or infinite values")
    return array


def gp_posterior(
    X: np.ndarray,
    prior_mean: np.ndarray,
    X_obs: np.ndarray,
    y_obs: np.ndarray,
    prior_obs: np.ndarray,
    length_scale: float = 0.1,
    noise: float = 0.01,
) -> tuple[np.ndarray, np.ndarray]:
    """Posterior of the Gaussian process with the map as prior mean (eq 1-5).

    With the Matern 5/2 kernel ``k`` (signal variance 1) and
    ``K = [k(x_i, x_j)] + sigma_noise^2 I`` (eq 4) over the ``t`` tried points,
    and ``k(x) = [k(x, x_1) ... k(x, x_t)]^T`` (eq 5):

    - eq 2: ``mu_t(x) = P(x) + k(x)^T K^-1 (P_1:t - P(x_1:t))``
    - eq 3: ``sigma_t^2(x) = k(x, x) - k(x)^T K^-1 k(x)``

    computed through the Cholesky factor ``K = L L^T``: with
    ``V = L^-1 [k(x_1) ... k(x_t)]`` and ``a = L^-1 (y - P(x_1:t))``,
    ``mu = P + V^T a`` and ``sigma^2 = 1 - sum_i V_i^2``.

    Parameters
    ----------
    X : numpy.ndarray
        ``(n, d)`` query points (the map's elites).
    prior_mean : numpy.ndarray
        ``(n,)`` the map's performance at ``X``.
    X_obs : numpy.ndarray
        ``(t, d)`` tried points; ``t`` may be 0.
    y_obs : numpy.ndarray
        ``(t,)`` observed performance.
    prior_obs : numpy.ndarray
        ``(t,)`` the map's performance at ``X_obs``.
    length_scale : float
        Kernel length scale rho.
    noise : float
        Observation noise variance sigma_noise^2, > 0.

    Returns
    -------
    mu, sigma : numpy.ndarray
        ``(n,)`` posterior mean and standard deviation. With ``t = 0``,
        ``mu = prior_mean`` and ``sigma = 1``.
    """
    X = _as_matrix("X", X)
    d = X.shape[1]
    prior_mean = _as_vector("prior_mean", prior_mean, len(X))
    X_obs = _as_matrix("X_obs", np.reshape(X_obs, (-1, d)) if np.size(X_obs) == 0 else X_obs, d)
    t = len(X_obs)
    y_obs = _as_vector("y_obs", y_obs, t)
    prior_obs = _as_vector("prior_obs", prior_obs, t)
    if not (math.isfinite(noise) and noise > 0):
        raise ValueError(f"noise must be a finite number > 0, got {noise!r}")
    kernel = Matern52(length_scale)
    if t == 0:
        return prior_mean.copy(), np.ones(len(X))
    gram = kernel(X_obs, X_obs) + noise * np.eye(t)
    lower, _ = cho_factor(gram, lower=True)
    v = solve_triangular(lower, kernel(X_obs, X), lower=True, check_finite=False)
    a = solve_triangular(lower, y_obs - prior_obs, lower=True, check_finite=False)
    mu = prior_mean + v.T @ a
    # Rounding can push 1 - sum V^2 a hair below zero at tried points.
    sigma = np.sqrt(np.maximum(1.0 - np.einsum("ij,ij->j", v, v), 0.0))
    return mu, sigma


class GaussianProcess:
    """The Gaussian process of eq 1-5 over the map's elites, updated one trial at a time.

    Holds the posterior mean ``mu`` and variance at every elite, and the rows
    of ``V = L^-1 [k(x_1) ... k(x_t)]`` where ``L`` is the Cholesky factor of
    ``K`` (eq 4). A new trial at elite ``j`` with performance ``y`` adds one
    row to ``L``: ``l = V[:, j]`` (``L^-1`` times the new column of ``K``),
    pivot ``p = sqrt(k(x_j, x_j) + sigma_noise^2 - l^T l)``; then

    - ``v = (k(x_j, X) - l^T V) / p`` (new row of ``V``),
    - ``a = (y - P(x_j) - l^T a_1:t) / p`` (new entry of ``L^-1 (y - P)``),
    - ``mu += a v`` and ``sigma^2 -= v^2``,

    which is exactly eq 2-3 recomputed from scratch (:func:`gp_posterior`),
    at a cost of O(n t) per trial instead of O(n t^2 + t^3).

    Parameters
    ----------
    kernel : Matern52
    prior : MapPrior
    noise : float
        Observation noise variance sigma_noise^2, > 0.
    capacity : int
        Trials to allocate room for; more are accepted (the storage grows).
    """

    def __init__(self, kernel: Matern52, prior: MapPrior, noise: float, capacity: int = 30) -> None:
        if not (math.isfinite(noise) and noise > 0):
            raise ValueError(f"noise must be a finite number > 0, got {noise!r}")
        self.kernel = kernel
        self.prior = prior
        self.noise = float(noise)
        n = len(prior)
        self._rows = np.empty((max(int(capacity), 1), n))
        self._residual = np.empty(len(self._rows))
        self._observed: list[int] = []
        self._performance: list[float] = []
        self.mean = prior.performance.copy()
        self._variance = np.ones(n)

    def __len__(self) -> int:
        """Number of observations ``t``."""
        return len(self._observed)

    @property
    def sigma(self) -> np.ndarray:
        """Posterior standard deviation at every elite (square root of eq 3)."""
        return np.sqrt(np.maximum(self._variance, 0.0))

    @property
    def observed(self) -> np.ndarray:
        """Indices of the tried elites, in trial order."""
        return np.array(self._observed, dtype=np.intp)

    @property
    def observations(self) -> np.ndarray:
        """Performance observed on each trial, in trial order."""
        return np.array(self._performance, dtype=float)

    def add(self, index: int, performance: float) -> None:
        """Update the posterior with the performance observed at elite ``index``."""
        if not math.isfinite(performance):
            raise ValueError(f"observed performance must be finite, got {performance!r}")
        t = len(self)
        if t == len(self._rows):
            self._rows = np.concatenate([self._rows, np.empty_like(self._rows)])
            self._residual = np.concatenate([self._residual, np.empty_like(self._residual)])
        rows = self._rows[:t]
        link = rows[:, index]
        pivot_sq = 1.0 + self.noise - float(link @ link)
        if not pivot_sq > 0:
            raise np.linalg.LinAlgError("kernel matrix is not positive definite; raise the noise")
        pivot = math.sqrt(pivot_sq)
        descriptors = self.prior.descriptors
        delta = descriptors - descriptors[index]
        column = self.kernel.of_distance(np.sqrt(np.einsum("ij,ij->i", delta, delta)))
        row = (column - link @ rows) / pivot
        residual = (performance - float(self.prior(index)) - float(link @ self._residual[:t])) / pivot
        self._rows[t] = row
        self._residual[t] = residual
        self.mean += residual * row
        self._variance -= row * row
        self._observed.append(int(index))
        self._performance.append(float(performance))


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


# --- trials on the damaged robot --------------------------------------------------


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


class DamagedRobot:
    """Runs trials on one (damaged, perturbed) robot, scored by the map's fitness.

    Parameters
    ----------
    evaluator : ite.simulation.Evaluator
        The damaged robot's evaluator.
    fitness : str
        The map's fitness name (``original`` or ``modified``).
    fitness_settings : FitnessSettings
        The map's fitness weights and length unit.
    """

    def __init__(self, evaluator: Evaluator, fitness: str, fitness_settings: FitnessSettings) -> None:
        self.evaluator = evaluator
        self.fitness = fitness
        self.fitness_settings = fitness_settings

    def __call__(self, params: np.ndarray) -> Measurement:
        result = self.evaluator.evaluate(np.asarray(params, dtype=float)[None, :])
        return Measurement(
            performance=float(result.fitness(self.fitness, self.fitness_settings)[0]),
            valid=bool(result.valid[0]),
            descriptor=result.descriptor[0],
            path=result.path[0],
            forward_distance=float(result.forward_distance[0]),
            max_forward=float(result.max_forward[0]),
            lateral_variance=float(result.lateral_variance[0]),
        )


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
        chosen, before its own observation.
    measurement : Measurement
    """

    index: int
    elite: int | None
    cell: int | None
    descriptor: np.ndarray | None
    mu: float | None
    sigma: float | None
    measurement: Measurement

    @property
    def performance(self) -> float:
        return self.measurement.performance

    @property
    def valid(self) -> bool:
        return self.measurement.valid

    def as_dict(self) -> dict[str, Any]:
        m = self.measurement
        return {
            "index": self.index,
            "cell": self.cell,
            "descriptor": None if self.descriptor is None else [float(v) for v in self.descriptor],
            "measured_descriptor": [float(v) for v in m.descriptor],
            "mu": self.mu,
            "sigma": self.sigma,
            "performance": m.performance,
            "forward_distance": m.forward_distance,
            "lateral_variance": m.lateral_variance,
            "valid": m.valid,
        }


def best_trial(trials: Sequence[Trial]) -> Trial:
    """The answer: the best valid trial, or the best of all when none is valid (ties: earliest)."""
    if not trials:
        raise ValueError("no trials to choose from")
    pool = [trial for trial in trials if trial.valid] or list(trials)
    return max(pool, key=lambda trial: (trial.performance, -trial.index))


@dataclass(frozen=True)
class Adaptation:
    """An adaptation run: its trials, why it stopped, and its answer."""

    method: str
    trials: tuple[Trial, ...]
    stopped_by: str

    @property
    def best(self) -> Trial:
        return best_trial(self.trials)

    def as_dict(self) -> dict[str, Any]:
        """The run as the ``ite adapt`` JSON document (see :func:`result_document`)."""
        best = self.best
        m = best.measurement
        return {
            "method": self.method,
            "trials": [trial.as_dict() for trial in self.trials],
            "iterations": len(self.trials),
            "stopped_by": self.stopped_by,
            "best_trial": best.index,
            "best_cell": best.cell,
            "best_performance": m.performance,
            "best_valid": m.valid,
            "forward_distance": m.forward_distance,
            "max_forward": m.max_forward,
            "lateral_variance": m.lateral_variance,
            "path": [[float(x), float(y)] for x, y in m.path],
        }


# --- the map ----------------------------------------------------------------------


@dataclass(frozen=True)
class ElitesMap:
    """A behaviour-performance map as plain arrays.

    Attributes
    ----------
    cells : numpy.ndarray
        ``(n,)`` int cell index of each elite.
    descriptors : numpy.ndarray
        ``(n, 6)`` each elite's descriptor.
    performance : numpy.ndarray
        ``(n,)`` each elite's performance (the prior mean).
    params : numpy.ndarray
        ``(n, P)`` each elite's gait parameters.
    fitness : str
        Name of the fitness the performance is measured with.
    fitness_settings : FitnessSettings
        Its weights and length unit.
    """

    cells: np.ndarray
    descriptors: np.ndarray
    performance: np.ndarray
    params: np.ndarray
    fitness: str = "original"
    fitness_settings: FitnessSettings = field(default_factory=FitnessSettings)

    def __post_init__(self) -> None:
        from ite.fitness import NAMES

        descriptors = _as_matrix("map descriptors", self.descriptors, N_DESCRIPTOR)
        n = len(descriptors)
        if n == 0:
            raise ValueError("the map holds no elites")
        performance = _as_vector("map performance", self.performance, n)
        params = _as_matrix("map parameters", self.params)
        if len(params) != n:
            raise ValueError(f"the map has {n} descriptors but {len(params)} parameter rows")
        if np.any((params < 0) | (params > 1)):
            raise ValueError("the map holds gait parameters outside [0, 1]")
        cells = np.asarray(self.cells)
        if cells.shape != (n,) or not np.issubdtype(cells.dtype, np.integer):
            raise ValueError(f"map cells must be {n} integers, got {cells.dtype} of shape {cells.shape}")
        if self.fitness not in NAMES:
            raise ValueError(f"unknown map fitness {self.fitness!r}; expected one of {', '.join(NAMES)}")
        object.__setattr__(self, "descriptors", descriptors)
        object.__setattr__(self, "performance", performance)
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "cells", cells.astype(np.int64))

    def __len__(self) -> int:
        return len(self.performance)

    @classmethod
    def from_frame(cls, frame: pd.DataFrame, n_params: int | None = None) -> ElitesMap:
        """The map of :func:`ite.map_elites.load_map`'s DataFrame.

        Reads columns ``cell``, ``d1``..``d6``, ``fitness``, ``p1``..``pK``
        and the fitness name, weights and length unit from ``frame.attrs``.

        Raises
        ------
        ValueError
            Naming a missing column or metadata item, or a parameter count
            other than ``n_params``.
        """
        descriptor_columns = [f"d{i}" for i in range(1, N_DESCRIPTOR + 1)]
        missing = [c for c in ("cell", *descriptor_columns, "fitness") if c not in frame.columns]
        if missing:
            raise ValueError(f"the map lacks column {missing[0]}")
        param_columns = []
        while f"p{len(param_columns) + 1}" in frame.columns:
            param_columns.append(f"p{len(param_columns) + 1}")
        if not param_columns:
            raise ValueError("the map lacks parameter columns p1..pK")
        if n_params is not None and len(param_columns) != n_params:
            raise ValueError(f"the map's gaits have {len(param_columns)} parameters, expected {n_params}")
        name, fitness_settings = map_fitness(frame.attrs)
        return cls(
            cells=frame["cell"].to_numpy(),
            descriptors=frame[descriptor_columns].to_numpy(dtype=float),
            performance=frame["fitness"].to_numpy(dtype=float),
            params=frame[param_columns].to_numpy(dtype=float),
            fitness=name,
            fitness_settings=fitness_settings,
        )


def map_fitness(attrs: Mapping[str, Any]) -> tuple[str, FitnessSettings]:
    """The fitness name, weights and length unit a map's metadata records.

    The keys are those :func:`ite.map_elites.map_metadata` writes:
    ``fitness`` (the name), ``fitness_weights`` (``w_distance``,
    ``w_variance``) and ``length_unit``.

    Raises
    ------
    ValueError
        When an item is missing or unusable.
    """
    name = attrs.get("fitness")
    if not isinstance(name, str):
        raise ValueError("the map's metadata does not name its fitness")
    weights = attrs.get("fitness_weights")
    if not isinstance(weights, Mapping):
        raise ValueError("the map's metadata lacks the fitness weights")
    absent = [key for key in ("w_distance", "w_variance") if key not in weights]
    if "length_unit" not in attrs:
        absent.append("length_unit")
    if absent:
        raise ValueError(f"the map's metadata lacks the fitness setting {absent[0]}")
    try:
        settings = FitnessSettings(
            w_distance=float(weights["w_distance"]),
            w_variance=float(weights["w_variance"]),
            length_unit=str(attrs["length_unit"]),
        )
    except (TypeError, ValueError) as error:
        raise ValueError(f"the map's fitness settings are unusable: {error}") from None
    return name, settings


# --- the adaptation loop --------------------------------------------------------------


def adapt(
    elites: ElitesMap,
    measure: Measure,
    settings: AdaptationSettings | None = None,
    acquisition: Acquisition | None = None,
    method: str = "mboa",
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

    Returns
    -------
    Adaptation
    """
    settings = settings or AdaptationSettings()
    prior = MapPrior(elites.descriptors, elites.performance)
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
                mu=float(gp.mean[elite]),
                sigma=float(sigma[elite]),
                measurement=measurement,
            )
        )
        observed = measurement.performance
        if not measurement.valid:
            observed = min(observed, settings.fall_performance)
        gp.add(elite, observed)
        for stop in stops:
            if stop(trials, gp.mean):
                return Adaptation(method=method, trials=tuple(trials), stopped_by=stop.name)


def single_trial(
    params: np.ndarray,
    measure: Measure,
    method: str,
    elites: ElitesMap | None = None,
    elite: int | None = None,
) -> Adaptation:
    """One trial of ``params`` and no learning (the ``none`` and ``map-best`` baselines).

    With an ``elite`` of ``elites``, the trial records its cell, descriptor
    and the prior's prediction there (``mu = P(x)``, ``sigma = 1``, eq 2-3
    with t = 0).
    """
    measurement = measure(params)
    if elites is None or elite is None:
        trial = Trial(1, None, None, None, None, None, measurement)
    else:
        trial = Trial(
            1,
            elite,
            int(elites.cells[elite]),
            elites.descriptors[elite],
            float(elites.performance[elite]),
            1.0,
            measurement,
        )
    return Adaptation(method=method, trials=(trial,), stopped_by="single")


def run_method(
    method: str,
    elites: ElitesMap,
    measure: Measure,
    settings: AdaptationSettings | None = None,
    seed: int = 0,
    layout: str = "36",
) -> Adaptation:
    """Run one of :data:`METHODS` on ``elites`` with trials from ``measure``.

    ``seed`` drives the ``random-map`` draw (its own stream of the seed);
    ``layout`` is the controller layout of the tripod that ``none`` plays.
    """
    settings = settings or AdaptationSettings()
    if method == "mboa":
        return adapt(elites, measure, settings, UCB(settings.kappa), method)
    if method == "random-map":
        rng = np.random.default_rng([int(seed), RANDOM_MAP_STREAM])
        return adapt(elites, measure, settings, RandomElites(rng, len(elites)), method)
    if method == "map-best":
        # Ties go to the first elite, as UCB's argmax over the prior does.
        best = int(np.argmax(elites.performance))
        return single_trial(elites.params[best], measure, method, elites, best)
    if method == "none":
        from ite.controller import tripod

        return single_trial(tripod(layout), measure, method)
    raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")


def run_experiment(
    elites: ElitesMap,
    damage: str,
    seed: int,
    settings: Settings,
    method: str = "mboa",
) -> Adaptation:
    """One adaptation experiment on the damaged robot with the seed's reality gap.

    The robot is ``damage`` perturbed by the draw of ``settings.reality_gap``
    for ``seed``; every trial is scored by the map's own fitness.
    """
    from ite.simulation import make_evaluator

    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")
    with make_evaluator(damage, settings.simulation, settings.reality_gap, seed) as evaluator:
        robot = DamagedRobot(evaluator, elites.fitness, elites.fitness_settings)
        return run_method(method, elites, robot, settings.adaptation, seed, settings.simulation.layout)


def load_elites(map_path: str | Path, settings: Settings) -> ElitesMap:
    """The map in ``map_path`` as an :class:`ElitesMap`.

    Raises
    ------
    ValueError, OSError, KeyError
        A missing, damaged or foreign map (built with other simulation
        settings), or one without fitness metadata.
    """
    from ite.controller import n_params
    from ite.map_elites import load_map

    frame = load_map(map_path, settings)
    return ElitesMap.from_frame(frame, n_params(settings.simulation.layout))


def experiment_document(
    elites: ElitesMap, damage: str, seed: int, settings: Settings, method: str = "mboa"
) -> dict[str, Any]:
    """Run one experiment (:func:`run_experiment`) and return its JSON document."""
    result = run_experiment(elites, damage, seed, settings, method)
    return result_document(result, elites, damage, seed, settings)


def result_document(
    result: Adaptation,
    elites: ElitesMap,
    damage: str,
    seed: int,
    settings: Settings,
) -> dict[str, Any]:
    """The JSON document ``ite adapt`` writes.

    Keys: ``method``, ``damage``, ``seed``, ``fitness`` (the map's: ``name``,
    ``w_distance``, ``w_variance``, ``length_unit``), ``adaptation`` (the
    hyperparameters used), ``map_size`` (elites in the map),
    ``map_best_performance``; ``trials``, a list of ``{index, cell,
    descriptor, measured_descriptor, mu, sigma, performance,
    forward_distance, lateral_variance, valid}`` (``index`` from 1;
    ``cell``, ``descriptor``, ``mu`` and ``sigma`` are null for the tripod of
    ``none``); ``iterations``; ``stopped_by`` (``ratio``, ``max_trials`` or
    ``single``); ``best_trial``, ``best_cell``, ``best_performance``,
    ``best_valid``; ``forward_distance``, ``max_forward`` (m) and
    ``lateral_variance`` (m^2) of the best controller; ``path``, its
    ``[[x, y], ...]`` in metres every 10 ms. Performance is in the map's
    fitness and length unit.
    """
    return {
        "method": result.method,
        "damage": damage,
        "seed": int(seed),
        "fitness": {"name": elites.fitness, **asdict(elites.fitness_settings)},
        "adaptation": asdict(settings.adaptation),
        "map_size": len(elites),
        "map_best_performance": float(np.max(elites.performance)),
        **result.as_dict(),
    }
