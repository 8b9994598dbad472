"""MAP-Elites, phase 1 of IT&E: the behaviour-performance map of the intact robot.

The algorithm
-------------
The map is a grid over the 6-D duty-factor descriptor (eq 10) with 5 bins
per leg, centred at 0, 0.25, 0.5, 0.75 and 1: 5^6 = 15,625 cells. A
descriptor ``d`` falls in the cell

.. math::

    b_i = \\lfloor 4 d_i + 1/2 \\rfloor, \\qquad
    \\text{cell} = \\sum_{i=1}^{6} b_i \\, 5^{6-i}

(``numpy.ravel_multi_index(b, (5,) * 6)``, leg 1 most significant), i.e. the
nearest bin centre, ties rounded up. The archive is pyribs'
:class:`ribs.archives.GridArchive` with ranges [-0.125, 1.125] per leg, which
places every descriptor in the same cell.

Evaluation ``k`` of the budget (counted from 0) is

* ``k = 0``: the tripod gait (:func:`ite.controller.tripod`);
* ``1 <= k <= random_init``: a controller drawn uniformly on the grid;
* ``k > random_init``: a mutant: an elite chosen uniformly among the
  occupied cells, with one parameter, chosen uniformly, set to one of the 20
  other grid values, chosen uniformly.

A valid controller of fitness ``f`` takes its cell when the cell is empty or
``f`` exceeds the occupant's fitness (strictly: a tie keeps the occupant);
an invalid one never enters. With ``null_performance = "zero"`` every cell
starts at performance 0, so only ``f > 0`` enters an empty cell.

Batches
-------
The paper's loop evaluates one controller at a time, each selection seeing
every earlier result. Here a batch of ``batch_size`` controllers is asked
for, simulated together, then inserted: the mutants of a batch are all drawn
from the archive as it stood before the batch. Insertion of a batch is the
same as inserting its controllers one after the other in batch order (the
best of several newcomers to one cell wins, the first of equals). When no
elite exists yet where a mutant is due, a random controller takes its place.
The batch size, not the thread count, fixes the sequence, so a map is the
same whatever the threads.

Map file (``DIR/map.csv``)
--------------------------
UTF-8 text, ``\\n`` line ends::

    # ite-map format 1
    # sha256 <hex digest of every byte after this line>
    # {"evaluations": ..., "fitness": ..., ...}     (JSON metadata, one line)
    cell,d1,d2,d3,d4,d5,d6,fitness,p1,...,pK
    ...                                            (one row per elite, by cell)

``pandas.read_csv(path, comment="#")`` reads the table on its own;
:func:`load_map` also checks the checksum and the settings and puts the
metadata in ``DataFrame.attrs``. Floats are written in their shortest
round-trip form, so a read gives back the exact values.
"""

from __future__ import annotations

import fcntl
import hashlib
import io
import json
import shutil
import sys
import tempfile
import time
import zipfile
from collections.abc import Iterable
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from ite import __version__
from ite.controller import GRID, N_LEGS, n_params, random_gaits, tripod
from ite.files import write_atomic
from ite.fitness import NAMES
from ite.robot import model_fingerprint
from ite.settings import Settings, SimulationSettings

if TYPE_CHECKING:
    from ribs.archives import GridArchive

    from ite.simulation import Evaluation

N_BINS = 5
#: Bin centres of each leg's duty factor.
CENTRES = np.linspace(0.0, 1.0, N_BINS)
N_CELLS = N_BINS**N_LEGS
#: GridArchive bounds: bins of width 0.25 centred on :data:`CENTRES`.
MEASURE_RANGES: tuple[tuple[float, float], ...] = ((-0.125, 1.125),) * N_LEGS

TRIPOD = 0
RANDOM = 1
MUTANT = 2

MAP_FILE = "map.csv"
LOG_FILE = "log.csv"
CHECKPOINT_FILE = "checkpoint.npz"
LOCK_FILE = "lock"
FORMAT_VERSION = 1
_MAGIC = "# ite-map format "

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

# Its own stream, so that no other draw of the same seed (random gaits of
# `ite evaluate`, the reality gap) coincides with the map's.
_MAP_ELITES_STREAM = 0x3E11
# Lifts exact ties (4 d + 1/2 an integer, possible when the sample count is a
# multiple of 8) above float error, so they round up as GridArchive does.
_TIE_EPS = 1e-9
_SUMMARY_KEYS = ("elites", "coverage", "best_fitness", "qd_score")


class MapError(ValueError):
    """A map, checkpoint or output directory that cannot be used, with the reason."""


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


def batch_origins(start: int, n: int, random_init: int) -> np.ndarray:
    """Where evaluations ``start .. start + n - 1`` of a budget come from.

    Evaluation 0 is the tripod (:data:`TRIPOD`), 1 to ``random_init`` are
    random controllers (:data:`RANDOM`), the rest mutants (:data:`MUTANT`).
    """
    index = start + np.arange(n)
    return np.where(index == 0, TRIPOD, np.where(index <= random_init, RANDOM, MUTANT)).astype(np.int8)


def mutate(rng: np.random.Generator, parents: np.ndarray) -> np.ndarray:
    """Copies of ``parents`` with one parameter each moved to another grid value.

    For each parent a parameter ``j`` is drawn uniformly, then its grid index
    ``g`` (value ``0.05 g``) is replaced by ``(g + s) mod 21`` with the shift
    ``s`` drawn uniformly from 1..20: uniform over the 20 other grid values.

    Parameters
    ----------
    rng : numpy.random.Generator
    parents : numpy.ndarray
        Shape ``(n, P)``, values on :data:`ite.controller.GRID`.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, P)``.
    """
    parents = np.asarray(parents, dtype=float)
    n, p = parents.shape
    rows = np.arange(n)
    gene = rng.integers(0, p, size=n)
    shift = rng.integers(1, len(GRID), size=n)
    grid_index = np.rint(parents[rows, gene] / (GRID[1] - GRID[0])).astype(np.intp)
    children = parents.copy()
    children[rows, gene] = GRID[(grid_index + shift) % len(GRID)]
    return children


def _make_archive(solution_dim: int, qd_offset: float) -> GridArchive:
    # ribs pulls in scikit-learn and numba (seconds of import): load it only
    # where a map is built, not where one is read or drawn.
    from ribs.archives import GridArchive

    return GridArchive(
        solution_dim=solution_dim,
        dims=[N_BINS] * N_LEGS,
        ranges=MEASURE_RANGES,
        qd_score_offset=qd_offset,
        seed=0,
    )


class MapElites:
    """The MAP-Elites archive and its ask/tell loop, one batch at a time.

    Parameters
    ----------
    fitness : str
        Name of the fitness the elites compete on (:data:`ite.fitness.NAMES`).
    seed : int
        Seed of selection, variation and the random controllers.
    settings : Settings, optional
        Simulation layout, fitness weights and MAP-Elites options.

    Examples
    --------
    >>> me = MapElites("original", seed=0)                     # doctest: +SKIP
    >>> params = me.ask(256)                                   # doctest: +SKIP
    >>> me.tell(evaluator.evaluate(params))                    # doctest: +SKIP
    """

    def __init__(self, fitness: str, seed: int, settings: Settings | None = None) -> None:
        if fitness not in NAMES:
            raise MapError(f"unknown fitness {fitness!r}; expected one of {', '.join(NAMES)}")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise MapError(f"seed must be an integer >= 0, got {seed!r}")
        self.fitness_name = fitness
        self.seed = int(seed)
        self.settings = settings or Settings()
        self.layout = self.settings.simulation.layout
        self.n_params = n_params(self.layout)
        self._options = self.settings.map_elites
        self._rng = np.random.default_rng([self.seed, _MAP_ELITES_STREAM])
        self._archive = _make_archive(self.n_params, self._options.qd_offset)
        self._evaluations = 0
        self._asked: np.ndarray | None = None
        self._last_origins = np.zeros(0, np.int8)
        self._elites: dict[str, np.ndarray] | None = None

    # --- state ------------------------------------------------------------

    @property
    def archive(self) -> GridArchive:
        """The pyribs archive holding the elites."""
        return self._archive

    @property
    def evaluations(self) -> int:
        """Evaluations told so far."""
        return self._evaluations

    @property
    def last_origins(self) -> np.ndarray:
        """Origin (:data:`TRIPOD`, :data:`RANDOM`, :data:`MUTANT`) of each controller of the last ask."""
        return self._last_origins.copy()

    def elites(self) -> dict[str, np.ndarray]:
        """The elites sorted by cell: ``cell``, ``descriptor``, ``fitness``, ``params``.

        The sort fixes the order selection indexes into, whatever order the
        archive stores its cells in (it differs after a resume).
        """
        if self._elites is None:
            data = self._archive.data(["index", "measures", "objective", "solution"], return_type="dict")
            order = np.argsort(data["index"], kind="stable")
            self._elites = {
                "cell": np.asarray(data["index"], np.int64)[order],
                "descriptor": np.asarray(data["measures"], float)[order],
                "fitness": np.asarray(data["objective"], float)[order],
                "params": np.asarray(data["solution"], float)[order],
            }
        return self._elites

    def summary(self) -> dict[str, float]:
        """Elites, coverage (elites / 15625), best fitness (NaN when empty) and QD-score.

        ``qd_score = sum_i (f_i - qd_offset)`` over the elites, summed in cell
        order so that it is the same number after a resume.
        """
        fitness = self.elites()["fitness"]
        return {
            "elites": len(fitness),
            "coverage": len(fitness) / N_CELLS,
            "best_fitness": float(fitness.max()) if len(fitness) else float("nan"),
            "qd_score": float(np.sum(fitness - self._options.qd_offset)),
        }

    # --- the loop ----------------------------------------------------------

    def ask(self, n: int) -> np.ndarray:
        """The next ``n`` controllers to evaluate, shape ``(n, P)``."""
        if self._asked is not None:
            raise RuntimeError("ask() called twice without tell()")
        if n < 1:
            raise ValueError(f"ask() needs n >= 1, got {n}")
        origins = batch_origins(self._evaluations, n, self._options.random_init)
        parents = self.elites()["params"]
        if len(parents) == 0:
            origins[origins == MUTANT] = RANDOM
        params = np.empty((n, self.n_params))
        params[origins == TRIPOD] = tripod(self.layout)
        random_rows = origins == RANDOM
        params[random_rows] = random_gaits(self._rng, int(random_rows.sum()), self.layout)
        mutant_rows = origins == MUTANT
        n_mutants = int(mutant_rows.sum())
        if n_mutants:
            chosen = self._rng.integers(0, len(parents), size=n_mutants)
            params[mutant_rows] = mutate(self._rng, parents[chosen])
        self._asked = params
        self._last_origins = origins
        return params.copy()

    def tell(self, evaluation: Evaluation) -> np.ndarray:
        """Insert the evaluated controllers of the last :meth:`ask`; returns :meth:`insert`'s status."""
        if self._asked is None:
            raise RuntimeError("tell() called without ask()")
        if len(evaluation) != len(self._asked):
            raise ValueError(f"asked for {len(self._asked)} controllers, told {len(evaluation)}")
        fitness = evaluation.fitness(self.fitness_name, self.settings.fitness)
        status = self.insert(self._asked, fitness, evaluation.descriptor, evaluation.valid)
        self._evaluations += len(self._asked)
        self._asked = None
        return status

    def insert(
        self, params: np.ndarray, fitness: np.ndarray, descriptor: np.ndarray, valid: np.ndarray
    ) -> np.ndarray:
        """Offer controllers to the archive.

        Returns
        -------
        numpy.ndarray
            Per controller: -1 not eligible (invalid, non-finite, or not
            above the null performance), 0 beaten by the occupant, 1 replaced
            the occupant, 2 filled an empty cell. As in pyribs, statuses refer
            to the archive before the call: two newcomers to one empty cell
            both read 2, and only the better (the first of equals) stays.
        """
        params = np.asarray(params, dtype=float)
        fitness = np.asarray(fitness, dtype=float)
        descriptor = np.asarray(descriptor, dtype=float)
        valid = np.asarray(valid, dtype=bool)
        n = len(params)
        if params.shape != (n, self.n_params) or descriptor.shape != (n, N_LEGS):
            raise ValueError(
                f"expected params (n, {self.n_params}) and descriptors (n, {N_LEGS}), "
                f"got {params.shape} and {descriptor.shape}"
            )
        if fitness.shape != (n,) or valid.shape != (n,):
            raise ValueError(
                f"expected {n} fitness values and validity flags, got {fitness.shape} and {valid.shape}"
            )
        eligible = valid & np.isfinite(fitness)
        if self._options.null_performance == "zero":
            eligible &= fitness > 0.0
        status = np.full(len(params), -1, np.int32)
        if eligible.any():
            info = self._archive.add(params[eligible], fitness[eligible], descriptor[eligible])
            status[eligible] = info["status"]
            self._elites = None
        return status

    # --- checkpoints ---------------------------------------------------------

    def state(self) -> dict[str, Any]:
        """Everything a resumed run needs: evaluations, elites and the generator state."""
        if self._asked is not None:
            raise RuntimeError("state() between ask() and tell(): the batch in flight would be lost")
        elites = self.elites()
        return {
            "evaluations": self._evaluations,
            "cell": elites["cell"],
            "descriptor": elites["descriptor"],
            "fitness": elites["fitness"],
            "params": elites["params"],
            "rng": json.dumps(self._rng.bit_generator.state),
        }

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from a :meth:`state` of a run with the same fitness, seed and settings."""
        if self._evaluations or len(self._archive):
            raise RuntimeError("restore() needs a fresh MapElites")
        params = np.asarray(state["params"], float)
        if params.ndim != 2 or params.shape[1] != self.n_params:
            raise MapError(f"checkpoint elites have shape {params.shape}, expected (n, {self.n_params})")
        if len(params):
            self._archive.add(params, np.asarray(state["fitness"], float), np.asarray(state["descriptor"]))
        self._elites = None
        if len(self._archive) != len(params) or not np.array_equal(self.elites()["cell"], state["cell"]):
            raise MapError("checkpoint is damaged: its elites do not match their cells")
        self._rng.bit_generator.state = json.loads(str(state["rng"]))
        self._evaluations = int(state["evaluations"])

    def to_frame(self) -> pd.DataFrame:
        """The elites as a map table: ``cell``, ``d1``..``d6``, ``fitness``, ``p1``..``pK``."""
        elites = self.elites()
        return map_frame(elites["cell"], elites["descriptor"], elites["fitness"], elites["params"])


def map_frame(
    cell: np.ndarray, descriptor: np.ndarray, fitness: np.ndarray, params: np.ndarray
) -> pd.DataFrame:
    """A map table from its columns (rows in the given order)."""
    columns: dict[str, np.ndarray] = {"cell": np.asarray(cell, np.int64)}
    descriptor = np.asarray(descriptor, float)
    params = np.asarray(params, float)
    n = len(columns["cell"])
    if descriptor.shape != (n, N_LEGS) or params.ndim != 2 or len(params) != n:
        raise ValueError(
            f"expected {n} cells, descriptors (n, {N_LEGS}) and params (n, P); "
            f"got {descriptor.shape} and {params.shape}"
        )
    for i in range(N_LEGS):
        columns[f"d{i + 1}"] = descriptor[:, i]
    columns["fitness"] = np.asarray(fitness, float)
    for j in range(params.shape[1]):
        columns[f"p{j + 1}"] = params[:, j]
    return pd.DataFrame(columns)


def map_metadata(fitness: str, evaluations: int, seed: int, settings: Settings) -> dict[str, Any]:
    """What a map records of how it was built (its summary is added when it is written).

    Everything that changes the map is here, nothing that does not (threads,
    checkpoint interval, paths, times), so that equal arguments give equal
    files.
    """
    options = settings.map_elites
    return {
        "fitness": fitness,
        "fitness_weights": {
            "w_distance": settings.fitness.w_distance,
            "w_variance": settings.fitness.w_variance,
        },
        "length_unit": settings.fitness.length_unit,
        "evaluations": int(evaluations),
        "seed": int(seed),
        "simulation": asdict(settings.simulation),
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


# --- map files ----------------------------------------------------------------


def _map_bytes(frame: pd.DataFrame, metadata: dict[str, Any]) -> tuple[bytes, str]:
    body = (
        "# " + json.dumps(metadata, sort_keys=True) + "\n" + frame.to_csv(index=False, lineterminator="\n")
    ).encode()
    digest = hashlib.sha256(body).hexdigest()
    return f"{_MAGIC}{FORMAT_VERSION}\n# sha256 {digest}\n".encode() + body, digest


def save_map(frame: pd.DataFrame, path: str | Path) -> str:
    """Write a map table with its metadata (``frame.attrs``) atomically; returns the checksum.

    The attrs need the keys of :func:`map_metadata`; a ``checksum`` key is
    ignored and written anew.
    """
    metadata = {k: v for k, v in frame.attrs.items() if k != "checksum"}
    missing = sorted({"fitness", "evaluations", "seed", "simulation", "model_fingerprint"} - set(metadata))
    if missing:
        raise MapError(f"map metadata lacks {', '.join(missing)}")
    data, digest = _map_bytes(frame, metadata)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, data)
    return digest


def _map_path(path: str | Path) -> Path:
    path = Path(path)
    return path / MAP_FILE if path.is_dir() else path


def is_map_file(path: str | Path) -> bool:
    """Whether ``path`` starts like a map file (its content is not checked)."""
    try:
        with open(path, "rb") as handle:
            return handle.read(len(_MAGIC)) == _MAGIC.encode()
    except OSError:
        return False


def load_map(path: str | Path, settings: Settings | SimulationSettings | None = None) -> pd.DataFrame:
    """Read a map file written by :func:`build_map` or :func:`save_map`.

    Parameters
    ----------
    path : str or Path
        The map file, or the directory holding ``map.csv``.
    settings : Settings or SimulationSettings, optional
        When given, a map built with other simulation settings (timestep,
        duration, controller layout) or another robot model or solver options
        (the model fingerprint) is refused. Damage and the reality gap are
        not part of a map.

    Returns
    -------
    pandas.DataFrame
        Columns ``cell`` (int), ``d1``..``d6``, ``fitness``, ``p1``..``pK``,
        one row per elite in cell order; ``attrs`` holds the metadata (see
        :func:`map_metadata`) plus ``checksum``, ``elites``, ``coverage``,
        ``best_fitness`` and ``qd_score``.

    Raises
    ------
    MapError
        The file is missing, not a map, damaged (checksum mismatch or bad
        content) or built with other simulation settings.
    """
    path = _map_path(path)
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise MapError(f"cannot read map file {path}: {error.strerror or error}") from None
    header, _, rest = raw.partition(b"\n")
    if not header.startswith(_MAGIC.encode()):
        raise MapError(
            f"{path} is not an ite map file (its first line should read '{_MAGIC}{FORMAT_VERSION}')"
        )
    version = header[len(_MAGIC) :].decode(errors="replace")
    if version != str(FORMAT_VERSION):
        raise MapError(f"map file {path} has format {version!r}; this version reads format {FORMAT_VERSION}")
    checksum_line, _, body = rest.partition(b"\n")
    stated = checksum_line.decode(errors="replace").removeprefix("# sha256 ")
    digest = hashlib.sha256(body).hexdigest()
    if stated != digest:
        raise MapError(f"map file {path} is damaged: its checksum does not match its content")
    try:
        meta_line, _, table = body.decode().partition("\n")
        metadata = json.loads(meta_line.removeprefix("# "))
        frame = pd.read_csv(io.StringIO(table))
    except (UnicodeDecodeError, json.JSONDecodeError, pd.errors.ParserError, ValueError) as error:
        raise MapError(f"map file {path} is damaged: {error}") from None
    _check_frame(frame, metadata, path)
    if frame.empty:
        # An empty table reads as text columns; give it the dtypes of a full one.
        frame = frame.astype({c: (np.int64 if c == "cell" else float) for c in frame.columns})
    frame.attrs.update(metadata)
    frame.attrs["checksum"] = digest
    if settings is not None:
        check_compatible(frame.attrs, settings, path)
    return frame


def _check_frame(frame: pd.DataFrame, metadata: Any, path: Path) -> None:
    if not isinstance(metadata, dict) or not isinstance(metadata.get("simulation"), dict):
        raise MapError(f"map file {path} is damaged: its metadata is not a mapping with simulation settings")
    try:
        k = n_params(metadata["simulation"].get("layout"))
    except ValueError as error:
        raise MapError(f"map file {path} is damaged: {error}") from None
    expected = ["cell", *(f"d{i + 1}" for i in range(N_LEGS)), "fitness", *(f"p{j + 1}" for j in range(k))]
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
    params = values[:, 2 + N_LEGS :]
    if np.any((descriptor < 0) | (descriptor > 1)) or np.any((params < 0) | (params > 1)):
        raise MapError(f"map file {path} is damaged: descriptor or parameters outside [0, 1]")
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


# --- checkpoints -----------------------------------------------------------------


def checkpoint_dir(out: str | Path) -> Path:
    """The checkpoint directory of output ``out``: its sibling ``<out>.checkpoint``.

    It lies outside ``out`` so that a workflow deleting a failed job's outputs
    before the rerun keeps the progress made.
    """
    resolved = Path(out).resolve()
    if not resolved.name:
        raise MapError(f"output directory {out} has no name to derive a checkpoint directory from")
    return resolved.with_name(f"{resolved.name}.checkpoint")


def _array_digest(arrays: dict[str, np.ndarray]) -> str:
    digest = hashlib.sha256()
    for name in sorted(arrays):
        array = np.ascontiguousarray(arrays[name])
        digest.update(f"{name}:{array.dtype.str}:{array.shape};".encode())
        digest.update(array.tobytes())
    return digest.hexdigest()


def write_checkpoint(path: Path, identity: dict[str, Any], state: dict[str, Any], log: np.ndarray) -> None:
    """Write a checkpoint atomically: the run's identity, its state and log rows, with a checksum."""
    arrays = {
        "identity": np.array(json.dumps(identity, sort_keys=True)),
        "evaluations": np.array(state["evaluations"], np.int64),
        "cell": state["cell"],
        "descriptor": state["descriptor"],
        "fitness": state["fitness"],
        "params": state["params"],
        "rng": np.array(state["rng"]),
        "log": np.asarray(log, float).reshape(-1, len(LOG_COLUMNS)),
    }
    buffer = io.BytesIO()
    np.savez(buffer, checksum=np.array(_array_digest(arrays)), **arrays)
    write_atomic(path, buffer.getvalue())


def read_checkpoint(path: Path, identity: dict[str, Any]) -> tuple[dict[str, Any], np.ndarray]:
    """State and log rows of a checkpoint made by the run ``identity``.

    Raises
    ------
    MapError
        The file is damaged, or was made by a run with other arguments.
    """
    advice = f"delete {path.parent} to start over"
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as error:
        raise MapError(f"checkpoint {path} is damaged ({error}); {advice}") from None
    checksum = arrays.pop("checksum", None)
    expected = {"identity", "evaluations", "cell", "descriptor", "fitness", "params", "rng", "log"}
    if checksum is None or set(arrays) != expected or str(checksum) != _array_digest(arrays):
        raise MapError(f"checkpoint {path} is damaged (checksum mismatch); {advice}")
    stored = json.loads(str(arrays["identity"]))
    for key in sorted(set(stored) | set(identity)):
        if stored.get(key) != identity.get(key):
            raise MapError(
                f"checkpoint {path} belongs to another run ({key} = {stored.get(key)!r}, not "
                f"{identity.get(key)!r}); rerun with that run's arguments, or {advice}"
            )
    state = {name: arrays[name] for name in ("evaluations", "cell", "descriptor", "fitness", "params", "rng")}
    return state, arrays["log"]


# --- building a map ---------------------------------------------------------------


def _format_log_row(row: Iterable[float]) -> str:
    cells = []
    for name, value in zip(LOG_COLUMNS, row, strict=True):
        cells.append(str(int(value)) if name in _LOG_INTEGERS else repr(float(value)))
    return ",".join(cells) + "\n"


def _log_text(rows: np.ndarray) -> str:
    return ",".join(LOG_COLUMNS) + "\n" + "".join(_format_log_row(row) for row in rows)


def _check_entries(directory: Path, allowed: set[str], what: str) -> None:
    if not directory.exists():
        return
    if not directory.is_dir():
        raise MapError(f"{what} {directory} exists and is not a directory")
    try:
        names = sorted(p.name for p in directory.iterdir())
    except OSError as error:
        raise MapError(f"cannot list {what} {directory}: {error.strerror or error}") from None
    temporary = {f".{name}.tmp" for name in allowed}
    # A directory or link under a map file's name is as foreign as any other file.
    foreign = [
        name
        for name in names
        if name not in allowed | temporary
        or (directory / name).is_symlink()
        or not (directory / name).is_file()
    ]
    if foreign:
        raise MapError(
            f"{what} {directory} holds files that are not a map's ({', '.join(foreign[:3])}); "
            "choose a new or empty directory"
        )


def _check_output(out: Path, overwrite: bool) -> None:
    _check_entries(out, {MAP_FILE, LOG_FILE}, "output directory")
    existing = out / MAP_FILE
    if existing.exists():
        if not is_map_file(existing):
            raise MapError(f"{existing} is not an ite map; choose a new or empty output directory")
        if not overwrite:
            raise MapError(f"{existing} already holds a finished map; pass --overwrite to replace it")


def _make_directory(path: Path, created: list[Path]) -> None:
    missing = []
    for parent in [path, *path.parents]:
        if parent.exists():
            break
        missing.append(parent)
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as error:
        raise MapError(f"cannot write to {path}: {error.strerror or error}") from None
    finally:
        created.extend(p for p in reversed(missing) if p.exists())


def _remove_created(created: list[Path]) -> None:
    for path in reversed(created):
        try:
            path.rmdir()
        except OSError:
            pass


def build_map(
    fitness: str,
    evaluations: int | None,
    seed: int,
    out: str | Path,
    settings: Settings | None = None,
    threads: int = 1,
    checkpoint_every: int | None = None,
    overwrite: bool = False,
    progress: bool = True,
) -> pd.DataFrame:
    """Build a map with MAP-Elites, resuming from a checkpoint when one exists.

    Writes ``out/log.csv`` (one row per batch, :data:`LOG_COLUMNS`) and then
    ``out/map.csv`` (see the module docstring), both atomically; checkpoints go
    to :func:`checkpoint_dir` every ``checkpoint_every`` evaluations (at the
    first batch end at or past each multiple) and are removed once the map is
    written. Rerunning after a kill resumes from the last checkpoint and gives
    the same map as an uninterrupted run.

    Parameters
    ----------
    fitness : str
        ``"original"`` or ``"modified"``.
    evaluations : int or None
        Budget, the tripod included; None takes ``settings.map_elites.evaluations``.
    seed : int
        Seed of the run (>= 0).
    out : str or Path
        Output directory: new, empty, or holding only a map's files.
    settings : Settings, optional
        Simulation, fitness and MAP-Elites settings.
    threads : int
        Simulation threads; the map does not depend on them.
    checkpoint_every : int, optional
        Default ``settings.map_elites.checkpoint_every``.
    overwrite : bool
        Replace a finished map in ``out``; without it a finished map is refused.
    progress : bool
        Show a tqdm bar on stderr.

    Returns
    -------
    pandas.DataFrame
        The map as :func:`load_map` returns it.

    Raises
    ------
    MapError
        Bad arguments, an unusable output or checkpoint directory, a damaged
        checkpoint or one of another run. Nothing in ``out`` is touched then.
    """
    from tqdm import tqdm

    from ite.simulation import make_evaluator

    settings = settings or Settings()
    options = settings.map_elites
    evaluations = options.evaluations if evaluations is None else evaluations
    checkpoint_every = options.checkpoint_every if checkpoint_every is None else checkpoint_every
    for name, value in (
        ("evaluations", evaluations),
        ("threads", threads),
        ("checkpoint_every", checkpoint_every),
    ):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise MapError(f"{name} must be a positive integer, got {value!r}")
    map_elites = MapElites(fitness, seed, settings)
    identity = map_metadata(fitness, evaluations, seed, settings)

    out = Path(out)
    ckpt_dir = checkpoint_dir(out)
    _check_output(out, overwrite)
    _check_entries(ckpt_dir, {CHECKPOINT_FILE, LOG_FILE, LOCK_FILE}, "checkpoint directory")
    created: list[Path] = []
    lock = None
    try:
        _make_directory(ckpt_dir, created)
        # Two runs on one output would overwrite each other's checkpoints; the
        # kernel drops the lock with the process, even on SIGKILL.
        lock = open(ckpt_dir / LOCK_FILE, "a")
        try:
            fcntl.flock(lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise MapError(f"another build-map is writing {ckpt_dir}; wait for it to end") from None
        log = np.zeros((0, len(LOG_COLUMNS)))
        if (ckpt_dir / CHECKPOINT_FILE).exists():
            state, log = read_checkpoint(ckpt_dir / CHECKPOINT_FILE, identity)
            map_elites.restore(state)
        _make_directory(out, created)
    except BaseException:
        if lock is not None:
            lock.close()
            if ckpt_dir in created:
                (ckpt_dir / LOCK_FILE).unlink(missing_ok=True)
        _remove_created(created)
        raise

    try:
        rows = [np.asarray(row, float) for row in log]
        live_log = ckpt_dir / LOG_FILE
        write_atomic(live_log, _log_text(np.asarray(rows).reshape(-1, len(LOG_COLUMNS))).encode())
        resumed = map_elites.evaluations
        if resumed and progress:
            tqdm.write(
                f"resuming from {ckpt_dir / CHECKPOINT_FILE} at {resumed} evaluations", file=sys.stderr
            )
        with (
            make_evaluator(
                "none", settings.simulation, threads=threads, batch_size=options.batch_size
            ) as evaluator,
            tqdm(
                total=evaluations,
                initial=resumed,
                unit="eval",
                desc=f"map {fitness}",
                disable=not progress,
                mininterval=0.5,
                file=sys.stderr,
            ) as bar,
            open(live_log, "a") as log_handle,
        ):
            last = time.perf_counter()
            while map_elites.evaluations < evaluations:
                before = map_elites.evaluations
                params = map_elites.ask(min(options.batch_size, evaluations - before))
                started = time.perf_counter()
                result = evaluator.evaluate(params)
                evaluate_s = time.perf_counter() - started
                map_elites.tell(result)
                done = map_elites.evaluations
                summary = map_elites.summary()
                now = time.perf_counter()
                # Time spent after this point (checkpoint, log line) counts
                # towards the next batch, so the batch times add up to the
                # run's wall time.
                batch_s, last = now - last, now
                rows.append(
                    np.array(
                        [
                            len(rows) + 1,
                            done,
                            summary["elites"],
                            summary["coverage"],
                            summary["qd_score"],
                            summary["best_fitness"],
                            (done - before) / batch_s,
                            evaluate_s,
                            batch_s,
                        ]
                    )
                )
                if done < evaluations and done // checkpoint_every > before // checkpoint_every:
                    write_checkpoint(
                        ckpt_dir / CHECKPOINT_FILE, identity, map_elites.state(), np.asarray(rows)
                    )
                log_handle.write(_format_log_row(rows[-1]))
                log_handle.flush()
                bar.set_postfix(
                    coverage=f"{summary['coverage']:.1%}",
                    best=f"{summary['best_fitness']:.4g}",
                    refresh=False,
                )
                bar.update(done - before)
        frame = map_elites.to_frame()
        frame.attrs.update(identity)
        frame.attrs.update(map_elites.summary())
        write_atomic(out / LOG_FILE, _log_text(np.asarray(rows)).encode())
        frame.attrs["checksum"] = save_map(frame, out / MAP_FILE)
    except BaseException:
        # Leaves the checkpoints (and whatever is not empty) for the rerun.
        _remove_created(created)
        raise
    finally:
        lock.close()
    # The map is safe on disk: the checkpoint has served its purpose.
    shutil.rmtree(ckpt_dir, ignore_errors=True)
    return frame
