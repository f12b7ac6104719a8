"""Reading `.skill` files and resolving their imports into one program.

An import is searched for next to the importing file, then in the include
path (``-I DIR`` options in order, then the folders of the ``SKILLC_PATH``
environment variable), then in the standard library (``stdlib_skills/``),
as a C compiler searches for headers.  A file is loaded once however often
it is imported; an import cycle is an error that names the cycle.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from importlib import resources
from pathlib import Path

from .. import ir
from .. import messages as msg
from ..diagnostics import (
    E_IMPORT_CYCLE,
    E_READ,
    E_TOO_LARGE,
    DiagnosticSink,
    decode_utf8,
    suggest,
)
from .source import MAX_SOURCE_BYTES, parse_module

SKILLC_PATH = "SKILLC_PATH"
"""The environment variable naming more folders to search for imports (``os.pathsep`` between)."""


def stdlib_dir() -> Path:
    """The folder holding the standard library's `.skill` files."""
    return Path(str(resources.files("skillc.stdlib_skills")))


def include_path(include: Iterable[Path | str] = ()) -> tuple[tuple[Path, str], ...]:
    """The folders searched after the importing file's own, each with where it came from.

    ``include`` (the ``-I`` options) comes first, then ``SKILLC_PATH``; the
    standard library is searched last and is not part of the result.
    Relative folders are relative to the working directory.
    """
    found = [(Path(d), "-I") for d in include]
    found += [
        (Path(d), SKILLC_PATH) for d in os.environ.get(SKILLC_PATH, "").split(os.pathsep) if d
    ]
    return tuple(found)


def display_path(path: Path) -> str:
    """A path as diagnostics show it: relative to the working directory when inside it."""
    try:
        rel = os.path.relpath(path)
    except ValueError:
        return str(path)
    return str(path) if rel.startswith("..") else rel


def read_source(
    path: Path, shown: str, sink: DiagnosticSink, origin: ir.Origin | None = None
) -> str | None:
    """A file's text, or None after reporting why it cannot be read as skill source."""
    try:
        size = path.stat().st_size
        if size > MAX_SOURCE_BYTES:
            sink.add(
                E_TOO_LARGE,
                f"`{shown}` is {size / 1e6:.1f} MB; the limit is {MAX_SOURCE_BYTES // 2**20} MiB",
                origin or ir.Origin(shown),
            )
            return None
        data = path.read_bytes()
    except IsADirectoryError:
        sink.add(E_READ, f"`{shown}` is a directory, not a .skill file", origin or ir.Origin(shown))
        return None
    except OSError as err:
        sink.add(
            E_READ, f"cannot read `{shown}`: {err.strerror or err}", origin or ir.Origin(shown)
        )
        return None
    return decode_source(data, shown, sink)


def decode_source(data: bytes, shown: str, sink: DiagnosticSink) -> str | None:
    """UTF-8 text of a file's bytes, or None after reporting the first bad byte."""
    if len(data) > MAX_SOURCE_BYTES:
        sink.add(
            E_TOO_LARGE,
            f"the input is larger than {MAX_SOURCE_BYTES // 2**20} MiB",
            ir.Origin(shown),
        )
        return None
    return decode_utf8(data, shown, sink, hint="skill files are UTF-8 text; is this a binary file?")


def load_program(
    path: Path, sink: DiagnosticSink, include: Sequence[Path | str] = ()
) -> ir.Program | None:
    """Parse a root file and everything it imports, or None after reporting errors.

    ``include`` holds the ``-I`` folders (see :func:`include_path`).
    """
    loader = _Loader(sink, include)
    root = loader.load(path.resolve(), display_path(path), None, ())
    if root is None or sink.has_errors:
        return None
    return ir.Program(tuple(loader.modules), root)


def program_from_text(
    text: str,
    shown: str,
    sink: DiagnosticSink,
    base_dir: Path | None = None,
    include: Sequence[Path | str] = (),
) -> ir.Program | None:
    """Parse source text that is not on disk (its imports resolve from ``base_dir``)."""
    loader = _Loader(sink, include)
    virtual = (base_dir or Path.cwd()).resolve() / "<text>"
    module = parse_module(text, shown, sink)
    if module is None:
        return None
    loader.resolve_imports(module, virtual, (virtual,))
    loader.modules.append(module)
    if sink.has_errors:
        return None
    return ir.Program(tuple(loader.modules), shown)


class _Loader:
    def __init__(self, sink: DiagnosticSink, include: Iterable[Path | str] = ()) -> None:
        self.sink = sink
        self.include = include_path(include)
        self.modules: list[ir.Module] = []
        self.done: dict[Path, str] = {}

    def load(
        self, path: Path, shown: str, origin: ir.Origin | None, stack: tuple[Path, ...]
    ) -> str | None:
        if path in self.done:
            return self.done[path]
        text = read_source(path, shown, self.sink, origin)
        if text is None:
            return None
        module = parse_module(text, shown, self.sink)
        if module is None:
            return None
        self.resolve_imports(module, path, (*stack, path))
        self.done[path] = shown
        self.modules.append(module)
        return shown

    def resolve_imports(self, module: ir.Module, path: Path, stack: tuple[Path, ...]) -> None:
        for decl in module.decls:
            if not isinstance(decl, ir.Import):
                continue
            target = self._find(decl, path.parent)
            if target is None:
                continue
            if target in stack:
                cycle = [*stack[stack.index(target) :], target]
                shown = " → ".join(display_path(p) for p in cycle)
                self.sink.add(
                    E_IMPORT_CYCLE,
                    f"import cycle: {shown}",
                    decl.origin,
                    hint="move the shared declarations into a file that both import",
                )
                continue
            self.load(target, display_path(target), decl.origin, stack)

    def _find(self, decl: ir.Import, base: Path) -> Path | None:
        name = decl.path if decl.path.endswith(".skill") else f"{decl.path}.skill"
        searched = [(base, msg.SEARCHED_NEXT_TO_FILE), *self.include, (stdlib_dir(), "")]
        for folder, _why in searched:
            candidate = folder / name
            try:
                if candidate.is_file():
                    return candidate.resolve()
            except OSError:  # an unreadable folder, a name too long: not found there
                continue
        looked = ", ".join(
            msg.SEARCHED_FOLDER.format(folder=display_path(folder), why=why)
            if why
            else msg.SEARCHED_STDLIB
            for folder, why in searched
        )
        self.sink.report(
            msg.IMPORT_NOT_FOUND.format(name=name),
            decl.origin,
            hint=_not_found_hint(name, [folder for folder, _ in searched]),
            notes=[(msg.NOTE_IMPORT_SEARCHED.format(folders=looked), None)],
        )
        return None


def _not_found_hint(name: str, folders: list[Path]) -> str | None:
    """A close name among the files the search saw, else what the standard library has."""
    sub = Path(name).parent
    near: set[str] = set()
    for folder in folders:
        try:
            near.update((sub / p.stem).as_posix() for p in (folder / sub).glob("*.skill"))
        except OSError:  # an unreadable folder on the include path hides no suggestion
            continue
    close = suggest(Path(name).with_suffix("").as_posix(), near)
    if close is not None:
        return close
    available = sorted(p.stem for p in stdlib_dir().glob("*.skill"))
    return msg.HINT_STDLIB_HAS.format(names=", ".join(available)) if available else None
