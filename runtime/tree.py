"""A loaded, runnable tree."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from .blackboard import Blackboard
from .nodes.base import FAILURE, IDLE, RUNNING, SUCCESS, Context, Node
from .nodes.leaves import WorldLeaf
from .status import Status


class Tree:
    """The instantiated main tree: its root node, root blackboard and run context."""

    __slots__ = ("blackboard", "ctx", "leaves", "main", "root", "source")

    def __init__(
        self, root: Node, blackboard: Blackboard, ctx: Context, main: str, source: str,
        leaves: list[WorldLeaf],
    ) -> None:
        self.root = root
        self.blackboard = blackboard
        self.ctx = ctx
        self.main = main
        self.source = source
        self.leaves = leaves

    @property
    def tick_count(self) -> int:
        """Root ticks done so far."""
        return self.ctx.tick

    @property
    def tracing(self) -> bool:
        """Whether this tree records a trace."""
        return self.ctx.records is not None

    @property
    def trace(self) -> list[dict[str, Any]] | None:
        """The trace records so far, as JSON-ready objects (None when tracing is off)."""
        return self.ctx.trace()

    @property
    def messages(self) -> list[str]:
        """Errors reported by leaves so far."""
        return self.ctx.messages

    def tick_once(self) -> Status:
        """One root tick (BT.CPP ``tickExactlyOnce``); a completed root is reset to IDLE."""
        ctx = self.ctx
        ctx.tick += 1
        if ctx.records is not None:
            ctx.records.append(ctx.tick)
        root = self.root
        status = root.tick()
        if status is SUCCESS or status is FAILURE:
            root.status = IDLE
        return status

    def halt(self) -> None:
        """Halt every RUNNING node (BT.CPP ``haltTree``)."""
        root = self.root
        if root.status is RUNNING:
            root.halt()
        root.status = IDLE

    def nodes(self) -> Iterator[Node]:
        """Every node, depth first."""
        stack = [self.root]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children_nodes()))

    def __len__(self) -> int:
        return sum(1 for _ in self.nodes())
