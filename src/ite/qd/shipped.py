"""Shipped maps: expensive maps kept, compressed, in a folder of the repository.

A paper-scale map costs about 18 minutes of a 2-core machine; a shipped one
lets anyone rerun every adaptation experiment, table and figure from it. The
folder holds, per map, ``{name}.map.csv.gz`` and ``{name}.log.csv.gz`` (the
map file and its build log, gzip with no timestamp, so the same map gives the
same bytes) and one ``manifest.json``::

    {"format": 1, "maps": [{"name": ..., "identity": {...}, "map_sha256": ...,
      "archive_sha256": ..., "log_sha256": ..., "elites": ..., ...}, ...]}

``name`` is the identity's hashed name (:meth:`ite.qd.identity.MapIdentity.name`),
whatever name a study gives the map. A map is restored only when its identity
equals the one asked for, its archives' checksums match the manifest, and the
map file inside checks out (:func:`verify`): its own checksum, the identity
its metadata records, the robot model it was built for, and the MuJoCo
release it was built with (the manifest records it: another release walks
differently). Anything else is refused with the reason, and nothing is
written.
"""

from __future__ import annotations

import gzip
import hashlib
import json
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ite.files import write_atomic
from ite.qd.identity import IdentityError, MapIdentity
from ite.qd.maps import LOG_FILE, MAP_FILE, MapError, check_identity, load_map, map_from_bytes, map_kind

if TYPE_CHECKING:
    from ite.qd.elites import ElitesMap
    from ite.settings import Settings

MANIFEST = "manifest.json"
MANIFEST_FORMAT = 1
MAP_SUFFIX = ".map.csv.gz"
LOG_SUFFIX = ".log.csv.gz"


class ShippedMapError(MapError):
    """A shipped map that cannot be used: damaged, of another identity, or missing."""


@dataclass(frozen=True)
class ShippedMap:
    """One entry of a manifest.

    Attributes
    ----------
    identity : MapIdentity
    map_sha256 : str
        The map file's own checksum (its ``# sha256`` line).
    archive_sha256, log_sha256 : str
        SHA-256 of the two compressed files.
    summary : dict
        Elites, coverage, best fitness, QD-score and the build's time, for a
        reader of the manifest; not checked.
    """

    identity: MapIdentity
    map_sha256: str
    archive_sha256: str
    log_sha256: str
    summary: Mapping[str, Any]

    @property
    def name(self) -> str:
        return self.identity.name()

    @property
    def map_archive(self) -> str:
        return self.name + MAP_SUFFIX

    @property
    def log_archive(self) -> str:
        return self.name + LOG_SUFFIX

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "identity": self.identity.as_dict(),
            "map_sha256": self.map_sha256,
            "archive_sha256": self.archive_sha256,
            "log_sha256": self.log_sha256,
            **self.summary,
        }


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _compress(data: bytes) -> bytes:
    # mtime=0 and no file name in the header: the same map always gives the same archive.
    return gzip.compress(data, compresslevel=9, mtime=0)


def read_manifest(folder: str | Path) -> dict[str, ShippedMap]:
    """The entries of ``folder/manifest.json`` by name; an empty dict where there is no manifest.

    Raises
    ------
    ShippedMapError
        A manifest that is not valid JSON of this format, or an entry whose
        name is not its identity's.
    """
    path = Path(folder) / MANIFEST
    if not path.exists():
        return {}
    try:
        document = json.loads(path.read_text())
        if document.get("format") != MANIFEST_FORMAT:
            raise ValueError(f"format {document.get('format')!r}, expected {MANIFEST_FORMAT}")
        entries = {}
        for item in document["maps"]:
            fixed = {"name", "identity", "map_sha256", "archive_sha256", "log_sha256"}
            entry = ShippedMap(
                identity=MapIdentity.from_dict(item["identity"]),
                map_sha256=str(item["map_sha256"]),
                archive_sha256=str(item["archive_sha256"]),
                log_sha256=str(item["log_sha256"]),
                summary={k: v for k, v in item.items() if k not in fixed},
            )
            if entry.name != item["name"]:
                raise ValueError(f"entry {item['name']!r} has the identity of {entry.name!r}")
            entries[entry.name] = entry
    except (OSError, ValueError, KeyError, TypeError, AttributeError, IdentityError) as error:
        raise ShippedMapError(f"shipped-map manifest {path} is unusable: {error}") from None
    return entries


def write_manifest(folder: str | Path, entries: Mapping[str, ShippedMap]) -> None:
    document = {
        "format": MANIFEST_FORMAT,
        "maps": [entries[name].as_dict() for name in sorted(entries)],
    }
    write_atomic(Path(folder) / MANIFEST, json.dumps(document, indent=1, sort_keys=True) + "\n")


TABLE_START = "<!-- maps table: start (ite ship-map writes this block from manifest.json) -->"
TABLE_END = "<!-- maps table: end -->"


def manifest_table(entries: Mapping[str, ShippedMap]) -> str:
    """The shipped maps as a markdown table, one row per map in name order.

    An original map is stored in metres and serves every unit and weighting
    of eq 7, so its unit and weights read "any". How long each took to build
    stays in the manifest (``build_seconds``): docs/performance.md is the one
    page that states durations.
    """
    rows = [
        "| map | variant | map seed | unit | eq 7 weights | elites | coverage | best fitness |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in sorted(entries):
        entry = entries[name]
        identity, summary = entry.identity, entry.summary
        fitness = identity.fitness
        unit = fitness.length_unit if fitness is not None else "m (any)"
        weights = f"{fitness.w_distance:g} / {fitness.w_variance:g}" if fitness is not None else "any"
        elites = f"{summary['elites']:,}"
        if identity.is_pareto:
            # A Pareto map's count is of members, several per cell.
            unit, weights, elites = "any", "any (a front per cell)", f"{elites} members"
        rows.append(
            f"| `{name}` | {identity.variant} | {identity.seed} | {unit} | {weights} | "
            f"{elites} | {100 * summary['coverage']:.1f}% | {summary['best_fitness']:.4g} |"
        )
    return "\n".join(rows) + "\n"


def write_readme_table(folder: str | Path) -> bool:
    """Rewrite the table between the markers of ``folder/README.md`` from the manifest.

    Returns False, and writes nothing, where the folder has no README with
    both markers (a folder of one's own need not have one).
    """
    readme = Path(folder) / "README.md"
    try:
        text = readme.read_text()
    except FileNotFoundError:
        return False
    if TABLE_START not in text or TABLE_END not in text:
        return False
    head, rest = text.split(TABLE_START, 1)
    _, tail = rest.split(TABLE_END, 1)
    table = manifest_table(read_manifest(folder))
    write_atomic(readme, f"{head}{TABLE_START}\n{table}{TABLE_END}{tail}")
    return True


def find(entries: Mapping[str, ShippedMap], identity: MapIdentity) -> ShippedMap | None:
    """The entry whose identity equals ``identity`` (the whole identity, not only its digest)."""
    entry = entries.get(identity.name())
    return entry if entry is not None and entry.identity == identity else None


def _read(folder: Path, file: str, expected: str, what: str) -> bytes:
    path = folder / file
    try:
        data = path.read_bytes()
    except OSError as error:
        raise ShippedMapError(
            f"shipped map {what} {path} cannot be read: {error.strerror or error}"
        ) from None
    if _sha256(data) != expected:
        raise ShippedMapError(
            f"shipped map {what} {path} is damaged: its SHA-256 does not match the manifest's "
            "(restore the file from git, or set shipped_maps.restore: false to build the map)"
        )
    try:
        return gzip.decompress(data)
    except (OSError, EOFError) as error:
        raise ShippedMapError(f"shipped map {what} {path} is damaged: {error}") from None


def verify(folder: str | Path, entry: ShippedMap) -> tuple[bytes, bytes]:
    """Check a shipped map through and through; return its map file's and build log's bytes.

    Raises
    ------
    ShippedMapError
        An archive that is missing or whose checksum differs from the
        manifest's; a map file that is damaged, whose metadata records
        another identity than the manifest's, or that was built for another
        robot model.
    """
    folder = Path(folder)
    built_with = entry.summary.get("mujoco")
    if built_with != mujoco_version():
        raise ShippedMapError(
            f"shipped map {entry.name} was built with MuJoCo {built_with}, and this is MuJoCo "
            f"{mujoco_version()}, whose walks differ: install the version pyproject.toml pins, or "
            "set shipped_maps.restore: false to build the map"
        )
    map_bytes = _read(folder, entry.map_archive, entry.archive_sha256, "archive")
    log_bytes = _read(folder, entry.log_archive, entry.log_sha256, "build log")
    try:
        frame = _frame(map_bytes, entry.identity, f"of shipped map {entry.name}", entry.identity.simulation)
    except MapError as error:
        raise ShippedMapError(str(error)) from None
    if frame.attrs["checksum"] != entry.map_sha256:
        raise ShippedMapError(f"shipped map {entry.name}: its map file is not the one the manifest records")
    try:
        check_identity(frame.attrs, entry.identity, "file", asked="the manifest's identity")
    except MapError as error:
        raise ShippedMapError(f"shipped map {entry.name}: {error}") from None
    return map_bytes, log_bytes


def _frame(raw: bytes, identity: MapIdentity, source: str, settings: Any = None, asked: Any = None) -> Any:
    """The map or Pareto map (as ``identity`` says) whose file content is ``raw``, checked."""
    if identity.is_pareto:
        from ite.qd.pareto_maps import pareto_from_bytes

        return pareto_from_bytes(raw, source, settings, asked)
    return map_from_bytes(raw, source, settings, asked)


def restore(folder: str | Path, entry: ShippedMap, directory: str | Path) -> Path:
    """Write a verified shipped map into the map directory ``directory``; returns the map file.

    Nothing is written unless :func:`verify` passes; the log is written
    first, so that a kill between the two leaves no map without its log.
    """
    map_bytes, log_bytes = verify(folder, entry)
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    write_atomic(directory / LOG_FILE, log_bytes)
    write_atomic(directory / MAP_FILE, map_bytes)
    return directory / MAP_FILE


def ship(directory: str | Path, folder: str | Path, built_by: str = "") -> ShippedMap:
    """Compress the map in ``directory`` into ``folder`` and add it to the manifest.

    Parameters
    ----------
    directory : str or Path
        A map directory (``map.csv`` and ``log.csv``) written by
        :func:`ite.qd.map_build.build_map`.
    folder : str or Path
        The shipped-map folder; created if missing.
    built_by : str
        Where and how it was built (commit, machine), kept in the manifest.

    Raises
    ------
    MapError
        A map that cannot be read or identified, or a log that is missing.
    """
    directory, folder = Path(directory), Path(folder)
    if map_kind(directory) == "pareto":
        from ite.qd.pareto_maps import load_pareto

        frame = load_pareto(directory)
    else:
        frame = load_map(directory)
    try:
        identity = MapIdentity.from_metadata(frame.attrs)
    except IdentityError as error:
        raise MapError(f"map {directory} cannot be shipped: {error}") from None
    try:
        map_bytes = (directory / MAP_FILE).read_bytes()
        log_bytes = (directory / LOG_FILE).read_bytes()
    except OSError as error:
        raise MapError(f"map {directory} cannot be shipped: {error.strerror or error}") from None
    archive, log = _compress(map_bytes), _compress(log_bytes)
    seconds = _build_seconds(log_bytes)
    summary = {
        "evaluations": int(frame.attrs["evaluations"]),
        "elites": int(frame.attrs["elites"]),
        "coverage": float(frame.attrs["coverage"]),
        "best_fitness": float(frame.attrs["best_fitness"]),
        "qd_score": float(frame.attrs["qd_score"]),
        "build_seconds": seconds,
        "built_by": built_by,
        "mujoco": mujoco_version(),
    }
    entry = ShippedMap(identity, frame.attrs["checksum"], _sha256(archive), _sha256(log), summary)
    folder.mkdir(parents=True, exist_ok=True)
    entries = read_manifest(folder)
    write_atomic(folder / entry.log_archive, log)
    write_atomic(folder / entry.map_archive, archive)
    entries[entry.name] = entry
    write_manifest(folder, entries)
    return entry


def mujoco_version() -> str:
    """The running MuJoCo's version: a shipped map is used only with the one it was built with."""
    import mujoco

    return mujoco.__version__


def _build_seconds(log_bytes: bytes) -> float:
    """The build's time: the sum of its batches' ``batch_s`` (0 for a log without batches)."""
    lines = log_bytes.decode().splitlines()
    if len(lines) < 2:
        return 0.0
    column = lines[0].split(",").index("batch_s")
    return round(sum(float(line.split(",")[column]) for line in lines[1:]), 1)


#: The repository's shipped-map folder, where the package runs from a clone (an editable install).
REPOSITORY_FOLDER = Path(__file__).resolve().parents[3] / "maps"


def default_folder() -> Path:
    """``maps/`` of the working directory if it has a manifest, else the repository's own."""
    here = Path("maps")
    return here if (here / MANIFEST).exists() else REPOSITORY_FOLDER


def select(
    entries: Mapping[str, ShippedMap],
    variant: str | None = None,
    map_seed: int | None = None,
    length_unit: str | float | None = None,
) -> dict[str, ShippedMap]:
    """The entries of that variant, map seed and length unit (None: any); an original map serves any unit.

    A unit given as text may be a name (``cm``) or a number (``"3.16"``, as a command line gives it).
    """
    from ite.settings import length_unit as canonical_unit

    if isinstance(length_unit, str):
        try:
            length_unit = float(length_unit)
        except ValueError:
            pass  # a name, which canonical_unit checks
    unit = None if length_unit is None else canonical_unit(length_unit)
    chosen = {}
    for name, entry in entries.items():
        identity = entry.identity
        if variant is not None and identity.variant != variant:
            continue
        if map_seed is not None and identity.seed != map_seed:
            continue
        if unit is not None and identity.fitness is not None and identity.fitness.length_unit != unit:
            continue
        chosen[name] = entry
    return chosen


def _differences(asked: MapIdentity, other: MapIdentity) -> list[str]:
    """What ``other`` sets otherwise than ``asked``, key by key, in words."""
    want, have = asked.as_dict(), other.as_dict()
    words = []
    for key in ("variant", "seed", "fitness", "simulation", "map_elites"):
        if want[key] == have[key]:
            continue
        if isinstance(want[key], dict) and isinstance(have[key], dict):
            for inner in sorted(set(want[key]) | set(have[key])):
                if want[key].get(inner) != have[key].get(inner):
                    words.append(f"{key}.{inner} {have[key].get(inner)!r}")
        else:
            words.append(f"{key} {have[key]!r}")
    return words


def nearest(entries: Mapping[str, ShippedMap], identity: MapIdentity, count: int = 3) -> list[str]:
    """The ``count`` shipped identities nearest ``identity`` (fewest keys apart), each with what differs."""
    ranked = sorted(
        ((len(_differences(identity, e.identity)), name) for name, e in entries.items()),
        key=lambda item: item,
    )
    return [
        f"{name} ({', '.join(_differences(identity, entries[name].identity))})" for _, name in ranked[:count]
    ]


def shipped_map(
    variant: str,
    map_seed: int,
    settings: Settings | None = None,
    *,
    folder: str | Path | None = None,
    **fitness: Any,
) -> ElitesMap:
    """The shipped map of that variant, map seed and settings, checked, as an :class:`ElitesMap`.

    Parameters
    ----------
    variant : str
        ``original`` or ``modified``.
    map_seed : int
    settings : Settings, optional
        The simulation and MAP-Elites settings the map was built with, and
        eq 7's; the paper's (``Settings()``) by default.
    folder : str or Path, optional
        The shipped-map folder: by default ``maps/`` of the working
        directory, else the repository's (:func:`default_folder`).
    **fitness
        ``w_distance``, ``w_variance``, ``length_unit`` (eq 7's settings) and
        ``function``, ``params``, ``version`` (a fitness function of the
        user's, docs/extending.md), replacing those of ``settings``. An
        original map, stored in metres, is read in the ``length_unit`` given.
        ``source="pareto"`` extracts the map, in memory, from the shipped
        Pareto map of that seed (:mod:`ite.qd.extraction`) instead of taking
        the dedicated one.

    Raises
    ------
    ShippedMapError
        No shipped map has that identity (the message lists the nearest
        ones), or the one that has it is damaged.
    """
    from ite.qd.elites import ElitesMap
    from ite.settings import FitnessSettings
    from ite.settings import Settings as _Settings
    from ite.sim.controller import n_params

    settings = settings or _Settings()
    source = fitness.pop("source", "dedicated")
    if source not in ("dedicated", "pareto"):
        raise ShippedMapError(f"shipped_map's source is 'dedicated' or 'pareto', not {source!r}")
    keys = {"w_distance", "w_variance", "length_unit", "function", "params", "version"}
    unknown = sorted(set(fitness) - keys)
    if unknown:
        raise ShippedMapError(
            f"shipped_map got {', '.join(unknown)}; the fitness keywords are {', '.join(sorted(keys))}"
        )
    wanted = FitnessSettings(**{**asdict(settings.fitness), **fitness})
    identity = MapIdentity.of(replace(settings, fitness=wanted), variant, map_seed)
    if source == "pareto":
        from ite.qd.extraction import check_servable

        check_servable(variant, wanted)
        identity = identity.pareto()
    folder = Path(folder) if folder is not None else default_folder()
    entries = read_manifest(folder)
    entry = find(entries, identity)
    if entry is None:
        near = nearest(entries, identity)
        listed = "; ".join(near) if near else f"{folder} ships none"
        raise ShippedMapError(
            f"no map in {folder} is the {'Pareto' if source == 'pareto' else variant} map of seed "
            f"{map_seed} with these settings; the "
            f"nearest: {listed}"
        )
    map_bytes, _ = verify(folder, entry)
    frame = _frame(map_bytes, identity, f"of shipped map {entry.name}", settings, identity)
    if source == "pareto":
        from ite.qd.extraction import extract_map

        frame = extract_map(frame, variant, wanted)
    elites = ElitesMap.from_frame(frame, n_params(settings.simulation.layout))
    return elites.in_unit(wanted.length_unit) if variant == "original" else elites
