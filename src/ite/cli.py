"""Command-line interface: ``ite <command> ...``.

Every command reports bad input as one line on stderr and exits with status 2
(usage errors) or 1 (bad files or values), never with a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from ite import __version__
from ite.cli_base import (
    MAX_RANDOM_GAITS,
    CliError,
    _add_backend,
    _check_damage,
    _int_in_range,
    _non_negative_int,
    _positive_int,
    _settings,
    write_output,
)
from ite.cli_maps import (
    _add_build_map,
    _add_check_maps,
    _add_extract_map,
    _add_ship_map,
    _add_shipped,
    _add_upgrade_map,
)

# --- export-model ---------------------------------------------------------


def _add_export_model(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("export-model", help="write the MJCF of the robot the evaluator simulates")
    p.add_argument("--damage", default="none", help="damage name (default: none)")
    p.add_argument("-o", "--out", "--output", dest="output", type=Path, help="output file (default: stdout)")
    p.add_argument("--config", type=Path, help="config file for the simulation settings")
    p.set_defaults(run=_run_export_model)


def _run_export_model(args: argparse.Namespace) -> int:
    from ite.sim.robot import export_xml

    settings = _settings(args)
    xml = export_xml(_check_damage(args.damage), settings.simulation.timestep)
    if args.output is None:
        sys.stdout.write(xml)
    else:
        write_output(args.output, xml)
    return 0


# --- evaluate ---------------------------------------------------------------


def read_params(path: Path) -> np.ndarray:
    """Gaits from a CSV or .npy file (:func:`ite.sim.controller.read_gaits`); a bad file is a CliError."""
    from ite.sim.controller import read_gaits

    try:
        return read_gaits(path)
    except ValueError as error:
        raise CliError(str(error)) from None


def _add_evaluate(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("evaluate", help="simulate gaits and print their descriptor and fitness")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--gait", choices=["tripod"], help="a reference gait")
    source.add_argument("--params", type=Path, metavar="FILE", help="CSV or .npy file, one gait per row")
    source.add_argument(
        "--random",
        type=_int_in_range(1, MAX_RANDOM_GAITS, f"an integer from 1 to {MAX_RANDOM_GAITS:,}"),
        metavar="N",
        help="N random gaits on the grid",
    )
    p.add_argument("--seed", type=_non_negative_int, default=0, help="seed of random gaits and reality gap")
    p.add_argument("--damage", default="none", help="damage name (default: none)")
    p.add_argument(
        "--reality-gap", action="store_true", help="perturb the physics with the seed's reality gap"
    )
    p.add_argument("--threads", type=_positive_int, default=1)
    _add_backend(p)
    p.add_argument("--json", action="store_true", help="print a JSON list and nothing else")
    p.add_argument("--config", type=Path, help="config file (simulation, reality_gap, fitness)")
    p.set_defaults(run=_run_evaluate)


# Random gaits draw from their own stream so that they never coincide with
# the reality-gap draw of the same seed.
RANDOM_GAIT_STREAM = 0x6A17


def _run_evaluate(args: argparse.Namespace) -> int:
    from ite.sim.controller import check_params, random_gaits, tripod
    from ite.sim.simulation import STATUS_NAMES, make_evaluator

    settings = _settings(args)
    layout = settings.simulation.layout
    damage = _check_damage(args.damage)
    if args.gait == "tripod":
        params = tripod(layout)[None, :]
    elif args.random is not None:
        params = random_gaits(np.random.default_rng([args.seed, RANDOM_GAIT_STREAM]), args.random, layout)
    else:
        try:
            params = check_params(read_params(args.params), layout)
        except ValueError as error:
            raise CliError(f"params file {args.params}: {error}") from None
    gap = settings.reality_gap if args.reality_gap else None
    with make_evaluator(damage, settings.simulation, gap, args.seed, threads=args.threads) as evaluator:
        result = evaluator.evaluate(params)
    columns = {
        "forward_distance": result.forward_distance.tolist(),
        "max_forward": result.max_forward.tolist(),
        "lateral_variance": result.lateral_variance.tolist(),
        "descriptor": result.descriptor.tolist(),
        "fitness_original": result.fitness("original", settings.fitness).tolist(),
        "fitness_modified": result.fitness("modified", settings.fitness).tolist(),
        "valid": result.valid.tolist(),
        "status": [STATUS_NAMES[int(code)] for code in result.status],
    }
    rows = [dict(zip(columns, values, strict=True)) for values in zip(*columns.values(), strict=True)]
    if args.json:
        json.dump(rows, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        for i, row in enumerate(rows):
            descriptor = " ".join(f"{v:.3f}" for v in row["descriptor"])
            print(
                f"gait {i}: forward_distance={row['forward_distance']:.4f} m "
                f"max_forward={row['max_forward']:.4f} m "
                f"lateral_variance={row['lateral_variance']:.6f} m^2 "
                f"descriptor=[{descriptor}] "
                f"fitness_original={row['fitness_original']:.4f} "
                f"fitness_modified={row['fitness_modified']:.4f} "
                f"valid={row['valid']} ({row['status']})"
            )
    return 0


# --- adapt -------------------------------------------------------------------

#: Methods of ``ite adapt``; kept in step with :data:`ite.adapt.experiments.METHODS` (a test checks).
ADAPT_METHODS: tuple[str, ...] = ("mboa", "none", "map-best", "random-map")


def _add_adapt(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "adapt",
        help="adapt to a damage with M-BOA on a map (or run a baseline) and write the trials as JSON",
    )
    p.add_argument(
        "--map", type=Path, required=True, metavar="PATH", help="map directory of build-map, or a .map.csv.gz"
    )
    p.add_argument("--damage", required=True, help="damage name, e.g. leg-1")
    p.add_argument(
        "--seed", type=_non_negative_int, required=True, help="seed of the reality gap (and random-map)"
    )
    p.add_argument("--method", choices=ADAPT_METHODS, default="mboa", help="default: mboa")
    p.add_argument("--config", type=Path, help="config file (simulation, reality_gap, adaptation)")
    p.add_argument("-o", "--out", type=Path, required=True, metavar="FILE", help="output JSON file")
    p.set_defaults(run=_run_adapt)


def _run_adapt(args: argparse.Namespace) -> int:
    from ite.adapt.experiments import experiment_result
    from ite.qd.elites import load_elites

    settings = _settings(args)
    damage = _check_damage(args.damage)
    try:
        elites = load_elites(args.map, settings)
    except (ValueError, OSError, KeyError) as error:
        raise CliError(f"cannot use map {args.map}: {error}") from None
    result = experiment_result(elites, damage, args.seed, settings, args.method)
    write_output(args.out, result.to_json())
    return 0


# --- video -------------------------------------------------------------------


def _size(text: str) -> tuple[int, int]:
    """An argparse type for WIDTHxHEIGHT."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT in pixels, e.g. 640x480, got {text!r}"
        ) from None
    return width, height


def _add_video(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("video", help="render a gait walking to an MP4 video (H.264)")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument(
        "--result",
        type=Path,
        metavar="FILE",
        help="an ite adapt result: its answer on its damaged, perturbed robot",
    )
    source.add_argument("--map", type=Path, metavar="DIR", help="a map directory; the elite of --cell")
    source.add_argument("--gait", choices=["tripod"], help="a reference gait")
    source.add_argument("--params", type=Path, metavar="FILE", help="CSV or .npy, one gait per row; --row")
    p.add_argument("--cell", type=_non_negative_int, metavar="C", help="the map cell whose elite walks")
    p.add_argument("--row", type=_non_negative_int, metavar="N", help="the row of --params (default 0)")
    p.add_argument("--damage", help="damage name (default: none; a result brings its own)")
    p.add_argument(
        "--seed",
        type=_non_negative_int,
        help="perturb the robot by this seed's reality gap, as ite adapt does (default: the nominal robot)",
    )
    p.add_argument("--config", type=Path, help="config file (simulation, reality_gap)")
    p.add_argument("--fps", type=int, default=25, help="frames per second, a divisor of 100 (default 25)")
    p.add_argument("--size", type=_size, default=(640, 480), metavar="WxH", help="default 640x480")
    p.add_argument("-o", "--out", type=Path, required=True, metavar="FILE", help="output MP4 file")
    p.set_defaults(run=_run_video)


def _video_subject(args: argparse.Namespace):
    """What ``ite video`` shows, from its arguments."""
    from ite.adapt.result import AdaptationResult, ResultError
    from ite.figures.video import Subject, result_subject
    from ite.sim.controller import check_params, tripod

    if args.result is not None:
        for flag in ("cell", "row", "damage", "seed"):
            if getattr(args, flag) is not None:
                raise CliError(f"--{flag} does not go with --result: the result fixes what it shows")
        try:
            result = AdaptationResult.read(args.result)
        except ResultError as error:
            raise CliError(f"{error} (ite adapt writes them)") from None
        try:
            subject = result_subject(result)
        except ValueError as error:
            raise CliError(
                f"{args.result} is not an adaptation result that can be replayed: {error}"
            ) from None
        _check_damage(subject.damage)
        return subject, result
    if args.cell is not None and args.map is None:
        raise CliError("--cell goes with --map")
    if args.row is not None and args.params is None:
        raise CliError("--row goes with --params")
    settings = _settings(args)
    damage = _check_damage(args.damage or "none")
    shown = f"{damage}, " + (f"seed {args.seed}'s robot" if args.seed is not None else "nominal robot")
    if args.map is not None:
        from ite.qd.maps import load_map

        if args.cell is None:
            raise CliError("--map needs --cell: the cell whose elite walks")
        try:
            frame = load_map(args.map, settings)
        except ValueError as error:
            raise CliError(f"cannot use map {args.map}: {error}") from None
        matches = np.flatnonzero(frame["cell"].to_numpy() == args.cell)
        if len(matches) == 0:
            raise CliError(f"cell {args.cell} is not in the map {args.map} ({len(frame)} elites)")
        params = frame.filter(regex=r"^p\d+$").to_numpy(float)[matches[0]]
        variant = frame.attrs["fitness"]
        title = f"{shown}; {variant} map, cell {args.cell}"
    elif args.gait == "tripod":
        params, variant, title = tripod(settings.simulation.layout), None, f"{shown}; tripod gait"
    else:
        gaits = read_params(args.params)
        row = args.row or 0
        if row >= len(gaits):
            raise CliError(f"--row {row} is out of range: {args.params} holds {len(gaits)} gaits")
        try:
            params = check_params(gaits[row], settings.simulation.layout)[0]
        except ValueError as error:
            raise CliError(f"params file {args.params}: {error}") from None
        variant, title = None, f"{shown}; gait {row} of {args.params.name}"
    gap = settings.reality_gap if args.seed is not None else None
    return Subject(params, damage, args.seed, settings.simulation, gap, variant, title), None


def _run_video(args: argparse.Namespace) -> int:
    from ite.figures.rendering import RenderingError
    from ite.figures.video import check_fps, check_size, replays, write_mp4
    from ite.files import why_unwritable

    try:
        check_fps(args.fps)
        check_size(args.size)
    except ValueError as error:
        raise CliError(str(error)) from None
    subject, result = _video_subject(args)
    if reason := why_unwritable(args.out):  # before any rendering; nothing is created
        raise CliError(reason)
    started = time.process_time()
    try:
        clip = subject.clip(args.fps, args.size)
    except (RenderingError, ValueError) as error:
        raise CliError(str(error)) from None
    if result is not None and not replays(result, clip):
        raise CliError(
            f"replaying {args.result} does not reproduce the walk it measured: it was made by another "
            "version of the robot or of MuJoCo"
        )
    try:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        write_mp4(clip.frames, args.out, args.fps)
    except OSError as error:
        raise CliError(f"cannot write {args.out}: {error.strerror or error}") from None
    cpu = time.process_time() - started
    print(f"wrote {args.out}: {len(clip.frames)} frames at {args.fps} fps, {cpu:.1f} s of CPU")
    return 0


# --- registry ----------------------------------------------------------------

#: One function per command, each adding its subparser. Commands of other
#: modules register here too.
COMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [
    _add_export_model,
    _add_evaluate,
    _add_build_map,
    _add_extract_map,
    _add_adapt,
    _add_upgrade_map,
    _add_ship_map,
    _add_check_maps,
    _add_shipped,
    _add_video,
]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit status 2, no traceback
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="ite", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for add in COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    from ite.settings import ConfigError
    from ite.sim.robot import DamageError
    from ite.sim.simulation import BackendUnavailable

    try:
        return int(args.run(args) or 0)
    except (CliError, ConfigError, DamageError, BackendUnavailable) as error:
        print(f"ite {args.command}: error: {error}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader went away (e.g. `| head`): not an error of ours
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print(f"ite {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
