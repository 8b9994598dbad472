"""A Pareto map: one archive per map seed that holds the best elite of every fitness the study uses.

The idea
--------
Every fitness this study compares is a function of three measures of a
controller's path on the intact robot (:data:`ite.qd.maps.MEASURE_COLUMNS`):
the original fitness is ``y_T`` (``forward_distance``), and eq 7 in a unit
of ``s`` per metre is ``w_d s (max_t y_t - lambda v)`` with
``lambda = s w_v / w_d`` and ``v`` the lateral variance. Both increase with
``y_T``, ``max_t y_t`` and ``-v``. So the controllers of a cell that no other
controller of the cell beats on all three (its *front*) contain a best
elite of that cell for the original fitness and for eq 7 at every
``lambda >= 0``. This is Multi-Objective MAP-Elites [2]_ on the 5^6 grid of
MAP-Elites (:mod:`ite.qd.map_elites`); :mod:`ite.qd.extraction` takes an
ordinary map out of it for any of those fitness functions.

The algorithm
-------------
The same budget, batches, initialisation (the tripod, then ``random_init``
random controllers) and mutation as :class:`ite.qd.map_elites.MapElites`.
Only selection and insertion differ:

* a parent is a cell drawn uniformly among the occupied ones, then one of
  its members drawn uniformly;
* a valid controller with finite measures enters its cell unless a member
  of the cell is at least as good on all three measures (an exact tie keeps
  the older, as MAP-Elites' ties keep the occupant); it removes the members
  it dominates. With ``null_performance = "zero"`` only a controller with
  ``max_t y_t > 0`` may enter: below it, neither fitness is above 0, the
  null performance of every cell.

A batch is inserted at once: its cells' members and its newcomers are
pooled, and the front of each pool is kept, which is what inserting the
newcomers one after the other in batch order gives (dominance is
transitive). Each controller carries its *birth*, the evaluation that
produced it (0 for the tripod), which orders ties.

The cap
-------
A cell keeps at most :data:`FRONT_CAP` members. When a batch leaves more,
the cell drops members outside the protected set, those of lowest ``y_T``
first (the youngest first among equals), until it has :data:`FRONT_CAP`
or only protected ones. The protected set (:func:`protected_members`) is the
``y_T`` maximiser and the maximiser of ``max_t y_t - lambda v`` for every
``lambda`` in ``[0, LAMBDA_MAX]``: the vertices of the upper convex hull of
(``v``, ``max_t y_t``) between those two ends. So pruning never loses the
best elite for the original fitness, nor for eq 7 at any weight up to
``LAMBDA_MAX`` (the study's largest, 1/1000 m, is 667).

File (``DIR/map.csv``)
----------------------
Written like a map file (:mod:`ite.qd.maps`) with its own first line::

    # ite-pareto-map format 1
    # sha256 <hex digest of every byte after this line>
    # {"fitness": "pareto", "front_cap": 50, ...}    (JSON metadata, one line)
    cell,member,birth,d1,...,d6,forward_distance,max_forward,lateral_variance,p1,...,pK

one row per member, by cell, then by birth (``member`` counts 0, 1, ... in
each cell). The build log (``DIR/log.csv``) has the columns of a map's log;
its ``elites`` are the members, its ``coverage`` the share of occupied
cells, its ``best_fitness`` and ``qd_score`` the original fitness's.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
.. [2] T. Pierrot, G. Richard, K. Beguir and A. Cully, "Multi-objective quality diversity
   optimization", GECCO 2022, doi:10.1145/3512290.3528823.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from ite.qd.identity import PARETO
from ite.qd.map_elites import BatchLoop, path_measures
from ite.qd.maps import (
    MEASURE_COLUMNS,
    N_CELLS,
    MapError,
    cell_index,
)
from ite.settings import Settings
from ite.sim.controller import N_LEGS

if TYPE_CHECKING:
    from ite.sim.simulation import Evaluation

#: Members a cell keeps at most (see the module's notes on the cap).
FRONT_CAP = 50
#: Eq 7's maximisers are protected from pruning for every lambda up to this.
LAMBDA_MAX = 1000.0

#: The columns of a Pareto map's table before its parameters.
PARETO_COLUMNS: tuple[str, ...] = (
    "cell",
    "member",
    "birth",
    *(f"d{i + 1}" for i in range(N_LEGS)),
    *MEASURE_COLUMNS,
)


def objectives(measures: np.ndarray) -> np.ndarray:
    """``(n, 3)``: ``y_T``, ``max_t y_t`` and ``-v`` of measures ``(n, 3)``, each to be maximised."""
    measures = np.asarray(measures, float)
    return np.column_stack([measures[:, 0], measures[:, 1], -measures[:, 2]])


def _within_cell_pairs(cells_sorted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every ordered pair ``(i, j)`` of positions of a cell-sorted array sharing a cell (``i == j`` too)."""
    _, starts, sizes = np.unique(cells_sorted, return_index=True, return_counts=True)
    size_of = np.repeat(sizes, sizes)
    start_of = np.repeat(starts, sizes)
    i = np.repeat(np.arange(len(cells_sorted)), size_of)
    # Position of each pair within its row i's block of size_of[i] partners.
    offset = np.arange(len(i)) - np.repeat(np.cumsum(size_of) - size_of, size_of)
    j = np.repeat(start_of, size_of) + offset
    return i, j


def beaten_in_cell(cells: np.ndarray, points: np.ndarray, birth: np.ndarray) -> np.ndarray:
    """Which rows another row of their cell beats: at least as good on every objective, and
    better on one or, on an exact tie, older (smaller ``birth``).

    The rows left are the front of each cell (one of each set of exact ties,
    the oldest). Vectorised over the pairs of rows that share a cell.

    Parameters
    ----------
    cells : numpy.ndarray
        ``(n,)`` cell of each row.
    points : numpy.ndarray
        ``(n, k)`` objectives to maximise (:func:`objectives`).
    birth : numpy.ndarray
        ``(n,)`` distinct integers ordering the rows by age.
    """
    cells = np.asarray(cells)
    points = np.asarray(points, float)
    birth = np.asarray(birth)
    order = np.lexsort((birth, cells))
    i, j = _within_cell_pairs(cells[order])
    p, b = points[order], birth[order]
    at_least = np.all(p[j] >= p[i], axis=1)
    better = np.any(p[j] > p[i], axis=1)
    beats = at_least & (better | (b[j] < b[i]))
    beaten = np.zeros(len(cells), bool)
    beaten[order] = np.bincount(i[beats], minlength=len(cells)) > 0
    return beaten


def eq7_maximisers(max_forward: np.ndarray, lateral_variance: np.ndarray, lambda_max: float) -> np.ndarray:
    """Indices of members that maximise ``max_forward - lambda * lateral_variance`` for each
    ``lambda`` in ``[0, lambda_max]``: one per stretch of ``lambda``, walking the upper convex
    hull of (``v``, ``max_t y_t``) from the highest ``max_t y_t`` towards lower ``v``.

    At ``lambda = 0`` the highest ``max_t y_t`` wins (the lower ``v`` among
    equals). From a maximiser ``c``, a member ``j`` with lower ``v`` overtakes
    it at ``lambda_j = (y_c - y_j) / (v_c - v_j)``; the walk moves to the one
    of smallest ``lambda_j`` (the lowest ``v`` among equals, the far end of an
    edge) until that ``lambda`` passes ``lambda_max``.
    """
    y = np.asarray(max_forward, float)
    v = np.asarray(lateral_variance, float)
    current = int(np.lexsort((v, -y))[0])
    kept = [current]
    while True:
        lower = np.flatnonzero(v < v[current])
        if len(lower) == 0:
            break
        # A gap in v too small for the quotient overflows to infinity: that member never overtakes.
        with np.errstate(over="ignore"):
            crossing = (y[current] - y[lower]) / (v[current] - v[lower])
        first = crossing.min()
        if first > lambda_max:
            break
        ties = lower[crossing == first]
        current = int(ties[np.argmin(v[ties])])
        kept.append(current)
    return np.array(kept, np.intp)


def protected_members(measures: np.ndarray, birth: np.ndarray, lambda_max: float = LAMBDA_MAX) -> np.ndarray:
    """Boolean mask of one cell's members that pruning keeps: the ``y_T`` maximiser (the oldest of
    equals) and :func:`eq7_maximisers` up to ``lambda_max``."""
    measures = np.asarray(measures, float)
    protected = np.zeros(len(measures), bool)
    if len(measures) == 0:
        return protected
    protected[np.lexsort((birth, -measures[:, 0]))[0]] = True
    protected[eq7_maximisers(measures[:, 1], measures[:, 2], lambda_max)] = True
    return protected


def prune(measures: np.ndarray, birth: np.ndarray, cap: int = FRONT_CAP) -> np.ndarray:
    """Boolean mask of the members of one cell that stay under the cap (all of them at or below it).

    Unprotected members go, lowest ``y_T`` first and the youngest first
    among equals, until ``cap`` remain or only protected ones.
    """
    keep = np.ones(len(measures), bool)
    excess = len(measures) - cap
    if excess <= 0:
        return keep
    protected = protected_members(measures, birth)
    candidates = np.flatnonzero(~protected)
    # Lowest y_T first; among equals the youngest (largest birth) first.
    order = np.lexsort((-np.asarray(birth)[candidates], np.asarray(measures)[candidates, 0]))
    keep[candidates[order[:excess]]] = False
    return keep


def eligible_members(measures: np.ndarray, valid: np.ndarray, null_performance: str) -> np.ndarray:
    """Which controllers may enter a Pareto map: valid with finite measures; with
    ``null_performance = "zero"`` also ``max_t y_t > 0`` (else no fitness of theirs exceeds 0)."""
    measures = np.asarray(measures, float)
    eligible = np.asarray(valid, bool) & np.all(np.isfinite(measures), axis=1)
    if null_performance == "zero":
        eligible &= measures[:, 1] > 0.0
    return eligible


class ParetoMapElites(BatchLoop):
    """The Pareto archive and its ask/tell loop, one batch at a time: the loop of
    :class:`ite.qd.map_elites.MapElites` (:class:`~ite.qd.map_elites.BatchLoop`), so that
    one build loop runs both.

    Parameters
    ----------
    seed : int
        Seed of selection, variation and the random controllers (the same
        stream as MAP-Elites', so that the tripod and the random start are
        the same controllers).
    settings : Settings, optional
        Simulation layout and MAP-Elites options (the fitness settings do
        not matter).
    """

    fitness_name = PARETO

    def __init__(self, seed: int, settings: Settings | None = None) -> None:
        super().__init__(seed, settings)
        self._members = _empty_members(self.n_params)

    def members(self) -> dict[str, np.ndarray]:
        """The members by cell, then birth: ``cell``, ``birth``, ``descriptor``, ``measures``, ``params``."""
        return {name: array.copy() for name, array in self._members.items()}

    def summary(self) -> dict[str, float]:
        """Members, occupied cells, coverage, and the original fitness's best and QD-score.

        ``elites`` counts members (what the build log records); ``qd_score``
        is the QD-score of the map extracted for the original fitness (in
        metres), ``best_fitness`` its best ``y_T``.
        """
        cells = self._members["cell"]
        distance = self._members["measures"][:, 0]
        eligible = distance > 0.0 if self._options.null_performance == "zero" else np.isfinite(distance)
        best_per_cell = np.zeros(0)
        if eligible.any():
            _, first = np.unique(cells[eligible], return_index=True)
            best_per_cell = np.maximum.reduceat(distance[eligible], first)
        occupied = np.unique(cells)
        return {
            "elites": len(cells),
            "cells": len(occupied),
            "coverage": len(occupied) / N_CELLS,
            "best_fitness": float(best_per_cell.max()) if len(best_per_cell) else float("nan"),
            "qd_score": float(np.sum(best_per_cell - self._options.qd_offset)),
        }

    # --- the loop ----------------------------------------------------------

    def _n_parents(self) -> int:
        return len(self._members["cell"])

    def _choose_parents(self, n: int) -> np.ndarray:
        """``n`` parents: a cell drawn uniformly among the occupied ones, then one of its members."""
        _, starts, sizes = np.unique(self._members["cell"], return_index=True, return_counts=True)
        cell = self._rng.integers(0, len(starts), size=n)
        member = self._rng.integers(0, sizes[cell])
        return self._members["params"][starts[cell] + member]

    def _insert_told(self, params: np.ndarray, evaluation: Evaluation, birth: np.ndarray) -> np.ndarray:
        measures = path_measures(evaluation)
        return self.insert(params, evaluation.descriptor, evaluation.valid, measures, birth)

    def insert(
        self,
        params: np.ndarray,
        descriptor: np.ndarray,
        valid: np.ndarray,
        measures: np.ndarray,
        birth: np.ndarray,
    ) -> np.ndarray:
        """Offer controllers to the archive; ``birth`` orders them after every member.

        Returns
        -------
        numpy.ndarray
            Per controller, relative to the archive before the call: -1 not
            eligible (:func:`eligible_members`), 0 not kept (beaten, or
            pruned by the cap), 1 kept in an occupied cell, 2 kept in a cell
            that was empty.
        """
        params = np.asarray(params, float)
        descriptor = np.asarray(descriptor, float)
        measures = np.asarray(measures, float)
        birth = np.asarray(birth, np.int64)
        n = len(params)
        if (
            params.shape != (n, self.n_params)
            or descriptor.shape != (n, N_LEGS)
            or measures.shape != (n, len(MEASURE_COLUMNS))
            or np.shape(valid) != (n,)
            or birth.shape != (n,)
        ):
            raise ValueError(
                f"expected {n} controllers of {self.n_params} parameters with descriptors (n, {N_LEGS}), "
                f"measures (n, 3), validity flags and births; got {params.shape}, {descriptor.shape}, "
                f"{measures.shape}, {np.shape(valid)} and {birth.shape}"
            )
        if len(self._members["birth"]) and n and birth.min() <= self._members["birth"].max():
            raise ValueError("newcomers must be born after every member")
        status = np.full(n, -1, np.int32)
        eligible = eligible_members(measures, valid, self._options.null_performance)
        if not eligible.any():
            return status
        rows = np.flatnonzero(eligible)
        newcomers = {
            "cell": cell_index(descriptor[rows]).astype(np.int64),
            "birth": birth[rows],
            "descriptor": descriptor[rows],
            "measures": measures[rows],
            "params": params[rows],
        }
        old = self._members
        touched = np.isin(old["cell"], newcomers["cell"])
        pool = {name: np.concatenate([old[name][touched], newcomers[name]]) for name in old}
        keep = ~beaten_in_cell(pool["cell"], objectives(pool["measures"]), pool["birth"])
        keep &= self._under_cap(pool, keep)
        # The untouched members stay sorted by (cell, birth) and share no cell with the kept pool, so the
        # pool's rows, sorted, go in at their cells' places: the sort of the whole archive, without it.
        rest = {name: old[name][~touched] for name in old}
        kept = {name: pool[name][keep] for name in old}
        order = np.lexsort((kept["birth"], kept["cell"]))
        at = np.searchsorted(rest["cell"], kept["cell"][order])
        self._members = {name: np.insert(rest[name], at, kept[name][order], axis=0) for name in old}
        kept_new = keep[touched.sum() :]
        was_occupied = np.isin(newcomers["cell"], old["cell"])
        status[rows] = np.where(kept_new, np.where(was_occupied, 1, 2), 0)
        return status

    @staticmethod
    def _under_cap(pool: dict[str, np.ndarray], keep: np.ndarray) -> np.ndarray:
        """Of the rows ``keep`` leaves, which the cap lets stay (True for rows already dropped)."""
        stays = np.ones(len(keep), bool)
        cells, counts = np.unique(pool["cell"][keep], return_counts=True)
        for cell in cells[counts > FRONT_CAP]:
            rows = np.flatnonzero(keep & (pool["cell"] == cell))
            stays[rows] = prune(pool["measures"][rows], pool["birth"][rows])
        return stays

    # --- checkpoints ---------------------------------------------------------

    def state(self) -> dict[str, Any]:
        """Everything a resumed run needs: evaluations, members and the generator state."""
        if self._asked is not None:
            raise RuntimeError("state() between ask() and tell(): the batch in flight would be lost")
        return {
            "evaluations": self._evaluations,
            **self.members(),
            "rng": json.dumps(self._rng.bit_generator.state),
        }

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from a :meth:`state` of a run with the same seed and settings."""
        if self._evaluations or len(self._members["cell"]):
            raise RuntimeError("restore() needs a fresh ParetoMapElites")
        members = {name: np.asarray(state[name]) for name in self._members}
        members["params"] = members["params"].astype(float).reshape(len(members["cell"]), -1)
        if members["params"].shape[1] != self.n_params:
            raise MapError(
                f"checkpoint members have {members['params'].shape[1]} parameters, expected {self.n_params}"
            )
        members["descriptor"] = members["descriptor"].astype(float).reshape(-1, N_LEGS)
        members["measures"] = members["measures"].astype(float).reshape(-1, len(MEASURE_COLUMNS))
        check_members(members, "checkpoint")
        self._members = {
            "cell": members["cell"].astype(np.int64),
            "birth": members["birth"].astype(np.int64),
            "descriptor": members["descriptor"],
            "measures": members["measures"],
            "params": members["params"],
        }
        self._rng.bit_generator.state = json.loads(str(state["rng"]))
        self._evaluations = int(state["evaluations"])

    def to_frame(self) -> pd.DataFrame:
        """The members as a Pareto map table (:data:`PARETO_COLUMNS`, then ``p1``..``pK``)."""
        return pareto_frame(**self._members)


#: The state entries of a Pareto build's checkpoint (:mod:`ite.qd.checkpoint`).
STATE_KEYS: tuple[str, ...] = ("evaluations", "cell", "birth", "descriptor", "measures", "params", "rng")


def _empty_members(k: int) -> dict[str, np.ndarray]:
    return {
        "cell": np.zeros(0, np.int64),
        "birth": np.zeros(0, np.int64),
        "descriptor": np.zeros((0, N_LEGS)),
        "measures": np.zeros((0, len(MEASURE_COLUMNS))),
        "params": np.zeros((0, k)),
    }


def member_index(cells: np.ndarray) -> np.ndarray:
    """0, 1, ... within each run of equal cells of a cell-sorted array."""
    cells = np.asarray(cells)
    if len(cells) == 0:
        return np.zeros(0, np.int64)
    starts = np.r_[0, np.flatnonzero(np.diff(cells)) + 1]
    sizes = np.diff(np.r_[starts, len(cells)])
    return np.arange(len(cells)) - np.repeat(starts, sizes)


def pareto_frame(
    cell: np.ndarray, birth: np.ndarray, descriptor: np.ndarray, measures: np.ndarray, params: np.ndarray
) -> pd.DataFrame:
    """A Pareto map table from members sorted by cell, then birth."""
    cell = np.asarray(cell, np.int64)
    columns: dict[str, np.ndarray] = {
        "cell": cell,
        "member": member_index(cell),
        "birth": np.asarray(birth, np.int64),
    }
    descriptor, measures, params = (np.asarray(a, float) for a in (descriptor, measures, params))
    for i in range(N_LEGS):
        columns[f"d{i + 1}"] = descriptor[:, i]
    for k, name in enumerate(MEASURE_COLUMNS):
        columns[name] = measures[:, k]
    for j in range(params.shape[1]):
        columns[f"p{j + 1}"] = params[:, j]
    return pd.DataFrame(columns)


def check_members(members: dict[str, np.ndarray], source: str) -> None:
    """Refuse members that break the archive's invariants: cells of their descriptors, sorted,
    one front per cell, within the cap."""
    cells, birth = members["cell"], members["birth"]
    descriptor, measures, params = members["descriptor"], members["measures"], members["params"]
    values = np.column_stack([descriptor, measures, params]) if len(cells) else np.zeros((0, 1))
    if not np.all(np.isfinite(values)):
        raise MapError(f"Pareto map {source} is damaged: missing or non-finite values")
    if np.any((descriptor < 0) | (descriptor > 1)) or np.any((params < 0) | (params > 1)):
        raise MapError(f"Pareto map {source} is damaged: descriptor or parameters outside [0, 1]")
    if np.any(measures[:, 2] < 0):
        raise MapError(f"Pareto map {source} is damaged: a negative lateral variance")
    if not len(cells):
        return
    order = np.lexsort((birth, cells))
    if (
        not np.array_equal(order, np.arange(len(cells)))
        or len(np.unique(birth)) != len(birth)
        or not np.array_equal(cells, cell_index(descriptor))
    ):
        raise MapError(
            f"Pareto map {source} is damaged: members are not sorted by cell and birth, births repeat, "
            "or cells are not those of the descriptors"
        )
    if beaten_in_cell(cells, objectives(measures), birth).any():
        raise MapError(f"Pareto map {source} is damaged: a member is beaten by another of its cell")
    if np.unique(cells, return_counts=True)[1].max() > FRONT_CAP and not _protected_only(members):
        raise MapError(f"Pareto map {source} is damaged: a cell holds more than {FRONT_CAP} members")


def _protected_only(members: dict[str, np.ndarray]) -> bool:
    """Whether every cell over the cap holds protected members only (the cap yields to them)."""
    cells, counts = np.unique(members["cell"], return_counts=True)
    for cell in cells[counts > FRONT_CAP]:
        rows = members["cell"] == cell
        if not protected_members(members["measures"][rows], members["birth"][rows]).all():
            return False
    return True
