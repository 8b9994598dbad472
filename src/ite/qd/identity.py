"""What a map depends on, and nothing else: :class:`MapIdentity`.

A map is fixed by its variant, its map seed, the ``simulation`` section
(backend included), the ``map_elites`` section (less ``checkpoint_every``,
which changes no map) and, for the modified fitness only, the eq 7 weights
and the length unit and, when the config names a fitness function of its
own for the modified arm, that function's name, params and version (absent
otherwise, so that every eq 7 map keeps its digest). The original fitness
(distance forward) ignores the weights, and its value in centimetres or
millimetres is its value in metres scaled, so its elites are the same in
every unit: an original map is built and stored in metres once and read in
the unit a study asks for
(:func:`ite.qd.elites.load_elites`).

The identity names the map's directory (:meth:`MapIdentity.name`), gives
the config sections its build job receives (:meth:`MapIdentity.sections`),
and is read back from a map file's metadata (:meth:`MapIdentity.from_metadata`)
to check that a shipped or restored map is the one asked for.

Two more kinds share it. A *Pareto map* (variant ``pareto``,
:mod:`ite.qd.pareto`) depends on no fitness at all: its identity is its
seed, simulation and map_elites settings. A map *extracted* from a Pareto
map (:mod:`ite.qd.extraction`) is an original or modified map whose
:attr:`MapIdentity.source` names that Pareto map, so that it is never taken
for the dedicated map of the same fitness and seed, nor the reverse.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

from ite.settings import FitnessSettings, MapElitesSettings, Settings, SimulationSettings

VARIANTS: tuple[str, ...] = ("original", "modified")
#: The variant of a Pareto map: one archive that serves both fitness functions.
PARETO = "pareto"
#: Every kind of map an identity describes.
KINDS: tuple[str, ...] = (*VARIANTS, PARETO)
#: The unit every original map is stored in.
STORED_UNIT = "m"


class IdentityError(ValueError):
    """Map metadata that does not describe a map this version can identify."""


def function_keys(recorded: Any) -> dict[str, Any]:
    """The :class:`FitnessSettings` keys of a map's ``fitness_function`` metadata item ({} when absent).

    The item is ``{"name", "params", "version"}``
    (:attr:`FitnessSettings.function_identity`).
    """
    if recorded is None:
        return {}
    if not isinstance(recorded, Mapping) or set(recorded) != {"name", "params", "version"}:
        raise IdentityError(f"the map's fitness_function metadata is unusable: {recorded!r}")
    return {"function": recorded["name"], "params": recorded["params"], "version": recorded["version"]}


@dataclass(frozen=True)
class MapIdentity:
    """One distinct map.

    Attributes
    ----------
    variant : str
        ``original``, ``modified`` or ``pareto``.
    seed : int
        The MAP-Elites seed.
    simulation : SimulationSettings
    map_elites : MapElitesSettings
        ``checkpoint_every`` is ignored (set to its default).
    fitness : FitnessSettings or None
        The eq 7 weights and length unit (and the user's fitness function,
        if any): None for the original variant, whose map does not depend
        on them, and for a Pareto map, which serves every weighting.
    source : str or None
        For a map extracted from a Pareto map, that Pareto map's name
        (:meth:`name`); None for a map MAP-Elites built for its fitness.
    """

    variant: str
    seed: int
    simulation: SimulationSettings
    map_elites: MapElitesSettings
    fitness: FitnessSettings | None = None
    source: str | None = None

    def __post_init__(self) -> None:
        if self.variant not in KINDS:
            # The variant is named by its fitness: the same word in every message.
            raise IdentityError(f"unknown fitness {self.variant!r}; expected one of {', '.join(KINDS)}")
        if (self.fitness is None) != (self.variant != "modified"):
            raise IdentityError(
                "the modified variant's identity needs its fitness settings, the original's and a "
                "Pareto map's none"
            )
        if self.source is not None and (self.variant == PARETO or not str(self.source).startswith(PARETO)):
            raise IdentityError(
                f"only an original or modified map is extracted, and from a Pareto map; got a {self.variant} "
                f"map extracted from {self.source!r}"
            )
        object.__setattr__(self, "seed", int(self.seed))
        # How often the build checkpoints changes no map, so it is no part of one.
        budget = asdict(self.map_elites) | {"checkpoint_every": MapElitesSettings.checkpoint_every}
        object.__setattr__(self, "map_elites", MapElitesSettings(**budget))

    @classmethod
    def of(cls, settings: Settings, variant: str, seed: int, source: str | None = None) -> MapIdentity:
        """The identity of the ``variant`` map with map seed ``seed`` that ``settings`` asks for.

        ``source`` names the Pareto map it is extracted from, if any.
        """
        fitness = settings.fitness if variant == "modified" else None
        return cls(variant, seed, settings.simulation, settings.map_elites, fitness, source)

    @property
    def is_pareto(self) -> bool:
        """Whether this is a Pareto map (:mod:`ite.qd.pareto`), not a map of one fitness."""
        return self.variant == PARETO

    def pareto(self) -> MapIdentity:
        """The identity of the Pareto map of the same seed, simulation and MAP-Elites settings."""
        return MapIdentity(PARETO, self.seed, self.simulation, self.map_elites)

    def _map_elites(self) -> dict[str, Any]:
        options = asdict(self.map_elites)
        del options["checkpoint_every"]
        return options

    def as_dict(self) -> dict[str, Any]:
        """The identity as JSON-ready data (what :attr:`digest` hashes)."""
        # FitnessSettings.as_dict names a function only when one is set: eq 7's digests stay.
        fitness = {} if self.fitness is None else self.fitness.as_dict()
        # Only an extracted map names a source: every dedicated map keeps its digest.
        source = {} if self.source is None else {"source": self.source}
        return {
            "variant": self.variant,
            "seed": self.seed,
            "fitness": fitness,
            "simulation": asdict(self.simulation),
            "map_elites": self._map_elites(),
            **source,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> MapIdentity:
        """Inverse of :meth:`as_dict`.

        Raises
        ------
        IdentityError
            A missing or unknown key, or a value the settings refuse.
        """
        try:
            fitness = dict(data["fitness"])
            return cls(
                variant=str(data["variant"]),
                seed=int(data["seed"]),
                simulation=SimulationSettings(**data["simulation"]),
                map_elites=MapElitesSettings(**data["map_elites"]),
                fitness=FitnessSettings(**fitness) if fitness else None,
                source=data.get("source"),
            )
        except (KeyError, TypeError, ValueError) as error:
            raise IdentityError(f"not a map identity: {error}") from None

    @property
    def digest(self) -> str:
        """First 16 hex digits of the SHA-256 of :meth:`as_dict` (sorted-key JSON)."""
        text = json.dumps(self.as_dict(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def name(self, plain: bool = False) -> str:
        """The map's directory name: the variant alone when ``plain``, else ``{variant}-seed{S}-{digest}``."""
        return self.variant if plain else f"{self.variant}-seed{self.seed}-{self.digest}"

    def fitness_settings(self) -> FitnessSettings:
        """The fitness settings the map is built with: an original map's are the defaults, in metres."""
        return self.fitness if self.fitness is not None else FitnessSettings(length_unit=STORED_UNIT)

    def settings(self) -> Settings:
        """Settings that build this map: its simulation, MAP-Elites and fitness; defaults elsewhere."""
        fitness = self.fitness_settings()
        return Settings(simulation=self.simulation, map_elites=self.map_elites, fitness=fitness)

    def sections(self) -> dict[str, Any]:
        """The config sections the map's build job receives (its Snakemake params)."""
        return {
            "simulation": asdict(self.simulation),
            "fitness": self.fitness_settings().as_dict(),
            "map_elites": self._map_elites(),
        }

    @classmethod
    def from_metadata(cls, metadata: Mapping[str, Any]) -> MapIdentity:
        """The identity of the map whose file metadata is ``metadata`` (:func:`ite.qd.maps.map_metadata`).

        Raises
        ------
        IdentityError
            Metadata that lacks an item, or an original map not stored in
            metres (built by an older version, per length unit).
        """
        try:
            variant = metadata["fitness"]
            weights = metadata["fitness_weights"]
            unit = metadata["length_unit"]
            options = dict(metadata["map_elites"]) | {"evaluations": metadata["evaluations"]}
            simulation = SimulationSettings(**metadata["simulation"])
            map_elites = MapElitesSettings(**options)
            seed = metadata["seed"]
        except (KeyError, TypeError, ValueError) as error:
            raise IdentityError(f"the map's metadata does not identify it: {error}") from None
        source = metadata.get("source")
        if variant in ("original", PARETO):
            if unit != STORED_UNIT:
                raise IdentityError(
                    f"an original map stored in {unit!r}; this version stores original maps in metres "
                    "and reads them in any unit: rebuild it"
                )
            return cls(variant, seed, simulation, map_elites, source=source)
        try:
            fitness = FitnessSettings(
                float(weights["w_distance"]),
                float(weights["w_variance"]),
                unit,
                **function_keys(metadata.get("fitness_function")),
            )
        except (KeyError, TypeError, ValueError) as error:
            raise IdentityError(f"the map's fitness settings are unusable: {error}") from None
        return cls(variant, seed, simulation, map_elites, fitness, source)
