"""Ordinary maps taken out of a Pareto map, for the original fitness or eq 7 at any weights.

A Pareto map (:mod:`ite.qd.pareto`) keeps, per cell, every controller no
other beats on ``y_T``, ``max_t y_t`` and ``-v``. For the original fitness
(``y_T``) or eq 7 (``w_d s max_t y_t - w_v s^2 v``), its best member per
cell is that cell's elite: :func:`extract_map` computes each member's fitness
from its measures (:func:`ite.sim.fitness.eq7_of_measures`), drops those
that the null performance rule keeps out of a map, and keeps the best of
each cell (the oldest among equals, as MAP-Elites keeps the occupant). The
result is a map in the format of :mod:`ite.qd.maps`, adapted with exactly as
a dedicated map is. Its identity (:class:`ite.qd.identity.MapIdentity`)
names the Pareto map in ``source``, so it is never taken for the map
MAP-Elites builds for that fitness, nor the reverse.

A user's fitness function (``fitness.function``) reads the whole path, which
a Pareto map does not keep: such an extraction is refused before anything
runs (:func:`check_servable`).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from ite.files import write_atomic
from ite.qd.identity import VARIANTS, MapIdentity
from ite.qd.maps import (
    LOG_FILE,
    MAP_FILE,
    N_CELLS,
    MapError,
    map_bytes,
    map_frame,
    map_metadata,
    map_path,
    save_map,
)
from ite.qd.pareto_maps import frame_members, load_pareto, pareto_identity
from ite.settings import FitnessSettings
from ite.sim.fitness import eq7_of_measures


class ExtractionError(MapError):
    """An extraction a Pareto map cannot serve (a fitness function of the whole path, an unknown fitness)."""


def check_servable(variant: str, fitness: FitnessSettings | None = None) -> None:
    """Refuse, before any job runs, an extraction no Pareto map can serve.

    Raises
    ------
    ExtractionError
        A variant other than ``original`` or ``modified``, or a modified arm
        whose fitness is a user's function of the path.
    """
    if variant not in VARIANTS:
        raise ExtractionError(f"a Pareto map serves the fitness {' and '.join(VARIANTS)}, not {variant!r}")
    if variant == "modified" and fitness is not None and fitness.function is not None:
        raise ExtractionError(
            f"a Pareto map cannot serve fitness function {fitness.function!r}: it keeps y_T, max_t y_t "
            "and the lateral variance of each member, not the path a function reads; use dedicated "
            "maps (maps: {source: dedicated})"
        )


def extracted_identity(pareto: MapIdentity, variant: str, fitness: FitnessSettings | None) -> MapIdentity:
    """The identity of the ``variant`` map extracted from the Pareto map ``pareto``."""
    check_servable(variant, fitness)
    settings = pareto.settings()
    if variant == "modified":
        settings = replace(settings, fitness=fitness or FitnessSettings())
    return MapIdentity.of(settings, variant, pareto.seed, source=pareto.name())


def member_fitness(
    members: dict[str, np.ndarray], variant: str, fitness: FitnessSettings | None
) -> np.ndarray:
    """Each member's fitness: ``y_T`` in metres (original), or eq 7 in ``fitness``'s unit (modified)."""
    measures = members["measures"]
    if variant == "original":
        return measures[:, 0].copy()
    return eq7_of_measures(measures[:, 1], measures[:, 2], fitness or FitnessSettings())


def extract_map(
    pareto: pd.DataFrame | str | Path, variant: str, fitness: FitnessSettings | None = None
) -> pd.DataFrame:
    """The map of fitness ``variant`` a Pareto map holds, in memory.

    Parameters
    ----------
    pareto : DataFrame, str or Path
        A Pareto map as :func:`ite.qd.pareto.load_pareto` returns it, or its
        file, archive or directory.
    variant : str
        ``original`` (stored in metres, as every original map) or ``modified``.
    fitness : FitnessSettings, optional
        Eq 7's weights and length unit for ``modified`` (the paper's, in
        metres, by default); ignored for ``original``.

    Returns
    -------
    pandas.DataFrame
        A map as :func:`ite.qd.maps.load_map` returns it: one elite per
        served cell, metadata, summary and checksum in ``attrs``.

    Raises
    ------
    ExtractionError
        A fitness the Pareto map cannot serve.
    MapError
        A Pareto map that is damaged, or a map of one fitness given instead.
    """
    frame = pareto if isinstance(pareto, pd.DataFrame) else load_pareto(pareto)
    source = pareto_identity(frame)
    identity = extracted_identity(source, variant, fitness)
    members = frame_members(frame)
    values = member_fitness(members, variant, identity.fitness_settings())
    options = identity.map_elites
    eligible = np.isfinite(values)
    if options.null_performance == "zero":
        eligible &= values > 0.0
    rows = np.flatnonzero(eligible)
    # Best first within each cell, the oldest first among equals: the first row of each cell wins.
    order = rows[np.lexsort((members["birth"][rows], -values[rows], members["cell"][rows]))]
    _, first = np.unique(members["cell"][order], return_index=True)
    best = order[first]
    elites = map_frame(
        members["cell"][best],
        members["descriptor"][best],
        values[best],
        members["measures"][best],
        members["params"][best],
    )
    elites.attrs.update(map_metadata(identity))
    fitness_values = values[best]
    elites.attrs.update(
        {
            "elites": len(best),
            "coverage": len(best) / N_CELLS,
            "best_fitness": float(fitness_values.max()) if len(best) else float("nan"),
            "qd_score": float(np.sum(fitness_values - options.qd_offset)),
        }
    )
    elites.attrs["checksum"] = map_bytes(elites, dict(elites.attrs))[1]
    return elites


def write_extracted_map(
    pareto: str | Path, variant: str, out: str | Path, fitness: FitnessSettings | None = None
) -> pd.DataFrame:
    """Extract a map and write it as a map directory: ``out/log.csv`` (the Pareto map's build log,
    the search that found its elites), then ``out/map.csv``.

    Raises
    ------
    ExtractionError, MapError
        As :func:`extract_map`; nothing is written then.
    """
    source = map_path(pareto)
    elites = extract_map(source, variant, fitness)
    log = source.parent / LOG_FILE
    try:
        log_bytes = log.read_bytes()
    except OSError as error:
        reason = error.strerror or error
        raise MapError(f"the Pareto map's build log {log} cannot be read: {reason}") from None
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / LOG_FILE, log_bytes)
    elites.attrs["checksum"] = save_map(elites, out / MAP_FILE)
    return elites
