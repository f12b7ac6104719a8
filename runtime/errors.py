"""Errors raised by the runtime: load errors (with XML line numbers) and tick-time errors."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class LoadMessage:
    """One problem found while loading a tree file."""

    line: int
    message: str
    file: str = "<string>"

    def render(self) -> str:
        """``file:line: error: message``, the format every tool of skillc prints."""
        if self.line:
            return f"{self.file}:{self.line}: error: {self.message}"
        return f"{self.file}: error: {self.message}"


class LoadError(Exception):
    """A tree file could not be loaded; ``messages`` lists every problem found."""

    def __init__(self, messages: list[LoadMessage]) -> None:
        self.messages = sorted(messages, key=lambda m: (m.file, m.line, m.message))
        super().__init__(self.render())

    def render(self) -> str:
        """All messages, one per line."""
        return "\n".join(m.render() for m in self.messages)


class TreeError(Exception):
    """A tree broke a BehaviorTree.CPP rule while ticking (BT.CPP throws ``LogicError`` there).

    The executor ends the run with FAILURE and reports the message.
    """
