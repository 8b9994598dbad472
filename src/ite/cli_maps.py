"""The ``ite`` commands of maps: build-map, extract-map, upgrade-map, ship-map, check-maps, shipped."""

from __future__ import annotations

import argparse
from pathlib import Path

from ite.cli_base import CliError, _add_backend, _non_negative_int, _positive_int, _settings

# --- build-map ---------------------------------------------------------------


def _add_build_map(sub: argparse._SubParsersAction) -> None:
    from ite.qd.identity import KINDS

    p = sub.add_parser("build-map", help="build a behaviour-performance map with MAP-Elites (phase 1)")
    p.add_argument(
        "--fitness",
        required=True,
        choices=KINDS,
        help="fitness the elites compete on; pareto: one archive of fronts that serves both (extract-map)",
    )
    p.add_argument(
        "--evaluations", required=True, type=_positive_int, metavar="N", help="budget, tripod included"
    )
    p.add_argument("--seed", required=True, type=_non_negative_int, metavar="S")
    p.add_argument(
        "-o",
        "--out",
        required=True,
        type=Path,
        metavar="DIR",
        help="output directory (map.csv, log.csv); checkpoints go to its sibling DIR.checkpoint",
    )
    p.add_argument(
        "--threads", type=_positive_int, default=1, metavar="T", help="simulation threads (any T, same map)"
    )
    p.add_argument(
        "--checkpoint-every",
        type=_positive_int,
        metavar="K",
        help="evaluations between checkpoints (default: map_elites.checkpoint_every of the config)",
    )
    p.add_argument("--config", type=Path, metavar="FILE", help="config (simulation, fitness, map_elites)")
    _add_backend(p)
    p.add_argument("--overwrite", action="store_true", help="replace a finished map in DIR")
    p.set_defaults(run=_run_build_map)


def _run_build_map(args: argparse.Namespace) -> int:
    from ite.qd.map_build import build_map
    from ite.qd.maps import MapError

    settings = _settings(args)
    try:
        frame = build_map(
            args.fitness,
            args.evaluations,
            args.seed,
            args.out,
            settings,
            threads=args.threads,
            checkpoint_every=args.checkpoint_every,
            overwrite=args.overwrite,
        )
    except MapError as error:
        raise CliError(str(error)) from None
    except OSError as error:  # e.g. a full disk while writing the map or a checkpoint
        raise CliError(f"cannot write the map in {args.out}: {error.strerror or error}") from None
    attrs = frame.attrs
    if args.fitness == "pareto":
        print(
            f"Pareto map written to {args.out / 'map.csv'}: {attrs['elites']} members in {attrs['cells']} "
            f"cells ({attrs['coverage']:.1%}), best y_T {attrs['best_fitness']:.4g} m"
        )
        return 0
    print(
        f"map written to {args.out / 'map.csv'}: {attrs['elites']} elites "
        f"({attrs['coverage']:.1%} of cells), best fitness {attrs['best_fitness']:.4g}"
    )
    return 0


# --- extract-map -------------------------------------------------------------


def _add_extract_map(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "extract-map",
        help="write the map of one fitness that a Pareto map (build-map --fitness pareto) holds",
    )
    p.add_argument("pareto", type=Path, metavar="PARETO", help="Pareto map directory, map.csv or .map.csv.gz")
    p.add_argument("--fitness", required=True, choices=("original", "modified"), help="the map's fitness")
    p.add_argument("--w-distance", type=float, metavar="W", help="eq 7's w_d (default: the config's, 0.6)")
    p.add_argument("--w-variance", type=float, metavar="W", help="eq 7's w_v (default: the config's, 0.4)")
    p.add_argument(
        "--length-unit", metavar="UNIT", help="eq 7's unit: m, dm, cm, mm or units per metre (default: m)"
    )
    p.add_argument("--config", type=Path, metavar="FILE", help="config whose fitness section is the default")
    p.add_argument("-o", "--out", required=True, type=Path, metavar="DIR", help="output map directory")
    p.add_argument("--overwrite", action="store_true", help="replace a finished map in DIR")
    p.set_defaults(run=_run_extract_map)


def _run_extract_map(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from ite.qd.extraction import write_extracted_map
    from ite.qd.map_build import check_entries
    from ite.qd.maps import LOG_FILE, MAP_FILE, MapError
    from ite.settings import FitnessSettings

    fitness = _settings(args).fitness
    given = {
        "w_distance": args.w_distance,
        "w_variance": args.w_variance,
        "length_unit": _unit_argument(args.length_unit),
    }
    fitness = FitnessSettings(**{**asdict(fitness), **{k: v for k, v in given.items() if v is not None}})
    if args.fitness == "original" and any(v is not None for v in given.values()):
        raise CliError("--w-distance, --w-variance and --length-unit set eq 7, the modified fitness's")
    try:
        check_entries(args.out, {MAP_FILE, LOG_FILE}, "output directory")
        if (args.out / MAP_FILE).exists() and not args.overwrite:
            raise MapError(f"{args.out / MAP_FILE} already holds a map; pass --overwrite to replace it")
        frame = write_extracted_map(args.pareto, args.fitness, args.out, fitness)
    except MapError as error:
        raise CliError(str(error)) from None
    except OSError as error:
        raise CliError(f"cannot write the map in {args.out}: {error.strerror or error}") from None
    attrs = frame.attrs
    print(
        f"{args.fitness} map extracted from {attrs['source']} into {args.out / MAP_FILE}: "
        f"{attrs['elites']} elites ({attrs['coverage']:.1%} of cells), "
        f"best fitness {attrs['best_fitness']:.4g}"
    )
    return 0


def _unit_argument(text: str | None) -> str | float | None:
    """A ``--length-unit`` value: a number of units per metre, or a unit's name."""
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        return text


# --- upgrade-map -------------------------------------------------------------


def _add_upgrade_map(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "upgrade-map",
        help="rewrite a map of an older file format in the current one (re-evaluates its elites)",
    )
    p.add_argument("map", type=Path, metavar="DIR", help="map directory (or its map.csv)")
    p.add_argument("--threads", type=_positive_int, default=1, metavar="T", help="simulation threads")
    p.set_defaults(run=_run_upgrade_map)


def _run_upgrade_map(args: argparse.Namespace) -> int:
    from ite.qd.map_build import upgrade_map
    from ite.qd.maps import FORMAT_VERSION, MapError

    try:
        found, elites = upgrade_map(args.map, threads=args.threads)
    except MapError as error:
        raise CliError(str(error)) from None
    except OSError as error:
        raise CliError(f"cannot rewrite the map in {args.map}: {error.strerror or error}") from None
    if elites == 0 and found == FORMAT_VERSION:
        print(f"{args.map} already has format {FORMAT_VERSION}: nothing to do")
    else:
        print(
            f"{args.map}: format {found} -> {FORMAT_VERSION}, {elites} elites re-evaluated "
            "(descriptors and fitness reproduced exactly)"
        )
    return 0


# --- ship-map, check-maps ---------------------------------------------------------


def _add_ship_map(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "ship-map",
        help="compress finished maps into a shipped-map folder and record them in its manifest",
    )
    p.add_argument("maps", type=Path, nargs="+", metavar="DIR", help="map directories (map.csv and log.csv)")
    p.add_argument("--folder", type=Path, default=Path("maps"), help="shipped-map folder (default: maps)")
    p.add_argument("--built-by", default="", metavar="TEXT", help="where and how the maps were built")
    p.set_defaults(run=_run_ship_map)


def _run_ship_map(args: argparse.Namespace) -> int:
    from ite.qd.maps import MapError
    from ite.qd.shipped import ship, write_readme_table

    shipped = 0
    try:
        for directory in args.maps:
            try:
                entry = ship(directory, args.folder, args.built_by)
            except MapError as error:
                raise CliError(str(error)) from None
            except OSError as error:
                raise CliError(f"cannot write into {args.folder}: {error.strerror or error}") from None
            shipped += 1
            size = (args.folder / entry.map_archive).stat().st_size
            elites = entry.summary["elites"]
            print(f"{directory} -> {args.folder / entry.map_archive} ({size / 1e6:.2f} MB, {elites} elites)")
    finally:
        # Maps shipped before a failing one are in the manifest: the README's table follows it.
        if shipped and write_readme_table(args.folder):
            print(f"rewrote the table of {args.folder / 'README.md'}")
    return 0


def _add_check_maps(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check-maps", help="verify every map of a shipped-map folder (checksums and identities)"
    )
    p.add_argument("--folder", type=Path, default=Path("maps"), help="shipped-map folder (default: maps)")
    p.set_defaults(run=_run_check_maps)


def _run_check_maps(args: argparse.Namespace) -> int:
    from ite.qd.shipped import ShippedMapError, read_manifest, verify

    try:
        entries = read_manifest(args.folder)
        if not entries:
            raise CliError(f"{args.folder} has no {args.folder / 'manifest.json'}, or it lists no map")
        for entry in entries.values():
            verify(args.folder, entry)
            print(f"ok {entry.name}")
    except ShippedMapError as error:
        raise CliError(str(error)) from None
    print(f"{len(entries)} shipped maps verified")
    return 0


def _add_shipped(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("shipped", help="list the shipped maps as a table (variant, map seed, eq 7 reading)")
    p.add_argument("--variant", choices=("original", "modified", "pareto"), help="only maps of this fitness")
    p.add_argument("--map-seed", type=_non_negative_int, metavar="S", help="only maps of this map seed")
    p.add_argument(
        "--length-unit",
        metavar="UNIT",
        help="only maps that serve eq 7 in this unit: m, dm, cm, mm or units per metre (original: any)",
    )
    p.add_argument(
        "--folder", type=Path, help="shipped-map folder (default: maps/ here, else the repository's)"
    )
    p.set_defaults(run=_run_shipped)


def _run_shipped(args: argparse.Namespace) -> int:
    from ite.qd.shipped import ShippedMapError, default_folder, manifest_table, read_manifest, select

    folder = args.folder or default_folder()
    try:
        entries = read_manifest(folder)
        if not entries:
            raise CliError(f"{folder} has no {folder / 'manifest.json'}, or it lists no map")
        chosen = select(entries, args.variant, args.map_seed, args.length_unit)
    except ShippedMapError as error:
        raise CliError(str(error)) from None
    if not chosen:
        raise CliError(f"no map of {len(entries)} in {folder} matches; `ite shipped` lists them all")
    print(manifest_table(chosen), end="")
    print(f"{len(chosen)} of {len(entries)} shipped maps in {folder}")
    return 0
