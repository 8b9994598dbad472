"""Building a map end to end: the budget loop, its log, checkpoints and output directory.

:func:`build_map` runs :class:`ite.qd.map_elites.MapElites` batch after batch
on the intact robot until the budget is spent, appends a line to the build
log after every batch, checkpoints every ``checkpoint_every`` evaluations
(:mod:`ite.qd.checkpoint`) and resumes from the last checkpoint when rerun
after a kill, ending with the same map. The output directory holds only a
map's files (:data:`ite.qd.maps.MAP_FILE`, :data:`ite.qd.maps.LOG_FILE`); the map
is written last, so a ``map.csv`` is always a finished map.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from ite.files import write_atomic
from ite.qd.checkpoint import (
    CHECKPOINT_ENTRIES,
    CHECKPOINT_FILE,
    LOCK_FILE,
    checkpoint_dir,
    lock_checkpoints,
    read_checkpoint,
    write_checkpoint,
)
from ite.qd.identity import IdentityError, MapIdentity
from ite.qd.map_elites import MapElites, path_measures
from ite.qd.maps import (
    FORMAT_VERSION,
    LOG_COLUMNS,
    LOG_FILE,
    MAP_FILE,
    MapError,
    check_compatible,
    format_log_row,
    log_text,
    map_frame,
    map_kind,
    map_path,
    read_map_file,
    save_map,
)
from ite.qd.pareto import ParetoMapElites
from ite.qd.pareto_maps import file_metadata, save_pareto
from ite.settings import FitnessSettings, Settings, SimulationSettings, section_from_mapping
from ite.sim.fitness import resolve

if TYPE_CHECKING:
    from ite.sim.simulation import Evaluator


# --- the output and checkpoint directories -------------------------------------------------


def check_entries(directory: Path, allowed: set[str] | frozenset[str], what: str) -> None:
    """Refuse a ``directory`` holding anything but regular files named in ``allowed``.

    Their temporary siblings (``.NAME.tmp``, left by a kill during a write)
    are allowed too. A missing directory passes.
    """
    if not directory.exists():
        return
    if not directory.is_dir():
        raise MapError(f"{what} {directory} exists and is not a directory")
    try:
        names = sorted(p.name for p in directory.iterdir())
    except OSError as error:
        raise MapError(f"cannot list {what} {directory}: {error.strerror or error}") from None
    temporary = {f".{name}.tmp" for name in allowed}
    # A directory or link under a map file's name is as foreign as any other file.
    foreign = [
        name
        for name in names
        if name not in allowed | temporary
        or (directory / name).is_symlink()
        or not (directory / name).is_file()
    ]
    if foreign:
        raise MapError(
            f"{what} {directory} holds files that are not a map's ({', '.join(foreign[:3])}); "
            "choose a new or empty directory"
        )


def _check_output(out: Path, overwrite: bool) -> None:
    check_entries(out, {MAP_FILE, LOG_FILE}, "output directory")
    existing = out / MAP_FILE
    if existing.exists():
        if map_kind(existing) is None:
            raise MapError(f"{existing} is not an ite map; choose a new or empty output directory")
        if not overwrite:
            raise MapError(f"{existing} already holds a finished map; pass --overwrite to replace it")


def _make_directory(path: Path, created: list[Path]) -> None:
    missing = []
    for parent in [path, *path.parents]:
        if parent.exists():
            break
        missing.append(parent)
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as error:
        raise MapError(f"cannot write to {path}: {error.strerror or error}") from None
    finally:
        created.extend(p for p in reversed(missing) if p.exists())


def _remove_created(created: list[Path]) -> None:
    for path in reversed(created):
        try:
            path.rmdir()
        except OSError:
            pass


def _undo(lock: IO[str] | None, ckpt_dir: Path, created: list[Path]) -> None:
    """After a failure: release the lock and remove what this call made and left empty.

    Checkpoints stay for the rerun; a checkpoint directory this call made
    and never filled goes, lock file and all.
    """
    if lock is not None:
        lock.close()
    if ckpt_dir in created and not (ckpt_dir / CHECKPOINT_FILE).exists():
        (ckpt_dir / LOCK_FILE).unlink(missing_ok=True)
    _remove_created(created)


def _check_counts(**counts: Any) -> None:
    for name, value in counts.items():
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise MapError(f"{name} must be a positive integer, got {value!r}")


# --- the steps of a build --------------------------------------------------------------------


@dataclass(frozen=True)
class _Build:
    """One build: the map it makes, where it checkpoints and how often, whether it shows progress."""

    identity: MapIdentity
    ckpt_dir: Path
    checkpoint_every: int
    progress: bool

    @property
    def evaluations(self) -> int:
        return self.identity.map_elites.evaluations

    @property
    def checkpoint(self) -> Path:
        return self.ckpt_dir / CHECKPOINT_FILE


def _open(out: Path, build: _Build, map_elites: MapElites, created: list[Path]) -> tuple[IO[str], np.ndarray]:
    """Lock the checkpoint directory, resume from its checkpoint if any, make the output directory.

    Returns the held lock and the log rows of the resumed run. On failure
    nothing is left behind but what existed before.
    """
    lock = None
    try:
        _make_directory(build.ckpt_dir, created)
        lock = lock_checkpoints(build.ckpt_dir)
        log = np.zeros((0, len(LOG_COLUMNS)))
        if build.checkpoint.exists():
            state, log = read_checkpoint(build.checkpoint, build.identity)
            map_elites.restore(state)
        _make_directory(out, created)
    except BaseException:
        _undo(lock, build.ckpt_dir, created)
        raise
    return lock, log


def _log_row(
    batch: int, before: int, done: int, summary: dict[str, float], times: tuple[float, float]
) -> np.ndarray:
    evaluate_s, batch_s = times
    return np.array(
        [
            batch,
            done,
            summary["elites"],
            summary["coverage"],
            summary["qd_score"],
            summary["best_fitness"],
            (done - before) / batch_s,
            evaluate_s,
            batch_s,
        ]
    )


def _run_batches(build: _Build, map_elites: MapElites, evaluator: Evaluator, rows: list[np.ndarray]) -> None:
    """Ask, evaluate and tell until the budget is spent, logging and checkpointing as it goes."""
    from tqdm import tqdm

    evaluations, checkpoint_every = build.evaluations, build.checkpoint_every
    live_log = build.ckpt_dir / LOG_FILE
    write_atomic(live_log, log_text(np.asarray(rows).reshape(-1, len(LOG_COLUMNS))).encode())
    resumed = map_elites.evaluations
    if resumed and build.progress:
        tqdm.write(f"resuming from {build.checkpoint} at {resumed} evaluations", file=sys.stderr)
    batch_size = map_elites.settings.map_elites.batch_size
    with (
        tqdm(
            total=evaluations,
            initial=resumed,
            unit="eval",
            desc=f"map {map_elites.fitness_name}",
            disable=not build.progress,
            mininterval=0.5,
            file=sys.stderr,
        ) as bar,
        open(live_log, "a") as log_handle,
    ):
        last = time.perf_counter()
        while map_elites.evaluations < evaluations:
            before = map_elites.evaluations
            params = map_elites.ask(min(batch_size, evaluations - before))
            started = time.perf_counter()
            result = evaluator.evaluate(params)
            evaluate_s = time.perf_counter() - started
            map_elites.tell(result)
            done = map_elites.evaluations
            summary = map_elites.summary()
            now = time.perf_counter()
            # Time spent after this point (checkpoint, log line) counts
            # towards the next batch, so the batch times add up to the run's
            # wall time.
            batch_s, last = now - last, now
            rows.append(_log_row(len(rows) + 1, before, done, summary, (evaluate_s, batch_s)))
            if done < evaluations and done // checkpoint_every > before // checkpoint_every:
                write_checkpoint(build.checkpoint, build.identity, map_elites.state(), np.asarray(rows))
            log_handle.write(format_log_row(rows[-1]))
            log_handle.flush()
            bar.set_postfix(
                coverage=f"{summary['coverage']:.1%}", best=f"{summary['best_fitness']:.4g}", refresh=False
            )
            bar.update(done - before)


def _write_outputs(
    out: Path, map_elites: MapElites | ParetoMapElites, identity: MapIdentity, rows: list[np.ndarray]
) -> pd.DataFrame:
    """Write the log, then the map (last, so that a ``map.csv`` is always finished)."""
    frame = map_elites.to_frame()
    frame.attrs.update(file_metadata(identity))
    frame.attrs.update(map_elites.summary())
    write_atomic(out / LOG_FILE, log_text(np.asarray(rows)).encode())
    save = save_pareto if identity.is_pareto else save_map
    frame.attrs["checksum"] = save(frame, out / MAP_FILE)
    return frame


def build_map(
    fitness: str,
    evaluations: int | None,
    seed: int,
    out: str | Path,
    settings: Settings | None = None,
    threads: int = 1,
    checkpoint_every: int | None = None,
    overwrite: bool = False,
    progress: bool = True,
) -> pd.DataFrame:
    """Build a map with MAP-Elites, resuming from a checkpoint when one exists.

    Writes ``out/log.csv`` (one row per batch, :data:`ite.qd.maps.LOG_COLUMNS`)
    and then ``out/map.csv`` (see :mod:`ite.qd.maps`), both atomically;
    checkpoints go to :func:`ite.qd.checkpoint.checkpoint_dir` every
    ``checkpoint_every`` evaluations (at the first batch end at or past each
    multiple) and are removed once the map is written. Rerunning after a
    kill resumes from the last checkpoint and gives the same map as an
    uninterrupted run.

    Parameters
    ----------
    fitness : str
        ``"original"`` or ``"modified"``, or ``"pareto"`` for a Pareto map
        (:mod:`ite.qd.pareto`): one archive that serves both.
    evaluations : int or None
        Budget, the tripod included; None takes ``settings.map_elites.evaluations``.
    seed : int
        Seed of the run (>= 0).
    out : str or Path
        Output directory: new, empty, or holding only a map's files.
    settings : Settings, optional
        Simulation, fitness and MAP-Elites settings.
    threads : int
        Simulation threads; the map does not depend on them.
    checkpoint_every : int, optional
        Default ``settings.map_elites.checkpoint_every``.
    overwrite : bool
        Replace a finished map in ``out``; without it a finished map is refused.
    progress : bool
        Show a tqdm bar on stderr.

    Returns
    -------
    pandas.DataFrame
        The map as :func:`ite.qd.maps.load_map` returns it.

    Raises
    ------
    MapError
        Bad arguments, an unusable output or checkpoint directory, a damaged
        checkpoint or one of another run. Nothing in ``out`` is touched then.
    ite.sim.fitness.FitnessFunctionError
        The modified arm's fitness function (``settings.fitness.function``)
        cannot be imported (before anything is written), or returns values
        of the wrong shape, NaN, infinity or different values for the same
        paths (at the first batch, before any checkpoint or map is written).
    """
    from ite.sim.simulation import check_backend, make_evaluator

    settings = settings or Settings()
    options = settings.map_elites
    evaluations = options.evaluations if evaluations is None else evaluations
    checkpoint_every = options.checkpoint_every if checkpoint_every is None else checkpoint_every
    _check_counts(evaluations=evaluations, threads=threads, checkpoint_every=checkpoint_every)
    budgeted = replace(settings, map_elites=replace(options, evaluations=evaluations))
    try:
        identity = MapIdentity.of(budgeted, fitness, seed)
    except IdentityError as error:
        raise MapError(str(error)) from None
    # An original map is built in metres whatever the unit asked for: it serves every unit.
    if identity.is_pareto:
        map_elites: MapElites | ParetoMapElites = ParetoMapElites(seed, identity.settings())
    else:
        map_elites = MapElites(fitness, seed, identity.settings())
    function = identity.fitness_settings().function
    if function is not None:
        # A function that cannot be imported fails here, before any directory is made;
        # its values are checked on the first batch (ite.sim.fitness.user_fitness).
        resolve(function)

    out = Path(out)
    build = _Build(identity, checkpoint_dir(out), checkpoint_every, progress)
    _check_output(out, overwrite)
    check_entries(build.ckpt_dir, CHECKPOINT_ENTRIES, "checkpoint directory")
    check_backend(settings.simulation.backend)
    created: list[Path] = []
    lock, log = _open(out, build, map_elites, created)
    try:
        rows = [np.asarray(row, float) for row in log]
        with make_evaluator(
            "none", settings.simulation, threads=threads, batch_size=options.batch_size
        ) as evaluator:
            _run_batches(build, map_elites, evaluator, rows)
        frame = _write_outputs(out, map_elites, identity, rows)
    except BaseException:
        _undo(lock, build.ckpt_dir, created)
        raise
    finally:
        lock.close()
    # The map is safe on disk: the checkpoint has served its purpose.
    shutil.rmtree(build.ckpt_dir, ignore_errors=True)
    return frame


# --- upgrading a map of an older format -----------------------------------------------------


#: How closely a re-evaluated elite's fitness must match the stored one
#: (relative). The same code and MuJoCo give the same descriptors on every
#: CPU measured, and fitness values that differ in the last bits between CPUs
#: (up to 2.3e-12 relative between an AMD EPYC and the machines that built
#: the shipped maps); another MuJoCo release or robot model changes far
#: more (MuJoCo 4.1.0 changes most elites of a map).
REPRODUCE_RTOL = 1e-9


def upgrade_map(directory: str | Path, threads: int = 1) -> tuple[int, int]:
    """Rewrite a format-1 map in the current format, re-evaluating its elites for their path measures.

    Each elite is simulated again on the intact, nominal robot with the
    simulation settings the map records. The descriptors must come out
    exactly as stored and the fitness within :data:`REPRODUCE_RTOL` of the
    stored value (the last bits of MuJoCo's arithmetic follow the CPU); the
    map is refused (left untouched) if any elite differs more. The new
    ``map.csv`` keeps the stored fitness and the metadata, and so equals, byte
    for byte, the file the current version builds with the same arguments on
    the same kind of CPU. ``log.csv`` is written again unchanged, so that a
    workflow finds both outputs newer than the code that made them and does
    not rebuild the map.

    Returns
    -------
    (int, int)
        The format found and the number of elites re-evaluated (0 when the
        map already has the current format).

    Raises
    ------
    MapError
        A missing, damaged or foreign map, one built for another robot model,
        or one whose re-evaluation does not reproduce it.
    """
    from ite.sim.simulation import make_evaluator

    _check_counts(threads=threads)
    path = map_path(directory)
    version, frame, metadata, _ = read_map_file(path)
    if version == FORMAT_VERSION:
        return version, 0
    # Format 1 predates the choice of physics backend: its maps are C MuJoCo's.
    metadata["simulation"] = {
        **metadata["simulation"],
        "backend": metadata["simulation"].get("backend", "mujoco"),
    }
    simulation = section_from_mapping(SimulationSettings, "simulation", metadata["simulation"])
    check_compatible(metadata, simulation, path)
    name = metadata["fitness"]
    fitness_settings = FitnessSettings(length_unit=metadata["length_unit"], **metadata["fitness_weights"])
    params = frame.filter(regex=r"^p\d+$").to_numpy(float)
    descriptor = frame[[f"d{i}" for i in range(1, 7)]].to_numpy(float)
    with make_evaluator("none", simulation, threads=threads) as evaluator:
        result = evaluator.evaluate(params)
    same = (
        result.valid
        & np.all(result.descriptor == descriptor, axis=1)
        & np.isclose(
            result.fitness(name, fitness_settings),
            frame["fitness"].to_numpy(float),
            rtol=REPRODUCE_RTOL,
            atol=0.0,
        )
    )
    if not same.all():
        raise MapError(
            f"re-evaluating the elites of {path} does not reproduce {np.count_nonzero(~same)} of "
            f"{len(same)} of them (another MuJoCo or robot build?): rebuild the map instead"
        )
    upgraded = map_frame(frame["cell"], descriptor, frame["fitness"], path_measures(result), params)
    upgraded.attrs.update(metadata)
    log = path.parent / LOG_FILE
    log_bytes = log.read_bytes() if log.is_file() else None
    save_map(upgraded, path)
    if log_bytes is not None:
        write_atomic(log, log_bytes)
    return version, len(upgraded)
