"""Columns as the client counts them: LSP positions are in UTF-16 code units by default.

The compiler and the index count characters (code points); a line that holds a
character outside the Basic Multilingual Plane (an emoji in a string) counts one
more unit per such character in UTF-16.  Answers are converted on the way out and
positions on the way in; pure-ASCII lines, the usual case, are left as they are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import attrs
from lsprotocol import types as lsp
from pygls.workspace.position_codec import PositionCodec

T = TypeVar("T")

LinesOf = Callable[[str], "list[str] | None"]
"""The lines of the file behind a URI (None when it cannot be read)."""


class Positions:
    """Converts between the server's character columns and the client's units."""

    def __init__(self, codec: PositionCodec, lines_of: LinesOf) -> None:
        self.codec = codec
        self.lines_of = lines_of

    def from_client(self, uri: str, position: lsp.Position) -> lsp.Position:
        """A client position as a character position."""
        lines = self.lines_of(uri)
        if not lines or position.line >= len(lines) or lines[position.line].isascii():
            return position
        server = self.codec.position_from_client_units(
            lines, lsp.Position(position.line, position.character)
        )
        return lsp.Position(server.line, server.character)

    def range_from_client(self, uri: str, r: lsp.Range) -> lsp.Range:
        """A client range as a character range."""
        return lsp.Range(self.from_client(uri, r.start), self.from_client(uri, r.end))

    def to_client(self, answer: T, uri: str) -> T:
        """``answer`` with every range in client units (in place; locations and workspace
        edits convert with the lines of the file they name)."""
        cache: dict[str, list[str] | None] = {}
        self._walk(answer, uri, cache, set())
        return answer

    def _walk(self, obj: Any, uri: str, cache: dict[str, list[str] | None], seen: set[int]) -> None:
        if id(obj) in seen:
            return
        if isinstance(obj, list):
            seen.add(id(obj))
            for item in obj:
                self._walk(item, uri, cache, seen)
        elif isinstance(obj, lsp.Range):
            seen.add(id(obj))
            if uri not in cache:
                cache[uri] = self.lines_of(uri)
            lines = cache[uri]
            if lines:
                obj.start = self._position(lines, obj.start)
                obj.end = self._position(lines, obj.end)
        elif isinstance(obj, lsp.Location):
            seen.add(id(obj))
            self._walk(obj.range, obj.uri, cache, seen)
        elif isinstance(obj, lsp.WorkspaceEdit):
            seen.add(id(obj))
            for target, edits in (obj.changes or {}).items():
                self._walk(edits, target, cache, seen)
        elif attrs.has(type(obj)):
            seen.add(id(obj))
            for f in attrs.fields(type(obj)):
                self._walk(getattr(obj, f.name), uri, cache, seen)

    def _position(self, lines: list[str], position: lsp.Position) -> lsp.Position:
        if position.line >= len(lines) or lines[position.line].isascii():
            return position
        return self.codec.position_to_client_units(lines, position)
