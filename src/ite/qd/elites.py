"""A behaviour-performance map as arrays, the form adaptation uses: :class:`ElitesMap`.

:func:`load_elites` reads one from a map file (:func:`ite.qd.maps.load_map`)
in the length unit a study asks for: an original map, stored in metres,
is scaled to that unit; a modified map must have been built in it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ite.arrays import as_matrix, as_vector
from ite.qd.identity import function_keys
from ite.qd.maps import MapError, load_map
from ite.settings import FitnessSettings, Settings
from ite.sim.controller import N_LEGS, n_params
from ite.sim.fitness import NAMES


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
    seed : int or None
        The MAP-Elites seed the map was built with, when known.
    checksum : str or None
        The map file's SHA-256 (see :func:`load_map`), when read from one.
    """

    cells: np.ndarray
    descriptors: np.ndarray
    performance: np.ndarray
    params: np.ndarray
    fitness: str = "original"
    fitness_settings: FitnessSettings = field(default_factory=FitnessSettings)
    seed: int | None = None
    checksum: str | None = None

    def __post_init__(self) -> None:
        descriptors = as_matrix("map descriptors", self.descriptors, N_LEGS)
        n = len(descriptors)
        if n == 0:
            raise ValueError("the map holds no elites")
        performance = as_vector("map performance", self.performance, n)
        params = as_matrix("map parameters", self.params)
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

    def in_unit(self, length_unit: str | float) -> ElitesMap:
        """The map with performance in ``length_unit``: only for the original fitness, which scales with it.

        The modified fitness (eq 7) does not scale: its x^2 term grows with
        the unit squared, so its map differs in each unit and is built in
        its own.
        """
        target = replace(self.fitness_settings, length_unit=length_unit)
        if target.length_unit == self.fitness_settings.length_unit:
            return self
        if self.fitness != "original":
            raise MapError(
                f"a {self.fitness} map built in {self.fitness_settings.length_unit!r} cannot be read in "
                f"{length_unit!r}: only the original fitness scales with the length unit"
            )
        factor = target.unit_scale / self.fitness_settings.unit_scale
        return replace(self, performance=self.performance * factor, fitness_settings=target)

    @classmethod
    def from_frame(cls, frame: pd.DataFrame, n_params: int | None = None) -> ElitesMap:
        """The map of :func:`load_map`'s DataFrame.

        Reads columns ``cell``, ``d1``..``d6``, ``fitness``, ``p1``..``pK``
        and, from ``frame.attrs``, the fitness name, weights and length unit,
        the seed and the checksum.

        Raises
        ------
        ValueError
            Naming a missing column or metadata item, or a parameter count
            other than ``n_params``.
        """
        descriptor_columns = [f"d{i}" for i in range(1, N_LEGS + 1)]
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
        seed = frame.attrs.get("seed")
        return cls(
            cells=frame["cell"].to_numpy(),
            descriptors=frame[descriptor_columns].to_numpy(dtype=float),
            performance=frame["fitness"].to_numpy(dtype=float),
            params=frame[param_columns].to_numpy(dtype=float),
            fitness=name,
            fitness_settings=fitness_settings,
            seed=int(seed) if isinstance(seed, int) else None,
            checksum=frame.attrs.get("checksum"),
        )


def map_fitness(attrs: Mapping[str, Any]) -> tuple[str, FitnessSettings]:
    """The fitness name, weights and length unit a map's metadata records.

    The keys are those :func:`map_metadata` writes: ``fitness`` (the name),
    ``fitness_weights`` (``w_distance``, ``w_variance``), ``length_unit``
    and, for a map of a user's fitness function, ``fitness_function``.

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
            length_unit=attrs["length_unit"],
            **function_keys(attrs.get("fitness_function")),
        )
    except (TypeError, ValueError) as error:
        raise ValueError(f"the map's fitness settings are unusable: {error}") from None
    return name, settings


def load_elites(
    map_path: str | Path, settings: Settings, fitness: FitnessSettings | None = None
) -> ElitesMap:
    """The map in ``map_path`` as an :class:`ElitesMap`.

    Parameters
    ----------
    map_path : str or Path
        A map file, its ``.map.csv.gz`` archive, or a map directory.
    settings : Settings
        The simulation settings the map must have been built with.
    fitness : FitnessSettings, optional
        The fitness settings of the study that adapts with the map. An
        original map (stored in metres) is then read in their length unit:
        its performance is scaled by the unit's factor, which is exactly
        what the original fitness in that unit gives. A modified map must
        have been built with these weights and this unit. Without it, the
        map is read as it was built.

    Raises
    ------
    ValueError, OSError, KeyError
        A missing, damaged or foreign map (built with other simulation
        settings, or a modified map of other fitness settings), or one
        without fitness metadata.
    """
    frame = load_map(map_path, settings)
    elites = ElitesMap.from_frame(frame, n_params(settings.simulation.layout))
    if fitness is None:
        return elites
    if elites.fitness == "original":
        return elites.in_unit(fitness.length_unit)
    if elites.fitness_settings != fitness:
        raise MapError(
            f"map {map_path} was built with the fitness settings {elites.fitness_settings.as_dict()}, "
            f"not the study's {fitness.as_dict()}: a modified map serves only its own weights and unit "
            "(or function)"
        )
    return elites
