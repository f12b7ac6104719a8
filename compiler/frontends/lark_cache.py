"""Building the LALR parser once per grammar, not once per process.

Building skillc's parser from ``grammar/skill.lark`` takes 60-120 ms, more than
the rest of a ``skillc check`` of a small file.  :func:`build_lark` keeps the
built tables (``Lark.save``) in the user's cache folder and loads them from
there next time (about 5 ms).  The parser is the same either way: the tables
are what lark computed for the same grammar, options, lark and Python version
(all part of the file's name), so the output never depends on the cache.

Safety: the file is a pickle, so it is only read from a folder that belongs to
the user and that nobody else may write (checked before each use), it is
written atomically (:func:`~skillc.compiler.fileio.write_atomically`: a
concurrent reader sees the old file or the new one), and it carries a SHA-256
of its contents that must match before it is unpickled.  Anything unexpected
(no home folder, a read-only disk, a damaged file, another lark) falls back to
building the parser as if there were no cache.

``$SKILLC_CACHE_DIR`` chooses the folder (default ``$XDG_CACHE_HOME/skillc``,
i.e. ``~/.cache/skillc``); ``SKILLC_NO_CACHE=1`` switches the cache off.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import stat
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from lark import Lark

FORMAT = 1
"""Bumped when what the cache stores changes."""

_RUNTIME_OPTIONS = ("transformer", "lexer_callbacks", "postlex")
"""Options that hold live objects: not saved, given again at load time."""


def cache_dir() -> Path | None:
    """The cache folder, created if needed; None when it is off or not safe to use."""
    if os.environ.get("SKILLC_NO_CACHE", "") not in ("", "0"):
        return None
    configured = os.environ.get("SKILLC_CACHE_DIR")
    if configured:
        folder = Path(configured).expanduser()
    else:
        xdg = os.environ.get("XDG_CACHE_HOME")
        try:
            base = Path(xdg) if xdg else Path.home() / ".cache"
        except RuntimeError:  # no home folder
            return None
        folder = base / "skillc"
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        info = folder.stat()
    except OSError:
        return None
    getuid = getattr(os, "getuid", None)
    if getuid is not None and (info.st_uid != getuid() or info.st_mode & (stat.S_IWGRP | stat.S_IWOTH)):
        return None  # someone else could plant a file there
    return folder


def _key(grammar: str, options: dict[str, Any]) -> str:
    from lark import __version__

    fixed = sorted((k, repr(v)) for k, v in options.items())
    text = repr((FORMAT, grammar, fixed, __version__, sys.version_info[:2]))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:32]


def _load(path: Path, runtime: dict[str, Any]) -> Lark | None:
    from lark import Lark

    try:
        data = path.read_bytes()
    except OSError:
        return None
    digest, _, payload = data.partition(b"\n")
    if digest != hashlib.sha256(payload).hexdigest().encode("ascii"):
        return None
    try:
        # Lark.load() cannot take the transformer and the lexer callbacks; its own
        # cache (Lark(cache=...)) loads through _load with them, as here.
        parser: Lark = Lark.__new__(Lark)._load(io.BytesIO(payload), **runtime)
    except Exception:  # a file another lark wrote, or damaged: build afresh
        return None
    return parser


def _save(parser: Lark, path: Path) -> None:
    from ..fileio import write_atomically

    buffer = io.BytesIO()
    try:
        parser.save(buffer, exclude_options=_RUNTIME_OPTIONS)
    except Exception:  # something lark cannot serialise: no cache, same parser
        return
    payload = buffer.getvalue()
    digest = hashlib.sha256(payload).hexdigest().encode("ascii")
    with contextlib.suppress(OSError):  # a read-only or full disk: no cache, same parser
        write_atomically(path, digest + b"\n" + payload)


def build_lark(grammar: str, **options: Any) -> Lark:
    """``Lark(grammar, parser="lalr", **options)``, its tables loaded from the cache when
    they are there (and saved there when not)."""
    from lark import Lark

    options.setdefault("parser", "lalr")
    options.pop("cache", None)
    runtime = {k: options.pop(k) for k in _RUNTIME_OPTIONS if k in options}
    folder = cache_dir() if options["parser"] == "lalr" else None
    path = folder / f"lark-{_key(grammar, options)}.pickle" if folder is not None else None
    if path is not None:
        cached = _load(path, runtime)
        if cached is not None:
            return cached
    parser = Lark(grammar, cache=False, **options, **runtime)
    if path is not None:
        _save(parser, path)
    return parser
