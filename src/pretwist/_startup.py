"""Ctrl-C while the ``pretwist`` command is still importing: one line and status 130.

The command's :func:`~pretwist.cli.main` turns a KeyboardInterrupt into one ``error:`` line,
but the imports before it (NumPy, SciPy, the package itself: most of a second) would end
in a traceback.  Imported first by the package, this module gives a process that is the
command line (the ``pretwist`` script, or ``python -m pretwist.cli``) a SIGINT handler that
writes ``error: interrupted`` and exits 130 at once: nothing has been written yet, so
there is nothing to clean up.  :func:`~pretwist.cli.main` puts Python's own handler back as
it starts (:func:`restore_interrupt`).  Anything else that imports pretwist (a script, a
notebook, a Dask worker, whose SIGINT is ignored) keeps the handler it had.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from types import FrameType

_ARGS = ("pretwist.cli", "pretwist.cli.app")


def _is_command_line() -> bool:
    script = os.path.basename(sys.argv[0]) if sys.argv else ""
    if script in ("pretwist", "pretwist.exe", "pretwist-script.py"):
        return True
    original = list(getattr(sys, "orig_argv", ()))
    for k, arg in enumerate(original):
        if arg == "-m" and k + 1 < len(original) and original[k + 1] in _ARGS:
            return True
        if arg.startswith("-m") and arg[2:] in _ARGS:
            return True
    return False


def _interrupted(signum: int, frame: FrameType | None) -> None:
    with contextlib.suppress(OSError):
        os.write(2, b"error: interrupted\n")
    os._exit(130)


def quiet_interrupt_while_importing() -> None:
    """In the command line's process, Ctrl-C before :func:`~pretwist.cli.main` runs exits 130
    with one line; elsewhere nothing changes."""
    try:
        if _is_command_line() and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            signal.signal(signal.SIGINT, _interrupted)
    except ValueError:  # not the main thread: signals are not ours to set
        pass


def restore_interrupt() -> None:
    """Python's own SIGINT handler (KeyboardInterrupt) again, where the import-time one is set.

    Examples
    --------
    >>> restore_interrupt()  # outside the command line there is nothing to restore
    >>> signal.getsignal(signal.SIGINT) is not _interrupted
    True
    """
    try:
        if signal.getsignal(signal.SIGINT) is _interrupted:
            signal.signal(signal.SIGINT, signal.default_int_handler)
    except ValueError:
        pass


quiet_interrupt_while_importing()
