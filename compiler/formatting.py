"""`skillc fmt`: parse a file and print it back in canonical form, comments kept."""

from __future__ import annotations

from pathlib import Path

from . import ir
from .backends.skill_source import format_module
from .diagnostics import E_NESTING, DiagnosticSink
from .frontends.loader import display_path, read_source
from .frontends.source import parse_with_comments


def format_text(text: str, shown: str, sink: DiagnosticSink) -> str | None:
    """Canonical source for ``text``, or None after reporting syntax errors."""
    try:
        module, comments = parse_with_comments(text, shown, sink)
        if module is None or sink.has_errors:
            return None
        return format_module(module, comments)
    except RecursionError:
        sink.add(E_NESTING, "the file is nested too deeply to format", ir.Origin(shown, 1, 1))
        return None


def format_path(path: Path) -> tuple[str | None, str | None, DiagnosticSink]:
    """(original text, formatted text, diagnostics) for one file; only syntax is checked."""
    sink = DiagnosticSink()
    shown = display_path(path)
    text = read_source(path, shown, sink)
    if text is None:
        return None, None, sink
    return text, format_text(text, shown, sink), sink
