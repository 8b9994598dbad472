"""What every ``ite`` command shares: its error type, argument types, the config, the output file."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path


class CliError(Exception):
    """A problem with the user's input, reported as one line and exit status 1."""


def _int_in_range(minimum: int, maximum: int | None, description: str) -> Callable[[str], int]:
    """An argparse type accepting integers from ``minimum`` to ``maximum`` (None: no bound)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum or (maximum is not None and value > maximum):
            raise argparse.ArgumentTypeError(f"expected {description}, got {text!r}")
        return value

    return parse


_positive_int = _int_in_range(1, None, "a positive integer")
_non_negative_int = _int_in_range(0, None, "an integer >= 0")
#: `evaluate` keeps every path in memory (about 11 kB a gait): a bound keeps
#: a typo from exhausting the machine.
MAX_RANDOM_GAITS = 100_000


def _settings(args: argparse.Namespace):
    """The settings of ``--config``, with ``--backend`` where the command has it.

    A config with ``scenarios`` (a workflow's study) gives its base settings;
    each scenario is still checked, so that a bad one is an error here too.
    """
    from dataclasses import replace

    from ite.settings import Settings, read_config

    path = getattr(args, "config", None)
    if path is None:
        settings = Settings()
    else:
        data = read_config(path)
        settings = Settings.from_mapping(data)
        _check_scenarios(data)
    backend = getattr(args, "backend", None)
    if backend is not None:
        settings = replace(settings, simulation=replace(settings.simulation, backend=backend))
    return settings


def _check_scenarios(data: dict) -> None:
    from ite.settings import ConfigError, Settings
    from ite.study.design import check_scenarios, layer

    for name, overrides in check_scenarios(data.get("scenarios")).items():
        try:
            Settings.from_mapping(layer(data, overrides))
        except ConfigError as error:
            raise ConfigError(f"scenario {name!r}: {error}") from None


def _add_backend(parser: argparse.ArgumentParser) -> None:
    from ite.settings import BACKENDS

    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        help="physics engine (default: simulation.backend of the config, else mujoco)",
    )


def _check_damage(name: str) -> str:
    from ite.sim.robot import parse_damage

    parse_damage(name)
    return name


def write_output(path: Path, text: str) -> None:
    """Write a command's output file atomically (:func:`ite.files.write_atomic`).

    Raises
    ------
    CliError
        When the file cannot be written; nothing is left behind then.
    """
    from ite.files import write_atomic

    if path.is_dir():
        raise CliError(f"cannot write {path}: it is a directory")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, text)
    except OSError as error:
        raise CliError(f"cannot write {path}: {error.strerror or error}") from None
