"""The state space the learner sees: world features plus the last k actions.

Columns of the feature matrix, in this order:

1. the demonstrations' world features (condition calls), sorted by their
   canonical text — booleans as 0/1, numbers as they are;
2. for ``history`` k > 0, one boolean column per position i = 1..k and
   demonstrated action A: ``last_action_is(i, "A")``, true when the i-th most
   recent action of the episode was A (BT-Espresso's "last ten actions").

The labels are the actions' canonical texts; an episode's final state
(``"action": null``) gets the label :data:`DONE`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ... import ir
from ...backends.skill_source import format_call
from .data import HISTORY_CONDITION, Demonstrations, Feature, Step

if TYPE_CHECKING:
    import numpy as np

DONE = "<done>"
"""The label of a final state: the task is complete, no action is taken."""

DEFAULT_HISTORY = 10
"""How many past actions are features by default (the paper's ten)."""


def history_call(position: int, action: str) -> ir.Call:
    """``last_action_is(position, "action")``."""
    return ir.Call(HISTORY_CONDITION, (ir.Arg(ir.Literal(position)), ir.Arg(ir.Literal(action))))


@dataclass(frozen=True, slots=True)
class Column:
    """One column of the feature matrix."""

    text: str
    """The canonical call text (what a demonstration's state key would say)."""
    call: ir.Call
    numeric: bool = False
    history: tuple[int, str] | None = None
    """(position, action) for a history column."""


@dataclass(frozen=True)
class FeatureSpace:
    """The columns, and how they were made."""

    columns: tuple[Column, ...]
    history: int
    actions: tuple[str, ...]
    """The actions history columns refer to (sorted)."""

    @property
    def world_columns(self) -> tuple[Column, ...]:
        """The columns that come from the demonstrations' states."""
        return tuple(c for c in self.columns if c.history is None)

    def row(self, state: dict[str, bool | int | float], past: list[str]) -> list[float]:
        """The feature vector of a state whose episode took the actions ``past`` (oldest first)."""
        recent = past[::-1][: self.history]
        out = []
        for col in self.columns:
            if col.history is None:
                out.append(float(state[col.text]))
            else:
                i, action = col.history
                out.append(1.0 if i <= len(recent) and recent[i - 1] == action else 0.0)
        return out


def feature_space(demos: Demonstrations, history: int) -> FeatureSpace:
    """The columns for ``demos`` with ``history`` past actions."""
    if history < 0:
        raise ValueError("history must be at least 0")
    cols: list[Column] = [_world(f) for f in demos.features.values()]
    actions = tuple(sorted(demos.actions))
    for i in range(1, history + 1):
        for action in actions:
            call = history_call(i, action)
            cols.append(Column(format_call(call), call, False, (i, action)))
    return FeatureSpace(tuple(cols), history, actions)


def _world(feature: Feature) -> Column:
    return Column(feature.text, ir.Call(feature.call.name, feature.call.args), feature.numeric)


def encode(demos: Demonstrations, space: FeatureSpace) -> tuple[np.ndarray, list[str], list[Step]]:
    """The feature matrix, the labels and the step of each row."""
    import numpy as np

    rows: list[list[float]] = []
    labels: list[str] = []
    steps: list[Step] = []
    for episode in demos.episodes.values():
        past: list[str] = []
        for step in episode:
            rows.append(space.row(step.state, past))
            labels.append(step.action if step.action is not None else DONE)
            steps.append(step)
            if step.action is not None:
                past.append(step.action)
    matrix = np.asarray(rows, dtype=np.float64).reshape(len(rows), len(space.columns))
    return matrix, labels, steps
