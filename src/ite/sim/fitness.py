"""The two fitness (performance) functions compared by the paper.

Both take paths of shape ``(..., T, 2)``: the body's (x, y) every 10 ms,
relative to the start, in the nominal start frame (y forward, x lateral), and
return one value per path (shape ``(...)``).

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
"""

from __future__ import annotations

import numpy as np

from ite.sim.behaviour import forward_distance, lateral_variance, max_forward

#: Fitness names, as used on the CLI and in config (the study's "variants").
NAMES: tuple[str, ...] = ("original", "modified")


def original(xy: np.ndarray) -> np.ndarray:
    """Original IT&E performance: forward displacement at the end, ``y_T``."""
    return forward_distance(xy)


def modified(xy: np.ndarray, w_distance: float = 0.6, w_variance: float = 0.4) -> np.ndarray:
    """The paper's modified performance (eq 7-8).

    ``w_distance * max_t y_t - w_variance * (1/T) sum_t x_t^2``

    The second term is :func:`ite.sim.behaviour.lateral_variance`: the mean
    squared distance to the straight start-goal line x = 0, not the variance
    of x around its mean.
    """
    return w_distance * max_forward(xy) - w_variance * lateral_variance(xy)


def evaluate(name: str, xy: np.ndarray, w_distance: float = 0.6, w_variance: float = 0.4) -> np.ndarray:
    """The fitness called ``name`` (one of :data:`NAMES`) of paths ``xy``."""
    if name == "original":
        return original(xy)
    if name == "modified":
        return modified(xy, w_distance, w_variance)
    raise ValueError(f"unknown fitness {name!r}; expected one of {', '.join(NAMES)}")
