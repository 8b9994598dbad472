"""The Gaussian process of M-BOA: the map as prior mean, a Matern 5/2 kernel (paper eq 1-5).

On the damaged robot, the performance of elite ``x`` is modelled as the
map's performance ``P(x)`` plus a zero-mean Gaussian process over the
behaviour descriptors. After ``t`` trials at ``x_1 .. x_t`` with measured
performance ``P_1:t``:

- eq 2: ``mu_t(x) = P(x) + k(x)^T K^-1 (P_1:t - P(x_1:t))``
- eq 3: ``sigma_t^2(x) = k(x, x) - k(x)^T K^-1 k(x)``
- eq 4: ``K = [k(x_i, x_j)] + sigma_noise^2 I``
- eq 5: ``k(x) = [k(x, x_1) ... k(x, x_t)]^T``

The parts, in the manner of limbo: the kernel :class:`Matern52`, the mean
function :class:`MapPrior`, and the model :class:`GaussianProcess`,
updated one trial at a time; :func:`gp_posterior` is the same posterior
computed from scratch.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] A. Cully, J. Clune, D. Tarapore and J.-B. Mouret, "Robots that can adapt like
   animals", Nature 521, 503-507, 2015, doi:10.1038/nature14422.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import cho_factor, solve_triangular
from scipy.spatial.distance import cdist

from ite.arrays import as_matrix, as_vector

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
    X = as_matrix("X", X)
    d = X.shape[1]
    prior_mean = as_vector("prior_mean", prior_mean, len(X))
    X_obs = as_matrix("X_obs", np.reshape(X_obs, (-1, d)) if np.size(X_obs) == 0 else X_obs, d)
    t = len(X_obs)
    y_obs = as_vector("y_obs", y_obs, t)
    prior_obs = as_vector("prior_obs", prior_obs, t)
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
