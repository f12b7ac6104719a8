"""The action history that learned policies read: ``note_action`` and ``last_action_is``.

A policy learned with history features (``skillc learn --history K``, K > 0)
calls ``note_action("MoveTo(sim_card)")`` when it decides to run an action,
and tests ``last_action_is(k, "OpenPump()")`` — the k-th most recent noted
action (k = 1: the last one) — to tell apart states that look alike but come
at different points of a task.  Both leaves are world-independent:
:class:`HistoryWorld` wraps any world and implements them, passing every
other leaf, the clock and the goals through to the wrapped world.

>>> from skillc.runtime.worlds import make_world
>>> world = HistoryWorld(make_world("assembly", seed=3))       # doctest: +SKIP

The history starts empty with the world (one episode per world).  A note
becomes visible at the *next* tick: every condition ticked in the tick
that made a decision sees the history as it was before it — the branches of
a learned Parallel are evaluated one after the other, and the first
branch's note must not change what the later branches' conditions read.
A new decision never starts in the tick that noted the previous one (an
iteration that completes within one tick makes ``RetryUntilSuccessful``
yield, BehaviorTree.CPP's quirk Q3), so it always sees its predecessor.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..status import Status
from .base import GoalReport, Leaf, LeafSpec, World, WorldError

NOTE_ACTION = "note_action"
LAST_ACTION_IS = "last_action_is"
HISTORY_LEAVES = frozenset({NOTE_ACTION, LAST_ACTION_IS})
"""The leaf IDs :class:`HistoryWorld` adds."""


class _Note:
    """``note_action(action)``: append ``action`` to the history (from the next tick on); SUCCESS."""

    def __init__(self, pending: list[str]) -> None:
        self.pending = pending

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        self.pending.append(str(inputs.get("action", "")))
        return Status.SUCCESS

    def on_running(self, inputs: Mapping[str, Any]) -> Status:  # pragma: no cover - never RUNNING
        return Status.SUCCESS

    def on_halted(self) -> None:
        """Nothing to stop."""


class _LastIs:
    """``last_action_is(k, action)``: the k-th most recent noted action is ``action``."""

    def __init__(self, history: list[str]) -> None:
        self.history = history

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        try:
            k = int(inputs.get("k", 0))
        except (TypeError, ValueError):
            return Status.FAILURE
        wanted = str(inputs.get("action", ""))
        h = self.history
        return Status.SUCCESS if 1 <= k <= len(h) and h[-k] == wanted else Status.FAILURE

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        return self.on_start(inputs)

    def on_halted(self) -> None:
        """Nothing to stop."""


class HistoryWorld:
    """A world plus ``note_action`` / ``last_action_is`` (see the module docstring)."""

    def __init__(self, inner: World) -> None:
        self.inner = inner
        self.name = inner.name
        self.tick_period = inner.tick_period
        self.history: list[str] = []
        """The noted actions, oldest first (those noted in the current tick excluded)."""
        self.pending: list[str] = []
        """Actions noted in the current tick; they join :attr:`history` at :meth:`advance`."""

    def __getattr__(self, attr: str) -> Any:
        # the wrapped world's extras (events, part_pose, ...) stay reachable
        return getattr(self.inner, attr)

    def leaf_ids(self) -> frozenset[str]:
        """The wrapped world's leaves and the two history leaves."""
        return frozenset(self.inner.leaf_ids()) | HISTORY_LEAVES

    def make_leaf(self, spec: LeafSpec) -> Leaf:
        """A history leaf, or the wrapped world's leaf."""
        if spec.id == NOTE_ACTION:
            if "action" not in spec.ports:
                raise WorldError(f"leaf note_action at {spec.path} lacks the port `action`")
            return _Note(self.pending)
        if spec.id == LAST_ACTION_IS:
            lacking = [p for p in ("k", "action") if p not in spec.ports]
            if lacking:
                raise WorldError(f"leaf last_action_is at {spec.path} lacks port(s) {', '.join(lacking)}")
            return _LastIs(self.history)
        return self.inner.make_leaf(spec)

    def advance(self) -> None:
        """Advance the wrapped world; this tick's notes join the history."""
        if self.pending:
            self.history.extend(self.pending)
            self.pending.clear()
        self.inner.advance()

    def sim_time(self) -> float:
        """The wrapped world's clock."""
        return self.inner.sim_time()

    def check_goal(self, goal: str) -> GoalReport:
        """The wrapped world's goal check."""
        return self.inner.check_goal(goal)

    def close(self) -> None:
        """Close the wrapped world."""
        self.inner.close()


def with_history(world: World, declared: Mapping[str, str] | None = None) -> World:
    """``world`` wrapped in a :class:`HistoryWorld` when the tree declares history leaves.

    ``declared`` is the tree file's leaf declarations (``Document.declared_leaves()``);
    None wraps unconditionally.  A world that implements the leaves itself is
    returned as is.
    """
    if set(world.leaf_ids()) >= HISTORY_LEAVES:
        return world
    if declared is not None and not (HISTORY_LEAVES & set(declared)):
        return world
    return HistoryWorld(world)
