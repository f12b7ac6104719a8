"""The blackboard's changes per tick, for ``skillc run --trace … --trace-blackboard``.

After each root tick the tracer compares every entry of the tree's
blackboards with what it saw last and records the changes as one trace
record ``{"tick": N, "blackboard": {KEY: VALUE, ...}}`` (a value of None: the
entry was emptied).  An entry of the root blackboard is named by its key; an
entry local to a subtree instance by the SubTree node's path, ``/`` and the
key (an entry a subtree remaps to its caller's is the caller's entry and
carries the caller's name).  Values that are not JSON are recorded as their
``str()``.  Tick 0 holds the entries set before the first tick (a SubTree's
literal ports).
"""

from __future__ import annotations

import json
from typing import Any

from ..blackboard import EMPTY, Blackboard, Entry
from ..nodes.decorators import SubTree
from ..status import Status
from ..tree import Tree
from .observer import HookedTree, walk


def _scopes(tree: Tree) -> list[tuple[str, Blackboard]]:
    scopes: list[tuple[str, Blackboard]] = [("", tree.blackboard)]
    for node in walk(tree.root):
        if isinstance(node, SubTree) and isinstance(node.blackboard, Blackboard):
            scopes.append((node.path + "/", node.blackboard))
    return scopes


def _encode(value: Any) -> str:
    return json.dumps(value, default=str, sort_keys=True)


class BlackboardTracer:
    """Records the blackboard's changes after every tick of a :class:`HookedTree`."""

    def __init__(self, tree: HookedTree) -> None:
        self.records: list[dict[str, Any]] = []
        self._seen: dict[str, str | None] = {}
        self._entries: list[tuple[str, Entry]] = []
        self.rescan(tree)
        self._record(0)
        tree.after.append(self._after)

    def rescan(self, tree: Tree) -> None:
        """Find the entries again (after a hot reload replaced the tree's nodes)."""
        seen: set[int] = set()
        entries: list[tuple[str, Entry]] = []
        for prefix, bb in _scopes(tree):
            for key, entry in sorted(bb.entries.items()):
                if id(entry) not in seen:
                    seen.add(id(entry))
                    entries.append((prefix + key, entry))
        self._entries = entries

    def _after(self, tree: HookedTree, status: Status | None) -> None:
        # entries can be created while the tree runs (an output port written late): rescan cheaply
        self.rescan(tree)
        self._record(tree.ctx.tick)

    def _record(self, tick: int) -> None:
        changes: dict[str, Any] = {}
        seen = self._seen
        for name, entry in self._entries:
            value = entry.value
            code = None if value is EMPTY else _encode(value)
            if seen.get(name) != code:
                if code is None and name not in seen:
                    continue
                seen[name] = code
                changes[name] = None if code is None else json.loads(code)
        if changes:
            self.records.append({"tick": tick, "blackboard": changes})


def merge(trace: list[dict[str, Any]], records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """``trace`` with the blackboard ``records`` placed after the last record of their tick."""
    out: list[dict[str, Any]] = []
    pending = list(records)
    for record in trace:
        tick = record.get("tick")
        while pending and (tick is None or pending[0]["tick"] < tick):
            out.append(pending.pop(0))
        out.append(record)
    # the final {"result": ...} record stays last
    if out and "result" in out[-1]:
        last = out.pop()
        out.extend(pending)
        out.append(last)
    else:
        out.extend(pending)
    return out
