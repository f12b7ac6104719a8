"""Writing files so that a reader, or a process killed mid-write, never sees a torn one."""

from __future__ import annotations

import errno
import os
import secrets
import stat
from pathlib import Path

_O_BINARY = getattr(os, "O_BINARY", 0)  # Windows: no newline translation


def _create_temporary(path: Path) -> tuple[int, Path]:
    """A new, empty file beside ``path``, made like ``open(…, "x")`` makes one (the umask applies)."""
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | _O_BINARY, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary file name", str(path.parent))


def write_atomically(path: Path, data: bytes) -> None:
    """Write a file so that readers see the old or the new content, never a torn one.

    A new file gets the mode ``open()`` would give it (0666 less the umask); a
    file that is replaced keeps its mode.
    """
    path = path.resolve()
    try:
        mode: int | None = stat.S_IMODE(path.stat().st_mode)
    except FileNotFoundError:
        mode = None
    fd, tmp = _create_temporary(path)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
