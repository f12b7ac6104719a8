"""Watch a running tree's node statuses without changing how it runs.

A parent resets its children to IDLE when it completes, so the statuses a
tree holds after a tick say little about what happened in it (a finished
Sequence shows all-IDLE children).  :class:`StatusProbe` records, for every
node, the last status its ``tick()`` *returned* (and IDLE when it was
halted), which is what Groot's monitor shows.

It works by giving each node of the tree a one-off subclass of its own class
(``__slots__ = ()``, so the object layout is unchanged) whose ``tick`` and
``halt`` call the original and then note the status; :meth:`detach` puts the
original classes back.  Parents keep the same child objects, so nothing the
executor does changes.
"""

from __future__ import annotations

from typing import Any

from skillc.runtime.nodes.base import IDLE, Node
from skillc.runtime.status import Status
from skillc.runtime.tree import Tree


class StatusProbe:
    """Last returned status of every node of one tree (see the module docstring)."""

    def __init__(self, tree: Tree) -> None:
        self.tree = tree
        self.last: dict[int, Status] = {}
        """id(node) → the last status it returned (absent: not ticked yet)."""
        self.changes = 0
        """How many times a node's recorded status changed."""
        self.seen: set[str] = set()
        """Every status value recorded so far."""
        self._classes: dict[type[Node], type[Node]] = {}
        self._swapped: list[tuple[Node, type[Node]]] = []
        for node in tree.nodes():
            cls = type(node)
            node.__class__ = self._probed(cls)
            self._swapped.append((node, cls))

    def _probed(self, cls: type[Node]) -> type[Node]:
        """The recording subclass of ``cls`` (one per class and probe)."""
        known = self._classes.get(cls)
        if known is not None:
            return known
        probe = self
        base_tick = cls.tick
        base_halt = cls.halt

        def tick(node: Any) -> Status:
            status: Status = base_tick(node)
            probe.saw(node, status)
            return status

        def halt(node: Any) -> None:
            base_halt(node)
            probe.saw(node, IDLE)

        probed: type[Node] = type(
            f"Live{cls.__name__}",
            (cls,),
            {
                "__slots__": (),
                "tick": tick,
                "halt": halt,
                "__module__": __name__,
            },
        )
        self._classes[cls] = probed
        return probed

    def saw(self, node: Node, status: Status) -> None:
        """Record that ``node`` returned (or was halted to) ``status``."""
        key = id(node)
        if self.last.get(key) is not status:
            self.last[key] = status
            self.changes += 1
            self.seen.add(status.value)

    def status_of(self, node: Node) -> str:
        """The node's recorded status value (``IDLE`` if it never returned one)."""
        value: str = self.last.get(id(node), IDLE).value
        return value

    def detach(self) -> None:
        """Give every node its original class back (the probe records nothing more)."""
        for node, cls in self._swapped:
            node.__class__ = cls
        self._swapped.clear()
