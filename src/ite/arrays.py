"""Checks of array arguments: shape and finiteness, the argument named in the error."""

from __future__ import annotations

import numpy as np


def as_matrix(name: str, array: np.ndarray, columns: int | None = None) -> np.ndarray:
    """``array`` as a finite 2-D float array, with ``columns`` columns when given."""
    array = np.asarray(array, dtype=float)
    if array.ndim != 2 or (columns is not None and array.shape[1] != columns):
        wanted = f"(n, {columns})" if columns is not None else "(n, d)"
        raise ValueError(f"{name} must have shape {wanted}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} holds NaN or infinite values")
    return array


def as_vector(name: str, array: np.ndarray, length: int) -> np.ndarray:
    """``array`` as a finite 1-D float array of ``length`` values."""
    array = np.asarray(array, dtype=float)
    if array.shape != (length,):
        raise ValueError(f"{name} must have shape ({length},), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} holds NaN or infinite values")
    return array
