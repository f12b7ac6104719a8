"""Feedback on stderr for work that takes a while, only when stderr is a terminal.

* :class:`Status` — one line (``checking big.skill (5.2 MB)… 12 s``) that appears
  once a block has run for a second and is erased when it ends: for work with no
  natural count (parsing a large file, a long run of a tree);
* :func:`bar` — a tqdm progress bar over a known number of steps (episodes,
  seeds); without a terminal, or without tqdm, its ``write`` still prints each
  line and the bar itself is silent.

Pipes, files and the tests (click's runner) see none of it: stdout never does.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from typing import IO, Any

import click

DELAY = 1.0
"""Seconds before a status line appears (quick commands never show one)."""


def _is_terminal(stream: IO[str]) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # a closed or odd stream
        return False


class Status:
    """``with Status("checking x.skill"):`` — see the module docstring.

    ``text`` may be a function, called each time the line is redrawn (say, to show
    the tick a run is at).  The line is drawn by a daemon thread; the block's own
    code is not slowed down beyond that thread's few writes a second.
    """

    def __init__(self, text: str | Callable[[], str], *, delay: float = DELAY,
                 interval: float = 0.5, stream: IO[str] | None = None) -> None:
        self.text = text
        self.delay = delay
        self.interval = interval
        self.stream = stream if stream is not None else sys.stderr
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._shown = False
        self._start = 0.0

    def _line(self) -> str:
        text = self.text() if callable(self.text) else self.text
        return f"{text}… {time.monotonic() - self._start:.0f} s"

    def _draw(self) -> None:
        if self._stop.wait(self.delay):
            return
        while True:
            try:
                self.stream.write(f"\r\x1b[K{self._line()}")
                self.stream.flush()
            except Exception:  # a closed terminal: stop drawing, never fail the work
                return
            self._shown = True
            if self._stop.wait(self.interval):
                return

    def __enter__(self) -> Status:
        self._start = time.monotonic()
        if _is_terminal(self.stream):
            self._thread = threading.Thread(target=self._draw, name="skillc-status", daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            if self._shown:
                try:
                    self.stream.write("\r\x1b[K")
                    self.stream.flush()
                except Exception:
                    pass


class Bar:
    """A progress bar over ``total`` steps (tqdm on a terminal; silent otherwise)."""

    def __init__(self, total: int, description: str, unit: str) -> None:
        self._tqdm: Any = None
        if total > 0 and _is_terminal(sys.stderr):
            try:
                from tqdm import tqdm
            except ImportError:  # tqdm comes with the extras that record, learn and evaluate
                tqdm = None
            if tqdm is not None:
                self._tqdm = tqdm(total=total, desc=description, unit=unit, file=sys.stderr,
                                  dynamic_ncols=True, leave=False)

    def update(self, steps: int = 1, postfix: str | None = None) -> None:
        """``steps`` more done; ``postfix`` is shown after the bar (e.g. ``ok 7/8``)."""
        if self._tqdm is not None:
            if postfix is not None:
                self._tqdm.set_postfix_str(postfix, refresh=False)
            self._tqdm.update(steps)

    def write(self, line: str, err: bool = True) -> None:
        """Print ``line`` on stderr, or stdout (above the bar, which stays at the bottom)."""
        if self._tqdm is not None:
            self._tqdm.write(line, file=sys.stderr if err else sys.stdout)
        else:
            click.echo(line, err=err)

    def close(self) -> None:
        """Remove the bar."""
        if self._tqdm is not None:
            self._tqdm.close()
            self._tqdm = None

    def __enter__(self) -> Bar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def bar(total: int, description: str, unit: str = "it") -> Bar:
    """A :class:`Bar` (a context manager)."""
    return Bar(total, description, unit)
