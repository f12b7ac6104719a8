"""The contract between the executor and a world.

A world owns the simulated (or scripted) environment and the implementations
of the leaves that a tree's `<TreeNodesModel>` declares.  The executor never
imports a world's internals: it asks the world for a leaf implementation by
ID, ticks it, and advances the world's clock by one tick period after every
root tick.

Lifecycle of one leaf instance (BehaviorTree.CPP's StatefulActionNode):

* ``on_start(inputs)`` is called when the node is ticked while IDLE;
* ``on_running(inputs)`` on every later tick while it returned RUNNING;
* ``on_halted()`` when its parent halts it while RUNNING.

``inputs`` maps each port name to its value after remapping and conversion
to the port's declared type (``str``, ``int``, ``float``, ``bool``).
A condition is a leaf whose ``on_start`` never returns RUNNING.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from ..status import Status


class Leaf(Protocol):
    """One instance of a leaf node in a running tree."""

    def on_start(self, inputs: Mapping[str, Any]) -> Status:
        """First tick from IDLE: start the behaviour (or evaluate the condition)."""
        ...

    def on_running(self, inputs: Mapping[str, Any]) -> Status:
        """A later tick while the leaf is RUNNING."""
        ...

    def on_halted(self) -> None:
        """The parent moved on while the leaf was RUNNING: stop what it was doing."""
        ...


@dataclass(frozen=True, slots=True)
class LeafSpec:
    """What the tree file declares about a leaf: its kind and typed ports."""

    id: str
    kind: str  # "Action" or "Condition"
    ports: Mapping[str, str]  # port name -> BT.CPP type string, e.g. "std::string", "double"
    path: str  # the node's path in the tree, for messages


@dataclass(frozen=True, slots=True)
class GoalReport:
    """The outcome of a task's success check after a run."""

    goal: str
    success: bool
    detail: str


class WorldError(Exception):
    """A world could not be created or cannot serve a tree (e.g. unknown leaves)."""


class World(Protocol):
    """An environment that implements leaves and advances in simulated time."""

    name: str
    tick_period: float
    """Simulated seconds that pass between two root ticks."""

    def leaf_ids(self) -> frozenset[str]:
        """Every leaf ID this world implements."""
        ...

    def make_leaf(self, spec: LeafSpec) -> Leaf:
        """A fresh implementation for one leaf instance in the tree."""
        ...

    def advance(self) -> None:
        """Advance the world by one tick period (physics steps, timers)."""
        ...

    def sim_time(self) -> float:
        """Simulated seconds since the world was reset."""
        ...

    def check_goal(self, goal: str) -> GoalReport:
        """Evaluate a named success check (e.g. ``sim_card`` or MetaWorld's success)."""
        ...

    def close(self) -> None:
        """Release resources (renderers, simulator handles)."""
        ...
