"""Typed settings built from a config mapping, with the package's defaults.

Each section of the config file (``simulation``, ``reality_gap``,
``fitness``, ...) maps onto a frozen dataclass below. Unknown keys, wrong
types and out-of-range values raise :class:`ConfigError` naming the key.

The dataclass defaults are the source of every default of these sections.
Snakemake fills a config's missing keys from
``workflow/schemas/config.schema.yaml`` before any package code runs, so the
schema repeats them, and ``config/config.yaml`` (the paper's study) states
them again; ``tests/system/test_config.py`` fails when the three differ.
Keys only the workflow reads (``damages``, ``seeds``, ``figures``, ...)
have their defaults in the schema alone.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, get_type_hints

import yaml


class ConfigError(ValueError):
    """A config value or file that cannot be used, with the offending key named."""


def _positive(section: str, name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{section}.{name} must be a finite number > 0, got {value!r}")


#: Parameter layouts of the controller (``ite.sim.controller`` documents each):
#: defined here because the settings check them and the package's phases
#: import the settings, never the other way round.
LAYOUTS: tuple[str, ...] = ("36", "54")
#: The controller's and the recorder's interval (s): 100 samples a second.
SAMPLE_INTERVAL = 0.01

#: Physics engines an evaluation can run on.
BACKENDS: tuple[str, ...] = ("mujoco", "warp")


@dataclass(frozen=True)
class SimulationSettings:
    """How one evaluation is simulated.

    Attributes
    ----------
    timestep : float
        Physics step (s); must divide the 10 ms control and sampling interval.
    duration : float
        Length of one evaluation (s); a whole number of 10 ms samples.
    layout : str
        Controller parameter layout, ``"36"`` (original IT&E) or ``"54"``.
    backend : str
        The physics engine: ``"mujoco"``, MuJoCo's C library on the CPU
        (``mujoco.rollout``), or ``"warp"``, MuJoCo Warp, every gait of a
        batch stepped together on a GPU (or, slowly, the CPU). Part of a
        map's identity: the two agree closely, not bit for bit.
    """

    timestep: float = 0.01
    duration: float = 5.0
    layout: str = "36"
    backend: str = "mujoco"

    def __post_init__(self) -> None:
        _positive("simulation", "timestep", self.timestep)
        _positive("simulation", "duration", self.duration)
        ratio = SAMPLE_INTERVAL / self.timestep
        if abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError(
                f"simulation.timestep {self.timestep!r} must divide the 10 ms control interval "
                "(0.01, 0.005, 0.0025, 0.002, 0.001, ...)"
            )
        samples = self.duration / SAMPLE_INTERVAL
        if abs(samples - round(samples)) > 1e-9:
            raise ConfigError(f"simulation.duration {self.duration!r} must be a multiple of 0.01 s")
        if self.layout not in LAYOUTS:
            raise ConfigError(f"simulation.layout must be one of {list(LAYOUTS)}, got {self.layout!r}")
        if self.backend not in BACKENDS:
            raise ConfigError(f"simulation.backend must be one of {list(BACKENDS)}, got {self.backend!r}")

    @property
    def steps_per_sample(self) -> int:
        """Physics steps per 10 ms sample."""
        return round(SAMPLE_INTERVAL / self.timestep)

    @property
    def n_samples(self) -> int:
        """Samples of the path and contacts per evaluation (500 for 5 s)."""
        return round(self.duration / SAMPLE_INTERVAL)

    @property
    def n_steps(self) -> int:
        """Physics steps simulated: one more than the samples span, to record t = duration."""
        return self.n_samples * self.steps_per_sample + 1


@dataclass(frozen=True)
class RealityGap:
    """Ranges of the seeded physics perturbation (the "reality gap").

    Each relative range r scales a quantity by a factor drawn uniformly from
    [1 - r, 1 + r]; the heading is turned by an angle drawn uniformly from
    [-heading_deg, +heading_deg]. All zero reproduces the nominal robot.

    Attributes
    ----------
    friction : float
        Relative range of one factor on the sliding friction of every contact
        pair.
    mass : float
        Relative range of an independent factor on each geom's mass.
    gain : float
        Relative range of an independent factor on each actuator's stiffness.
    heading_deg : float
        Range of the initial heading error, degrees: the robot is turned, the
        frame in which paths are measured stays the nominal one.
    """

    friction: float = 0.2
    mass: float = 0.1
    gain: float = 0.1
    heading_deg: float = 5.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"reality_gap.{f.name} must be a finite number >= 0, got {value!r}")
        for name in ("friction", "mass", "gain"):
            if getattr(self, name) >= 1:
                raise ConfigError(f"reality_gap.{name} must be < 1 so that every factor stays positive")

    @classmethod
    def nominal(cls) -> RealityGap:
        """No perturbation at all."""
        return cls(friction=0.0, mass=0.0, gain=0.0, heading_deg=0.0)


#: Named length units of eq 7, in units per metre. Any other positive number
#: of units per metre is a unit too (:func:`length_unit`).
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "dm": 10.0, "cm": 100.0, "mm": 1000.0}
#: How close a number must be to a named unit's scale to be that unit.
_UNIT_RTOL = 1e-12


def length_unit(value: Any) -> str | float:
    """The canonical form of a length unit: a name of :data:`LENGTH_UNITS`, or units per metre.

    A number equal to a named unit's scale becomes that name, so that
    ``100`` and ``"cm"`` are one unit (one map identity); any other finite
    number > 0 stays a float.

    Raises
    ------
    ConfigError
        Text that names no unit, a bool, zero, a negative or non-finite number.
    """
    accepted = f"one of {', '.join(LENGTH_UNITS)} or a number of units per metre > 0"
    if isinstance(value, str):
        if value in LENGTH_UNITS:
            return value
        raise ConfigError(f"fitness.length_unit must be {accepted}, got {value!r}")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"fitness.length_unit must be {accepted}, got {value!r}")
    scale = float(value)
    if not (math.isfinite(scale) and scale > 0):
        raise ConfigError(f"fitness.length_unit must be {accepted}, got {value!r}")
    for name, named in LENGTH_UNITS.items():
        if math.isclose(scale, named, rel_tol=_UNIT_RTOL):
            return name
    return scale


def units_per_metre(unit: str | float) -> float:
    """``s``, how many of a length unit make a metre: 100 for ``cm``, 3.16 for 3.16."""
    unit = length_unit(unit)
    return LENGTH_UNITS[unit] if isinstance(unit, str) else unit


def unit_label(unit: str | float) -> str:
    """How a length unit is written on an axis: ``cm``, or ``1/3.16 m`` for 3.16 units per metre."""
    unit = length_unit(unit)
    return unit if isinstance(unit, str) else f"1/{unit:g} m"


@dataclass(frozen=True)
class FitnessSettings:
    """Weights of the modified fitness (eq 7) and the unit paths are measured in.

    The paper states no unit; the lateral penalty's weight relative to the
    distance term depends on it, since x^2 scales with the unit squared.
    With ``s`` units per metre, eq 7 is ``w_d s y - w_v s^2 v`` =
    ``w_d s (y - lambda v)`` with ``lambda = s w_v / w_d``
    (:attr:`penalty_weight`): the one number a modified map's elites depend on.

    Attributes
    ----------
    w_distance, w_variance : float
        ``w_d`` and ``w_v`` of eq 7 (paper: 0.6 and 0.4).
    length_unit : str or float
        A name of :data:`LENGTH_UNITS` or a number of units per metre; kept
        in canonical form (:func:`length_unit`).
    function : str or None
        A user's fitness in place of eq 7 for the modified arm,
        ``"module:attribute"`` (a module importable on ``sys.path``) or
        ``"path/to/file.py:attribute"`` (relative to the working directory);
        see :func:`ite.sim.fitness.resolve`. None (default): eq 7.
    params : dict or None
        Keyword arguments of ``function`` (JSON-ready values); ``{}`` when a
        function is set without them.
    version : str or None
        The user's version of ``function``, required with it: the map's
        identity records it, so changing it rebuilds the function's maps.
    """

    w_distance: float = 0.6
    w_variance: float = 0.4
    length_unit: str | float = "m"
    function: str | None = None
    # A mapping cannot be hashed: equal settings still hash equal without it.
    params: dict[str, Any] | None = field(default=None, hash=False)
    version: str | None = None

    def __post_init__(self) -> None:
        for name in ("w_distance", "w_variance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"fitness.{name} must be a finite number >= 0, got {value!r}")
        object.__setattr__(self, "length_unit", length_unit(self.length_unit))
        if self.function is None:
            for name in ("params", "version"):
                if getattr(self, name) is not None:
                    raise ConfigError(f"fitness.{name} is given without fitness.function, its function")
            return
        object.__setattr__(self, "params", _function_params(self.function, self.params))
        if not isinstance(self.version, str) or not self.version.strip():
            what = "is missing" if self.version is None else f"must be a string, got {self.version!r}"
            raise ConfigError(
                f"fitness.version of fitness function {self.function!r} {what}: the map's identity "
                'records it, so that a changed function is rebuilt (write it quoted, e.g. "1")'
            )

    def as_dict(self) -> dict[str, Any]:
        """The settings as plain data; ``function``, ``params`` and ``version`` only when a function is set.

        Without a function this is what the settings were before user
        functions existed, so that every map identity and job param of eq 7
        keeps its value.
        """
        data = asdict(self)
        if self.function is None:
            for name in ("function", "params", "version"):
                del data[name]
        return data

    @property
    def function_identity(self) -> dict[str, Any] | None:
        """``{"name", "params", "version"}`` of the user's function, or None for eq 7."""
        if self.function is None:
            return None
        return {"name": self.function, "params": dict(self.params or {}), "version": self.version}

    @property
    def unit_scale(self) -> float:
        """Factor from metres to the configured length unit (``s``, units per metre)."""
        return units_per_metre(self.length_unit)

    @property
    def penalty_weight(self) -> float:
        """``lambda = s w_v / w_d``: eq 7's penalty on 1 m^2 of lateral variance against 1 m forward.

        Infinite when ``w_d`` is 0 (the distance term is gone).
        """
        if self.w_distance == 0:
            return math.inf
        return self.unit_scale * self.w_variance / self.w_distance


def _function_params(function: str, params: Any) -> dict[str, Any]:
    """``params`` as a plain dict with string keys and JSON-ready values (a map's identity hashes them).

    Raises
    ------
    ConfigError
        Params that are not a mapping, a key that is not a string, or a
        value JSON cannot write, naming ``function``.
    """
    if not isinstance(function, str) or ":" not in function:
        raise ConfigError(
            f"fitness.function must be 'module:attribute' or 'path/to/file.py:attribute', got {function!r}"
        )
    if params is None:
        return {}
    if not isinstance(params, Mapping):
        raise ConfigError(
            f"fitness.params of fitness function {function!r} must be a mapping of keyword arguments, "
            f"got {params!r}"
        )
    bad = [key for key in params if not isinstance(key, str)]
    if bad:
        raise ConfigError(f"fitness.params of fitness function {function!r}: key {bad[0]!r} is not a string")
    try:
        return json.loads(json.dumps(dict(params), sort_keys=True, allow_nan=False))
    except (TypeError, ValueError) as error:
        raise ConfigError(
            f"fitness.params of fitness function {function!r} must hold finite numbers, strings, "
            f"booleans, lists and mappings: {error}"
        ) from None


#: Readings of the paper's "null" initial cell performance.
NULL_PERFORMANCE: tuple[str, ...] = ("empty", "zero")


@dataclass(frozen=True)
class MapElitesSettings:
    """MAP-Elites budget and bookkeeping (phase 1).

    Attributes
    ----------
    evaluations : int
        Total evaluations of the map, the tripod start included (paper: 300,000).
    random_init : int
        Random controllers evaluated right after the tripod (paper: 1000).
    batch_size : int
        Controllers evaluated per batch; never depends on the thread count, so
        the map is the same whatever the threads.
    checkpoint_every : int
        Evaluations between checkpoints.
    null_performance : str
        How the paper's "null" initial performance of a cell is read:
        ``"empty"`` (default) - a cell starts without an elite and takes any
        valid controller; ``"zero"`` - every cell starts at performance 0, so
        a controller enters only with a fitness above 0 (and above the
        occupant's).
    qd_offset : float
        Offset of the QD-score, in fitness units:
        ``qd_score = sum over elites of (fitness - qd_offset)``. Fitness can
        be negative (walking backwards, drifting sideways); an offset below
        every fitness seen keeps each new elite adding to the score.
    """

    evaluations: int = 300_000
    random_init: int = 1000
    batch_size: int = 256
    checkpoint_every: int = 10_000
    null_performance: str = "empty"
    qd_offset: float = -1.0

    def __post_init__(self) -> None:
        for name in ("evaluations", "batch_size", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise ConfigError(f"map_elites.{name} must be >= 1, got {getattr(self, name)!r}")
        if self.random_init < 0:
            raise ConfigError(f"map_elites.random_init must be >= 0, got {self.random_init!r}")
        if self.null_performance not in NULL_PERFORMANCE:
            raise ConfigError(
                f"map_elites.null_performance must be one of {list(NULL_PERFORMANCE)}, "
                f"got {self.null_performance!r}"
            )
        if not math.isfinite(self.qd_offset):
            raise ConfigError(f"map_elites.qd_offset must be a finite number, got {self.qd_offset!r}")


#: Scales on which M-BOA's Gaussian process can see performance.
GP_UNITS: tuple[str, ...] = ("metres", "fitness")


@dataclass(frozen=True)
class AdaptationSettings:
    """M-BOA hyperparameters (phase 2), as the paper sets them.

    Attributes
    ----------
    max_trials : int
        Trials on the damaged robot before giving up (paper: 30).
    stop_ratio : float
        Stop when the best observed performance reaches this share of the
        largest posterior mean (eq 11, paper: 0.9).
    length_scale : float
        Matern 5/2 kernel length scale rho (paper: 0.1).
    kappa : float
        UCB exploration weight (eq 6, paper: 0.05).
    noise : float
        Observation noise variance sigma_noise^2 (eq 4, paper: 0.01).
    fall_performance : float
        The most a trial whose gait falls counts for in the Gaussian process:
        it enters as ``min(measured, fall_performance)``. The paper does not
        say; 0 reads a fall as no progress, which keeps the model from
        proposing that gait again.
    gp_units : str
        The scale on which the Gaussian process, UCB and eq 11 see
        performance: ``"metres"`` (default) divides it by the fitness's
        length-unit factor, so that noise, kappa and the signal variance keep
        their meaning when the unit changes and only the fitness's shape
        does; ``"fitness"`` uses the raw fitness values. The two are the same
        in metres.
    """

    max_trials: int = 30
    stop_ratio: float = 0.9
    length_scale: float = 0.1
    kappa: float = 0.05
    noise: float = 0.01
    fall_performance: float = 0.0
    gp_units: str = "metres"

    def __post_init__(self) -> None:
        if self.max_trials < 1:
            raise ConfigError(f"adaptation.max_trials must be >= 1, got {self.max_trials!r}")
        for name in ("stop_ratio", "length_scale", "noise"):
            _positive("adaptation", name, getattr(self, name))
        if not (math.isfinite(self.kappa) and self.kappa >= 0):
            raise ConfigError(f"adaptation.kappa must be a finite number >= 0, got {self.kappa!r}")
        if not math.isfinite(self.fall_performance):
            raise ConfigError(
                f"adaptation.fall_performance must be a finite number, got {self.fall_performance!r}"
            )
        if self.gp_units not in GP_UNITS:
            raise ConfigError(f"adaptation.gp_units must be one of {list(GP_UNITS)}, got {self.gp_units!r}")


def _coerce(section: str, name: str, kind: Any, value: Any) -> Any:
    key = f"{section}.{name}"
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key} must be a number, got {value!r}")
        return float(value)
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key} must be an integer, got {value!r}")
        return value
    if kind is str:
        if isinstance(value, bool) or not isinstance(value, (str, int)):
            raise ConfigError(f"{key} must be a string, got {value!r}")
        return str(value)
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key} must be true or false, got {value!r}")
        return value
    return value


def section_from_mapping(cls: type, section: str, mapping: Any) -> Any:
    """Build the dataclass ``cls`` from ``mapping``, rejecting unknown keys."""
    if mapping is None:
        mapping = {}
    if not isinstance(mapping, dict):
        raise ConfigError(f"{section} must be a mapping of keys to values, got {mapping!r}")
    hints = get_type_hints(cls)
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(mapping) - known)
    if unknown:
        raise ConfigError(
            f"unknown key {section}.{unknown[0]}; known keys of {section}: {', '.join(sorted(known))}"
        )
    values = {k: _coerce(section, k, hints[k], v) for k, v in mapping.items()}
    return cls(**values)


#: Top-level keys of the workflow's config that the package itself does not
#: read (the workflow's schema checks them).
WORKFLOW_KEYS: tuple[str, ...] = (
    "variants",
    "damages",
    "seeds",
    "baselines",
    "map_seed",
    "map_seeds",
    "maps",
    "placebo",
    "scenarios",
    "scenarios_only",
    "statistics",
    "figures",
    "shipped_maps",
)


@dataclass(frozen=True)
class Settings:
    """Every setting the package reads from a config file."""

    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    reality_gap: RealityGap = field(default_factory=RealityGap)
    fitness: FitnessSettings = field(default_factory=FitnessSettings)
    map_elites: MapElitesSettings = field(default_factory=MapElitesSettings)
    adaptation: AdaptationSettings = field(default_factory=AdaptationSettings)

    @classmethod
    def from_mapping(cls, config: dict[str, Any] | None, strict: bool = True) -> Settings:
        """Settings from a parsed config.

        Parameters
        ----------
        config : dict
            The parsed config; missing sections and keys take their defaults.
        strict : bool
            Reject top-level keys that are neither a section of this class nor
            one of the workflow's own keys (:data:`WORKFLOW_KEYS`), so that a
            misspelt section is an error rather than silently ignored.
        """
        config = config or {}
        if not isinstance(config, dict):
            raise ConfigError("a config file must hold a mapping of sections")
        sections = {f.name for f in fields(cls)}
        if strict:
            unknown = sorted(set(config) - sections - set(WORKFLOW_KEYS))
            if unknown:
                raise ConfigError(
                    f"unknown config key {unknown[0]}; known keys: "
                    f"{', '.join(sorted(sections | set(WORKFLOW_KEYS)))}"
                )
        hints = get_type_hints(cls)
        return cls(**{name: section_from_mapping(hints[name], name, config.get(name)) for name in sections})

    def as_dict(self) -> dict[str, Any]:
        """Every section as plain data (the fitness section as :meth:`FitnessSettings.as_dict` gives it)."""
        return asdict(self) | {"fitness": self.fitness.as_dict()}


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that refuses a key given twice in one mapping.

    Plain YAML keeps the last of two equal keys, which would silently drop,
    say, the first of two scenarios of one name.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                line = key_node.start_mark.line + 1
                raise ConfigError(f"key {key!r} appears twice in one mapping (line {line})")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _load_unique(text: str) -> Any:
    """``yaml.safe_load`` that also refuses repeated keys."""
    loader = _UniqueKeyLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def read_config(path: str | Path) -> dict[str, Any]:
    """Parse a YAML config file safely (no arbitrary objects, no key given twice)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ConfigError(f"cannot read config file {path}: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"config file {path} is not UTF-8 text") from None
    try:
        data = _load_unique(text)
    except ConfigError as error:
        raise ConfigError(f"config file {path}: {error}") from None
    except yaml.YAMLError as error:
        where = getattr(error, "problem_mark", None)
        position = f" (line {where.line + 1}, column {where.column + 1})" if where is not None else ""
        problem = getattr(error, "problem", None) or str(error).splitlines()[0]
        raise ConfigError(f"config file {path} is not valid YAML: {problem}{position}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path} must hold a mapping of sections, not {type(data).__name__}")
    return data


def load_settings(path: str | Path | None = None) -> Settings:
    """Settings from a YAML config file, or the defaults when ``path`` is None."""
    if path is None:
        return Settings()
    return Settings.from_mapping(read_config(path))
