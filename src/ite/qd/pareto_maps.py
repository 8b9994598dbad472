"""A Pareto map as data: its table, the invariants a file must keep, the file itself.

The format and the archive it stores are described in :mod:`ite.qd.pareto`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ite.files import write_atomic
from ite.qd.identity import PARETO, IdentityError, MapIdentity
from ite.qd.maps import (
    MEASURE_COLUMNS,
    PARETO_MAGIC,
    MapError,
    _read_bytes,
    checked_against,
    checked_body,
    map_bytes,
    map_metadata,
    map_path,
)
from ite.qd.pareto import FRONT_CAP, PARETO_COLUMNS, check_members, member_index
from ite.settings import Settings, SimulationSettings
from ite.sim.controller import N_LEGS, n_params

PARETO_FORMAT = 1


def frame_members(frame: pd.DataFrame) -> dict[str, np.ndarray]:
    """The member arrays of a Pareto map table (the inverse of :func:`pareto_frame`)."""
    k = sum(1 for c in frame.columns if c.startswith("p") and c[1:].isdigit())
    return {
        "cell": frame["cell"].to_numpy(np.int64),
        "birth": frame["birth"].to_numpy(np.int64),
        "descriptor": frame[[f"d{i + 1}" for i in range(N_LEGS)]].to_numpy(float),
        "measures": frame[list(MEASURE_COLUMNS)].to_numpy(float),
        "params": frame[[f"p{j + 1}" for j in range(k)]].to_numpy(float),
    }


# --- the file ---------------------------------------------------------------------------------


def file_metadata(identity: MapIdentity) -> dict[str, Any]:
    """What the file of the map ``identity`` records: a map's metadata, or a Pareto map's."""
    return pareto_metadata(identity) if identity.is_pareto else map_metadata(identity)


def pareto_metadata(identity: MapIdentity) -> dict[str, Any]:
    """A Pareto map's metadata: a map's (:func:`ite.qd.maps.map_metadata`) plus its front cap."""
    if not identity.is_pareto:
        raise MapError(f"{identity.name()} is a {identity.variant} map, not a Pareto map")
    return {**map_metadata(identity), "front_cap": FRONT_CAP, "objectives": list(MEASURE_COLUMNS)}


def save_pareto(frame: pd.DataFrame, path: str | Path) -> str:
    """Write a Pareto map table with its metadata (``frame.attrs``) atomically; returns the checksum."""
    metadata = {k: v for k, v in frame.attrs.items() if k != "checksum"}
    if metadata.get("fitness") != PARETO:
        raise MapError("a Pareto map's metadata must name the fitness 'pareto'")
    data, digest = map_bytes(frame, metadata, PARETO_FORMAT, PARETO_MAGIC)
    write_atomic(Path(path), data)
    return digest


def pareto_from_bytes(
    raw: bytes,
    source: str | Path,
    settings: Settings | SimulationSettings | None = None,
    identity: MapIdentity | None = None,
) -> pd.DataFrame:
    """The Pareto map whose file content is ``raw``, checked as :func:`load_pareto` checks a file."""
    header, _, rest = raw.partition(b"\n")
    if not header.startswith(PARETO_MAGIC.encode()):
        kind = "a map of one fitness" if header.startswith(b"# ite-map format ") else "no ite file"
        raise MapError(
            f"{source} is not a Pareto map but {kind} (its first line should read "
            f"'{PARETO_MAGIC}{PARETO_FORMAT}'): a Pareto map comes from `ite build-map --fitness pareto`"
        )
    version = header[len(PARETO_MAGIC) :].decode(errors="replace")
    if version != str(PARETO_FORMAT):
        raise MapError(
            f"Pareto map {source} has format {version!r}; this version reads format {PARETO_FORMAT}"
        )
    metadata, frame, digest = checked_body(rest, str(source), "Pareto map")
    if not isinstance(metadata, dict) or metadata.get("fitness") != PARETO:
        raise MapError(f"Pareto map {source} is damaged: its metadata does not name the fitness 'pareto'")
    if metadata.get("front_cap") != FRONT_CAP:
        raise MapError(
            f"Pareto map {source} keeps {metadata.get('front_cap')!r} members per cell; this version "
            f"keeps {FRONT_CAP}: rebuild it"
        )
    try:
        k = n_params(metadata["simulation"]["layout"])
    except (KeyError, TypeError, ValueError) as error:
        raise MapError(f"Pareto map {source} is damaged: {error}") from None
    expected = [*PARETO_COLUMNS, *(f"p{j + 1}" for j in range(k))]
    if list(frame.columns) != expected:
        raise MapError(f"Pareto map {source} is damaged: its columns are not {', '.join(expected[:4])}, ...")
    if len(frame) and not all(np.issubdtype(t, np.number) for t in frame.dtypes):
        raise MapError(f"Pareto map {source} is damaged: non-numeric values")
    if frame.empty:
        frame = frame.astype(
            {c: (np.int64 if c in ("cell", "member", "birth") else float) for c in frame.columns}
        )
    members = frame_members(frame)
    check_members(members, str(source))
    if not np.array_equal(frame["member"].to_numpy(), member_index(members["cell"])):
        raise MapError(f"Pareto map {source} is damaged: member numbers do not count 0, 1, ... in each cell")
    return checked_against(frame, metadata, digest, source, settings, identity)


def load_pareto(
    path: str | Path,
    settings: Settings | SimulationSettings | None = None,
    identity: MapIdentity | None = None,
) -> pd.DataFrame:
    """Read a Pareto map file (or its directory, or its ``.map.csv.gz`` archive).

    Returns the table (:data:`PARETO_COLUMNS`, then ``p1``..``pK``) with the
    metadata and checksum in ``attrs``.

    Raises
    ------
    MapError
        A missing or damaged file, one that is a map of one fitness (the
        message names both kinds), one built with other simulation settings
        or for another robot model, or not the Pareto map ``identity``.
    """
    path = map_path(path)
    return pareto_from_bytes(_read_bytes(path), path, settings, identity)


def pareto_identity(frame: pd.DataFrame) -> MapIdentity:
    """The identity a Pareto map's metadata records."""
    try:
        identity = MapIdentity.from_metadata(frame.attrs)
    except IdentityError as error:
        raise MapError(f"Pareto map: {error}") from None
    if not identity.is_pareto:
        raise MapError(f"{identity.name()} is a {identity.variant} map, not a Pareto map")
    return identity
