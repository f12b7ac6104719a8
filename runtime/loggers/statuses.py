"""The status each node of a run last took, for pictures and the console tree.

A completed tick leaves most nodes IDLE again (a parent resets its children),
so the state worth showing is each node's last status other than IDLE and the
tick it took it in.
"""

from __future__ import annotations

from typing import Any

from ..nodes.base import Node
from ..status import Status
from ..tree import Tree
from .observer import observe
from .xmltree import NodeInfo, tree_nodes


class StatusTracker:
    """Records, per node UID, its last non-IDLE status and the tick of it."""

    def __init__(self, doc: Any, tree: Tree) -> None:
        self.infos: list[NodeInfo] = tree_nodes(doc, tree)
        self._uids = {id(info.node): info.uid for info in self.infos}
        self._tick = tree.ctx
        self.last: dict[int, tuple[Status, int]] = {}
        self._detach = observe(tree.root, self._changed)

    def _changed(self, node: Node, old: Status, new: Status) -> None:
        if new is not Status.IDLE:
            uid = self._uids.get(id(node))
            if uid is not None:
                self.last[uid] = (new, self._tick.tick)

    def statuses(self, tick: int | None = None) -> dict[int, Status]:
        """The last status of every node that had one (only those of ``tick`` if given)."""
        return {uid: st for uid, (st, t) in self.last.items() if tick is None or t == tick}

    @property
    def tick(self) -> int:
        """The tick in progress (or the last one done)."""
        return self._tick.tick

    def close(self) -> None:
        """Stop observing."""
        self._detach()
