"""Open-loop periodic gait controller of the paper's eq 9.

Every driven joint follows a square wave of amplitude ``alpha``, phase ``phi``
and duty cycle ``tau`` (eq 9), period T = 2 s, sampled every 10 ms (200
samples a period) and smoothed by a circular Gaussian filter, as the original
IT&E controller does (its kernel shape, rescaled from 100 to 200 samples a
period: sigma 6.6 samples, half-width 20).

Parameter layouts
-----------------
``"36"`` (default, as the original IT&E code)
    For each leg 1..6, for its hip and knee: (amplitude, phase, duty), so a
    vector reshapes to ``(6, 2, 3)``. The ankle follows the knee's signal with
    the opposite sign, which keeps the tibia vertical.
``"54"`` (the literal reading of eq 9)
    Every joint is driven: the vector reshapes to ``(6, 3, 3)`` over (hip,
    knee, ankle).

Every parameter lies on the grid {0, 0.05, ..., 1}. Commanded angles are
``pi/8 * signal`` for the hip, ``pi/4 * signal`` for the knee and
``-pi/4 * signal`` for the ankle.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] A. Cully, J. Clune, D. Tarapore and J.-B. Mouret, "Robots that can adapt like
   animals", Nature 521, 503-507, 2015, doi:10.1038/nature14422.
"""

from __future__ import annotations

import functools
import warnings
from pathlib import Path
from typing import Literal

import numpy as np
from scipy.ndimage import gaussian_filter1d

from ite.settings import LAYOUTS

Layout = Literal["36", "54"]

N_LEGS = 6
JOINTS: tuple[str, ...] = ("hip", "knee", "ankle")
#: Joint names in the canonical order of the targets' last axis: leg-major.
JOINT_NAMES: tuple[str, ...] = tuple(f"leg{leg}_{joint}" for leg in range(1, N_LEGS + 1) for joint in JOINTS)
#: Angle (rad) that a signal of 1 commands, per joint of a leg.
JOINT_SCALE = np.array([np.pi / 8, np.pi / 4, -np.pi / 4])

SAMPLES_PER_PERIOD = 200
SMOOTHING_SIGMA = 6.6
SMOOTHING_RADIUS = 20

GRID_STEP = 0.05
GRID = np.round(np.arange(21) * GRID_STEP, 2)

# Multiples of 0.05 times 200 land within 1e-12 of an integer; the epsilon
# keeps floor() from dropping a sample when the product falls just below it.
_FLOOR_EPS = 1e-9


def n_params(layout: Layout = "36") -> int:
    """Number of parameters of a gait in the given layout (36 or 54)."""
    if layout not in LAYOUTS:
        raise ValueError(f"unknown controller layout {layout!r}; expected one of {LAYOUTS}")
    return int(layout)


def driven_joints(layout: Layout = "36") -> int:
    """Number of joints per leg that have their own parameters."""
    return n_params(layout) // (N_LEGS * 3)


def square_wave(
    amplitude: np.ndarray, phase: np.ndarray, duty: np.ndarray, samples: int = SAMPLES_PER_PERIOD
) -> np.ndarray:
    """One period of the unsmoothed square wave of eq 9.

    The wave is ``+amplitude`` on the first ``floor(samples * duty)`` samples
    and ``-amplitude`` on the rest, then advanced by ``floor(samples * phase)``
    samples: with phase ``phi`` the high part starts at ``t = -phi T``
    (mod T), as in eq 9 where the high window is
    ``T - phi < m(t, T) < T (tau + 1) - phi`` or ``m(t, T) < tau T - phi``.

    Parameters
    ----------
    amplitude, phase, duty : array_like
        Broadcastable arrays of values in [0, 1].
    samples : int
        Samples per period.

    Returns
    -------
    numpy.ndarray
        Shape ``broadcast_shape + (samples,)``.
    """
    amplitude, phase, duty = np.broadcast_arrays(
        np.asarray(amplitude, float), np.asarray(phase, float), np.asarray(duty, float)
    )
    high_samples = np.floor(samples * duty + _FLOOR_EPS).astype(int)
    shift = np.floor(samples * phase + _FLOOR_EPS).astype(int) % samples
    index = np.arange(samples)
    # Advancing by `shift` samples means sample i shows the unshifted wave's
    # sample (i + shift) mod samples.
    source = (index + shift[..., None]) % samples
    high = source < high_samples[..., None]
    return np.where(high, amplitude[..., None], -amplitude[..., None])


def smooth(wave: np.ndarray) -> np.ndarray:
    """Circular Gaussian smoothing of periodic signals along the last axis.

    A Gaussian kernel of sigma 6.6 samples truncated at 20 samples either side,
    normalised to sum 1, applied with wrap-around boundaries so that the
    result stays periodic and within the wave's bounds.
    """
    return gaussian_filter1d(wave, sigma=SMOOTHING_SIGMA, axis=-1, mode="wrap", radius=SMOOTHING_RADIUS)


@functools.cache
def _smoothed_unit_waves() -> np.ndarray:
    """Smoothed unit square waves with phase 0, one row per number of high samples (0..200).

    Smoothing commutes with a circular shift, so every smoothed wave is one of
    these rows, rotated and scaled by its amplitude: a lookup replaces one
    filter per joint and gait on the evaluation's hot path.
    """
    high = np.arange(SAMPLES_PER_PERIOD + 1)
    return smooth(square_wave(1.0, 0.0, high / SAMPLES_PER_PERIOD))


def joint_signals(params: np.ndarray, layout: Layout = "36") -> np.ndarray:
    """Smoothed signals in [-1, 1] of every joint over one period.

    Equal to ``smooth(square_wave(amplitude, phase, duty))`` for each driven
    joint.

    Parameters
    ----------
    params : numpy.ndarray
        Shape ``(n, 36)`` or ``(n, 54)``, values in [0, 1].
    layout : {"36", "54"}

    Returns
    -------
    numpy.ndarray
        Shape ``(n, 6, 3, 200)``: leg, joint (hip, knee, ankle), sample. In the
        36 layout the ankle carries the knee's signal; its sign flip lives in
        :data:`JOINT_SCALE`.
    """
    params = np.asarray(params, dtype=float)
    per_leg = driven_joints(layout)
    if params.ndim != 2 or params.shape[1] != n_params(layout):
        raise ValueError(
            f"expected gaits of shape (n, {n_params(layout)}) for layout {layout}, got {params.shape}"
        )
    grouped = params.reshape(len(params), N_LEGS, per_leg, 3)
    samples = SAMPLES_PER_PERIOD
    high = np.floor(samples * grouped[..., 2] + _FLOOR_EPS).astype(np.intp)
    shift = np.floor(samples * grouped[..., 1] + _FLOOR_EPS).astype(np.intp) % samples
    source = (np.arange(samples) + shift[..., None]) % samples
    signals = grouped[..., 0, None] * _smoothed_unit_waves()[high[..., None], source]
    if per_leg == 2:
        signals = np.concatenate([signals, signals[:, :, 1:2]], axis=2)
    return signals


def joint_targets(params: np.ndarray, layout: Layout = "36") -> np.ndarray:
    """Commanded joint angles (rad) over one period.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, 200, 18)``, the last axis ordered as :data:`JOINT_NAMES`.
    """
    angles = joint_signals(params, layout) * JOINT_SCALE[None, None, :, None]
    n = angles.shape[0]
    return np.ascontiguousarray(angles.reshape(n, N_LEGS * 3, SAMPLES_PER_PERIOD).transpose(0, 2, 1))


def tripod(layout: Layout = "36") -> np.ndarray:
    """The tripod reference gait.

    Legs 1, 3, 5 and legs 2, 4, 6 alternate, half a period apart. Each hip
    swings forward (duty 0.5, full amplitude) while its knee is lifted; the
    knee's high half is centred on the hip's forward swing (phase 0.25 after
    the hip), so that each foot moves back only while it is on the ground.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_params(layout),)``.
    """
    per_leg = driven_joints(layout)
    gait = np.empty((N_LEGS, per_leg, 3))
    for leg in range(N_LEGS):
        hip_phase = 0.0 if leg % 2 == 0 else 0.5
        knee_phase = (hip_phase + 0.25) % 1.0
        gait[leg, 0] = (1.0, hip_phase, 0.5)
        gait[leg, 1:] = (1.0, knee_phase, 0.5)
    return gait.reshape(-1)


def random_gaits(rng: np.random.Generator, n: int, layout: Layout = "36") -> np.ndarray:
    """``n`` gaits with every parameter drawn uniformly from the grid."""
    return GRID[rng.integers(0, len(GRID), size=(n, n_params(layout)))]


def check_params(params: np.ndarray, layout: Layout = "36") -> np.ndarray:
    """Validate gait parameters and return them as a float ``(n, P)`` array.

    Raises
    ------
    ValueError
        Naming the problem: wrong shape or parameter count, NaN or infinite
        values, values outside [0, 1].
    """
    array = np.asarray(params, dtype=float)
    if array.ndim == 1:
        array = array[None, :]
    expected = n_params(layout)
    if array.ndim != 2 or array.shape[1] != expected:
        got = array.shape[-1] if array.ndim >= 1 else 0
        raise ValueError(
            f"a gait has {expected} parameters in layout {layout}, got {got} (array of shape {array.shape})"
        )
    if not np.all(np.isfinite(array)):
        row = int(np.argwhere(~np.isfinite(array))[0, 0])
        raise ValueError(f"gait {row} has NaN or infinite parameters")
    outside = (array < 0) | (array > 1)
    if outside.any():
        row, col = (int(v) for v in np.argwhere(outside)[0])
        raise ValueError(f"gait {row} parameter {col + 1} is {array[row, col]!r}, outside [0, 1]")
    return array


def read_gaits(path: str | Path) -> np.ndarray:
    """Gaits from a CSV (comma-separated, one gait per row) or .npy file, as a 2-D float array.

    Raises
    ------
    ValueError
        A file that is missing, unreadable, not one array of real numbers, or empty.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"params file {path} does not exist or is not a file")
    try:
        if path.suffix == ".npy":
            array = np.load(path, allow_pickle=False)
        else:
            with warnings.catch_warnings():
                # An empty file is reported below as one line, not as numpy's warning.
                warnings.simplefilter("ignore", UserWarning)
                array = np.loadtxt(path, delimiter=",", ndmin=2, comments="#")
    except (ValueError, OSError, EOFError, UnicodeDecodeError) as error:
        raise ValueError(f"cannot read params file {path}: {error}") from None
    if not isinstance(array, np.ndarray):  # an .npz archive under an .npy name
        raise ValueError(f"params file {path} is not a single .npy array")
    if not (np.issubdtype(array.dtype, np.integer) or np.issubdtype(array.dtype, np.floating)):
        raise ValueError(f"params file {path} holds {array.dtype} values, not real numbers")
    if array.ndim == 1:
        array = array[None, :]
    if array.ndim != 2 or array.size == 0:
        raise ValueError(f"params file {path} must hold one gait per row, got shape {array.shape}")
    return array.astype(float)
