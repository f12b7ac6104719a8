"""Base classes of the node library and the per-run context.

Every node is a plain slotted class.  ``tick()`` plays the part of BT.CPP's
``TreeNode::executeTick()``: it runs the node's logic and stores the status
it returns in ``self.status``, except SKIPPED, which leaves the stored status
as it was ("preserve the IDLE state if skipped, but communicate SKIPPED to
parent").  ``halt()`` is BT.CPP's ``haltNode()``: a parent calls it only on a
RUNNING child, and it must leave the node (and its subtree) IDLE.
Resetting a child that is not RUNNING only sets its status to IDLE, exactly
like ``resetStatus()``; its descendants keep their state.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

from ..blackboard import EMPTY
from ..errors import TreeError
from ..ports import ConversionError
from ..status import Status

IDLE = Status.IDLE
RUNNING = Status.RUNNING
SUCCESS = Status.SUCCESS
FAILURE = Status.FAILURE
SKIPPED = Status.SKIPPED


class Context:
    """State shared by all nodes of one tree: tick number, clock, messages, trace."""

    __slots__ = ("messages", "now", "records", "tick")

    def __init__(self, now: Callable[[], float] | None = None, tracing: bool = False) -> None:
        self.tick = 0
        """The number of the root tick in progress (the first is 1)."""
        self.now: Callable[[], float] = now or (lambda: 0.0)
        """Simulated seconds (the world's clock)."""
        self.messages: list[str] = []
        """Errors reported by leaves (the run goes on)."""
        self.records: list[Any] | None = [] if tracing else None
        """The raw trace when tracing is on (a flat list; see :meth:`trace`)."""

    def trace(self, start: int = 0) -> list[dict[str, Any]] | None:
        """The trace from raw entry ``start`` on, as JSON-ready objects (None: tracing off).

        See :class:`~skillc.runtime.nodes.leaves._TracedMixin` for the raw layout.
        """
        from .leaves import TraceError  # leaves imports this module

        records = self.records
        if records is None:
            return None
        out: list[dict[str, Any]] = []
        tick = 0
        i = 0
        n = len(records)
        while i < n:
            item = records[i]
            first = i
            i += 1
            if type(item) is int:
                tick = item
                continue
            if type(item) is TraceError:
                if first >= start:
                    out.append({"tick": tick, "node": item.leaf_id, "status": "FAILURE",
                                "inputs": dict(item.inputs), "error": item.message})
                continue
            status = records[i]
            i += 1
            if status == "HALTED":
                if first >= start:
                    out.append({"tick": tick, "node": item.leaf_id, "status": "HALTED"})
                continue
            if item.static is None:
                inputs = records[i]
                i += 1
            else:
                inputs = item.static
            if first >= start:
                out.append({"tick": tick, "node": item.leaf_id, "status": status._value_,
                            "inputs": dict(inputs)})
        return out

    def error(self, path: str, message: str) -> None:
        """Record a leaf error; it also goes into the trace when tracing is on."""
        self.messages.append(f"tick {self.tick}: {path}: {message}")


class Node:
    """A node of a running tree."""

    __slots__ = ("line", "name", "path", "status")
    ID: ClassVar[str] = ""

    def __init__(self, name: str, path: str, line: int = 0) -> None:
        self.status = IDLE
        self.name = name
        self.path = path
        self.line = line

    def tick(self) -> Status:
        """Tick the node once (BT.CPP ``executeTick``)."""
        raise NotImplementedError

    def halt(self) -> None:
        """Stop a RUNNING node and leave it, and its subtree, IDLE (BT.CPP ``haltNode``)."""
        self.status = IDLE

    def children_nodes(self) -> tuple[Node, ...]:
        """The node's children (empty for leaves)."""
        return ()

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.path}>"


class ControlNode(Node):
    """A node with one or more children."""

    __slots__ = ("children",)

    def __init__(self, name: str, path: str, children: list[Node], line: int = 0) -> None:
        super().__init__(name, path, line)
        self.children = children

    def children_nodes(self) -> tuple[Node, ...]:
        """The node's children."""
        return tuple(self.children)

    def reset_children(self) -> None:
        """Halt RUNNING children and set every child IDLE (BT.CPP ``resetChildren``)."""
        for child in self.children:
            if child.status is RUNNING:
                child.halt()
            child.status = IDLE

    def halt_child(self, index: int) -> None:
        """Halt one child if RUNNING and set it IDLE (BT.CPP ``haltChild``)."""
        child = self.children[index]
        if child.status is RUNNING:
            child.halt()
        child.status = IDLE

    def halt(self) -> None:
        """Reset the children, then this node (BT.CPP ``ControlNode::halt``)."""
        self.reset_children()
        self.status = IDLE

    def idle_child_error(self) -> TreeError:
        """BT.CPP's LogicError for a child that returned IDLE."""
        return TreeError(f"[{self.path}]: A children should not return IDLE")


class DecoratorNode(Node):
    """A node with exactly one child."""

    __slots__ = ("child",)

    def __init__(self, name: str, path: str, child: Node, line: int = 0) -> None:
        super().__init__(name, path, line)
        self.child = child

    def children_nodes(self) -> tuple[Node, ...]:
        """The node's child."""
        return (self.child,)

    def reset_child(self) -> None:
        """Halt the child if RUNNING and set it IDLE (BT.CPP ``resetChild``)."""
        child = self.child
        if child.status is RUNNING:
            child.halt()
        child.status = IDLE

    def halt(self) -> None:
        """Reset the child, then this node."""
        self.reset_child()
        self.status = IDLE




class Param:
    """A builtin node's port value: a converted literal, or a blackboard entry read per use."""

    __slots__ = ("coerce", "const", "entry", "port")

    def __init__(
        self,
        port: str,
        const: Any = None,
        entry: Any = None,
        coerce: Callable[[Any], Any] | None = None,
    ) -> None:
        self.port = port
        self.const = const
        self.entry = entry  # an Entry of the blackboard, or None for a literal
        self.coerce = coerce

    def get(self, path: str) -> Any:
        """The current value (raises TreeError when a blackboard entry is empty or invalid)."""
        entry = self.entry
        if entry is None:
            return self.const
        value = entry.value
        if value is EMPTY:
            raise TreeError(f"{path}: missing parameter [{self.port}]: "
                            f"blackboard entry '{entry.key}' is empty")
        try:
            return self.coerce(value) if self.coerce is not None else value
        except ConversionError as exc:
            raise TreeError(f"{path}: port [{self.port}]: {exc}") from None


__all__ = [
    "FAILURE",
    "IDLE",
    "RUNNING",
    "SKIPPED",
    "SUCCESS",
    "Context",
    "ControlNode",
    "DecoratorNode",
    "Node",
    "Param",
    "TreeError",
]
