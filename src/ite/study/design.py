"""The study a config describes: its scenarios, map replicates, distinct maps and result paths.

Base and scenarios
------------------
A config without ``scenarios`` is one study, the base, with its results in
``results/``. With ``scenarios``, the study is the scenarios: each maps a
name (:data:`NAME`) to a partial config over :data:`SCENARIO_KEYS`, layered
on the base by :func:`layer` (a section's keys replace the base's one by
one; ``damages``, ``seeds`` and ``map_seeds`` replace the base's value), and
is a complete study of its own in ``results/scenarios/{name}/``. A scenario
may have no overrides at all.

Replicates
----------
``map_seeds`` = R builds R independent maps per variant, with map seeds
``map_seed .. map_seed + R - 1``; a scenario may set either, so that the
points where the claims are decided have more maps than the others. Every experiment of replicate r adapts
with replicate r's maps; experiments are paired across the variants by
(map seed, damage, seed). The first replicate's experiments keep the
historical paths (``{root}/adaptation/{variant}/{damage}/seed{S}.json``);
replicate r's others lie under ``{root}/adaptation/map-seed{r}/``.

Placebo
-------
A scenario with ``placebo: {map_seed: P}`` compares the original fitness
with itself: its second arm (the ``modified`` one, in every path and table)
adapts with the *original* maps of map seeds ``P .. P + R - 1`` instead of
modified ones, replicate ``r`` pairing original seed ``map_seed + r`` with
``P + r``. There is no true difference, so it shows what the rules say when
there is none. Its seeds must not overlap the first arm's.

Maps
----
A map depends on its variant, the eq 7 weights and the length unit (the
modified variant only: the original fitness ignores the weights and only
scales with the unit, so its maps are stored in metres and read in any
unit), the ``simulation`` and ``map_elites`` sections (not
``checkpoint_every``) and its map seed:
:class:`ite.qd.identity.MapIdentity`. Each distinct map is built once and
shared by every study that needs it, in ``results/maps/{name}/``:
:meth:`~ite.qd.identity.MapIdentity.name` names the base's first-replicate maps by their variant
alone (``results/maps/original``, as ever) and every other map
``{variant}-seed{S}-{h}``, with ``h`` the first 16 hex digits of the
SHA-256 of its identity. Distinct maps sharing a name would need a 64-bit
hash collision, and no name ends in ``.checkpoint`` (the build's
checkpoint directory) or lies inside another map's directory.

With ``maps: {source: pareto}`` a study's maps are extracted
(:mod:`ite.qd.extraction`) from one Pareto map per map seed
(:mod:`ite.qd.pareto`), itself a distinct map of the plan, named
``pareto-seed{S}-{h}``: every fitness and every weighting of a seed shares
it. The extracted maps are named as any other, their identity naming
their Pareto map, so they never share a directory with dedicated maps.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ite.qd.identity import MapIdentity
from ite.settings import ConfigError, Settings
from ite.sim.robot import DamageError, parse_damage

#: Top-level keys a scenario may set.
SCENARIO_KEYS: tuple[str, ...] = (
    "simulation",
    "reality_gap",
    "fitness",
    "map_elites",
    "adaptation",
    "damages",
    "seeds",
    "map_seed",
    "map_seeds",
    "maps",
    "placebo",
)
#: Keys whose value is a section of settings, layered key by key.
SECTIONS: tuple[str, ...] = ("simulation", "reality_gap", "fitness", "map_elites", "adaptation", "maps")
#: Where a study's maps come from (``maps.source``).
MAP_SOURCES: tuple[str, ...] = ("dedicated", "pareto")
#: What a scenario's name must look like: it becomes a directory name.
NAME = re.compile(r"^[a-z0-9][a-z0-9.-]*$")
RESULTS = "results"
VARIANTS: tuple[str, ...] = ("original", "modified")


def layer(base: Mapping[str, Any], overrides: Mapping[str, Any] | None) -> dict[str, Any]:
    """The base config with a scenario's overrides on top (neither is changed).

    A section (:data:`SECTIONS`) is merged key by key, so a scenario that
    sets ``adaptation.length_scale`` keeps the base's other ``adaptation``
    keys; any other key replaces the base's value. The result has no
    ``scenarios`` of its own.
    """
    merged = copy.deepcopy(dict(base))
    merged.pop("scenarios", None)
    for key, value in (overrides or {}).items():
        if key in SECTIONS:
            merged[key] = {**merged.get(key, {}), **copy.deepcopy(value)}
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def check_scenarios(scenarios: Any) -> dict[str, dict[str, Any]]:
    """The scenarios of a config as name -> overrides, or an error naming the first bad one.

    Checks the names (:data:`NAME`) and the keys (:data:`SCENARIO_KEYS`);
    a scenario of no overrides may be written ``name: {}`` or ``name:``.

    Raises
    ------
    ConfigError
        A name that does not match, a scenario that is not a mapping, a key
        no scenario may set (``variants`` among them), naming the scenario.
    """
    if scenarios is None:
        return {}
    if not isinstance(scenarios, Mapping):
        raise ConfigError(f"scenarios must map scenario names to partial configs, got {scenarios!r}")
    checked = {}
    for name, overrides in scenarios.items():
        if not isinstance(name, str) or not NAME.match(name):
            raise ConfigError(
                f"scenario name {name!r} must match {NAME.pattern} (lower-case letters, digits, "
                "'.' and '-', starting with a letter or digit)"
            )
        overrides = {} if overrides is None else overrides
        if not isinstance(overrides, Mapping):
            raise ConfigError(f"scenario {name!r} must be a mapping of config keys, got {overrides!r}")
        for key in overrides:
            if key == "variants":
                raise ConfigError(
                    f"scenario {name!r} changes variants: every scenario compares both variants "
                    "(original and modified); remove the key"
                )
            if key not in SCENARIO_KEYS:
                raise ConfigError(
                    f"scenario {name!r} sets {key!r}, which a scenario cannot set; it may set "
                    f"{', '.join(SCENARIO_KEYS)}"
                )
        for section in SECTIONS:
            if section in overrides and not isinstance(overrides[section], Mapping):
                raise ConfigError(f"scenario {name!r}: {section} must be a mapping of keys to values")
        checked[name] = dict(overrides)
    return checked


def only_scenarios(config: Mapping[str, Any]) -> dict[str, Any]:
    """The config's scenarios, less those ``scenarios_only`` leaves out (all where it is unset).

    ``scenarios_only`` names scenarios to run alone: a list, or one string of
    names separated by commas (as ``--config scenarios_only=unit-cm,unit-24``
    gives it), in any order; the study keeps the config's order.

    Raises
    ------
    ConfigError
        A name that is no scenario of the config (the message lists the known
        ones), an empty selection, or one given where the config has no scenarios.
    """
    scenarios = dict(config.get("scenarios") or {})
    chosen = config.get("scenarios_only")
    if chosen is None or chosen == "" or chosen == []:
        return scenarios
    names = [n.strip() for n in chosen.split(",")] if isinstance(chosen, str) else list(chosen)
    if not names or not all(isinstance(n, str) and n for n in names):
        raise ConfigError(f"scenarios_only must name scenarios, got {chosen!r}")
    if not scenarios:
        raise ConfigError(f"scenarios_only names {', '.join(names)}, but the config has no scenarios")
    unknown = [n for n in names if n not in scenarios]
    if unknown:
        raise ConfigError(
            f"scenarios_only names {', '.join(unknown)}, which {'is' if len(unknown) == 1 else 'are'} no "
            f"scenario of the config; its scenarios: {', '.join(scenarios)}"
        )
    return {name: overrides for name, overrides in scenarios.items() if name in names}


@dataclass(frozen=True)
class MapSpec:
    """One distinct map: its name, its identity (what builds it), and the studies that use it."""

    name: str
    identity: MapIdentity
    studies: tuple[str, ...] = ()

    @property
    def variant(self) -> str:
        return self.identity.variant

    @property
    def seed(self) -> int:
        return self.identity.seed

    @property
    def sections(self) -> dict[str, Any]:
        """The config sections its build job receives."""
        return self.identity.sections()

    @property
    def source(self) -> str | None:
        """The name of the Pareto map this map is extracted from; None for a map that is built."""
        return self.identity.source

    @property
    def directory(self) -> str:
        return f"{RESULTS}/maps/{self.name}"

    @property
    def path(self) -> str:
        return f"{self.directory}/map.csv"


@dataclass(frozen=True)
class Study:
    """One complete study: the base, or a scenario layered on it.

    Attributes
    ----------
    name : str
        The scenario's name; ``""`` for the base.
    root : str
        Where its results go: ``results`` or ``results/scenarios/{name}``.
    config : dict
        The layered config.
    settings : Settings
        Its package settings.
    map_seeds : tuple of int
        The map seeds of its replicates, the first first: each replicate's
        key, which pairs its two arms (the first arm's map seed).
    maps : dict
        ``(variant, map seed) -> map name``; in a placebo, the ``modified``
        arm's maps are original maps of other seeds.
    placebo : bool
        Whether the second arm is the original fitness again (:func:`placebo_seeds`).
    """

    name: str
    root: str
    config: dict[str, Any]
    settings: Settings
    map_seeds: tuple[int, ...]
    maps: dict[tuple[str, int], str] = field(default_factory=dict)
    placebo: bool = False

    @property
    def label(self) -> str:
        """How a person names it: the scenario's name, or ``base``."""
        return self.name or "base"

    @property
    def damages(self) -> list[str]:
        return list(self.config["damages"])

    @property
    def seeds(self) -> list[int]:
        return list(range(self.config["seeds"]))

    def sections(self, *names: str) -> dict[str, Any]:
        """The config sections a job reads, as its params (so that a change reruns it)."""
        # The fitness section names a function only when one is set, so eq 7's params stay.
        data = self.settings.as_dict()
        return {name: data[name] for name in names}

    def replicate(self, map_seed: int) -> str:
        """The path part of replicate ``map_seed``: empty for the first, ``map-seed{r}/`` for others."""
        return "" if map_seed == self.map_seeds[0] else f"map-seed{map_seed}/"

    def adaptation_dir(self, variant: str, map_seed: int) -> str:
        return f"{self.root}/adaptation/{self.replicate(map_seed)}{variant}"

    def baseline_dir(self, method: str, variant: str, map_seed: int) -> str:
        return f"{self.root}/baselines/{self.replicate(map_seed)}{method}/{variant}"

    def result_files(self, directory: str) -> list[str]:
        """The experiment files of one job's directory: ``{damage}/seed{S}.json`` for each damage and seed."""
        return [f"{directory}/{damage}/seed{seed}.json" for damage in self.damages for seed in self.seeds]


@dataclass(frozen=True)
class Plan:
    """Every study of a config and the distinct maps they need."""

    studies: tuple[Study, ...]
    maps: dict[str, MapSpec]
    scenarios: bool
    #: The base study's settings and layered config (what every scenario is layered on).
    base: Settings = field(default_factory=Settings)
    base_config: dict[str, Any] = field(default_factory=dict)

    def study(self, root: str) -> Study:
        for study in self.studies:
            if study.root == root:
                return study
        raise KeyError(f"no study has its results in {root}")


def _study_settings(config: Mapping[str, Any], label: str | None) -> Settings:
    """The settings of one study's layered config; errors name the scenario (``label``) if any."""
    prefix = f"{label}: " if label else ""
    try:
        settings = Settings.from_mapping(dict(config), strict=True)
        for damage in config["damages"]:
            parse_damage(damage)
    except (ConfigError, DamageError) as error:
        raise ConfigError(f"{prefix}{error}") from None
    for key, minimum in (("seeds", 1), ("map_seeds", 1), ("map_seed", 0)):
        value = config[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise ConfigError(f"{prefix}{key} must be an integer >= {minimum}, got {value!r}")
    return settings


def placebo_seeds(config: Mapping[str, Any], label: str | None = None) -> tuple[int, ...] | None:
    """The map seeds of a placebo's second arm (original maps), or None for a study that is no placebo.

    Raises
    ------
    ConfigError
        A ``placebo`` that is not ``{map_seed: P}`` with P an integer >= 0,
        or whose seeds overlap the first arm's.
    """
    placebo = config.get("placebo")
    if placebo is None:
        return None
    prefix = f"{label}: " if label else ""
    first = placebo.get("map_seed") if isinstance(placebo, Mapping) else None
    if not isinstance(placebo, Mapping) or set(placebo) != {"map_seed"}:
        raise ConfigError(
            f"{prefix}placebo must be {{map_seed: P}}, the second arm's first map seed; got {placebo!r}"
        )
    if isinstance(first, bool) or not isinstance(first, int) or first < 0:
        raise ConfigError(f"{prefix}placebo.map_seed must be an integer >= 0, got {first!r}")
    count, start = config["map_seeds"], config["map_seed"]
    seeds = tuple(range(first, first + count))
    arm = range(start, start + count)
    if set(seeds) & set(arm):
        raise ConfigError(
            f"{prefix}the placebo's original maps (map seeds {seeds[0]}-{seeds[-1]}) overlap the first "
            f"arm's ({arm[0]}-{arm[-1]}): a map compared with itself; set placebo.map_seed >= "
            f"{start + count} or <= {start - count}"
        )
    return seeds


def map_source(config: Mapping[str, Any], label: str | None = None) -> str:
    """``maps.source`` of a layered config: ``dedicated`` (the default) or ``pareto``."""
    maps = config.get("maps") or {}
    source = maps.get("source", "dedicated") if isinstance(maps, Mapping) else maps
    if source not in MAP_SOURCES:
        prefix = f"{label}: " if label else ""
        raise ConfigError(f"{prefix}maps.source must be one of {', '.join(MAP_SOURCES)}, got {source!r}")
    return source


def _extracted(identity: MapIdentity, label: str | None) -> MapIdentity:
    """The identity of the map ``identity`` describes, extracted from its seed's Pareto map instead."""
    from ite.qd.extraction import ExtractionError, check_servable

    try:
        check_servable(identity.variant, identity.fitness)
    except ExtractionError as error:
        prefix = f"{label}: " if label else ""
        raise ConfigError(f"{prefix}maps.source is pareto, but {error}") from None
    return replace(identity, source=identity.pareto().name())


def plan(config: Mapping[str, Any]) -> Plan:
    """The studies of a (schema-checked, defaults filled) config and their distinct maps.

    Raises
    ------
    ConfigError
        A bad scenario or a value the settings refuse, naming the scenario.
    """
    scenarios = check_scenarios(config.get("scenarios"))
    base = layer(config, None)
    base_settings = _study_settings(base, None)
    plain = {v: MapIdentity.of(base_settings, v, int(config["map_seed"])) for v in VARIANTS}
    if scenarios:
        layered = [(name, f"{RESULTS}/scenarios/{name}", layer(config, o)) for name, o in scenarios.items()]
    else:
        layered = [("", RESULTS, base)]
    studies, maps = [], {}
    users: dict[str, list[str]] = {}
    for name, root, study_config in layered:
        label = f"scenario {name!r}" if name else None
        settings = base_settings if not name else _study_settings(study_config, label)
        first = study_config["map_seed"]
        seeds = tuple(range(first, first + study_config["map_seeds"]))
        second = placebo_seeds(study_config, label)
        from_pareto = map_source(study_config, label) == "pareto"
        names = {}
        for variant in config["variants"]:
            for index, seed in enumerate(seeds):
                if second is not None and variant == "modified":
                    identity = MapIdentity.of(settings, "original", second[index])
                else:
                    identity = MapIdentity.of(settings, variant, seed)
                if from_pareto:
                    identity = _extracted(identity, label)
                    source = identity.source
                    maps.setdefault(source, MapSpec(source, identity.pareto()))
                    users.setdefault(source, []).append(name or "base")
                key = identity.name(plain=identity == plain[variant])
                maps.setdefault(key, MapSpec(key, identity))
                users.setdefault(key, []).append(name or "base")
                names[(variant, seed)] = key
        studies.append(Study(name, root, study_config, settings, seeds, names, second is not None))
    maps = {key: replace(spec, studies=tuple(dict.fromkeys(users[key]))) for key, spec in maps.items()}
    return Plan(tuple(studies), maps, bool(scenarios), base_settings, base)


def unavailable_maps(plan: Plan, shipped: set[str], exists: Callable[[MapSpec], bool]) -> str:
    """The maps of ``plan`` that are neither shipped nor built (``exists``), by study, in words ('' if none).

    For a run that may build no map (``shipped_maps.build: false``): says
    which map seeds each study asks for beyond what it can find.
    """
    absent = {name for name, spec in plan.maps.items() if name not in shipped and not exists(spec)}
    parts = []
    for study in plan.studies:
        # An extracted map that is absent needs its Pareto map only: that is what is lacking.
        needed = {plan.maps[name].source or name for name in study.maps.values() if name in absent}
        lacking = sorted({(plan.maps[name].variant, plan.maps[name].seed) for name in needed & absent})
        if lacking:
            seeds = ", ".join(f"{variant} seed {seed}" for variant, seed in lacking)
            parts.append(
                f"{study.label} (map seeds {study.map_seeds[0]}-{study.map_seeds[-1]}) lacks {seeds}"
            )
    return "; ".join(parts)
