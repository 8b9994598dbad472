"""The two fitness (performance) functions compared by the paper, and a user's own.

Both take paths of shape ``(..., T, 2)``: the body's (x, y) every 10 ms,
relative to the start, in the nominal start frame (y forward, x lateral), and
return one value per path (shape ``(...)``).

A config's ``fitness.function`` replaces eq 7 in the modified arm with a
function of the user's (:func:`resolve` finds it, :func:`user_fitness`
calls and checks it). :func:`score` is the one place every phase (the map
build, M-BOA's trials, the summary's documents) computes a fitness from a
path in metres and the fitness settings.

References
----------
.. [1] A. Albadin, C. Albitar and A. Jafar, "Modified IT and E Algorithm for Mobile Robot
   Self-Adaptation to Failure", Journal of Global Research in Computer Sciences 13(1),
   2022, doi:10.4172/2229-371X.13.1.005.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.util
import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ite.settings import FitnessSettings
from ite.sim.behaviour import forward_distance, lateral_variance, max_forward

#: Fitness names, as used on the CLI and in config (the study's "variants").
NAMES: tuple[str, ...] = ("original", "modified")


def original(xy: np.ndarray) -> np.ndarray:
    """Original IT&E performance: forward displacement at the end, ``y_T``."""
    return forward_distance(xy)


def modified(xy: np.ndarray, w_distance: float = 0.6, w_variance: float = 0.4) -> np.ndarray:
    """The paper's modified performance (eq 7-8).

    ``w_distance * max_t y_t - w_variance * (1/T) sum_t x_t^2``

    The second term is :func:`ite.sim.behaviour.lateral_variance`: the mean
    squared distance to the straight start-goal line x = 0, not the variance
    of x around its mean.
    """
    return w_distance * max_forward(xy) - w_variance * lateral_variance(xy)


def evaluate(name: str, xy: np.ndarray, w_distance: float = 0.6, w_variance: float = 0.4) -> np.ndarray:
    """The fitness called ``name`` (one of :data:`NAMES`) of paths ``xy``."""
    if name == "original":
        return original(xy)
    if name == "modified":
        return modified(xy, w_distance, w_variance)
    raise ValueError(f"unknown fitness {name!r}; expected one of {', '.join(NAMES)}")


class FitnessFunctionError(ValueError):
    """A user's fitness function that cannot be found, or whose values cannot be used; names the function."""


def _load_file(file: str, spec: str) -> object:
    """The module of a ``.py`` file, relative to the working directory (or absolute)."""
    path = Path(file).expanduser()
    resolved = path if path.is_absolute() else Path.cwd() / path
    if not resolved.is_file():
        raise FitnessFunctionError(
            f"fitness function {spec!r}: no file {resolved} (a .py path is read relative to the "
            "working directory, Snakemake's --directory in a workflow)"
        )
    # A name of its own per file, so that two files of one stem do not clash.
    name = "ite_user_fitness_" + hashlib.sha256(str(resolved.resolve()).encode()).hexdigest()[:12]
    module_spec = importlib.util.spec_from_file_location(name, resolved)
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module
    try:
        module_spec.loader.exec_module(module)
    except Exception as error:
        del sys.modules[name]
        raise FitnessFunctionError(
            f"fitness function {spec!r}: importing {resolved} failed: {error!r}"
        ) from error
    return module


@functools.cache
def resolve(spec: str) -> Callable[..., np.ndarray]:
    """The function a ``fitness.function`` value names.

    ``"package.module:attribute"`` imports a module found on ``sys.path``;
    ``"path/to/file.py:attribute"`` (a module part ending in ``.py``) loads
    that file, relative to the current working directory unless absolute.
    The attribute may be dotted (``"module:Class.method"``).

    Raises
    ------
    FitnessFunctionError
        The module or file cannot be imported, the attribute is missing or
        is not callable; the message names ``spec``.
    """
    module_part, _, attribute = spec.rpartition(":")
    if not module_part or not attribute:
        raise FitnessFunctionError(
            f"fitness function {spec!r} must be 'module:attribute' or 'path/to/file.py:attribute'"
        )
    if module_part.endswith(".py"):
        module = _load_file(module_part, spec)
    else:
        try:
            module = importlib.import_module(module_part)
        except ImportError as error:
            raise FitnessFunctionError(
                f"fitness function {spec!r}: module {module_part!r} cannot be imported ({error}); "
                "it must be on sys.path (PYTHONPATH), or name a .py file"
            ) from None
        except Exception as error:
            raise FitnessFunctionError(
                f"fitness function {spec!r}: importing {module_part!r} failed: {error!r}"
            ) from error
    target: object = module
    for part in attribute.split("."):
        if not hasattr(target, part):
            raise FitnessFunctionError(
                f"fitness function {spec!r}: {module_part!r} has no attribute {attribute!r}"
            )
        target = getattr(target, part)
    if not callable(target):
        raise FitnessFunctionError(f"fitness function {spec!r}: {attribute!r} is not callable")
    return target


#: The (function, params) pairs already called twice on the same paths in this process.
_CHECKED: set[tuple[str, str]] = set()


def _call(function: Callable[..., np.ndarray], xy: np.ndarray, settings: FitnessSettings) -> np.ndarray:
    """The function's values on a copy of ``xy`` (a function that writes into its input harms nothing)."""
    spec = settings.function
    try:
        values = function(np.array(xy, dtype=float, copy=True), **(settings.params or {}))
    except Exception as error:
        raise FitnessFunctionError(f"fitness function {spec!r} raised {error!r}") from error
    try:
        values = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as error:
        raise FitnessFunctionError(f"fitness function {spec!r} returned no numbers: {error}") from None
    expected = xy.shape[:-2]
    if values.shape != expected:
        raise FitnessFunctionError(
            f"fitness function {spec!r} returned shape {values.shape} for paths of shape {xy.shape}: "
            f"expected one value per path, shape {expected}"
        )
    bad = ~np.isfinite(values)
    if bad.any():
        raise FitnessFunctionError(
            f"fitness function {spec!r} returned {np.count_nonzero(bad)} NaN or infinite values of "
            f"{values.size} (the first at index {np.argwhere(bad)[0].tolist()})"
        )
    return values


def user_fitness(xy: np.ndarray, settings: FitnessSettings) -> np.ndarray:
    """The user's fitness (``settings.function``) of paths ``xy`` in metres, checked.

    The function gets ``xy`` of shape ``(..., T, 2)`` and ``settings.params``
    as keywords and must return ``(...)`` finite numbers. The first call of
    each function and params in a process (the map build's first batch, an
    experiment's first trial) calls it twice on the same paths and demands
    equal values: a map is a record of what a fitness gives, which a
    function that is not deterministic cannot be.

    Raises
    ------
    FitnessFunctionError
        Naming the function: it cannot be found, raises, returns the wrong
        shape, NaN or infinity, or two different answers to one question.
    """
    spec = settings.function
    function = resolve(spec)
    xy = np.asarray(xy, dtype=float)
    values = _call(function, xy, settings)
    key = (spec, json.dumps(settings.params, sort_keys=True))
    if key not in _CHECKED:
        again = _call(function, xy, settings)
        if not np.array_equal(values, again):
            raise FitnessFunctionError(
                f"fitness function {spec!r} is not deterministic: two calls on the same paths gave "
                f"{np.count_nonzero(values != again)} different values of {values.size}"
            )
        _CHECKED.add(key)
    return values


def score(name: str, xy: np.ndarray, settings: FitnessSettings | None = None) -> np.ndarray:
    """The fitness ``name`` of paths ``xy`` in metres, as ``settings`` define it.

    The one place a fitness is computed from a path.

    ``original``: ``y_T`` in the settings' length unit. ``modified``: eq 7
    in that unit, or, when ``settings.function`` is set, the user's
    function of the paths in metres, its values used as they are (the
    length unit and the eq 7 weights do not apply to it).
    """
    settings = settings or FitnessSettings()
    if name == "modified" and settings.function is not None:
        return user_fitness(xy, settings)
    return evaluate(name, np.asarray(xy) * settings.unit_scale, settings.w_distance, settings.w_variance)


def eq7_of_measures(
    max_forward: np.ndarray, lateral_variance: np.ndarray, settings: FitnessSettings | None = None
) -> np.ndarray:
    """Eq 7 from a path's two measures in metres, ``max_t y_t`` and ``v = mean_t x_t^2``.

    With ``s`` units per metre: ``w_d (s max_t y_t) - w_v (s^2 v)``, which is
    :func:`score`'s value on the path itself (to rounding; exactly for
    metres). A Pareto map's extraction (:mod:`ite.qd.extraction`) computes
    eq 7 so.
    """
    settings = settings or FitnessSettings()
    if settings.function is not None:
        raise FitnessFunctionError(
            f"fitness function {settings.function!r} is a function of the whole path, not of "
            "max_t y_t and the lateral variance"
        )
    s = settings.unit_scale
    return settings.w_distance * (s * np.asarray(max_forward, float)) - settings.w_variance * (
        s * s * np.asarray(lateral_variance, float)
    )
