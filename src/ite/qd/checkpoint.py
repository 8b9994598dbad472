"""Checkpoints of a map being built: where they live, their file, the lock, resuming.

A build writes its checkpoints to ``<out>.checkpoint/``, a sibling of the
output directory and outside it, so that a workflow deleting a failed job's
outputs before the rerun keeps the progress made. The directory holds:

- ``checkpoint.npz``: the run's identity (the map's metadata without its
  summary), the evaluations done, the elites (with their path measures),
  the generator state and the log rows so far, with a SHA-256 over all of
  it; written atomically;
- ``log.csv``: the build log, one line appended per batch;
- ``lock``: an advisory lock, so that two runs on one output cannot
  interleave their checkpoints; the kernel drops it with the process, even
  on SIGKILL.
"""

from __future__ import annotations

import fcntl
import hashlib
import io
import json
import zipfile
from pathlib import Path
from typing import IO, Any

import numpy as np

from ite.files import write_atomic
from ite.qd.identity import MapIdentity
from ite.qd.maps import LOG_COLUMNS, LOG_FILE, MapError
from ite.qd.pareto import STATE_KEYS as PARETO_STATE_KEYS
from ite.qd.pareto_maps import file_metadata

CHECKPOINT_FILE = "checkpoint.npz"
LOCK_FILE = "lock"
#: The files a checkpoint directory may hold.
CHECKPOINT_ENTRIES = frozenset({CHECKPOINT_FILE, LOG_FILE, LOCK_FILE})

_STATE_KEYS = ("evaluations", "cell", "descriptor", "fitness", "measures", "params", "rng")


def _state_keys(identity: MapIdentity) -> tuple[str, ...]:
    """The state entries of a build of ``identity``: a Pareto map's members carry births, no fitness."""
    return PARETO_STATE_KEYS if identity.is_pareto else _STATE_KEYS


def checkpoint_dir(out: str | Path) -> Path:
    """The checkpoint directory of output ``out``: its sibling ``<out>.checkpoint``."""
    resolved = Path(out).resolve()
    if not resolved.name:
        raise MapError(f"output directory {out} has no name to derive a checkpoint directory from")
    return resolved.with_name(f"{resolved.name}.checkpoint")


def _array_digest(arrays: dict[str, np.ndarray]) -> str:
    digest = hashlib.sha256()
    for name in sorted(arrays):
        array = np.ascontiguousarray(arrays[name])
        digest.update(f"{name}:{array.dtype.str}:{array.shape};".encode())
        digest.update(array.tobytes())
    return digest.hexdigest()


def write_checkpoint(path: Path, identity: MapIdentity, state: dict[str, Any], log: np.ndarray) -> None:
    """Write a checkpoint atomically: the map's metadata, the run's state and log rows, with a checksum.

    The metadata (:func:`ite.qd.pareto_maps.file_metadata` of ``identity``) says which
    map the run builds, and with which version and robot model.
    """
    arrays = {
        "identity": np.array(json.dumps(file_metadata(identity), sort_keys=True)),
        **{name: np.asarray(state[name]) for name in _state_keys(identity)},
        "evaluations": np.array(state["evaluations"], np.int64),
        "rng": np.array(state["rng"]),
        "log": np.asarray(log, float).reshape(-1, len(LOG_COLUMNS)),
    }
    buffer = io.BytesIO()
    np.savez(buffer, checksum=np.array(_array_digest(arrays)), **arrays)
    write_atomic(path, buffer.getvalue())


def read_checkpoint(path: Path, identity: MapIdentity) -> tuple[dict[str, Any], np.ndarray]:
    """State and log rows of a checkpoint made by a run building the map ``identity``.

    Raises
    ------
    MapError
        The file is damaged, or was made by a run with other arguments.
    """
    advice = f"delete {path.parent} to start over"
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as error:
        raise MapError(f"checkpoint {path} is damaged ({error}); {advice}") from None
    checksum = arrays.pop("checksum", None)
    keys = _state_keys(identity)
    expected = {"identity", "log", *keys}
    if set(arrays) == expected - {"measures"}:
        raise MapError(
            f"checkpoint {path} was written by an older version (its elites lack their path measures); "
            f"{advice}"
        )
    if checksum is None or set(arrays) != expected or str(checksum) != _array_digest(arrays):
        raise MapError(f"checkpoint {path} is damaged (checksum mismatch); {advice}")
    stored = json.loads(str(arrays["identity"]))
    asked = file_metadata(identity)
    for key in sorted(set(stored) | set(asked)):
        if stored.get(key) != asked.get(key):
            raise MapError(
                f"checkpoint {path} belongs to another run ({key} = {stored.get(key)!r}, not "
                f"{asked.get(key)!r}); rerun with that run's arguments, or {advice}"
            )
    state = {name: arrays[name] for name in keys}
    return state, arrays["log"]


def lock_checkpoints(directory: Path) -> IO[str]:
    """Take the advisory lock of a checkpoint directory; close the returned file to release it.

    Raises
    ------
    MapError
        When another process holds it.
    """
    lock = open(directory / LOCK_FILE, "a")
    try:
        fcntl.flock(lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        lock.close()
        raise MapError(f"another build-map is writing {directory}; wait for it to end") from None
    return lock
