"""What every job script shares: its output and errors go to the job's log."""

import contextlib
import traceback
from collections.abc import Iterator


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
