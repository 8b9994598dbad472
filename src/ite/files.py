"""Writing result files so that a kill never leaves half of one."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path


def write_atomic(path: str | Path, data: bytes | str) -> None:
    """Write ``data`` to ``path`` through a temporary sibling file and a rename.

    A reader, or a rerun after a kill, sees the old file or the new one,
    never half of one. The data is fsync'ed before the rename so that the
    rename cannot reach the disk first. On failure the temporary file is
    removed and the error (an ``OSError``) propagates.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    payload = data.encode() if isinstance(data, str) else data
    try:
        with open(tmp, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)
        raise


def why_unwritable(path: str | Path) -> str:
    """Why ``path`` cannot be written ('' when it can), found without creating or leaving anything.

    Folders ``path`` needs are made only when it is written, so a command that
    checks first and fails later leaves no empty folders either.
    """
    path = Path(path)
    if path.is_dir():
        return f"cannot write {path}: it is a directory"
    existing = path.parent
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot write {path}: {existing} is not a directory"
    if existing != path.parent:
        if not os.access(existing, os.W_OK | os.X_OK):
            return f"cannot write {path}: {existing} is not writable"
        return ""
    try:
        with tempfile.TemporaryFile(dir=path.parent):
            pass
    except OSError as error:
        return f"cannot write {path}: {error.strerror or error}"
    return ""
