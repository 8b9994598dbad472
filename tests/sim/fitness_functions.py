"""Fitness functions of a user's, good and bad, for tests/sim/test_user_fitness.py (loaded by file path)."""

import itertools

import numpy as np

_calls = itertools.count()


def eq7(xy, w_distance=0.6, w_variance=0.4):
    """Eq 7 in metres, written out as a user would."""
    return w_distance * np.max(xy[..., :, 1], axis=-1) - w_variance * np.mean(xy[..., :, 0] ** 2, axis=-1)


def one_value(xy):
    return np.zeros(1)


def nan(xy):
    values = xy[..., -1, 1].copy()
    values[..., 0] = np.nan
    return values


def infinite(xy):
    return np.full(xy.shape[:-2], np.inf)


def drifting(xy):
    """A different answer on each call: not deterministic."""
    return xy[..., -1, 1] + next(_calls)


def raises(xy, weight):
    raise RuntimeError(f"weight {weight} is too heavy")


not_a_function = 3
