"""Writing result files so that a kill never leaves half of one."""

from __future__ import annotations

import contextlib
import os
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
