"""Ctrl-C: exit status 130 and one line saying what was done, never a traceback.

A command that knows what it has done so far catches ``KeyboardInterrupt`` and
calls :func:`interrupted` (``interrupted: 37 ticks run``); anything else is
caught by the ``skillc`` group (``cli.py``), which prints ``interrupted``.
Files are never left half-written: every output goes through
:func:`~skillc.compiler.fileio.write_atomically`, and :func:`deferred` keeps
Ctrl-C out of a block that writes several files that belong together.

This module imports only the standard library: it is loaded before anything
else of a command.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any, NoReturn

EXIT_INTERRUPTED = 130
"""128 + SIGINT, what shells report for a process ended by Ctrl-C."""


def interrupted(what: str | None = None) -> NoReturn:
    """Print ``interrupted: WHAT`` (or ``interrupted``) on stderr and exit with status 130.

    Further Ctrl-C are ignored from here on, so that the clean-up on the way out
    (closing worlds, stopping servers) is not interrupted in turn.
    """
    with contextlib.suppress(ValueError):  # not the main thread: nothing to ignore
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(Exception):
        sys.stderr.write(f"interrupted: {what}\n" if what else "interrupted\n")
        sys.stderr.flush()
    raise SystemExit(EXIT_INTERRUPTED)


def quiet_interrupts() -> Callable[[], None]:
    """Make Ctrl-C exit at once (one line, status 130) until the returned function is called.

    ``cli.py`` calls it before importing click and building its commands: a
    ``KeyboardInterrupt`` raised there would escape as a traceback before
    ``main()`` runs.  The function returned puts the previous handler back.
    """

    def leave(signum: int, frame: Any) -> None:
        interrupted()

    if threading.current_thread() is not threading.main_thread():
        return lambda: None
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.SIG_IGN or previous is None:  # ignored (nohup, &): leave it so
        return lambda: None
    signal.signal(signal.SIGINT, leave)

    def restore() -> None:
        if signal.getsignal(signal.SIGINT) is leave:
            signal.signal(signal.SIGINT, previous)

    return restore


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Run the block to its end even if Ctrl-C comes; the interrupt is raised after it.

    Used around writes that must happen together (a library's `.skill` and its
    XML).  Outside the main thread (where signals cannot be handled) it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[Any] = []

    def remember(signum: int, frame: Any) -> None:
        received.append(signum)

    previous = signal.signal(signal.SIGINT, remember)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt
