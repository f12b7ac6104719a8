"""What a checked demonstration file is: :class:`Step`, :class:`Feature`, :class:`Demonstrations`.

Also the names of the two leaves that keep the action history, which a
demonstration may not use itself (``skillc learn`` adds them).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ... import ir
from ...typecheck import Scope

Value = bool | int | float
"""A feature value: a boolean predicate, or a number."""

HISTORY_CONDITION = "last_action_is"
"""The condition leaf that reads the action history (``last_action_is(k, action)``)."""
HISTORY_ACTION = "note_action"
"""The action leaf that appends to the action history (``note_action(action)``)."""
RESERVED_LEAVES = (HISTORY_CONDITION, HISTORY_ACTION)



@dataclass(frozen=True, slots=True)
class Step:
    """One line: the state before acting and the action (None: the episode's final state)."""

    episode: int | str
    index: int
    """Position of the step in its episode, from 0."""
    state: dict[str, Value]
    """Canonical condition call text → value."""
    action: str | None
    """Canonical call text of the action, or None for a final state."""
    line: int
    extra: dict[str, Any] = field(default_factory=dict)
    """The line's other keys, as read."""


@dataclass(frozen=True, slots=True)
class Feature:
    """A state feature: a condition call, boolean or numeric."""

    text: str
    call: ir.Call
    numeric: bool


@dataclass
class Demonstrations:
    """A checked demonstration file."""

    path: str
    steps: list[Step]
    episodes: dict[int | str, list[Step]]
    features: dict[str, Feature]
    """Canonical text → feature, sorted by text."""
    actions: dict[str, ir.Call]
    """Canonical text → call, in order of first use."""
    imports: tuple[str, ...]
    """Libraries the calls come from (``--import`` or the ``library`` key)."""
    declarations: tuple[ir.Decl, ...]
    """Inferred declarations of the calls no library declares (symbols, then leaves)."""
    scope: Scope | None
    """The imported libraries' scope (None without imports)."""
    param_types: dict[str, tuple[ir.Param, ...]] = field(default_factory=dict)
    """Parameters of every leaf or definition a call names (library or inferred)."""

    @property
    def has_final_states(self) -> bool:
        """Whether some episode ends with an ``"action": null`` step."""
        return any(s.action is None for s in self.steps)

