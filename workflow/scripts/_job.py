"""What every job script shares: its output and errors go to the job's log."""

import contextlib
import re
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def logged(log_path: str) -> Iterator[None]:
    """Send stdout and stderr to ``log_path``; a failure's traceback lands there too.

    The exception is re-raised once the log is closed, so Snakemake still
    sees the job fail and prints the error itself.
    """
    with open(log_path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            yield
        except BaseException:
            traceback.print_exc(file=log)
            raise


RESULT_PATH = re.compile(
    r"(?:baselines/(?P<method>[^/]+)|adaptation)/(?P<variant>original|modified)/(?P<damage>[^/]+)"
    r"/seed(?P<seed>\d+)\.json$"
)


def result_entry(path: str) -> dict:
    """Method (None for M-BOA), variant, damage and seed of a result file, read off its path."""
    match = RESULT_PATH.search(Path(path).as_posix())
    if match is None:
        sys.exit(f"cannot tell variant, damage and seed from the result path {path}")
    entry = match.groupdict()
    entry["seed"] = int(entry["seed"])
    return entry
