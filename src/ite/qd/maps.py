"""Behaviour-performance maps as data: cells, the map directory's files, compatibility.

Cells
-----
The map is a grid over the 6-D duty-factor descriptor (eq 10) with 5 bins
per leg, centred at 0, 0.25, 0.5, 0.75 and 1: 5^6 = 15,625 cells. A
descriptor ``d`` falls in the cell

.. math::

    b_i = \\lfloor 4 d_i + 1/2 \\rfloor, \\qquad
    \\text{cell} = \\sum_{i=1}^{6} b_i \\, 5^{6-i}

(``numpy.ravel_multi_index(b, (5,) * 6)``, leg 1 most significant), i.e. the
nearest bin centre, ties rounded up. pyribs' GridArchive with the ranges
:data:`MEASURE_RANGES` places every descriptor in the same cell.

Map file (``DIR/map.csv``)
--------------------------
UTF-8 text, ``\\n`` line ends::

    # ite-map format 2
    # sha256 <hex digest of every byte after this line>
    # {"evaluations": ..., "fitness": ..., ...}     (JSON metadata, one line)
    cell,d1,...,d6,fitness,forward_distance,max_forward,lateral_variance,p1,...,pK
    ...                                            (one row per elite, by cell)

Besides its descriptor and fitness, each elite records the measures of its
own path on the intact robot, in metres whatever the fitness's unit:
``forward_distance`` (y at the end), ``max_forward`` (max_t y_t) and
``lateral_variance`` (mean_t x_t^2, eq 8). Format 1 lacked them; such a map
is refused with a pointer to ``ite upgrade-map``
(:func:`ite.qd.map_build.upgrade_map`), which re-evaluates its elites.

``pandas.read_csv(path, comment="#")`` reads the table on its own;
:func:`load_map` also checks the checksum and the settings and puts the
metadata in ``DataFrame.attrs``. Floats are written in their shortest
round-trip form, so a read gives back the exact values.

Build log (``DIR/log.csv``)
---------------------------
One row per batch of the build, columns :data:`LOG_COLUMNS`.

For adaptation, :class:`ite.qd.elites.ElitesMap` holds a map as plain arrays with the
fitness it was built with (:func:`ite.qd.elites.load_elites` reads one from a directory).

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] A. Cully, J. Clune, D. Tarapore and J.-B. Mouret, "Robots that can adapt like
   animals", Nature 521, 503-507, 2015, doi:10.1038/nature14422.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import json
from collections.abc import Iterable, Mapping
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ite import __version__
from ite.files import write_atomic
from ite.qd.identity import IdentityError, MapIdentity
from ite.settings import Settings, SimulationSettings
from ite.sim.controller import N_LEGS, n_params
from ite.sim.robot import model_fingerprint

N_BINS = 5
#: Bin centres of each leg's duty factor.
CENTRES = np.linspace(0.0, 1.0, N_BINS)
N_CELLS = N_BINS**N_LEGS
#: GridArchive bounds: bins of width 0.25 centred on :data:`CENTRES`.
MEASURE_RANGES: tuple[tuple[float, float], ...] = ((-0.125, 1.125),) * N_LEGS

MAP_FILE = "map.csv"
LOG_FILE = "log.csv"
FORMAT_VERSION = 2
_MAGIC = "# ite-map format "
#: The first line of a Pareto map's file starts so (:mod:`ite.qd.pareto`), then its format.
PARETO_MAGIC = "# ite-pareto-map format "
#: Path measures each elite records, in metres, in this order (``map.csv`` columns).
MEASURE_COLUMNS: tuple[str, ...] = ("forward_distance", "max_forward", "lateral_variance")

#: Columns of the per-batch log, in order.
LOG_COLUMNS: tuple[str, ...] = (
    "batch",
    "evaluations",
    "elites",
    "coverage",
    "qd_score",
    "best_fitness",
    "evaluations_per_s",
    "evaluate_s",
    "batch_s",
)
_LOG_INTEGERS = frozenset({"batch", "evaluations", "elites"})

# Lifts exact ties (4 d + 1/2 an integer, possible when the sample count is a
# multiple of 8) above float error, so they round up as GridArchive does.
_TIE_EPS = 1e-9


class MapError(ValueError):
    """A map, checkpoint or output directory that cannot be used, with the reason."""


# --- cells ----------------------------------------------------------------------------


def cell_index(descriptor: np.ndarray) -> np.ndarray:
    """Cell of each descriptor.

    ``b_i = floor(4 d_i + 1/2)`` (the nearest of 0, 0.25, ..., 1, ties up) and
    ``cell = ravel_multi_index(b, (5,) * 6)``, leg 1 most significant.

    Parameters
    ----------
    descriptor : array_like
        Shape ``(..., 6)``, values in [0, 1].

    Returns
    -------
    numpy.ndarray
        Shape ``(...)``, integers in [0, 15625).
    """
    d = np.asarray(descriptor, dtype=float)
    if d.ndim < 1 or d.shape[-1] != N_LEGS:
        raise ValueError(f"a descriptor has {N_LEGS} values, got an array of shape {d.shape}")
    if not np.all(np.isfinite(d)) or np.any((d < 0) | (d > 1)):
        raise ValueError("descriptor values must be finite and within [0, 1]")
    bins = np.clip(np.floor(d * (N_BINS - 1) + 0.5 + _TIE_EPS).astype(np.intp), 0, N_BINS - 1)
    return np.ravel_multi_index(tuple(np.moveaxis(bins, -1, 0)), (N_BINS,) * N_LEGS)


def cell_bins(cells: np.ndarray) -> np.ndarray:
    """Per-leg bins (0..4) of each cell, shape ``cells.shape + (6,)``; inverse of :func:`cell_index`."""
    cells = np.asarray(cells)
    return np.stack(np.unravel_index(cells, (N_BINS,) * N_LEGS), axis=-1)


# --- the table and its metadata ------------------------------------------------------------


def map_frame(
    cell: np.ndarray, descriptor: np.ndarray, fitness: np.ndarray, measures: np.ndarray, params: np.ndarray
) -> pd.DataFrame:
    """A map table from its columns (rows in the given order).

    ``measures`` is ``(n, 3)``: the :data:`MEASURE_COLUMNS` of each elite.
    """
    columns: dict[str, np.ndarray] = {"cell": np.asarray(cell, np.int64)}
    descriptor = np.asarray(descriptor, float)
    measures = np.asarray(measures, float)
    params = np.asarray(params, float)
    n = len(columns["cell"])
    if (
        descriptor.shape != (n, N_LEGS)
        or measures.shape != (n, len(MEASURE_COLUMNS))
        or params.ndim != 2
        or len(params) != n
    ):
        raise ValueError(
            f"expected {n} cells, descriptors (n, {N_LEGS}), measures (n, {len(MEASURE_COLUMNS)}) and "
            f"params (n, P); got {descriptor.shape}, {measures.shape} and {params.shape}"
        )
    for i in range(N_LEGS):
        columns[f"d{i + 1}"] = descriptor[:, i]
    columns["fitness"] = np.asarray(fitness, float)
    for k, name in enumerate(MEASURE_COLUMNS):
        columns[name] = measures[:, k]
    for j in range(params.shape[1]):
        columns[f"p{j + 1}"] = params[:, j]
    return pd.DataFrame(columns)


def map_metadata(identity: MapIdentity) -> dict[str, Any]:
    """What the map ``identity`` records of how it was built (its summary is added when it is written).

    The identity's items, with what this version adds: the robot model's
    fingerprint, the grid, the package version. Nothing that changes no map
    is here (threads, checkpoint interval, paths, times), so that equal
    arguments give equal files. An original map records the default eq 7
    weights in metres, which it does not depend on. A map of a user's
    fitness function records it as ``fitness_function`` (name, params,
    version); eq 7's maps have no such item, so their files are unchanged.
    """
    options = identity.map_elites
    fitness = identity.fitness_settings()
    function = {} if fitness.function is None else {"fitness_function": fitness.function_identity}
    source = {} if identity.source is None else {"source": identity.source}
    return {
        **function,
        **source,
        "fitness": identity.variant,
        "fitness_weights": {"w_distance": fitness.w_distance, "w_variance": fitness.w_variance},
        "length_unit": fitness.length_unit,
        "evaluations": int(options.evaluations),
        "seed": identity.seed,
        "simulation": asdict(identity.simulation),
        "model_fingerprint": model_fingerprint(),
        "map_elites": {
            "batch_size": options.batch_size,
            "random_init": options.random_init,
            "null_performance": options.null_performance,
            "qd_offset": options.qd_offset,
        },
        "descriptor": {"bins_per_leg": N_BINS, "centres": CENTRES.tolist(), "cells": N_CELLS},
        "package_version": __version__,
    }


# --- the map file -------------------------------------------------------------------------


def map_bytes(
    frame: pd.DataFrame, metadata: dict[str, Any], version: int = FORMAT_VERSION, magic: str = _MAGIC
) -> tuple[bytes, str]:
    """The bytes of a map file holding ``frame`` and ``metadata``, and their checksum.

    ``magic`` starts the first line: a Pareto map's file (:mod:`ite.qd.pareto`)
    has its own, so that neither kind is ever read as the other.
    """
    body = (
        "# " + json.dumps(metadata, sort_keys=True) + "\n" + frame.to_csv(index=False, lineterminator="\n")
    ).encode()
    digest = hashlib.sha256(body).hexdigest()
    return f"{magic}{version}\n# sha256 {digest}\n".encode() + body, digest


def checked_body(raw: bytes, source: str, what: str = "map file") -> tuple[dict[str, Any], pd.DataFrame, str]:
    """Metadata, table and checksum of a file's content after its first line, the checksum checked.

    Raises
    ------
    MapError
        A checksum that does not match, or metadata or a table that cannot be read.
    """
    checksum_line, _, body = raw.partition(b"\n")
    stated = checksum_line.decode(errors="replace").removeprefix("# sha256 ")
    digest = hashlib.sha256(body).hexdigest()
    if stated != digest:
        raise MapError(f"{what} {source} is damaged: its checksum does not match its content")
    try:
        meta_line, _, table = body.decode().partition("\n")
        metadata = json.loads(meta_line.removeprefix("# "))
        frame = pd.read_csv(io.StringIO(table))
    except (UnicodeDecodeError, json.JSONDecodeError, pd.errors.ParserError, ValueError) as error:
        raise MapError(f"{what} {source} is damaged: {error}") from None
    return metadata, frame, digest


def save_map(frame: pd.DataFrame, path: str | Path) -> str:
    """Write a map table with its metadata (``frame.attrs``) atomically; returns the checksum.

    The attrs need the keys of :func:`map_metadata`; a ``checksum`` key is
    ignored and written anew.
    """
    metadata = {k: v for k, v in frame.attrs.items() if k != "checksum"}
    missing = sorted({"fitness", "evaluations", "seed", "simulation", "model_fingerprint"} - set(metadata))
    if missing:
        raise MapError(f"map metadata lacks {', '.join(missing)}")
    data, digest = map_bytes(frame, metadata)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, data)
    return digest


def map_path(path: str | Path) -> Path:
    """The map file of ``path``: ``path/map.csv`` for a directory, ``path`` itself otherwise."""
    path = Path(path)
    return path / MAP_FILE if path.is_dir() else path


def is_map_file(path: str | Path) -> bool:
    """Whether ``path`` starts like a map file (its content is not checked)."""
    try:
        with open(path, "rb") as handle:
            return handle.read(len(_MAGIC)) == _MAGIC.encode()
    except OSError:
        return False


def _first_line(path: str | Path) -> bytes:
    """The start of the first line of the map file of ``path`` (empty when it cannot be read)."""
    try:
        with open(map_path(path), "rb") as handle:
            return handle.readline(64)
    except OSError:
        return b""


def map_kind(path: str | Path) -> str | None:
    """``"map"``, ``"pareto"`` (a Pareto map's file), or None for a file that is neither or is missing."""
    header = _first_line(path)
    if header.startswith(_MAGIC.encode()):
        return "map"
    if header.startswith(PARETO_MAGIC.encode()):
        return "pareto"
    return None


def map_format(path: str | Path) -> int | None:
    """The format version a map file's first line states; None for a file that is no map."""
    header = _first_line(path)
    if not header.startswith(_MAGIC.encode()):
        return None
    try:
        return int(header[len(_MAGIC) :])
    except ValueError:
        return None


def upgrade_advice(path: str | Path) -> str:
    """The sentence that tells how to bring an old-format map at ``path`` to this version's format."""
    directory = map_path(path).parent
    return (
        f"run `ite upgrade-map {directory}` to re-evaluate its elites and rewrite it in format "
        f"{FORMAT_VERSION} (seconds; no rebuild needed)"
    )


def load_map(
    path: str | Path,
    settings: Settings | SimulationSettings | None = None,
    identity: MapIdentity | None = None,
) -> pd.DataFrame:
    """Read a map file written by :func:`ite.qd.map_build.build_map` or :func:`save_map`.

    Parameters
    ----------
    path : str or Path
        The map file, its gzip archive (``.map.csv.gz``, as ``maps/`` ships
        it), or the directory holding ``map.csv``.
    settings : Settings or SimulationSettings, optional
        When given, a map built with other simulation settings (timestep,
        duration, controller layout) or another robot model or solver options
        (the model fingerprint) is refused. Damage and the reality gap are
        not part of a map.
    identity : MapIdentity, optional
        When given, a map that is not this one (another variant, seed,
        budget, fitness settings or simulation) is refused.

    Returns
    -------
    pandas.DataFrame
        Columns ``cell`` (int), ``d1``..``d6``, ``fitness``, the
        :data:`MEASURE_COLUMNS` (metres), ``p1``..``pK``, one row per elite in
        cell order; ``attrs`` holds the metadata (see
        :func:`map_metadata`) plus ``checksum``, ``elites``, ``coverage``,
        ``best_fitness`` and ``qd_score``.

    Raises
    ------
    MapError
        The file is missing, not a map, of an older format (the message says
        how to upgrade it), damaged (checksum mismatch or bad content),
        built with other simulation settings, or not the map ``identity``.
    """
    path = map_path(path)
    return map_from_bytes(_read_bytes(path), path, settings, identity)


def map_from_bytes(
    raw: bytes,
    source: str | Path,
    settings: Settings | SimulationSettings | None = None,
    identity: MapIdentity | None = None,
) -> pd.DataFrame:
    """The map whose file content is ``raw``, checked as :func:`load_map` checks a file.

    ``source`` names the content in messages: the file's path, or words such
    as ``"of shipped map NAME"`` (read "map file of shipped map NAME") for content read from an
    archive, which then needs no temporary file.
    """
    version, frame, metadata, digest = parse_map(raw, str(source))
    if version != FORMAT_VERSION:
        advice = upgrade_advice(source) if isinstance(source, Path) else "run `ite upgrade-map` on it"
        raise MapError(
            f"map file {source} has format {version}, older than this version's {FORMAT_VERSION} "
            f"(its elites lack {', '.join(MEASURE_COLUMNS)}): {advice}"
        )
    return checked_against(frame, metadata, digest, source, settings, identity)


def checked_against(
    frame: pd.DataFrame,
    metadata: dict[str, Any],
    digest: str,
    source: str | Path,
    settings: Settings | SimulationSettings | None = None,
    identity: MapIdentity | None = None,
) -> pd.DataFrame:
    """``frame`` with its metadata and checksum in ``attrs``, refused if built with other simulation
    settings than ``settings`` or as another map than ``identity`` (each check where given)."""
    frame.attrs.update(metadata)
    frame.attrs["checksum"] = digest
    if settings is not None:
        check_compatible(frame.attrs, settings, source)
    if identity is not None:
        check_identity(frame.attrs, identity, source)
    return frame


def read_map_file(path: Path) -> tuple[int, pd.DataFrame, dict[str, Any], str]:
    """Format version, table, metadata and checksum of a map file of any known format (1 or 2).

    The checksum and the table are checked; the format is not (see :func:`load_map`).

    Raises
    ------
    MapError
        The file is missing, not a map, of an unknown format or damaged.
    """
    return parse_map(_read_bytes(path), str(path))


def _read_bytes(path: Path) -> bytes:
    """A map file's bytes; a ``.gz`` file (a shipped map's archive) is decompressed first."""
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise MapError(f"cannot read map file {path}: {error.strerror or error}") from None
    if path.suffix != ".gz":
        return raw
    try:
        return gzip.decompress(raw)
    except (OSError, EOFError) as error:
        raise MapError(f"map archive {path} is damaged: {error}") from None


def parse_map(raw: bytes, source: str) -> tuple[int, pd.DataFrame, dict[str, Any], str]:
    """:func:`read_map_file` of content already read; ``source`` names it in messages."""
    header, _, rest = raw.partition(b"\n")
    if header.startswith(PARETO_MAGIC.encode()):
        raise MapError(
            f"map file {source} holds a Pareto map (variant pareto: every controller no other in its "
            "cell beats on y_T, max_t y_t and the lateral variance), not a map of one fitness: extract "
            "one with `ite extract-map` (ite.qd.extraction.extract_map)"
        )
    if not header.startswith(_MAGIC.encode()):
        raise MapError(
            f"map file {source} is not an ite map file "
            f"(its first line should read '{_MAGIC}{FORMAT_VERSION}')"
        )
    stated_version = header[len(_MAGIC) :].decode(errors="replace")
    if stated_version not in {str(v) for v in range(1, FORMAT_VERSION + 1)}:
        raise MapError(
            f"map file {source} has format {stated_version!r}; this version reads format {FORMAT_VERSION}"
        )
    version = int(stated_version)
    metadata, frame, digest = checked_body(rest, source)
    _check_frame(frame, metadata, source, measures=version >= 2)
    if frame.empty:
        # An empty table reads as text columns; give it the dtypes of a full one.
        frame = frame.astype({c: (np.int64 if c == "cell" else float) for c in frame.columns})
    return version, frame, metadata, digest


def _check_frame(frame: pd.DataFrame, metadata: Any, path: str | Path, measures: bool = True) -> None:
    if not isinstance(metadata, dict) or not isinstance(metadata.get("simulation"), dict):
        raise MapError(f"map file {path} is damaged: its metadata is not a mapping with simulation settings")
    try:
        k = n_params(metadata["simulation"].get("layout"))
    except ValueError as error:
        raise MapError(f"map file {path} is damaged: {error}") from None
    expected = ["cell", *(f"d{i + 1}" for i in range(N_LEGS)), "fitness"]
    expected += [*MEASURE_COLUMNS] if measures else []
    expected += [f"p{j + 1}" for j in range(k)]
    columns = list(frame.columns)
    if columns != expected:
        wrong = next((i for i, (a, b) in enumerate(zip(columns, expected, strict=False)) if a != b), None)
        detail = (
            f"column {wrong + 1} is {columns[wrong]!r}, expected {expected[wrong]!r}"
            if wrong is not None
            else f"{len(columns)} columns, expected {len(expected)}"
        )
        raise MapError(f"map file {path} is damaged: {detail}")
    if len(frame) and not (
        np.issubdtype(frame["cell"].dtype, np.integer)
        and all(np.issubdtype(t, np.number) for t in frame.dtypes)
    ):
        raise MapError(f"map file {path} is damaged: non-numeric values or non-integer cells")
    values = frame.to_numpy(float)
    if not np.all(np.isfinite(values)):
        raise MapError(f"map file {path} is damaged: missing or non-finite values")
    cells = frame["cell"].to_numpy()
    descriptor = values[:, 1 : 1 + N_LEGS]
    params = values[:, len(expected) - k :]
    if np.any((descriptor < 0) | (descriptor > 1)) or np.any((params < 0) | (params > 1)):
        raise MapError(f"map file {path} is damaged: descriptor or parameters outside [0, 1]")
    if measures and np.any(frame["lateral_variance"].to_numpy(float) < 0):
        raise MapError(f"map file {path} is damaged: a negative lateral variance")
    if len(frame) and (not np.all(np.diff(cells) > 0) or not np.array_equal(cells, cell_index(descriptor))):
        raise MapError(
            f"map file {path} is damaged: cells are not unique, sorted and those of the descriptors"
        )


def check_compatible(
    metadata: dict[str, Any], settings: Settings | SimulationSettings, path: str | Path = "map"
) -> None:
    """Refuse a map whose simulation settings or robot model differ from ``settings``.

    Raises
    ------
    MapError
        Naming the first setting that differs.
    """
    simulation = settings.simulation if isinstance(settings, Settings) else settings
    built = metadata.get("simulation", {})
    for name, value in asdict(simulation).items():
        if built.get(name) != value:
            raise MapError(
                f"map {path} was built with simulation.{name} = {built.get(name)!r}, not {value!r}: "
                "rebuild it, or use the settings it was built with"
            )
    if metadata.get("model_fingerprint") != model_fingerprint():
        raise MapError(
            f"map {path} was built for another robot model or solver options (model fingerprint differs): "
            "rebuild it"
        )


def check_identity(
    metadata: Mapping[str, Any],
    identity: MapIdentity,
    path: str | Path = "map",
    asked: str = "the map asked for",
) -> None:
    """Refuse a map whose metadata records another identity than ``identity`` (``asked`` says whose).

    Raises
    ------
    MapError
        Naming the first item of the identity that differs.
    """
    try:
        found = MapIdentity.from_metadata(metadata)
    except IdentityError as error:
        raise MapError(f"map {path}: {error}") from None
    if found == identity:
        return
    built, wanted = found.as_dict(), identity.as_dict()
    # An extracted map's identity has a source that a dedicated one lacks (and the reverse).
    for key in [*wanted, *(k for k in built if k not in wanted)]:
        value = wanted.get(key)
        built.setdefault(key, None)
        if built[key] != value:
            if isinstance(value, dict):
                item = next(k for k in sorted({*value, *built[key]}) if built[key].get(k) != value.get(k))
                key, built_value, value = f"{key}.{item}", built[key].get(item), value.get(item)
            else:
                built_value = built[key]
            raise MapError(
                f"map {path} was built as {found.name()}, not as {asked} ({identity.name()}): "
                f"its {key} is {built_value!r}, not {value!r}"
            )


# --- the build log ----------------------------------------------------------------------------


def format_log_row(row: Iterable[float]) -> str:
    """One line of ``log.csv`` (counts as integers, the rest in shortest round-trip form)."""
    cells = []
    for name, value in zip(LOG_COLUMNS, row, strict=True):
        cells.append(str(int(value)) if name in _LOG_INTEGERS else repr(float(value)))
    return ",".join(cells) + "\n"


def log_text(rows: np.ndarray) -> str:
    """The whole ``log.csv``: the header and one line per row of ``rows``."""
    return ",".join(LOG_COLUMNS) + "\n" + "".join(format_log_row(row) for row in rows)
