"""An example fitness of one's own (docs/extending.md): distance forward, less a penalty on the end heading.

The modified arm of a scenario whose config says
``fitness: {function: "docs/examples/heading.py:heading_penalty", ...}``
scores every gait with :func:`heading_penalty` in place of eq 7.
"""

from __future__ import annotations

import numpy as np


def heading_penalty(xy: np.ndarray, weight: float = 0.5, tail: int = 50) -> np.ndarray:
    """``y_T - weight * |theta|``: forward distance at the end less the heading error of the last stretch.

    ``theta`` is the angle between +y (straight ahead) and the direction of
    the body's displacement over the last ``tail`` samples (0.5 s at the
    default), in radians, positive towards +x. A robot that ends its walk
    veering off course loses ``weight`` fitness per radian of that veer.

    Parameters
    ----------
    xy : numpy.ndarray
        ``(..., T, 2)`` paths in metres (x lateral, y forward, every 10 ms,
        relative to the start), as :mod:`ite.sim.fitness` states; T > tail.
    weight : float
        Metres of fitness lost per radian of heading error.
    tail : int
        Samples over which the final direction is measured.

    Returns
    -------
    numpy.ndarray
        ``(...)`` one finite value per path. A path that does not move in
        its last stretch has no direction; ``arctan2(0, 0) = 0`` counts it
        as straight.
    """
    xy = np.asarray(xy, dtype=float)
    step = xy[..., -1, :] - xy[..., -1 - tail, :]
    # arctan2(x, y), not (y, x): the angle is measured from the forward axis +y.
    theta = np.arctan2(step[..., 0], step[..., 1])
    return xy[..., -1, 1] - weight * np.abs(theta)
