"""MAP-Elites, phase 1 of IT&E: the behaviour-performance map of the intact robot.

The algorithm
-------------
The archive is a grid of 5^6 cells over the duty-factor descriptor (eq 10;
the cell of a descriptor is :func:`ite.qd.maps.cell_index`), held by pyribs'
:class:`ribs.archives.GridArchive`. Evaluation ``k`` of the budget (counted
from 0) is

* ``k = 0``: the tripod gait (:func:`ite.sim.controller.tripod`);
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

The map's file format lives in :mod:`ite.qd.maps`, checkpoints in
:mod:`ite.qd.checkpoint`, and the budget loop that builds a map file in
:mod:`ite.qd.map_build`.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] J.-B. Mouret and J. Clune, "Illuminating search spaces by mapping elites",
   arXiv:1504.04909, 2015.
.. [3] A. Cully, J. Clune, D. Tarapore and J.-B. Mouret, "Robots that can adapt like
   animals", Nature 521, 503-507, 2015, doi:10.1038/nature14422.
"""

from __future__ import annotations

import json
from enum import IntEnum
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from ite.qd.maps import MEASURE_COLUMNS, MEASURE_RANGES, N_BINS, N_CELLS, MapError, map_frame
from ite.settings import Settings
from ite.sim.controller import GRID, N_LEGS, n_params, random_gaits, tripod
from ite.sim.fitness import NAMES

if TYPE_CHECKING:
    from ribs.archives import GridArchive

    from ite.sim.simulation import Evaluation


class Origin(IntEnum):
    """Where a controller of a batch comes from; :attr:`MapElites.last_origins` holds them as ``int8``."""

    TRIPOD = 0
    RANDOM = 1
    MUTANT = 2


TRIPOD, RANDOM, MUTANT = Origin

# Its own stream, so that no other draw of the same seed (random gaits of
# `ite evaluate`, the reality gap) coincides with the map's.
_MAP_ELITES_STREAM = 0x3E11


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
        Shape ``(n, P)``, values on :data:`ite.sim.controller.GRID`.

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


def eligible_for_archive(fitness: np.ndarray, valid: np.ndarray, null_performance: str) -> np.ndarray:
    """Which controllers may enter the archive.

    Valid ones of finite fitness; with ``null_performance = "zero"`` only
    those above 0 too, since every cell then starts at performance 0.
    """
    eligible = valid & np.isfinite(fitness)
    if null_performance == "zero":
        eligible &= fitness > 0.0
    return eligible


def _as_batch(
    params: np.ndarray,
    fitness: np.ndarray,
    descriptor: np.ndarray,
    valid: np.ndarray,
    measures: np.ndarray,
    n_params: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    params = np.asarray(params, dtype=float)
    fitness = np.asarray(fitness, dtype=float)
    descriptor = np.asarray(descriptor, dtype=float)
    valid = np.asarray(valid, dtype=bool)
    measures = np.asarray(measures, dtype=float)
    n = len(params)
    if params.shape != (n, n_params) or descriptor.shape != (n, N_LEGS):
        raise ValueError(
            f"expected params (n, {n_params}) and descriptors (n, {N_LEGS}), "
            f"got {params.shape} and {descriptor.shape}"
        )
    if fitness.shape != (n,) or valid.shape != (n,) or measures.shape != (n, len(MEASURE_COLUMNS)):
        raise ValueError(
            f"expected {n} fitness values, validity flags and rows of {len(MEASURE_COLUMNS)} measures, "
            f"got {fitness.shape}, {valid.shape} and {measures.shape}"
        )
    return params, fitness, descriptor, valid, measures


def path_measures(evaluation: Evaluation) -> np.ndarray:
    """``(n, 3)``: each gait's :data:`ite.qd.maps.MEASURE_COLUMNS`, in metres."""
    return np.stack([getattr(evaluation, name) for name in MEASURE_COLUMNS], axis=1)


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
        # The path measures ride along with each elite, replaced with it.
        extra_fields={name: ((), np.float64) for name in MEASURE_COLUMNS},
    )


class BatchLoop:
    """The ask/tell loop both archives share: a batch's origins, its controllers, and the count.

    A subclass says how many parents it can offer (:meth:`_n_parents`), how
    it chooses them (:meth:`_choose_parents`) and what it does with a told
    batch (:meth:`_insert_told`). The draws come from the seed's own stream
    in one order (random controllers, then the parents, then the mutation),
    so that both archives of a seed start from the same controllers.
    """

    fitness_name: str

    def __init__(self, seed: int, settings: Settings | None) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise MapError(f"seed must be an integer >= 0, got {seed!r}")
        self.seed = int(seed)
        self.settings = settings or Settings()
        self.layout = self.settings.simulation.layout
        self.n_params = n_params(self.layout)
        self._options = self.settings.map_elites
        self._rng = np.random.default_rng([self.seed, _MAP_ELITES_STREAM])
        self._evaluations = 0
        self._asked: np.ndarray | None = None
        self._last_origins = np.zeros(0, np.int8)

    @property
    def evaluations(self) -> int:
        """Evaluations told so far."""
        return self._evaluations

    @property
    def last_origins(self) -> np.ndarray:
        """Origin (:data:`TRIPOD`, :data:`RANDOM`, :data:`MUTANT`) of each controller of the last ask."""
        return self._last_origins.copy()

    def _n_parents(self) -> int:
        raise NotImplementedError

    def _choose_parents(self, n: int) -> np.ndarray:
        raise NotImplementedError

    def _insert_told(self, params: np.ndarray, evaluation: Evaluation, birth: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def ask(self, n: int) -> np.ndarray:
        """The next ``n`` controllers to evaluate, shape ``(n, P)``."""
        if self._asked is not None:
            raise RuntimeError("ask() called twice without tell()")
        if n < 1:
            raise ValueError(f"ask() needs n >= 1, got {n}")
        origins = batch_origins(self._evaluations, n, self._options.random_init)
        params = self._draw(origins)
        self._asked = params
        self._last_origins = origins
        return params.copy()

    def _draw(self, origins: np.ndarray) -> np.ndarray:
        """The controllers of a batch by origin: the tripod, random ones, mutants of chosen parents.

        Mutants wait for a parent: with an empty archive they become random
        controllers (``origins`` is updated in place).
        """
        if self._n_parents() == 0:
            origins[origins == MUTANT] = RANDOM
        params = np.empty((len(origins), self.n_params))
        params[origins == TRIPOD] = tripod(self.layout)
        random_rows = origins == RANDOM
        params[random_rows] = random_gaits(self._rng, int(random_rows.sum()), self.layout)
        mutant_rows = origins == MUTANT
        n_mutants = int(mutant_rows.sum())
        if n_mutants:
            params[mutant_rows] = mutate(self._rng, self._choose_parents(n_mutants))
        return params

    def tell(self, evaluation: Evaluation) -> np.ndarray:
        """Insert the evaluated controllers of the last :meth:`ask`; returns the insertion's status."""
        if self._asked is None:
            raise RuntimeError("tell() called without ask()")
        if len(evaluation) != len(self._asked):
            raise ValueError(f"asked for {len(self._asked)} controllers, told {len(evaluation)}")
        birth = self._evaluations + np.arange(len(self._asked))
        status = self._insert_told(self._asked, evaluation, birth)
        self._evaluations += len(self._asked)
        self._asked = None
        return status


class MapElites(BatchLoop):
    """The MAP-Elites archive and its ask/tell loop, one batch at a time.

    Parameters
    ----------
    fitness : str
        Name of the fitness the elites compete on (:data:`ite.sim.fitness.NAMES`).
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
        super().__init__(seed, settings)
        self.fitness_name = fitness
        self._archive = _make_archive(self.n_params, self._options.qd_offset)
        self._elites: dict[str, np.ndarray] | None = None

    # --- state ------------------------------------------------------------

    @property
    def archive(self) -> GridArchive:
        """The pyribs archive holding the elites."""
        return self._archive

    def elites(self) -> dict[str, np.ndarray]:
        """The elites sorted by cell: ``cell``, ``descriptor``, ``fitness``, ``measures``, ``params``.

        The sort fixes the order selection indexes into, whatever order the
        archive stores its cells in (it differs after a resume).
        """
        if self._elites is None:
            fields = ["index", "measures", "objective", "solution", *MEASURE_COLUMNS]
            data = self._archive.data(fields, return_type="dict")
            order = np.argsort(data["index"], kind="stable")
            path = np.stack([np.asarray(data[name], float) for name in MEASURE_COLUMNS], axis=-1)
            self._elites = {
                "cell": np.asarray(data["index"], np.int64)[order],
                "descriptor": np.asarray(data["measures"], float)[order],
                "fitness": np.asarray(data["objective"], float)[order],
                "measures": path.reshape(-1, len(MEASURE_COLUMNS))[order],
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

    def _n_parents(self) -> int:
        return len(self.elites()["params"])

    def _choose_parents(self, n: int) -> np.ndarray:
        """``n`` elites drawn uniformly among the occupied cells."""
        parents = self.elites()["params"]
        return parents[self._rng.integers(0, len(parents), size=n)]

    def _insert_told(self, params: np.ndarray, evaluation: Evaluation, birth: np.ndarray) -> np.ndarray:
        fitness = evaluation.fitness(self.fitness_name, self.settings.fitness)
        return self.insert(
            params, fitness, evaluation.descriptor, evaluation.valid, path_measures(evaluation)
        )

    def insert(
        self,
        params: np.ndarray,
        fitness: np.ndarray,
        descriptor: np.ndarray,
        valid: np.ndarray,
        measures: np.ndarray,
    ) -> np.ndarray:
        """Offer controllers to the archive.

        ``measures`` ``(n, 3)`` are their path measures (:func:`path_measures`),
        stored with those that become elites.

        Returns
        -------
        numpy.ndarray
            Per controller: -1 not eligible (invalid, non-finite, or not
            above the null performance), 0 beaten by the occupant, 1 replaced
            the occupant, 2 filled an empty cell. As in pyribs, statuses refer
            to the archive before the call: two newcomers to one empty cell
            both read 2, and only the better (the first of equals) stays.
        """
        params, fitness, descriptor, valid, measures = _as_batch(
            params, fitness, descriptor, valid, measures, self.n_params
        )
        eligible = eligible_for_archive(fitness, valid, self._options.null_performance)
        status = np.full(len(params), -1, np.int32)
        if eligible.any():
            extra = {name: measures[eligible, k] for k, name in enumerate(MEASURE_COLUMNS)}
            info = self._archive.add(params[eligible], fitness[eligible], descriptor[eligible], **extra)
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
            "measures": elites["measures"],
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
        measures = np.asarray(state["measures"], float).reshape(len(params), len(MEASURE_COLUMNS))
        if len(params):
            extra = {name: measures[:, k] for k, name in enumerate(MEASURE_COLUMNS)}
            self._archive.add(
                params, np.asarray(state["fitness"], float), np.asarray(state["descriptor"]), **extra
            )
        self._elites = None
        if len(self._archive) != len(params) or not np.array_equal(self.elites()["cell"], state["cell"]):
            raise MapError("checkpoint is damaged: its elites do not match their cells")
        self._rng.bit_generator.state = json.loads(str(state["rng"]))
        self._evaluations = int(state["evaluations"])

    def to_frame(self) -> pd.DataFrame:
        """The elites as a map table: ``cell``, ``d1``..``d6``, ``fitness``, the measures, ``p1``..``pK``."""
        elites = self.elites()
        return map_frame(
            elites["cell"], elites["descriptor"], elites["fitness"], elites["measures"], elites["params"]
        )
