"""One adaptation experiment's result: the document ``ite adapt`` and the workflow write.

:class:`AdaptationResult` is the one place that knows the document's
layout. The adaptation loop's :class:`~ite.adapt.mboa.Adaptation` and the
experiment's context (the map, the damage, the seed, the settings) make it
(:meth:`AdaptationResult.of`); the summary table, the videos and the
figures read it back (:meth:`AdaptationResult.read`). A document that is
not one raises :class:`ResultError`, naming the file and what is wrong.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ite.files import write_atomic

if TYPE_CHECKING:
    from ite.adapt.mboa import Adaptation, Trial
    from ite.qd.elites import ElitesMap
    from ite.settings import Settings


class ResultError(ValueError):
    """A file or document that is not an adaptation result, with what is wrong named."""


def _trial_record(trial: Trial) -> dict[str, Any]:
    measured = trial.measurement
    return {
        "index": trial.index,
        "cell": trial.cell,
        "descriptor": None if trial.descriptor is None else [float(v) for v in trial.descriptor],
        "measured_descriptor": [float(v) for v in measured.descriptor],
        "mu": trial.mu,
        "sigma": trial.sigma,
        "performance": measured.performance,
        "forward_distance": measured.forward_distance,
        "lateral_variance": measured.lateral_variance,
        "valid": measured.valid,
    }


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_optional_int(value: Any) -> bool:
    return value is None or _is_int(value)


#: What each field of the document must be; a document failing one is refused.
_CHECKS: dict[str, tuple[Any, str]] = {
    "method": (lambda v: isinstance(v, str), "a string"),
    "damage": (lambda v: isinstance(v, str), "a string"),
    "seed": (_is_int, "an integer"),
    "fitness": (lambda v: isinstance(v, dict) and isinstance(v.get("name"), str), "a mapping with a name"),
    "adaptation": (lambda v: isinstance(v, dict), "a mapping"),
    "simulation": (lambda v: isinstance(v, dict), "a mapping"),
    "reality_gap": (lambda v: isinstance(v, dict), "a mapping"),
    "map_seed": (_is_optional_int, "an integer or null"),
    "map_checksum": (lambda v: v is None or isinstance(v, str), "a string or null"),
    "map_size": (_is_int, "an integer"),
    "map_best_performance": (_is_number, "a number"),
    "trials": (lambda v: isinstance(v, list) and all(isinstance(t, dict) for t in v), "a list of mappings"),
    "iterations": (_is_int, "an integer"),
    "stopped_by": (lambda v: isinstance(v, str), "a string"),
    "best_trial": (_is_int, "an integer"),
    "best_cell": (_is_optional_int, "an integer or null"),
    "best_performance": (_is_number, "a number"),
    "best_valid": (lambda v: isinstance(v, bool), "true or false"),
    "best_params": (
        lambda v: v is None or (isinstance(v, list) and all(_is_number(x) for x in v)),
        "a list of numbers or null",
    ),
    "forward_distance": (_is_number, "a number"),
    "max_forward": (_is_number, "a number"),
    "lateral_variance": (_is_number, "a number"),
    "path": (
        lambda v: isinstance(v, list) and all(isinstance(p, list) and len(p) == 2 for p in v),
        "a list of [x, y] pairs",
    ),
}


@dataclass(frozen=True)
class AdaptationResult:
    """One adaptation experiment: what was adapted, how, and the answer.

    The fields are the document's keys, in its order. Performance, ``mu``
    and ``sigma`` are in the map's fitness and length unit.

    Attributes
    ----------
    method : str
        ``mboa``, ``none``, ``map-best`` or ``random-map``.
    damage : str
        The damage, as ``leg-1`` or ``none``.
    seed : int
        The seed of the reality gap (and of random-map's draws).
    fitness : dict
        The map's fitness: ``name``, ``w_distance``, ``w_variance``, ``length_unit``.
    adaptation, simulation, reality_gap : dict
        The settings the experiment ran with.
    map_seed : int or None
        The map's MAP-Elites seed (None for a map not read from a file).
    map_checksum : str or None
        The map file's SHA-256 (None for a map not read from a file).
    map_size : int
        Elites in the map.
    map_best_performance : float
        The map's best fitness.
    trials : tuple of dict
        Per trial: ``index`` (from 1), ``cell``, ``descriptor``,
        ``measured_descriptor``, ``mu``, ``sigma``, ``performance``,
        ``forward_distance``, ``lateral_variance``, ``valid`` (``cell``,
        ``descriptor``, ``mu`` and ``sigma`` are null for the tripod of
        ``none``).
    iterations : int
        Trials run.
    stopped_by : str
        ``ratio``, ``max_trials`` or ``single``.
    best_trial, best_cell, best_performance, best_valid :
        The answer: the best valid trial (the best of all when none is valid).
    best_params : list of float or None
        The answer's gait parameters, with which it can be replayed on the
        same robot (``ite video --result``).
    forward_distance, max_forward : float
        The answer's ``y_T`` and ``max_t y_t`` (m).
    lateral_variance : float
        The answer's ``(1/T) sum_t x_t^2`` (m^2), eq 8.
    path : list of [x, y]
        The answer's body path in metres every 10 ms.
    """

    method: str
    damage: str
    seed: int
    fitness: dict[str, Any]
    adaptation: dict[str, Any]
    simulation: dict[str, Any]
    reality_gap: dict[str, Any]
    map_seed: int | None
    map_checksum: str | None
    map_size: int
    map_best_performance: float
    trials: tuple[dict[str, Any], ...]
    iterations: int
    stopped_by: str
    best_trial: int
    best_cell: int | None
    best_performance: float
    best_valid: bool
    best_params: list[float] | None
    forward_distance: float
    max_forward: float
    lateral_variance: float
    path: list[list[float]]

    @classmethod
    def of(
        cls, adaptation: Adaptation, elites: ElitesMap, damage: str, seed: int, settings: Settings
    ) -> AdaptationResult:
        """The result of ``adaptation``, run with ``elites`` on ``damage``'s robot for ``seed``."""
        best = adaptation.best
        measured = best.measurement
        return cls(
            method=adaptation.method,
            damage=damage,
            seed=int(seed),
            fitness={"name": elites.fitness, **elites.fitness_settings.as_dict()},
            adaptation=asdict(settings.adaptation),
            simulation=asdict(settings.simulation),
            reality_gap=asdict(settings.reality_gap),
            map_seed=elites.seed,
            map_checksum=elites.checksum,
            map_size=len(elites),
            map_best_performance=float(np.max(elites.performance)),
            trials=tuple(_trial_record(trial) for trial in adaptation.trials),
            iterations=len(adaptation.trials),
            stopped_by=adaptation.stopped_by,
            best_trial=best.index,
            best_cell=best.cell,
            best_performance=measured.performance,
            best_valid=measured.valid,
            best_params=None if best.params is None else [float(v) for v in best.params],
            forward_distance=measured.forward_distance,
            max_forward=measured.max_forward,
            lateral_variance=measured.lateral_variance,
            path=[[float(x), float(y)] for x, y in measured.path],
        )

    @property
    def variant(self) -> str:
        """The map's fitness, which names the IT&E variant: ``original`` or ``modified``."""
        return self.fitness["name"]

    def path_array(self) -> np.ndarray:
        """The answer's path as a ``(T, 2)`` array (m)."""
        return np.asarray(self.path, float)

    def to_dict(self) -> dict[str, Any]:
        """The document as a mapping, keys in the document's order."""
        document = {field.name: getattr(self, field.name) for field in fields(self)}
        document["trials"] = list(self.trials)
        return document

    def to_json(self) -> str:
        """The document's text: JSON indented by one space, no NaN, a final newline."""
        return json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n"

    @classmethod
    def from_dict(cls, document: Any) -> AdaptationResult:
        """The result a parsed document holds.

        Raises
        ------
        ResultError
            Naming every missing key, or the first key of the wrong kind.
        """
        if not isinstance(document, dict):
            raise ResultError(f"it is a JSON {type(document).__name__}, not an object")
        missing = [field.name for field in fields(cls) if field.name not in document]
        if missing:
            raise ResultError(f"it lacks {', '.join(missing)}")
        for key, (check, kind) in _CHECKS.items():
            if not check(document[key]):
                raise ResultError(f"its {key} is not {kind}: {document[key]!r}"[:200])
        return cls(**{**{f.name: document[f.name] for f in fields(cls)}, "trials": tuple(document["trials"])})

    @classmethod
    def from_json(cls, text: str) -> AdaptationResult:
        """The result a document's text holds (:meth:`from_dict`)."""
        try:
            document = json.loads(text)
        except json.JSONDecodeError as error:
            raise ResultError(f"it is not JSON: {error}") from None
        return cls.from_dict(document)

    @classmethod
    def read(cls, path: str | Path) -> AdaptationResult:
        """The result in the file ``path``.

        Raises
        ------
        ResultError
            ``"{path} is not an adaptation result: ..."``, whatever the fault.
        """
        path = Path(path)
        try:
            return cls.from_json(path.read_text())
        except (OSError, UnicodeDecodeError, ResultError) as error:
            reason = error.strerror if isinstance(error, OSError) and error.strerror else error
            raise ResultError(f"{path} is not an adaptation result: {reason}") from None

    def write(self, path: str | Path) -> None:
        """Write the document to ``path`` atomically (a reader never sees half of it)."""
        write_atomic(Path(path), self.to_json())
