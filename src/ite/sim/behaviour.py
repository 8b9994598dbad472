"""Behaviour descriptor (eq 10) and the path measures the fitnesses use.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] A. Cully, J. Clune, D. Tarapore and J.-B. Mouret, "Robots that can adapt like
   animals", Nature 521, 503-507, 2015, doi:10.1038/nature14422.
"""

from __future__ import annotations

import numpy as np


def descriptor(contacts: np.ndarray) -> np.ndarray:
    """Duty factor of each foot (eq 10).

    ``d_i = (1 / N) sum_t C_i(t)``: the fraction of the N samples (every
    10 ms) in which foot i touches the ground.

    Parameters
    ----------
    contacts : numpy.ndarray
        Shape ``(..., T, 6)``, truthy where the foot touches the ground. A
        removed leg's column is all false, so it reads 0.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 6)``, values in [0, 1].
    """
    return np.mean(np.asarray(contacts, dtype=bool), axis=-2)


def forward_distance(xy: np.ndarray) -> np.ndarray:
    """Forward displacement at the end of the path, ``y_T`` (shape ``(...)``)."""
    return np.asarray(xy)[..., -1, 1]


def max_forward(xy: np.ndarray) -> np.ndarray:
    """Largest forward displacement reached, ``max_t y_t`` (the paper's "performance")."""
    return np.max(np.asarray(xy)[..., :, 1], axis=-1)


def lateral_variance(xy: np.ndarray) -> np.ndarray:
    """Eq 8: ``(1/T) sum_t x_t^2``, the mean squared lateral offset from x = 0.

    The straight start-goal line is x = 0, so this is the mean squared
    deviation from it, not the variance of x around its own mean.
    """
    x = np.asarray(xy)[..., :, 0]
    return np.mean(x * x, axis=-1)
