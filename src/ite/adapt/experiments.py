"""Adaptation experiments: the damaged robot, the methods compared, one experiment's document.

An experiment is one method (:data:`METHODS`) run on one damaged robot,
perturbed by one seed's draw of the reality gap, with one map; every trial
is scored by the map's own fitness. Methods: ``mboa`` (:func:`ite.adapt.mboa.adapt`);
``none`` (the tripod gait, no adaptation); ``map-best`` (the map's best
elite, no learning); ``random-map`` (uniformly random elites, stopped by the
same criteria on a Gaussian process that only serves the stop rule).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ite.adapt.mboa import UCB, Adaptation, Measure, Measurement, RandomElites, Trial, adapt
from ite.adapt.result import AdaptationResult
from ite.qd.elites import ElitesMap
from ite.settings import AdaptationSettings, FitnessSettings

if TYPE_CHECKING:
    from ite.settings import Settings
    from ite.sim.simulation import Evaluator

METHODS: tuple[str, ...] = ("mboa", "none", "map-best", "random-map")

# The random-map baseline draws from its own stream of the seed, so that its
# choice of elites never coincides with the reality-gap draw of that seed.
RANDOM_MAP_STREAM = 0x4D42


# --- the damaged robot --------------------------------------------------------------------


class DamagedRobot:
    """Runs trials on one (damaged, perturbed) robot, scored by the map's fitness.

    Parameters
    ----------
    evaluator : ite.sim.simulation.Evaluator
        The damaged robot's evaluator.
    fitness : str
        The map's fitness name (``original`` or ``modified``).
    fitness_settings : FitnessSettings
        The map's fitness weights and length unit.
    """

    def __init__(self, evaluator: Evaluator, fitness: str, fitness_settings: FitnessSettings) -> None:
        self.evaluator = evaluator
        self.fitness = fitness
        self.fitness_settings = fitness_settings

    def __call__(self, params: np.ndarray) -> Measurement:
        result = self.evaluator.evaluate(np.asarray(params, dtype=float)[None, :])
        return Measurement(
            performance=float(result.fitness(self.fitness, self.fitness_settings)[0]),
            valid=bool(result.valid[0]),
            descriptor=result.descriptor[0],
            path=result.path[0],
            forward_distance=float(result.forward_distance[0]),
            max_forward=float(result.max_forward[0]),
            lateral_variance=float(result.lateral_variance[0]),
        )


# --- the methods --------------------------------------------------------------------------


def gp_scale(settings: AdaptationSettings, fitness_settings: FitnessSettings) -> float:
    """Fitness units per unit of M-BOA's Gaussian process.

    ``gp_units = "metres"``: the length unit's factor (100 in centimetres),
    so the model sees performance in metres; ``"fitness"``: 1. A user's
    fitness function has no length unit (it sees metres, its values are
    used as they are): 1 whatever ``gp_units`` says.
    """
    if fitness_settings.function is not None:
        return 1.0
    return fitness_settings.unit_scale if settings.gp_units == "metres" else 1.0


def single_trial(
    params: np.ndarray,
    measure: Measure,
    method: str,
    elites: ElitesMap | None = None,
    elite: int | None = None,
    performance_scale: float = 1.0,
) -> Adaptation:
    """One trial of ``params`` and no learning (the ``none`` and ``map-best`` baselines).

    With an ``elite`` of ``elites``, the trial records its cell, descriptor
    and the prior's prediction there (``mu = P(x)``, ``sigma = 1``, eq 2-3
    with t = 0, sigma in the Gaussian process's units times
    ``performance_scale``, as :func:`ite.adapt.mboa.adapt` records it).
    """
    measurement = measure(params)
    if elites is None or elite is None:
        trial = Trial(1, None, None, None, None, None, measurement, params)
    else:
        trial = Trial(
            1,
            elite,
            int(elites.cells[elite]),
            elites.descriptors[elite],
            float(elites.performance[elite]),
            1.0 * performance_scale,
            measurement,
            params,
        )
    return Adaptation(method=method, trials=(trial,), stopped_by="single")


def run_method(
    method: str,
    elites: ElitesMap,
    measure: Measure,
    settings: AdaptationSettings | None = None,
    seed: int = 0,
    layout: str = "36",
) -> Adaptation:
    """Run one of :data:`METHODS` on ``elites`` with trials from ``measure``.

    ``seed`` drives the ``random-map`` draw (its own stream of the seed);
    ``layout`` is the controller layout of the tripod that ``none`` plays.
    The Gaussian process sees performance on the scale ``settings.gp_units``
    names (:func:`gp_scale`).
    """
    settings = settings or AdaptationSettings()
    scale = gp_scale(settings, elites.fitness_settings)
    if method == "mboa":
        return adapt(elites, measure, settings, UCB(settings.kappa), method, scale)
    if method == "random-map":
        rng = np.random.default_rng([int(seed), RANDOM_MAP_STREAM])
        return adapt(elites, measure, settings, RandomElites(rng, len(elites)), method, scale)
    if method == "map-best":
        # Ties go to the first elite, as UCB's argmax over the prior does.
        best = int(np.argmax(elites.performance))
        return single_trial(elites.params[best], measure, method, elites, best, scale)
    if method == "none":
        from ite.sim.controller import tripod

        return single_trial(tripod(layout), measure, method)
    raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")


def run_experiment(
    elites: ElitesMap,
    damage: str,
    seed: int,
    settings: Settings,
    method: str = "mboa",
) -> Adaptation:
    """One adaptation experiment on the damaged robot with the seed's reality gap.

    The robot is ``damage`` perturbed by the draw of ``settings.reality_gap``
    for ``seed``; every trial is scored by the map's own fitness.
    """
    from ite.sim.simulation import make_evaluator

    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")
    with make_evaluator(damage, settings.simulation, settings.reality_gap, seed) as evaluator:
        robot = DamagedRobot(evaluator, elites.fitness, elites.fitness_settings)
        return run_method(method, elites, robot, settings.adaptation, seed, settings.simulation.layout)


def experiment_result(
    elites: ElitesMap, damage: str, seed: int, settings: Settings, method: str = "mboa"
) -> AdaptationResult:
    """Run one experiment (:func:`run_experiment`) and return its result."""
    adaptation = run_experiment(elites, damage, seed, settings, method)
    return AdaptationResult.of(adaptation, elites, damage, seed, settings)


def experiment_document(
    elites: ElitesMap, damage: str, seed: int, settings: Settings, method: str = "mboa"
) -> dict[str, Any]:
    """Run one experiment (:func:`run_experiment`) and return its JSON document as a mapping."""
    return experiment_result(elites, damage, seed, settings, method).to_dict()


def result_document(
    result: Adaptation,
    elites: ElitesMap,
    damage: str,
    seed: int,
    settings: Settings,
) -> dict[str, Any]:
    """The JSON document of an adaptation run, as a mapping (:class:`~ite.adapt.result.AdaptationResult`)."""
    return AdaptationResult.of(result, elites, damage, seed, settings).to_dict()
