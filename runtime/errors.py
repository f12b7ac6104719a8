"""Errors raised by the runtime: load errors (diagnostics with codes and positions) and tick-time errors."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from ..compiler.diagnostics import Diagnostic, DiagnosticSink


class LoadError(Exception):
    """A tree file could not be loaded; ``diagnostics`` lists every problem found.

    Each is a compiler :class:`~skillc.compiler.diagnostics.Diagnostic` (code
    ``E3xx`` for a load rule, ``E0xx`` for unreadable XML) with a line and
    column; :meth:`render` prints them as ``skillc check`` does: ``file:line:col:
    error[E304]: message``, the source line, a caret and a hint.
    """

    def __init__(
        self, diagnostics: Iterable[Diagnostic], sources: Mapping[str, str] | None = None
    ) -> None:
        self.sink = DiagnosticSink(list(diagnostics), dict(sources or {}))
        self.diagnostics = self.sink.sorted()
        super().__init__(self.render())

    def render(self) -> str:
        """Every diagnostic with its source line and caret, then the count line."""
        return self.sink.render().rstrip("\n")


class TreeError(Exception):
    """A tree broke a BehaviorTree.CPP rule while ticking (BT.CPP throws ``LogicError`` there).

    The executor ends the run with FAILURE and reports the message.
    """
